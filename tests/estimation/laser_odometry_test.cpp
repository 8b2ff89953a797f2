#include "marssim/estimation/laser_odometry.hpp"

#include <gtest/gtest.h>

#include "marssim/core/error.hpp"
#include "surface_sampling.hpp"

namespace marssim::estimation {
namespace {

using testing::Outcrop;
using testing::Rectangle;

constexpr core::Time kScan = 25'000'000;  // 40 Hz

Eigen::Isometry3d Body(const Eigen::Vector3d& offset = Eigen::Vector3d::Zero()) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(10, 5, -1) + offset;
  return X;
}

/// The scene's points as `count` scans from stamp `first`, placed on a pose
/// that is `offset` off the truth (so the points are off by as much).
std::vector<PlacedScan> Scans(int count, core::Time first, const Eigen::Vector3d& offset, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const std::vector<Eigen::Vector3d> points = testing::SampleRectangles(Outcrop(), 0.15, 0.01, rng);
  std::vector<PlacedScan> scans(count);
  for (int k = 0; k < count; ++k) {
    PlacedScan& s = scans[k];
    s.stamp = first + k * kScan;
    s.mid_stamp = s.stamp + kScan / 2;
    s.X_NB_mid = Body(offset);
    s.placed = PlacedPoints{};
    for (std::size_t i = k; i < points.size(); i += count) s.placed->points_A.push_back(points[i] + offset);
  }
  return scans;
}

LaserOdometryConfig Config() {
  LaserOdometryConfig c;
  c.sweep_s = 0.5;
  return c;
}

/// Feeds the scans; returns the fixes they closed.
std::vector<SweepFix> Feed(LaserOdometry& lo, std::vector<PlacedScan> scans,
                           const Eigen::Isometry3d& X_KN = Eigen::Isometry3d::Identity()) {
  std::vector<SweepFix> fixes;
  for (PlacedScan& s : scans) {
    if (auto fix = lo.AddScan(std::move(s), X_KN)) fixes.push_back(std::move(*fix));
  }
  return fixes;
}

}  // namespace

TEST(LaserOdometry, ASweepClosesWithTheFirstScanPastItsSpanAndTheFirstOnlyAnchors) {
  LaserOdometry lo(Config());
  std::vector<SweepFix> fixes = Feed(lo, Scans(20, 0, Eigen::Vector3d::Zero(), 1));  // 0.475 s: still open
  EXPECT_TRUE(fixes.empty());
  EXPECT_TRUE(lo.map().empty());
  fixes = Feed(lo, Scans(1, 20 * kScan, Eigen::Vector3d::Zero(), 2));
  ASSERT_EQ(fixes.size(), 1u);
  EXPECT_TRUE(fixes[0].first);
  EXPECT_EQ(fixes[0].stamp, 10 * kScan + kScan / 2);  // the middle scan's middle beam
  EXPECT_GT(lo.map().planes(), 1000u);
}

TEST(LaserOdometry, ALaterSweepOnADriftedPoseMeasuresThePoseInTheMap) {
  LaserOdometry lo(Config());
  Feed(lo, Scans(21, 0, Eigen::Vector3d::Zero(), 1));
  // The next sweep's poses have drifted 20 cm east and 10 cm down; an unplaced
  // scan among them is skipped.
  std::vector<PlacedScan> scans = Scans(21, 21 * kScan, {0.0, 0.2, 0.1}, 3);
  scans[5].placed.reset();
  const std::vector<SweepFix> fixes = Feed(lo, std::move(scans));
  ASSERT_EQ(fixes.size(), 1u);
  const SweepFix& fix = fixes[0];
  EXPECT_FALSE(fix.first);
  EXPECT_EQ(fix.registration.Status(), "full");
  // Within 2 cm: the map holds a 20 cm subsample of the first sweep's points.
  EXPECT_LT((fix.X_KB().translation() - Body().translation()).norm(), 0.02);
  EXPECT_NEAR(fix.travelled_m, 0.0, 0.02);  // both sweeps centred on the same true place
}

TEST(LaserOdometry, TakesTheScansIntoTheMapsFrameFirst) {
  LaserOdometry lo(Config());
  Feed(lo, Scans(21, 0, Eigen::Vector3d::Zero(), 1));
  // The filter now believes K lies 0.3 m north of where it did: X_KN shifts
  // the next sweep by −0.3 m before registering, and the pose in K comes out
  // where the map says, whatever N is.
  Eigen::Isometry3d X_KN = Eigen::Isometry3d::Identity();
  X_KN.translation() = Eigen::Vector3d(-0.3, 0, 0);
  const std::vector<SweepFix> fixes = Feed(lo, Scans(21, 21 * kScan, {0.3, 0.0, 0.0}, 3), X_KN);
  ASSERT_EQ(fixes.size(), 1u);
  EXPECT_LT(fixes[0].registration.delta.head<3>().norm(), 0.02);  // nothing left to correct
  EXPECT_LT((fixes[0].X_KB().translation() - Body().translation()).norm(), 0.02);
}

TEST(LaserOdometry, RefusesABadConfigNamingTheKey) {
  LaserOdometryConfig c = Config();
  c.sweep_s = 0.0;
  try {
    LaserOdometry lo(c);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sweep_s"), std::string::npos) << e.what();
  }
}

}  // namespace marssim::estimation
