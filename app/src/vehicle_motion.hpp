#pragma once
// The vehicles' true motion over a run: scripted routes sampled up front,
// vehicles with a mission stepped by the fleet one physics step at a time.
// Private to the Simulation.
#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "marssim/app/world.hpp"
#include "marssim/core/error.hpp"
#include "marssim/vehicles/fleet.hpp"

namespace marssim::app {

class VehicleMotion {
 public:
  /// Input errors (a scripted route off the DEM, a quadrotor that cannot
  /// hover) are thrown here, before a run writes anything.
  explicit VehicleMotion(const World& world);
  ~VehicleMotion();

  /// Steps the fleet, every pilot following its truth, until every truth is
  /// final up to t (clamped to the end).
  void AdvanceTo(core::Time t);
  /// One physics step, short of the end: the pilot of vehicle v follows
  /// `followed[v]` where it is given, else its truth.
  void Step(const std::vector<std::optional<vehicles::FollowedState>>& followed);
  /// Up to where the fleet's truth is final: the end for a fleet of none.
  core::Time physics_time() const { return fleet_ ? std::min(fleet_->time(), end_) : end_; }
  /// Vehicle v's truth (X_NB), final up to the time advanced to, from the time
  /// given to DropTruthBefore.
  const vehicles::Trajectory& truth(std::size_t v) const;
  /// Forgets a vehicle with a mission's truth before t but the pose X_NB(t)
  /// reads; a scripted route, sampled whole before the run, is kept.
  void DropTruthBefore(std::size_t v, core::Time t);
  bool has_mission(std::size_t v) const { return fleet_index_[v] != kNone; }
  /// For a vehicle with a mission: the names of its wheel or rotor states, the
  /// rows of them (t_s first) recorded since the last take, and its mission figures so far.
  const std::vector<std::string>& state_header(std::size_t v) const { return log_->states(fleet_index_[v]).header; }
  std::vector<std::vector<double>> TakeStateRows(std::size_t v) { return log_->TakeStateRows(fleet_index_[v]); }
  vehicles::MissionFigures figures(std::size_t v) const { return fleet_->Figures(fleet_index_[v]); }
  /// For a UGV with a mission and wheel encoders: its wheel angles at every
  /// physics step, from the last one at or before the time given to
  /// DropWheelAnglesBefore.
  const vehicles::WheelAngleLog& wheel_angles(std::size_t v) const { return log_->wheel_angles(fleet_index_[v]); }
  void DropWheelAnglesBefore(std::size_t v, core::Time t) { log_->DropWheelAnglesBefore(fleet_index_[v], t); }
  /// Vehicle v drives on `command` instead of its pilot (nullopt: its pilot
  /// again) from the next physics step; an InputError naming a vehicle that
  /// follows a script, or a command that does not fit it (Fleet::Command).
  void Command(std::size_t v, std::optional<vehicles::ExternalCommand> command) {
    fleet_->Command(CommandedMember(v), std::move(command));
  }
  /// Vehicle v's pilot goes to `to` after `wait_s` (Fleet::Redirect).
  void Redirect(std::size_t v, const vehicles::MissionWaypoint& to, double wait_s) {
    fleet_->Redirect(CommandedMember(v), to, wait_s);
  }
  /// Faults so far: the scripted routes' first, then the fleet's by vehicle.
  std::vector<Fault> faults() const;

 private:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  /// Vehicle v's fleet member; an InputError for one that follows a script.
  std::size_t CommandedMember(std::size_t v) const {
    if (!has_mission(v)) {
      throw core::InputError("vehicle '" + w_.vehicles[v].name + "' follows a scripted route: it takes no commands");
    }
    return fleet_index_[v];
  }

  const World& w_;
  core::Time end_;
  std::vector<vehicles::Trajectory> scripted_;  // per vehicle; unused for fleet vehicles
  std::vector<Fault> scripted_faults_;
  std::vector<std::size_t> fleet_index_, fleet_vehicle_;  // vehicle -> fleet member, and back
  std::unique_ptr<vehicles::PhysicsWorld> physics_;
  std::unique_ptr<vehicles::Fleet> fleet_;
  std::unique_ptr<vehicles::FleetLog> log_;
};

}  // namespace marssim::app
