#pragma once
#include <Eigen/Geometry>

#include <vector>

#include "marssim/core/time.hpp"

namespace marssim::vehicles {

/// A timed pose of the body frame B in N.
struct Waypoint {
  core::Time t = 0;
  Eigen::Isometry3d X_NB = Eigen::Isometry3d::Identity();
};

/// Timed poses of a body: straight lines at constant speed between them,
/// attitude slerped; the pose is held before the first and after the last.
/// A scripted vehicle's route, or a vehicle's truth as physics records it.
class Trajectory {
 public:
  /// Waypoints with strictly increasing times (an InputError otherwise).
  explicit Trajectory(std::vector<Waypoint> waypoints);

  /// Adds a pose later than the last one (a std::logic_error otherwise). Poses up to
  /// the one before it no longer change: X_NB(t) is final for t <= end_time().
  void Append(const Waypoint& w);
  core::Time end_time() const { return waypoints_.back().t; }

  Eigen::Isometry3d X_NB(core::Time t) const;
  /// Length of the path in metres.
  double PathLength() const;
  const std::vector<Waypoint>& waypoints() const { return waypoints_; }

 private:
  std::vector<Waypoint> waypoints_;
};

}  // namespace marssim::vehicles
