#pragma once
// What a viewer draws of a laser's newest scan.
#include <Eigen/Core>

#include <vector>

#include "marssim/core/time.hpp"

namespace marssim::app {

/// The latest scan of one laser: where it was taken and the points it saw (N,
/// placed on the truth poses).
struct LatestScan {
  core::Time t_first = -1;  // -1: no scan yet
  Eigen::Vector3d origin_N = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> points_N;
};

}  // namespace marssim::app
