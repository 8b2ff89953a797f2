#include "marssim/core/interval.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "marssim/core/error.hpp"

namespace marssim::core {

TEST(Interval, ContainsItsClosedEndsButNotNaN) {
  constexpr Interval i{0.5, 2.0};
  EXPECT_TRUE(i.Contains(0.5));
  EXPECT_TRUE(i.Contains(2.0));
  EXPECT_FALSE(i.Contains(2.0000001));
  EXPECT_FALSE(i.Contains(std::nan("")));
}

TEST(Interval, RequireInsideNamesTheContextKeyRangeAndValue) {
  EXPECT_NO_THROW(RequireInside("mapping", "resolution_m", 0.1, {0.01, 10.0}));
  try {
    RequireInside("mapping", "resolution_m", 20.0, {0.01, 10.0});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "mapping: resolution_m must be in [0.01, 10], got 20");
  }
}

}  // namespace marssim::core
