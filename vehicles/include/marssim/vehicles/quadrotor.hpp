#pragma once
#include <array>
#include <string>
#include <vector>

#include "marssim/core/planet.hpp"
#include "marssim/vehicles/ground_contact.hpp"
#include "marssim/vehicles/rigid_body.hpp"

namespace marssim::vehicles {

/// A quadrotor in X configuration. Rotor thrust and drag torque follow
/// momentum theory with constant coefficients: T = C_T·ρ·A·(ΩR)²,
/// Q = C_Q·ρ·A·R·(ΩR)², A = πR²; each motor is first order, Ω̇ = (Ω_cmd − Ω)/τ;
/// the body has quadratic drag ½ρ·C_dA·|v|v. It rests on four landing feet
/// (ground_contact.hpp).
struct QuadrotorParams {
  std::string preset;
  double mass_kg = 1.9;
  Eigen::Vector3d inertia_kgm2{0.03, 0.03, 0.05};
  double arm_m = 0.21;                   // centre to rotor axis
  double rotor_radius_m = 0.127;
  double thrust_coefficient = 0.018;     // C_T
  double torque_coefficient = 0.0016;    // C_Q
  double max_rotor_speed_radps = 838.0;
  double motor_time_constant_s = 0.02;
  double drag_area_m2 = 0.05;            // C_d·A
  Eigen::Vector3d body_size_m{0.5, 0.5, 0.15};

  /// Full-throttle thrust over weight at the planet's surface density.
  double ThrustToWeight(const core::Planet& planet, double density_kgpm3) const;
  /// Throws an InputError naming `vehicle`: a bad mass, inertia or motor limit,
  /// or a thrust-to-weight below 1.05 (it cannot hover; the message gives the ratio).
  void Validate(const std::string& vehicle, const core::Planet& planet, double density_kgpm3) const;
};

/// Presets: "pelican" (AscTec Pelican, 1.9 kg, 10" rotors, for Earth; on Mars
/// its thrust-to-weight is 0.09) and "mars_quad" (2.0 kg, 0.5 m rotors at up to
/// 2800 rpm, tip Mach ≈ 0.6 in CO₂: thrust-to-weight 1.64 at Mars density;
/// Ingenuity for scale: 1.8 kg, 0.6 m rotors at 2400–2700 rpm).
QuadrotorParams QuadrotorPreset(const std::string& name);

/// The rotors of a quadrotor at an air density ρ (momentum theory, constant
/// coefficients): thrust per rotor T(Ω) = C_T·ρ·πR²·(ΩR)², the speed that
/// gives a thrust, and drag torque per thrust Q/T = C_Q·R / C_T. The simulated
/// body and the pilot's mixer use the same model.
struct RotorModel {
  QuadrotorParams params;
  double rho_kgpm3 = 0.0;
  double Thrust(double omega_radps) const;
  double SpeedForThrust(double thrust_n) const;
  double torque_per_thrust_m() const;
};
const std::vector<std::string>& QuadrotorPresetNames();

class Quadrotor {
 public:
  /// Rotor order: front-left (CCW seen from above), front-right (CW), rear-right (CCW), rear-left (CW).
  Quadrotor(PhysicsWorld& world, const QuadrotorParams& params, double air_density_kgpm3, const Eigen::Isometry3d& X_WB0);

  void SetRotorSpeeds(const std::array<double, 4>& radps);
  /// Starts the rotors already turning at these speeds (a vehicle that begins airborne).
  void SpinUp(const std::array<double, 4>& radps);
  /// Rotor, drag and foot forces for one step; false when off the DEM.
  bool ApplyForces(const TerrainSurface& ground, double dt);

  Eigen::Isometry3d X_WB() const { return body_.X_WB(); }
  Eigen::Isometry3d X_WF() const { return body_.X_WF(); }
  Eigen::Vector3d v_W() const { return body_.v_W(); }
  Eigen::Vector3d w_W() const { return body_.w_W(); }
  const std::array<double, 4>& rotor_speeds() const { return speed_; }
  std::array<double, 4> thrusts_n() const;
  const RotorModel& rotors() const { return rotors_; }
  const QuadrotorParams& params() const { return params_; }
  double energy_j() const { return energy_j_; }
  void Freeze() { body_.Freeze(); }

 private:
  QuadrotorParams params_;
  RotorModel rotors_;
  RigidBody body_;
  std::array<double, 4> speed_{}, command_{};
  std::array<GroundContact, 4> feet_;
  double energy_j_ = 0.0;
};

/// Rotor positions in F (forward-left-up) and spin signs (+1 CCW from above).
std::array<Eigen::Vector3d, 4> RotorPositionsF(double arm_m);
constexpr std::array<double, 4> kRotorSpin{+1.0, -1.0, +1.0, -1.0};

}  // namespace marssim::vehicles
