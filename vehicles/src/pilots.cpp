#include "marssim/vehicles/pilots.hpp"

#include <algorithm>
#include <cmath>

#include "marssim/core/rotation.hpp"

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
// The quadrotor's attitude loop, τ = J·(−k_R·e_R − k_ω·ω) (Lee et al. 2010):
// ω_n = √50 = 7.1 rad/s, damping 12/(2·ω_n) = 0.85.
constexpr double kAttitudeGain = 50.0, kRateGain = 12.0;
// The share of the acceleration limits the velocity loop's integral may take.
constexpr double kIntegralShare = 0.5;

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
      gravity_(gravity),
      starts_on_feet_(!StartsAirborne(spec)) {}

std::array<double, 4> QuadrotorPilot::Control(const FollowedState& state, double dt) {
  const QuadrotorParams& p = params_;
  const Eigen::Matrix3d R = FluAxes(state.X_WB.linear());
  const Eigen::Vector3d q = state.X_WB.translation(), v = state.v_WB_W;
  if (!heading_) heading_ = HeadingEnu(R.col(0));  // hold the start heading until the first leg
  const Path& path = progress_.path();
  double s;
  double speed = progress_.Advance(q, dt, kQuadArriveM, &s);
  // On its feet before the first leg the rotors stay stopped, as a real
  // vehicle's do while it aligns: hover thrust on the ground, steered by a
  // position and tilt still being aligned, tipped it over on sloping ground.
  if (starts_on_feet_ && progress_.holding_at_start()) return Mix(0.0, Eigen::Vector3d::Zero());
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
  Eigen::Vector3d a_des = 4.0 * ev + integral_;
  // Tilt at most ~17° for manoeuvres and keep a vertical margin under full thrust.
  const double a_horizontal_max = 0.3 * gravity_;
  const bool tilt_limited = a_des.head<2>().norm() > a_horizontal_max;
  const bool thrust_limited = a_des.z() < -0.5 * gravity_ || a_des.z() > 0.3 * gravity_;
  a_des.head<2>() *= std::min(1.0, a_horizontal_max / std::max(1e-9, a_des.head<2>().norm()));
  a_des.z() = std::clamp(a_des.z(), -0.5 * gravity_, 0.3 * gravity_);
  // The integral takes out steady errors (drag, a thrust model off the air's
  // density, a tilt the estimate does not know). It integrates only while its
  // axis is not saturated, and at most to the acceleration it may ask for:
  // integrating on through a saturated turn wound it to ±10 m/s² on Mars, ten
  // times what the tilt limit gives, and the pilot weaved ±7 m about its lanes
  // ever after (conditional integration, Åström & Hägglund, PID Controllers, 1995, §3.5).
  if (!tilt_limited) {
    integral_.head<2>() += ev.head<2>() * dt;
    if (integral_.head<2>().norm() > kIntegralShare * a_horizontal_max)
      integral_.head<2>() *= kIntegralShare * a_horizontal_max / integral_.head<2>().norm();
  }
  if (!thrust_limited) integral_.z() = std::clamp(integral_.z() + ev.z() * dt, -kIntegralShare * 0.3 * gravity_,
                                                  kIntegralShare * 0.3 * gravity_);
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
  const Eigen::Vector3d gyroscopic = w_F.cross(J.cwiseProduct(w_F));
  Eigen::Vector3d tau = J.cwiseProduct(-kAttitudeGain * e_R - kRateGain * w_F) + gyroscopic;
  // Yaw has the least authority (rotor drag torque): cap it so it never starves
  // roll and pitch, and turn at a rate the cap can stop (YawRateCommand).
  const double yaw_cap = 0.1 * thrust * rotors_.torque_per_thrust_m();
  const double yaw_rate = YawRateCommand(R, yaw_cap / J.z());
  tau.z() = std::clamp(J.z() * kRateGain * (yaw_rate - w_F.z()) + gyroscopic.z(), -yaw_cap, yaw_cap);
  return Mix(thrust, tau);
}

/// The yaw rate to turn at toward the held heading. Under the yaw torque's cap
/// a PD loop would build up more rate than the cap can take out again and
/// overshoot (a 90° turn swung 60° past its heading). So the rate is limited to
/// what the cap's angular acceleration α stops within the remaining error e,
/// √(2·(α/2)·|e|) (half of α kept for the rate loop): a turn that ends on its
/// heading. A spin would rotate the accelerometers' bias, which the levelled
/// attitude hides only while the heading stays (b/g, docs/scene-format.md), into an
/// error that free inertial navigation integrates twice.
double QuadrotorPilot::YawRateCommand(const Eigen::Matrix3d& R_WF, double max_yaw_accel) const {
  const double e = std::remainder(*heading_ - HeadingEnu(R_WF.col(0)), 2.0 * core::kPi);
  const double linear = kAttitudeGain / kRateGain * e;  // the PD loop's rate, ω_n²/(2ζω_n)·e
  return std::copysign(std::min(std::abs(linear), std::sqrt(max_yaw_accel * std::abs(e))), e);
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
