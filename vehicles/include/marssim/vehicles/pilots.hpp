#pragma once
// Pilots: the controllers that turn a mission into actuator commands. A pilot
// is told the state it must follow (truth for `guidance: truth`, the on-board
// estimate otherwise) and never reads the simulated body itself.
#include <Eigen/Geometry>

#include <array>
#include <optional>

#include "marssim/vehicles/mission.hpp"

namespace marssim::vehicles {

/// The state a pilot follows, in W: body pose (forward-right-down), velocity
/// of the body origin and angular velocity.
struct FollowedState {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  Eigen::Vector3d v_WB_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_WB_W = Eigen::Vector3d::Zero();
};

/// What a UGV pilot commands: wheel speeds (FL, FR, RL, RR) and the forward
/// speed it asked for (to tell a stall from a stop).
struct UgvCommand {
  std::array<double, 4> wheel_radps{};
  double forward_speed_mps = 0.0;
};

/// Pure pursuit along the mission (look-ahead max(0.6 m, 1.5 s·v); curvature
/// 2·y/L² of the target in body axes, Coulter 1992) with yaw-rate feedback,
/// through the skid-steer body-velocity controller.
class UgvPilot {
 public:
  UgvPilot(const TerrainSurface& ground, const VehicleSpec& spec);
  UgvCommand Control(const FollowedState& state, double dt);
  const MissionProgress& progress() const { return progress_; }
  /// Follows another mission from now on (a waypoint commanded over TCP).
  void Follow(MissionProgress progress) { progress_ = std::move(progress); }

 private:
  UgvParams params_;
  MissionProgress progress_;
};

/// A cascaded position → velocity → attitude (geometric control on SO(3),
/// Lee et al. 2010) → rate → rotor-speed controller that follows the mission.
class QuadrotorPilot {
 public:
  /// `rho`: the air density the pilot plans its thrust with.
  QuadrotorPilot(const TerrainSurface& ground, const VehicleSpec& spec, double gravity_mps2, double rho_kgpm3);
  /// Rotor speed commands [rad/s], in the rotor order of quadrotor.hpp.
  std::array<double, 4> Control(const FollowedState& state, double dt);
  const MissionProgress& progress() const { return progress_; }
  void Follow(MissionProgress progress) { progress_ = std::move(progress); }

 private:
  std::array<double, 4> Mix(double thrust, const Eigen::Vector3d& tau) const;
  double YawRateCommand(const Eigen::Matrix3d& R_WF, double max_yaw_accel) const;

  QuadrotorParams params_;
  RotorModel rotors_;
  MissionProgress progress_;
  double gravity_;
  std::optional<double> heading_;  // ENU, from east counter-clockwise; the start heading until the first leg
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
  bool starts_on_feet_;  // it waits out its start hold on the ground, rotors stopped
};

}  // namespace marssim::vehicles
