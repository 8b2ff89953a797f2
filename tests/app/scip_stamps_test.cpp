#include "scip_stamps.hpp"

#include <gtest/gtest.h>

namespace marssim::app {
namespace {

comm::LaserScan Scan(core::Time stamp) {
  comm::LaserScan s;
  s.stamp = stamp;
  return s;
}

}  // namespace

TEST(ScipStamps, ATurretScanTakesTheStampOfItsSyncPulseWhicheverComesFirst) {
  ScipStamps stamps(true);
  EXPECT_TRUE(stamps.AddSync(100'000'300).empty());
  auto ready = stamps.AddScan(Scan(100'000'000));  // the timer's whole millisecond
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_EQ(ready[0].stamp, 100'000'300);
  EXPECT_TRUE(stamps.AddScan(Scan(125'000'000)).empty());  // its pulse has not come yet
  ready = stamps.AddSync(125'000'900);
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_EQ(ready[0].stamp, 125'000'900);
  EXPECT_EQ(stamps.unmatched(), 0u);
}

TEST(ScipStamps, AScanNoPulseComesForIsDroppedAfterASecondOfPulses) {
  ScipStamps stamps(true);
  EXPECT_TRUE(stamps.AddScan(Scan(50'000'000)).empty());
  EXPECT_TRUE(stamps.AddSync(500'000'000).empty());
  const auto ready = stamps.AddSync(1'100'000'000);
  EXPECT_TRUE(ready.empty());
  EXPECT_EQ(stamps.unmatched(), 1u);
}

TEST(ScipStamps, ALaserWithoutATurretKeepsItsTimersStamp) {
  ScipStamps stamps(false);
  const auto ready = stamps.AddScan(Scan(42'000'000));
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_EQ(ready[0].stamp, 42'000'000);
}

}  // namespace marssim::app
