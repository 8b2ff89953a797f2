#include "marssim/core/parallel.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace marssim::core {

TEST(ParallelFor, VisitsEveryIndexOnce) {
  std::vector<int> hits(10007, 0);
  ParallelFor(hits.size(), [&](std::size_t i) { hits[i] += 1; });
  for (int h : hits) EXPECT_EQ(h, 1);
}

TEST(ParallelFor, RethrowsTheFirstError) {
  EXPECT_THROW(ParallelFor(100, [](std::size_t i) {
                 if (i == 42) throw std::runtime_error("boom");
               }),
               std::runtime_error);
}

// The worker pool is reused call after call, and a body may itself call
// ParallelFor (the mapper does, inside the per-map loop).
TEST(ParallelFor, ManyCallsInARowAndNestedCallsVisitEveryIndexOnce) {
  std::vector<int> hits(64 * 50, 0);
  for (std::size_t call = 0; call < 2000; ++call) {
    ParallelFor(2, [&](std::size_t i) { hits[(call % 50) * 64 + i] += 1; });
  }
  ParallelFor(4, [&](std::size_t outer) {
    ParallelFor(16, [&](std::size_t inner) { hits[outer * 16 + inner] += 1000; });
  });
  for (std::size_t k = 0; k < hits.size(); ++k) {
    const int from_calls = k % 64 < 2 ? 40 : 0;  // 2000 calls over 50 rows
    EXPECT_EQ(hits[k], from_calls + (k < 64 ? 1000 : 0)) << k;
  }
}

TEST(ParallelFor, ZeroItemsIsANoOp) {
  ParallelFor(0, [](std::size_t) { FAIL(); });
}

}  // namespace marssim::core
