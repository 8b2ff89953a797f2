#include "marssim/vehicles/ugv.hpp"

#include <algorithm>
#include <cmath>

#include "marssim/core/error.hpp"

namespace marssim::vehicles {
namespace {

Eigen::Vector3d BoxInertia(double m, const Eigen::Vector3d& s) {
  return m / 12.0 * Eigen::Vector3d(s.y() * s.y() + s.z() * s.z(), s.x() * s.x() + s.z() * s.z(),
                                    s.x() * s.x() + s.y() * s.y());
}

}  // namespace

std::array<double, 4> SkidSteerWheelSpeeds(const UgvParams& p, double v, double w) {
  const double half = 0.75 * p.track_m;
  const double left = (v - w * half) / p.wheel_radius_m, right = (v + w * half) / p.wheel_radius_m;
  return {left, right, left, right};
}

void UgvParams::Validate(const std::string& v) const {
  auto fail = [&](const std::string& what) { throw core::InputError("vehicle '" + v + "': " + what); };
  if (!(chassis_mass_kg > 0.0)) fail("chassis mass must be > 0 kg, got " + std::to_string(chassis_mass_kg));
  if (payload_kg < 0.0 || payload_kg > 30.0) fail("payload must be in [0, 30] kg, got " + std::to_string(payload_kg));
  if (!(wheel_radius_m > 0.0 && wheelbase_m > 0.0 && track_m > 0.0)) fail("wheel radius, wheelbase and track must be > 0");
  if (!(chassis_size_m.minCoeff() > 0.0)) fail("chassis size must be > 0 (its inertia would be zero)");
  if (!(max_wheel_torque_nm > 0.0)) fail("motor torque limit must be > 0 N·m, got " + std::to_string(max_wheel_torque_nm));
  if (!(max_wheel_speed_radps > 0.0)) fail("motor speed limit must be > 0 rad/s, got " + std::to_string(max_wheel_speed_radps));
}

Ugv::Ugv(PhysicsWorld& world, const UgvParams& p, const Eigen::Isometry3d& X_WB0)
    : params_(p),
      body_(world, p.mass_kg(), BoxInertia(p.mass_kg(), p.chassis_size_m), p.chassis_size_m, X_WB0) {}

Eigen::Vector3d Ugv::HardpointF(int w) const {
  const double x = (w < 2 ? 0.5 : -0.5) * params_.wheelbase_m;
  const double y = (w % 2 == 0 ? 0.5 : -0.5) * params_.track_m;  // left is +y in F
  return Eigen::Vector3d(x, y, -0.5 * params_.chassis_size_m.z());
}

void Ugv::SetWheelSpeeds(const std::array<double, 4>& radps) {
  for (int w = 0; w < 4; ++w) {
    wheels_[w].command_radps = std::clamp(radps[w], -params_.max_wheel_speed_radps, params_.max_wheel_speed_radps);
  }
}

bool Ugv::ApplyForces(const TerrainSurface& ground, double dt) {
  const Eigen::Isometry3d X = body_.X_WF();
  const Eigen::Vector3d down = -X.linear().col(2), forward = X.linear().col(0);
  const double reach = params_.suspension_travel_m + params_.wheel_radius_m;
  const double max_traction = params_.max_wheel_torque_nm / params_.wheel_radius_m;
  // Rocker-differential: each side's wheels sit on a beam pivoting at mid-wheelbase,
  // the differential keeps the beams' pitch opposite (β, −β). Its one degree of
  // freedom settles where Σ s_i·N_i = 0, i.e. β = Σ s_i·d_i / (2L) for ground
  // distances d_i, so the chassis takes the least-squares plane of the contacts.
  constexpr std::array<double, 4> s{-1.0, +1.0, +1.0, -1.0};  // FL, FR, RL, RR
  std::array<Eigen::Vector3d, 4> mount, normal;
  std::array<std::optional<double>, 4> distance;
  double beam_sum = 0.0;
  for (int w = 0; w < 4; ++w) {
    mount[w] = X * HardpointF(w);
    if (!ground.Height(mount[w].x(), mount[w].y())) return false;
    normal[w] = Eigen::Vector3d::UnitZ();
    distance[w] = ground.Ray(mount[w], down, reach + 0.5, &normal[w]);
    beam_sum += s[w] * distance[w].value_or(reach + 0.5);
  }
  const double travel = std::clamp(0.25 * beam_sum, -params_.suspension_travel_m, params_.suspension_travel_m);
  for (int w = 0; w < 4; ++w) {
    WheelState& ws = wheels_[w];
    const double step = params_.max_wheel_accel_radps2 * dt;
    ws.speed_radps += std::clamp(ws.command_radps - ws.speed_radps, -step, step);
    ws.angle_rad += ws.speed_radps * dt;
    ws.contact = contacts_[w].Update(distance[w], normal[w], mount[w], down, reach + s[w] * travel,
                                     body_.PointVelocity(mount[w], X), forward, ws.speed_radps * params_.wheel_radius_m,
                                     max_traction, dt);
    if (!ws.contact.touching) continue;
    body_.ApplyForce(ws.contact.force_W, ws.contact.point_W, X);
    // Motor output power (no regeneration): drive force times wheel surface speed.
    energy_j_ += std::max(0.0, ws.contact.traction_n * ws.speed_radps * params_.wheel_radius_m) * dt;
  }
  return true;
}

}  // namespace marssim::vehicles
