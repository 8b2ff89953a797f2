#include "marssim/estimation/scan_placer.hpp"

#include <algorithm>

namespace marssim::estimation {

ScanPlacer::ScanPlacer(std::vector<PlacedLaser> lasers, Sink sink)
    : lasers_(std::move(lasers)), sink_(std::move(sink)) {}

void ScanPlacer::AddScan(std::size_t laser, const comm::LaserScan& scan) {
  const core::Time last_beam = scan.size() ? scan.BeamTime(scan.size() - 1) : scan.stamp;
  pending_.push_back({laser, scan, std::nullopt, last_beam});
  if (laser < early_syncs_.size() && early_syncs_[laser] && early_syncs_[laser]->stamp == scan.stamp) {
    pending_.back().sync = early_syncs_[laser];
  }
  PlaceReady();
}

void ScanPlacer::AddSync(std::size_t laser, const comm::TurretSync& sync) {
  for (Pending& p : pending_) {
    if (p.laser == laser && p.scan.stamp == sync.stamp) {
      p.sync = sync;
      return;
    }
  }
  if (early_syncs_.size() <= laser) early_syncs_.resize(laser + 1);
  early_syncs_[laser] = sync;  // its scan is still to come
}

void ScanPlacer::AddPose(core::Time stamp, const Eigen::Isometry3d& X_NB) {
  if (!first_pose_) first_pose_ = stamp;
  poses_.emplace_back(stamp, X_NB);
  PlaceReady();
  // Keep the poses the oldest waiting scan needs (one at or before its first
  // beam), or only the newest one when none waits.
  const core::Time keep_from = pending_.empty() ? stamp : pending_.front().scan.stamp;
  while (poses_.size() > 1 && poses_[1].first <= keep_from) poses_.pop_front();
}

void ScanPlacer::PlaceReady() {
  while (!pending_.empty()) {
    Pending& p = pending_.front();
    const bool covered_from = first_pose_ && *first_pose_ <= p.scan.stamp;
    if (covered_from && (poses_.empty() || poses_.back().first < p.last_beam)) return;  // its poses are still to come
    PlacedScan out{p.laser, p.scan.stamp, std::nullopt, 0, Eigen::Isometry3d::Identity()};
    const PlacedLaser& laser = lasers_.at(p.laser);
    if (covered_from && (p.sync || !laser.mount.turret)) {
      out.placed = PlaceScan(laser.mount, p.sync ? &*p.sync : nullptr, p.scan, laser.echoes,
                             [this](core::Time t) { return PoseAt(t); });
      out.mid_stamp = p.scan.size() ? p.scan.BeamTime(p.scan.size() / 2) : p.scan.stamp;
      out.X_NB_mid = PoseAt(out.mid_stamp);
    }
    pending_.pop_front();
    sink_(std::move(out));
  }
}

Eigen::Isometry3d ScanPlacer::PoseAt(core::Time t) const {
  auto after = std::lower_bound(poses_.begin(), poses_.end(), t,
                                [](const auto& pose, core::Time x) { return pose.first < x; });
  if (after == poses_.end()) return poses_.back().second;
  if (after == poses_.begin() || after->first == t) return after->second;
  const auto& [t0, X0] = *(after - 1);
  const auto& [t1, X1] = *after;
  // Between two solutions one IMU interval apart: linear in position, slerp in attitude.
  const double u = static_cast<double>(t - t0) / static_cast<double>(t1 - t0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(X0.linear()).slerp(u, Eigen::Quaterniond(X1.linear())).toRotationMatrix();
  X.translation() = (1.0 - u) * X0.translation() + u * X1.translation();
  return X;
}

void ScanPlacer::Finish() {
  while (!pending_.empty()) {
    sink_({pending_.front().laser, pending_.front().scan.stamp, std::nullopt, 0, Eigen::Isometry3d::Identity()});
    pending_.pop_front();
  }
}

}  // namespace marssim::estimation
