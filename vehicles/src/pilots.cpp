#include "marssim/vehicles/pilots.hpp"

#include <algorithm>
#include <cmath>

namespace marssim::vehicles {
namespace {

/// ENU heading (from east, counter-clockwise) of a forward vector.
double HeadingEnu(const Eigen::Vector3d& forward_W) { return std::atan2(forward_W.y(), forward_W.x()); }

/// R_BF = diag(1, −1, −1): body forward-right-down to forward-left-up axes (its own inverse).
Eigen::Matrix3d FluAxes(const Eigen::Matrix3d& R_WB) {
  Eigen::Matrix3d R = R_WB;
  R.col(1) = -R.col(1);
  R.col(2) = -R.col(2);
  return R;
}

constexpr double kUgvArriveM = 0.15, kQuadArriveM = 0.3;  // a leg's end is reached within this

}  // namespace

UgvPilot::UgvPilot(const TerrainSurface& ground, const VehicleSpec& spec)
    : params_(std::get<UgvParams>(spec.params)), progress_(ground, spec) {}

UgvCommand UgvPilot::Control(const FollowedState& state, double dt) {
  const Eigen::Vector3d q = state.X_WB.translation(), fwd = state.X_WB.linear().col(0);
  const Path& path = progress_.path();
  double s;
  double v = progress_.Advance(q, dt, kUgvArriveM, &s);
  const double dist_end = (path.point(path.segments()) - q).head<2>().norm();
  if (progress_.on_last_leg()) v = std::min(v, 0.6 * dist_end + 0.05);  // slow down into the last waypoint
  // Holding (a stop on the route, the start, the end): the wheels are held
  // still, as a rover's brakes hold them; a yaw-rate feedback at zero speed
  // would only dither them on the gyro's noise, and the dither is no stop to
  // the on-board stack, which takes its stops from the wheel encoders.
  if (v == 0.0) return UgvCommand{};
  const Eigen::Vector3d target = path.Ahead(progress_.current_segment(), s, std::max(0.6, 1.5 * v));
  // Pure pursuit: curvature 2·y/L² of the target in body axes (y left).
  const Eigen::Vector2d d = (target - q).head<2>();
  const double yaw = HeadingEnu(fwd);
  const double dx = std::cos(yaw) * d.x() + std::sin(yaw) * d.y();
  const double dy = -std::sin(yaw) * d.x() + std::cos(yaw) * d.y();
  const double kappa = 2.0 * dy / std::max(1e-6, dx * dx + dy * dy);
  const double w_des = std::clamp(v * kappa, -1.0, 1.0);
  // Yaw-rate feedback makes up for the scrubbing that slows skid-steer turns.
  const double w_cmd = w_des + 2.0 * (w_des - state.w_WB_W.z());
  return UgvCommand{SkidSteerWheelSpeeds(params_, v, w_cmd), v};
}

QuadrotorPilot::QuadrotorPilot(const TerrainSurface& ground, const VehicleSpec& spec, double gravity, double rho)
    : params_(std::get<QuadrotorParams>(spec.params)), rotors_{params_, rho}, progress_(ground, spec),
      gravity_(gravity) {}

std::array<double, 4> QuadrotorPilot::Control(const FollowedState& state, double dt) {
  const QuadrotorParams& p = params_;
  const Eigen::Matrix3d R = FluAxes(state.X_WB.linear());
  const Eigen::Vector3d q = state.X_WB.translation(), v = state.v_WB_W;
  if (!heading_) heading_ = HeadingEnu(R.col(0));  // hold the start heading until the first leg
  const Path& path = progress_.path();
  double s;
  double speed = progress_.Advance(q, dt, kQuadArriveM, &s);
  const std::size_t leg = progress_.current_segment();
  const Eigen::Vector3d a = path.point(leg), b = path.point(leg + 1);
  const Eigen::Vector3d dir = (b - a).norm() > 1e-6 ? Eigen::Vector3d((b - a).normalized()) : Eigen::Vector3d::Zero();
  Eigen::Vector3d target;
  if (progress_.done() || progress_.holding()) {
    // A hold is at the end of the leg just flown, or at the start before any.
    target = progress_.done() ? path.point(path.segments()) : (progress_.holding_at_start() ? a : b);
    speed = 0.0;
  } else {
    target = a + s * (b - a);
    speed = std::min(speed, 0.8 * (b - target).norm() + 0.1);
  }
  if (dir.head<2>().norm() > 0.5 && speed > 0.0) heading_ = std::atan2(dir.y(), dir.x());
  // Position → velocity → acceleration, with an integral on the velocity error.
  Eigen::Vector3d v_des = speed * dir + 1.5 * (target - q);
  if (v_des.norm() > speed + 1.5) v_des *= (speed + 1.5) / v_des.norm();
  const Eigen::Vector3d ev = v_des - v;
  integral_ += ev * dt;
  Eigen::Vector3d a_des = 4.0 * ev + 1.0 * integral_;
  // Tilt at most ~17° for manoeuvres and keep a vertical margin under full thrust.
  a_des.head<2>() *= std::min(1.0, 0.3 * gravity_ / std::max(1e-9, a_des.head<2>().norm()));
  a_des.z() = std::clamp(a_des.z(), -0.5 * gravity_, 0.3 * gravity_);
  const Eigen::Vector3d F =
      p.mass_kg * (a_des + Eigen::Vector3d(0, 0, gravity_)) + 0.5 * rotors_.rho_kgpm3 * p.drag_area_m2 * v.norm() * v;
  // Attitude from the thrust direction and heading (geometric control).
  const Eigen::Vector3d z_des = F.normalized();
  const Eigen::Vector3d y_des = z_des.cross(Eigen::Vector3d(std::cos(*heading_), std::sin(*heading_), 0)).normalized();
  Eigen::Matrix3d R_des;
  R_des << y_des.cross(z_des), y_des, z_des;
  const double thrust = std::max(0.0, F.dot(R.col(2)));
  const Eigen::Matrix3d E = 0.5 * (R_des.transpose() * R - R.transpose() * R_des);
  const Eigen::Vector3d e_R(E(2, 1), E(0, 2), E(1, 0));
  const Eigen::Vector3d w_F = R.transpose() * state.w_WB_W;
  const Eigen::Vector3d J = p.inertia_kgm2;
  Eigen::Vector3d tau = J.cwiseProduct(-50.0 * e_R - 12.0 * w_F) + w_F.cross(J.cwiseProduct(w_F));
  // Yaw has the least authority (rotor drag torque): cap it so it never starves roll and pitch.
  const double yaw_cap = 0.1 * thrust * rotors_.torque_per_thrust_m();
  tau.z() = std::clamp(tau.z(), -yaw_cap, yaw_cap);
  return Mix(thrust, tau);
}

/// Rotor speeds for the collective thrust and body torques: solve
/// [T; τx; τy; τz] = M·[T0 … T3], rows 1, y_i, −x_i, −s_i·(C_Q R / C_T).
std::array<double, 4> QuadrotorPilot::Mix(double thrust, const Eigen::Vector3d& tau) const {
  Eigen::Matrix4d M;
  const auto r = RotorPositionsF(params_.arm_m);
  for (int i = 0; i < 4; ++i) M.col(i) << 1.0, r[i].y(), -r[i].x(), -kRotorSpin[i] * rotors_.torque_per_thrust_m();
  Eigen::Vector4d t = M.inverse() * Eigen::Vector4d(thrust, tau.x(), tau.y(), tau.z());
  // Keep attitude authority when a rotor saturates: give up collective thrust first.
  const double t_max = rotors_.Thrust(params_.max_rotor_speed_radps);
  if (t.maxCoeff() > t_max) t.array() -= t.maxCoeff() - t_max;
  if (t.minCoeff() < 0.0) t.array() -= t.minCoeff();
  return {rotors_.SpeedForThrust(t[0]), rotors_.SpeedForThrust(t[1]), rotors_.SpeedForThrust(t[2]),
          rotors_.SpeedForThrust(t[3])};
}

}  // namespace marssim::vehicles
