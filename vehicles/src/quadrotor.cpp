#include "marssim/vehicles/quadrotor.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "marssim/core/error.hpp"
#include "marssim/core/rotation.hpp"

namespace marssim::vehicles {

std::array<Eigen::Vector3d, 4> RotorPositionsF(double arm) {
  const double a = arm / std::sqrt(2.0);
  return {Eigen::Vector3d(a, a, 0), Eigen::Vector3d(a, -a, 0), Eigen::Vector3d(-a, -a, 0), Eigen::Vector3d(-a, a, 0)};
}

double QuadrotorParams::ThrustToWeight(const core::Planet& planet, double rho) const {
  const double area = core::kPi * rotor_radius_m * rotor_radius_m;
  const double tip = max_rotor_speed_radps * rotor_radius_m;
  return 4.0 * thrust_coefficient * rho * area * tip * tip / (mass_kg * planet.surface_gravity_mps2);
}

void QuadrotorParams::Validate(const std::string& v, const core::Planet& planet, double rho) const {
  auto fail = [&](const std::string& what) { throw core::InputError("vehicle '" + v + "': " + what); };
  if (!(mass_kg > 0.0)) fail("mass must be > 0 kg, got " + std::to_string(mass_kg));
  if (!(inertia_kgm2.minCoeff() > 0.0)) fail("inertia must be > 0 kg·m² on every axis");
  if (!(max_rotor_speed_radps > 0.0)) fail("rotor speed limit must be > 0 rad/s, got " + std::to_string(max_rotor_speed_radps));
  if (!(rotor_radius_m > 0.0 && thrust_coefficient > 0.0 && arm_m > 0.0)) fail("rotor radius, C_T and arm must be > 0");
  if (!(motor_time_constant_s > 0.0)) fail("motor time constant must be > 0 s");
  const double tw = ThrustToWeight(planet, rho);
  if (tw < 1.05) {
    std::ostringstream s;
    s.precision(3);
    s << "cannot hover on " << planet.name << ": full-throttle thrust-to-weight is " << tw << " at air density "
      << rho << " kg/m³ (needs > 1.05)";
    fail(s.str());
  }
}

const std::vector<std::string>& QuadrotorPresetNames() {
  static const std::vector<std::string> names = {"pelican", "mars_quad"};
  return names;
}

QuadrotorParams QuadrotorPreset(const std::string& name) {
  QuadrotorParams p;
  p.preset = name;
  if (name == "pelican") return p;
  if (name == "mars_quad") {
    p.mass_kg = 2.0;
    p.inertia_kgm2 = Eigen::Vector3d(0.12, 0.12, 0.22);
    p.arm_m = 0.65;
    p.rotor_radius_m = 0.5;
    p.thrust_coefficient = 0.012;
    p.torque_coefficient = 0.0012;
    p.max_rotor_speed_radps = 2800.0 * 2.0 * core::kPi / 60.0;
    p.motor_time_constant_s = 0.04;
    p.drag_area_m2 = 0.1;
    p.body_size_m = Eigen::Vector3d(0.4, 0.4, 0.2);
    return p;
  }
  throw core::InputError("unknown quadrotor preset '" + name + "': expected pelican or mars_quad");
}

Quadrotor::Quadrotor(PhysicsWorld& world, const QuadrotorParams& p, double rho, const Eigen::Isometry3d& X_WB0)
    : params_(p),
      rotors_{p, rho},
      body_(world, p.mass_kg, p.inertia_kgm2, p.body_size_m, X_WB0) {
  // Soft landing feet: a quarter of the mass each, critically damped-ish.
  const ContactParams feet{5000.0, 60.0, 0.7, 2000.0, 40.0};
  feet_.fill(GroundContact(feet));
}

double RotorModel::Thrust(double omega) const {
  const double tip = omega * params.rotor_radius_m;
  return params.thrust_coefficient * rho_kgpm3 * core::kPi * params.rotor_radius_m * params.rotor_radius_m * tip * tip;
}

double RotorModel::SpeedForThrust(double thrust) const {
  const double k = Thrust(1.0);
  return std::sqrt(std::max(0.0, thrust) / k);
}

double RotorModel::torque_per_thrust_m() const {
  return params.torque_coefficient * params.rotor_radius_m / params.thrust_coefficient;
}

std::array<double, 4> Quadrotor::thrusts_n() const {
  std::array<double, 4> t{};
  for (int i = 0; i < 4; ++i) t[i] = rotors_.Thrust(speed_[i]);
  return t;
}

void Quadrotor::SetRotorSpeeds(const std::array<double, 4>& radps) {
  for (int i = 0; i < 4; ++i) command_[i] = std::clamp(radps[i], 0.0, params_.max_rotor_speed_radps);
}

void Quadrotor::SpinUp(const std::array<double, 4>& radps) {
  SetRotorSpeeds(radps);
  speed_ = command_;
}

bool Quadrotor::ApplyForces(const TerrainSurface& ground, double dt) {
  const Eigen::Isometry3d X = body_.X_WF();
  const Eigen::Matrix3d& R = X.linear();
  // Exact first-order motor response over the step.
  const double a = std::exp(-dt / params_.motor_time_constant_s);
  Eigen::Vector3d torque_F = Eigen::Vector3d::Zero();
  double thrust = 0.0;
  const auto rotors = RotorPositionsF(params_.arm_m);
  for (int i = 0; i < 4; ++i) {
    speed_[i] = command_[i] + (speed_[i] - command_[i]) * a;
    const double t = rotors_.Thrust(speed_[i]);
    thrust += t;
    torque_F += rotors[i].cross(Eigen::Vector3d(0, 0, t));
    torque_F.z() -= kRotorSpin[i] * rotors_.torque_per_thrust_m() * t;  // reaction to the rotor's drag torque
    energy_j_ += rotors_.torque_per_thrust_m() * t * speed_[i] * dt;     // shaft power Q·Ω
  }
  body_.ApplyCentralForce(R * Eigen::Vector3d(0, 0, thrust));
  body_.ApplyTorque(R * torque_F);
  const Eigen::Vector3d v = body_.v_W();
  body_.ApplyCentralForce(-0.5 * rotors_.rho_kgpm3 * params_.drag_area_m2 * v.norm() * v);
  // Landing feet under the rotors (only near the ground: a flying vehicle skips the rays).
  const auto below = ground.Height(X.translation().x(), X.translation().y());
  if (!below) return false;
  if (X.translation().z() - *below > 1.0 + params_.arm_m) return true;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d foot = X * (0.6 * rotors[i] + Eigen::Vector3d(0, 0, -0.5 * params_.body_size_m.z()));
    if (!ground.Height(foot.x(), foot.y())) return false;
    const ContactForce c = feet_[i].Update(ground, foot, -R.col(2), 0.02, body_.PointVelocity(foot, X), R.col(0), 0.0,
                                           1e9, dt);
    if (c.touching) body_.ApplyForce(c.force_W, c.point_W, X);
  }
  return true;
}

}  // namespace marssim::vehicles
