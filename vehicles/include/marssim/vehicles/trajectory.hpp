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
  /// Forgets the poses before the last one at or before t, which X_NB(t) is
  /// interpolated from, so X_NB is unchanged from t on. A run's truth is kept
  /// only as far back as its slowest reader needs it: at 500 poses a second it
  /// would otherwise grow by 0.24 GB per vehicle-hour.
  void DropBefore(core::Time t);
  /// How many poses DropBefore forgot: waypoints()[i] is pose first_index() + i
  /// of all the trajectory ever held.
  std::size_t first_index() const { return dropped_; }

  /// A std::logic_error for a time before the poses kept since DropBefore.
  Eigen::Isometry3d X_NB(core::Time t) const;
  /// The body origin's velocity in N at t: the slope of the straight line t is
  /// on (the next one's on a pose), zero where the pose is held. Same errors.
  Eigen::Vector3d v_NB_N(core::Time t) const;
  const std::vector<Waypoint>& waypoints() const { return waypoints_; }

 private:
  std::vector<Waypoint> waypoints_;
  std::size_t dropped_ = 0;
};

}  // namespace marssim::vehicles
