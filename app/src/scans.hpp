#pragma once
// Scans of a run: which ones to simulate, and simulating one. Private to the runner.
#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "marssim/app/world.hpp"
#include "marssim/comm/laser_scan.hpp"

namespace marssim::app {

struct ScanJob {
  std::size_t vehicle, laser;
  std::uint64_t index;
  core::Time t_first;
};

/// What one scan gives the evaluators and the map: points from the vehicle's
/// view (its pose belief — truth for now — and its encoder), plus the truth normals.
struct ScanOutput {
  comm::LaserScan scan;      // as the vehicle receives it: readout-unit stamps
  comm::TurretSync sync;     // the turret encoder at the scan's sync pulse
  std::vector<Eigen::Vector3d> points_N;
  std::vector<Eigen::Vector3f> normals_N;
  std::vector<std::uint32_t> surfaces;
  Eigen::Vector3d origin_N = Eigen::Vector3d::Zero();
};

/// Every scan of every laser that ends within the scene, in order of start time.
std::vector<ScanJob> PlanScans(const World& w);
/// The longest a scan takes from its first beam to its last: truth must be
/// final this far past a scan's t_first before it is simulated.
constexpr core::Time kLongestScan = sensors::kUtmScanPeriod;
/// One scan, each beam at its firing time from the vehicle's truth, stamped by
/// its clock; deterministic in (seed, vehicle, laser, index).
ScanOutput SimulateScan(const World& w, const vehicles::Trajectory& truth, const sensors::ReadoutClock& clock,
                        const ScanJob& job);

}  // namespace marssim::app
