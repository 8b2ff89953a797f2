#include "marssim/estimation/laser_odometry.hpp"

#include "marssim/core/error.hpp"

namespace marssim::estimation {

void LaserOdometryConfig::Validate() const {
  map.Validate();
  registration.Validate();
  core::RequireInside("laser_odometry", "sweep_s", sweep_s, kSweep);
  core::RequireInside("laser_odometry", "downsample_m", downsample_m, kDownsample);
  core::RequireInside("laser_odometry", "map_cell_m", map_cell_m, kMapCell);
  core::RequireInside("laser_odometry", "map_drift_m", map_drift_m, kDrift);
  core::RequireInside("laser_odometry", "map_drift_rad", map_drift_rad, kDrift);
  core::RequireInside("laser_odometry", "gate_probability", gate_probability, kGate);
}

LaserOdometry::LaserOdometry(const LaserOdometryConfig& config) : config_(config), map_(config.map) {
  config_.Validate();
}

std::optional<SweepFix> LaserOdometry::AddScan(PlacedScan scan, const Eigen::Isometry3d& X_KN) {
  if (!scan.placed) return std::nullopt;
  for (Eigen::Vector3d& p : scan.placed->points_A) p = X_KN * p;
  scan.placed->origin_A = X_KN * scan.placed->origin_A;
  scan.X_NB_mid = X_KN * scan.X_NB_mid;  // now X_KB
  std::optional<SweepFix> fix;
  if (!sweep_.empty() && scan.stamp - sweep_.front().stamp >= core::FromSeconds(config_.sweep_s)) fix = CloseSweep();
  sweep_.push_back(std::move(scan));
  return fix;
}

void LaserOdometry::JoinPending() {
  if (pending_.empty()) return;
  map_.Insert(VoxelDownsample(pending_, config_.map_cell_m));
  map_.RemoveFarFrom(*last_center_);
  pending_.clear();
}

SweepFix LaserOdometry::CloseSweep() {
  JoinPending();
  SweepFix fix;
  const PlacedScan& middle = sweep_[sweep_.size() / 2];
  fix.stamp = middle.mid_stamp;
  fix.X_KB_placed = middle.X_NB_mid;
  const Eigen::Vector3d center = fix.X_KB_placed.translation();
  std::vector<Eigen::Vector3d> points;
  for (const PlacedScan& s : sweep_) points.insert(points.end(), s.placed->points_A.begin(), s.placed->points_A.end());
  sweep_.clear();
  fix.points = points.size();
  fix.first = map_.empty();
  if (!fix.first) {
    const std::vector<Eigen::Vector3d> registered = VoxelDownsample(points, config_.downsample_m);
    fix.registered = registered.size();
    fix.registration = RegisterSweep(map_, registered, center, config_.registration);
    for (Eigen::Vector3d& p : points) p = fix.registration.correction * p;
  }
  const Eigen::Vector3d center_K = fix.registration.correction * center;
  fix.travelled_m = last_center_ ? (center_K - *last_center_).norm() : 0.0;
  last_center_ = center_K;
  pending_ = std::move(points);
  if (fix.first) JoinPending();
  return fix;
}

}  // namespace marssim::estimation
