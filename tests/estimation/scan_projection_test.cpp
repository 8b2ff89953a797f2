#include "marssim/estimation/scan_projection.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace marssim::estimation {

TEST(ScanProjection, PlacesValidBeamsAlongTheirAngleAtTheirPose) {
  comm::LaserScan scan;
  scan.first_step = 540;
  scan.range_m = {2.0f, 0.0f, 3.0f};
  scan.status = {comm::BeamStatus::kOk, comm::BeamStatus::kNoReturn, comm::BeamStatus::kOk};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(1, 2, 3);
  std::vector<Eigen::Vector3d> points, origins;
  ProjectScan(scan, core::PoseTrack::Constant(X), &points, &origins);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_TRUE(points[0].isApprox(Eigen::Vector3d(3, 2, 3)));
  const double a = 2 * 2 * M_PI / 1440;
  EXPECT_TRUE(points[1].isApprox(Eigen::Vector3d(1 + 3 * std::cos(a), 2 + 3 * std::sin(a), 3)));
  EXPECT_TRUE(origins[1].isApprox(X.translation()));
}

TEST(LaserTrack, ATurretIsPlacedFromItsSyncPulseAdvancedAtTheNominalRate) {
  const comm::LaserMountGeometry turret = comm::UgvTurret(Eigen::Vector3d(0.1, 0, -0.2), 0.25);
  const comm::TurretSync sync{0, 1.2, 0.5};
  auto X_AB = [](core::Time t) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(core::ToSeconds(t), 0, 0);  // 1 m/s along x
    return X;
  };
  const core::Time t0 = core::FromSeconds(3.0), span = 18'750'000;
  const core::PoseTrack track = LaserTrack(turret, &sync, t0, span, 16, X_AB);
  for (const core::Time t : {t0, t0 + span / 2, t0 + span}) {
    const Eigen::Isometry3d expected = X_AB(t) * turret.X_BL_AtAngle(1.2 + 0.5 * core::ToSeconds(t - t0));
    EXPECT_TRUE(track.At(t).isApprox(expected, 1e-9)) << t;
  }
  // A fixed mount has no encoder: the sync is not needed.
  const comm::LaserMountGeometry fixed = comm::UavVerticalMount(Eigen::Vector3d(0, 0, 0.1));
  EXPECT_TRUE(LaserTrack(fixed, nullptr, t0, span, 16, X_AB).At(t0 + span).isApprox(X_AB(t0 + span) * fixed.X_BL, 1e-12));
}

}  // namespace marssim::estimation
