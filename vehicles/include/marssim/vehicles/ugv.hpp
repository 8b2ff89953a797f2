#pragma once
#include <array>
#include <memory>
#include <string>

#include "marssim/vehicles/ground_contact.hpp"
#include "marssim/vehicles/rigid_body.hpp"

namespace marssim::vehicles {

/// A Jaguar-4x4-class skid-steer rover: a box chassis on four independently
/// driven wheels, each on a stiff spring-damper (the wheel–terrain contact of
/// ground_contact.hpp), the wheels of each side on a rocker beam joined by a
/// differential (as on Mars rovers), so all four stay loaded on rough ground. Wheels are ideal speed-controlled motors: each follows
/// its speed command within max_wheel_accel, and its traction is capped at
/// max_wheel_torque / wheel_radius and by friction μN. Turning comes only from
/// the left/right speed difference and costs lateral scrubbing.
struct UgvParams {
  double chassis_mass_kg = 20.5;
  double payload_kg = 0.0;                       // 0 … 30 kg
  Eigen::Vector3d chassis_size_m{0.64, 0.52, 0.18};
  double wheel_radius_m = 0.135;
  double wheelbase_m = 0.56;
  double track_m = 0.52;
  double suspension_travel_m = 0.05;             // hardpoint (chassis bottom) to wheel centre, unloaded
  double max_wheel_torque_nm = 15.0;
  double max_wheel_speed_radps = 12.0;           // 1.6 m/s on 0.135 m wheels
  double max_wheel_accel_radps2 = 20.0;
  ContactParams contact;
  /// Throws an InputError naming `vehicle` and the bad field.
  void Validate(const std::string& vehicle) const;
  double mass_kg() const { return chassis_mass_kg + payload_kg; }
};

/// The body-velocity controller of a skid steer: wheel speeds (FL, FR, RL, RR)
/// for forward speed v [m/s] and yaw rate ω [rad/s, counter-clockwise seen
/// from above]. The effective track of a skid steer is wider than the real one
/// because the wheels scrub sideways; 1.5 × track is typical (Mandow et al. 2007).
std::array<double, 4> SkidSteerWheelSpeeds(const UgvParams& params, double v_mps, double w_radps);

struct WheelState {
  double angle_rad = 0.0;     // turned since the start (what an encoder on the wheel reads)
  double speed_radps = 0.0;
  double command_radps = 0.0;
  ContactForce contact;
};

class Ugv {
 public:
  /// Wheel order: front-left, front-right, rear-left, rear-right. X_WB0 is the
  /// body pose (forward-right-down) to start from; the body drops onto the ground.
  Ugv(PhysicsWorld& world, const UgvParams& params, const Eigen::Isometry3d& X_WB0);

  void SetWheelSpeeds(const std::array<double, 4>& radps);
  /// Contact and drive forces for one step; call before PhysicsWorld::Step.
  /// Returns false when a wheel is off the DEM.
  bool ApplyForces(const TerrainSurface& ground, double dt);

  Eigen::Isometry3d X_WB() const { return body_.X_WB(); }       // body (forward-right-down) in W
  Eigen::Vector3d v_W() const { return body_.v_W(); }
  Eigen::Vector3d w_W() const { return body_.w_W(); }
  const std::array<WheelState, 4>& wheels() const { return wheels_; }
  const UgvParams& params() const { return params_; }
  double energy_j() const { return energy_j_; }
  void Freeze() { body_.Freeze(); }

 private:
  Eigen::Vector3d HardpointF(int wheel) const;  // in the chassis' F axes

  UgvParams params_;
  RigidBody body_;
  std::array<WheelState, 4> wheels_;
  std::array<GroundContact, 4> contacts_;
  double energy_j_ = 0.0;
};

}  // namespace marssim::vehicles
