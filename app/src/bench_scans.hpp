#pragma once
// Simulated UTM-30LX scans for the benchmarks: a UGV's turret or a UAV's
// vertical scanner driven along a straight line over generated Mars terrain.
#include <Eigen/Geometry>

#include <vector>

#include "marssim/core/frames.hpp"
#include "marssim/core/time.hpp"
#include "marssim/terrain/height_grid.hpp"
#include "marssim/terrain/ray_scene.hpp"

namespace marssim::app {

/// The benchmarks' terrain: 200 m square, 0.2 m posts, dense craters and rocks.
terrain::HeightGrid BenchTerrain();

/// One scan placed on its true poses, in N.
struct BenchScan {
  core::Time stamp = 0;
  Eigen::Isometry3d X_NB_mid = Eigen::Isometry3d::Identity();  // the body at the scan's middle
  Eigen::Vector3d origin_N = Eigen::Vector3d::Zero();          // the laser at the scan's start
  std::vector<Eigen::Vector3d> points_N;
};

/// A straight pass through the terrain's centre: east on a turret (0.5 m/s,
/// 0.5 m up, 4 s per revolution) or a UAV's vertical mount (2 m/s, 10 m up);
/// `westward` flies it back, `north_offset_m` beside the centre line.
struct BenchPass {
  bool turret = true;
  double seconds = 10.0;
  bool westward = false;
  double north_offset_m = 0.0;
};
std::vector<BenchScan> SimulateBenchScans(const terrain::RayScene& scene, const terrain::HeightGrid& grid,
                                          const core::MapFrame& frame, const BenchPass& pass);

}  // namespace marssim::app
