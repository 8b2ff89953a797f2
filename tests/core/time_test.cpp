#include "marssim/core/time.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace marssim::core {

TEST(Time, SecondsRoundTripToTheNanosecond) {
  EXPECT_EQ(FromSeconds(1.5), 1'500'000'000);
  EXPECT_EQ(FromSeconds(0.025), 25'000'000);
  EXPECT_EQ(FromSeconds(-2e-9), -2);
  EXPECT_DOUBLE_EQ(ToSeconds(FromSeconds(3600.000000001)), 3600.000000001);
}

TEST(Time, HoldsCenturiesOfNanoseconds) {
  const Time hundred_years = FromSeconds(100.0 * 365.25 * 86400.0);
  EXPECT_GT(hundred_years, 0);
  EXPECT_NEAR(ToSeconds(hundred_years), 3.15576e9, 1.0);
}

TEST(Time, BracketTimeFindsTheSampleAtOrBeforeAndTheFractionToTheNext) {
  const std::vector<Time> t{10, 20, 40};
  auto at = [&](Time q) { return BracketTime(t, q, [](Time v) { return v; }); };
  EXPECT_EQ(at(5).a, 0u);  // before the first: the first
  EXPECT_EQ(at(5).s, 0.0);
  EXPECT_EQ(at(10).a, 0u);
  EXPECT_EQ(at(10).s, 0.0);
  EXPECT_EQ(at(15).a, 0u);
  EXPECT_DOUBLE_EQ(at(15).s, 0.5);
  EXPECT_EQ(at(20).a, 1u);  // on a sample: that sample, s = 0
  EXPECT_EQ(at(20).s, 0.0);
  EXPECT_EQ(at(35).a, 1u);
  EXPECT_DOUBLE_EQ(at(35).s, 0.75);
  EXPECT_EQ(at(40).a, 2u);  // at or after the last: the last
  EXPECT_EQ(at(99).a, 2u);
  EXPECT_EQ(at(99).s, 0.0);
  const std::vector<Time> one{7};
  EXPECT_EQ(BracketTime(one, 3, [](Time v) { return v; }).a, 0u);
  EXPECT_EQ(BracketTime(one, 9, [](Time v) { return v; }).a, 0u);
}

}  // namespace marssim::core
