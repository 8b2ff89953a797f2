#pragma once
#include <Eigen/Core>

#include <functional>
#include <vector>

#include "marssim/comm/laser_mount_geometry.hpp"
#include "marssim/comm/laser_scan.hpp"
#include "marssim/core/pose_track.hpp"

namespace marssim::estimation {

/// The points of a scan's valid beams in the frame of `X_AL` (the laser pose the
/// vehicle believes, per beam firing time): p_A = R_AL·(r·(cos α, sin α, 0)) + p_AL.
/// Appends to `points_A`; `origins_A` (optional) gets the laser position of each.
void ProjectScan(const comm::LaserScan& scan, const core::PoseTrack& X_AL,
                 std::vector<Eigen::Vector3d>* points_A, std::vector<Eigen::Vector3d>* origins_A = nullptr);

/// The laser pose X_AL over one scan as the vehicle reconstructs it (paper
/// 3.4.1): on a turret, the encoder angle latched by the scan's sync pulse at
/// `t0`, advanced at the nominal turret rate, through the mount geometry; on
/// the body poses X_AB(t) it is given. Sampled at t0 + k·span/knots, k = 0 … knots,
/// in the time base of X_AB (the same as the scan's stamps when it projects them).
/// `sync` is null for a fixed mount.
core::PoseTrack LaserTrack(const comm::LaserMountGeometry& mount, const comm::TurretSync* sync, core::Time t0,
                           core::Time span, int knots, const std::function<Eigen::Isometry3d(core::Time)>& X_AB);

/// A scan's valid beams placed in A, and the laser's position at mid-scan.
struct PlacedPoints {
  std::vector<Eigen::Vector3d> points_A;
  Eigen::Vector3d origin_A = Eigen::Vector3d::Zero();
};

/// The whole chain for one scan on the body poses X_AB(t), in the scan's own
/// time base: LaserTrack over the scan's beams (kKnotsPerScan knots), then
/// ProjectScan. The vehicle's placement and the simulator's truth-pose
/// reference both use it, so that they differ only by the poses.
constexpr int kKnotsPerScan = 16;  // a UTM scan's 18.75 ms of beams: knots 1.2 ms apart
PlacedPoints PlaceScan(const comm::LaserMountGeometry& mount, const comm::TurretSync* sync, const comm::LaserScan& scan,
                       const std::function<Eigen::Isometry3d(core::Time)>& X_AB);

}  // namespace marssim::estimation
