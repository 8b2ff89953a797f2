#include "marssim/vehicles/trajectory.hpp"

#include <stdexcept>

#include "marssim/core/error.hpp"
#include "marssim/core/rotation.hpp"

namespace marssim::vehicles {

Trajectory::Trajectory(std::vector<Waypoint> waypoints) : waypoints_(std::move(waypoints)) {
  if (waypoints_.empty()) throw core::InputError("trajectory: needs at least one waypoint");
  for (std::size_t k = 1; k < waypoints_.size(); ++k) {
    if (waypoints_[k].t <= waypoints_[k - 1].t) {
      throw core::InputError("trajectory: waypoint " + std::to_string(k) +
                             " must come later than the one before it");
    }
  }
}

void Trajectory::Append(const Waypoint& w) {
  if (w.t <= end_time()) throw std::logic_error("Trajectory::Append: a pose must come later than the last one");
  waypoints_.push_back(w);
}

void Trajectory::DropBefore(core::Time t) {
  const std::size_t drop = core::BracketTime(waypoints_, t, [](const Waypoint& w) { return w.t; }).a;
  waypoints_.erase(waypoints_.begin(), waypoints_.begin() + static_cast<std::ptrdiff_t>(drop));
  dropped_ += drop;
}

Eigen::Isometry3d Trajectory::X_NB(core::Time t) const {
  const core::Time first = waypoints_.front().t;
  if (dropped_ > 0 && t < first) throw std::logic_error("Trajectory::X_NB: a time before the poses kept (DropBefore)");
  const auto [a, s] = core::BracketTime(waypoints_, t, [](const Waypoint& w) { return w.t; });
  // Inside, interpolate even on a waypoint (s = 0): its pose then comes out as
  // before, and the same whether or not the poses before it were dropped.
  if ((dropped_ == 0 && t <= first) || t >= waypoints_.back().t) return waypoints_[a].X_NB;
  return core::Interpolate(waypoints_[a].X_NB, waypoints_[a + 1].X_NB, s);
}

Eigen::Vector3d Trajectory::v_NB_N(core::Time t) const {
  const core::Time first = waypoints_.front().t;
  if (dropped_ > 0 && t < first) throw std::logic_error("Trajectory::v_NB_N: a time before the poses kept (DropBefore)");
  if ((dropped_ == 0 && t < first) || t >= waypoints_.back().t) return Eigen::Vector3d::Zero();
  const std::size_t a = core::BracketTime(waypoints_, t, [](const Waypoint& w) { return w.t; }).a;
  const Waypoint &from = waypoints_[a], &to = waypoints_[a + 1];
  return (to.X_NB.translation() - from.X_NB.translation()) / core::ToSeconds(to.t - from.t);
}

}  // namespace marssim::vehicles
