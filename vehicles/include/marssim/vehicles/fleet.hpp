#pragma once
// The fleet: every vehicle with a mission, its simulated body in one Bullet
// world and its pilot, advanced one physics step at a time.
#include <Eigen/Geometry>

#include <array>
#include <functional>
#include <optional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "marssim/core/time.hpp"
#include "marssim/vehicles/mission.hpp"
#include "marssim/vehicles/physics_world.hpp"
#include "marssim/vehicles/pilots.hpp"
#include "marssim/vehicles/trajectory.hpp"

namespace marssim::vehicles {

/// A runtime fault: reported with its time; the vehicle stops there, the run goes on.
struct VehicleFault {
  double t_s;
  std::string what;
};

/// A mission's figures so far.
struct MissionFigures {
  double cross_track_rms_m = 0.0;
  double cross_track_max_m = 0.0;
  double energy_j = 0.0;
  bool mission_complete = false;
};

/// Actuator speeds from outside the simulator (a user's controller over TCP):
/// they replace the vehicle's pilot until withdrawn.
struct ExternalCommand {
  enum class Kind { kWheelSpeeds, kRotorSpeeds, kBodyVelocity };
  Kind kind = Kind::kWheelSpeeds;
  std::array<double, 4> radps{};  // wheels FL, FR, RL, RR; or rotors, in quadrotor.hpp's order
  double forward_mps = 0.0, yaw_rate_radps = 0.0;  // kBodyVelocity (a UGV): through SkidSteerWheelSpeeds
};

class Fleet {
 public:
  /// Bodies start at their missions' first waypoints (mission.hpp); a UAV that
  /// starts airborne has its rotors spun up to hover. Throws an InputError
  /// naming a quadrotor that cannot hover in the air at the scene origin.
  /// `physics` must outlive the fleet.
  Fleet(PhysicsWorld& physics, std::vector<VehicleSpec> specs, double physics_rate_hz);
  ~Fleet();
  Fleet(const Fleet&) = delete;
  Fleet& operator=(const Fleet&) = delete;

  std::size_t size() const { return members_.size(); }
  const VehicleSpec& spec(std::size_t k) const;
  core::Time time() const { return t_; }   // truth time of the current state
  core::Time step() const { return step_; }
  double physics_rate_hz() const { return rate_hz_; }

  /// Vehicle k's true state now, in W.
  FollowedState Truth(std::size_t k) const;
  /// The same pose in N (body forward-right-down).
  Eigen::Isometry3d X_NB(std::size_t k) const;

  /// One physics step: each running vehicle's pilot follows `followed[k]`
  /// (one per vehicle), forces are applied and faults checked at the current
  /// time, then Bullet advances by step().
  void Step(const std::vector<FollowedState>& followed);
  /// The same with every pilot following its vehicle's truth.
  void Step();

  /// Vehicle k drives on `command` from the next step on, instead of its
  /// pilot; nullopt gives it back to its pilot, which picks the mission up from
  /// where the vehicle is. An InputError naming the vehicle when the kind does
  /// not fit it (wheels for a UGV, rotors for a quadrotor) or a speed is not
  /// finite or beyond its actuator's limit.
  void Command(std::size_t k, std::optional<ExternalCommand> command);
  /// Vehicle k's own pilot (any external command is dropped) stays where it
  /// is told it is at the next physics step for `wait_s`, then goes straight
  /// to `to` and stays there: its mission from then on. An InputError naming a
  /// waypoint off the DEM or a speed or height outside what a scene's mission may ask.
  void Redirect(std::size_t k, const MissionWaypoint& to, double wait_s = 0.0);

  bool stopped(std::size_t k) const;
  const std::vector<VehicleFault>& faults(std::size_t k) const;
  /// The wheel (UGV) or rotor (UAV) state now, and its column names.
  const std::vector<std::string>& state_header(std::size_t k) const;
  std::vector<double> StateRow(std::size_t k) const;
  /// A UGV's wheel angles now (FL, FR, RL, RR) [rad]; none for a UAV.
  std::optional<std::array<double, 4>> WheelAngles(std::size_t k) const;
  MissionFigures Figures(std::size_t k) const;

 private:
  struct Member;
  void Control(Member& m, const FollowedState& followed);

  PhysicsWorld& physics_;
  TerrainSurface ground_;
  std::vector<std::unique_ptr<Member>> members_;
  core::Time t_ = 0, step_;
  double rate_hz_, dt_;
};

/// A fleet member's wheel or rotor states at 100 Hz (states/<vehicle>.csv).
struct StateLog {
  std::vector<std::string> header;         // the columns after t_s
  std::vector<std::vector<double>> rows;   // t_s, then the columns
};

/// A UGV's wheel angles at every physics step, for its wheel encoders, from
/// the earliest step its reader still needs.
struct WheelAngleLog {
  std::vector<core::Time> t;
  std::vector<std::array<double, 4>> angle_rad;  // FL, FR, RL, RR
};

/// What a fleet did, recorded at every physics step: each member's truth X_NB
/// (body forward-right-down, in N) and, for the UGVs that ask, wheel angles;
/// and each member's states at 100 Hz. A run hands on or drops what its readers
/// are done with (DropTruthBefore, TakeStateRows, DropWheelAnglesBefore), so the
/// log stays seconds long; SimulateMissions keeps all of it.
class FleetLog {
 public:
  /// Records the fleet's start; times past `end` are never recorded (a last
  /// step past an end that is no whole number of steps). Wheel angles are
  /// recorded for the UGVs k with `wheel_angles_of[k]` (none when it is empty):
  /// only wheel encoders read them.
  FleetLog(const Fleet& fleet, core::Time end, std::vector<bool> wheel_angles_of = {});
  /// Records the fleet's state now: call after each Step.
  void Record(const Fleet& fleet);
  const Trajectory& truth(std::size_t k) const { return truth_.at(k); }
  /// Forgets member k's truth before t but the pose X_NB(t) reads (Trajectory::DropBefore).
  void DropTruthBefore(std::size_t k, core::Time t) { truth_.at(k).DropBefore(t); }
  /// Member k's states since the last take (all of them until the first).
  const StateLog& states(std::size_t k) const { return states_.at(k); }
  /// Hands over member k's state rows recorded since the last take, for a
  /// writer that streams them: kept, they grow by 0.05 GB per vehicle-hour.
  std::vector<std::vector<double>> TakeStateRows(std::size_t k) { return std::exchange(states_.at(k).rows, {}); }
  const WheelAngleLog& wheel_angles(std::size_t k) const { return wheel_angles_.at(k); }
  /// Forgets member k's wheel angles before t but the last one at or before it,
  /// which an angle at t is interpolated from. A reader that is done with every
  /// time before t calls it, so the log stays a few steps long however long the
  /// run (at every physics step it would grow by 72 MB per UGV-hour).
  void DropWheelAnglesBefore(std::size_t k, core::Time t);

 private:
  core::Time end_;
  int state_every_;
  std::int64_t steps_ = 0;
  std::vector<Trajectory> truth_;
  std::vector<StateLog> states_;
  std::vector<bool> wheel_angles_of_;
  std::vector<WheelAngleLog> wheel_angles_;
};

/// What a vehicle did in SimulateMissions.
struct VehicleRun {
  std::vector<Waypoint> truth;  // X_NB at the physics rate
  StateLog states;
  std::vector<VehicleFault> faults;
  MissionFigures figures;
};

/// Runs a fleet guided by truth from 0 to `duration_s`, recording what
/// VehicleRun holds. `progress`, when given, hears the simulated time about
/// once per simulated second.
std::vector<VehicleRun> SimulateMissions(PhysicsWorld& world, const std::vector<VehicleSpec>& specs, double duration_s,
                                         double physics_rate_hz,
                                         const std::function<void(double sim_s)>& progress = nullptr);

}  // namespace marssim::vehicles
