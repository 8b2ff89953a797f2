#pragma once
// Exact IMU increments of a motion given as functions of time: what a perfect
// IMU on that motion would integrate. For the estimation tests.
#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <functional>
#include <utility>

#include "marssim/core/gravity.hpp"
#include "marssim/core/random.hpp"
#include "marssim/estimation/navigation_filter.hpp"
#include "marssim/estimation/strapdown_ins.hpp"

namespace marssim::estimation::testing {

/// A body moving in N: its attitude and position as functions of time [s].
struct Motion {
  std::function<Eigen::Matrix3d(double)> R_NU;
  std::function<Eigen::Vector3d(double)> p_OU_N;
};

/// The ideal increments of [t, t + τ], integrated with `panels` Simpson panels from the
/// motion's derivatives (central differences of 1 µs, 0.1 ms for the acceleration): ω_IU_U = R_UN·ω_IN + ω_NU_U and
/// f_U = R_UN·(a + 2·ω_IN × v − g(p)) (Groves eq. 5.43, 5.52).
inline ImuIncrement IdealIncrement(const Motion& m, const core::LocalGravity& g, double t, double tau, int panels = 64) {
  const double h = 1e-6;
  auto rate = [&](double s, Eigen::Vector3d* w, Eigen::Vector3d* f) {
    const Eigen::Matrix3d R = m.R_NU(s);
    const Eigen::Matrix3d dR = (m.R_NU(s + h) - m.R_NU(s - h)) / (2 * h);
    const Eigen::Matrix3d W = R.transpose() * dR;  // [ω_NU_U×]
    const Eigen::Vector3d v = (m.p_OU_N(s + h) - m.p_OU_N(s - h)) / (2 * h);
    const double ha = 1e-4;
    const Eigen::Vector3d a = (m.p_OU_N(s + ha) - 2 * m.p_OU_N(s) + m.p_OU_N(s - ha)) / (ha * ha);
    *w = R.transpose() * g.w_IN_N() + Eigen::Vector3d(W(2, 1), W(0, 2), W(1, 0));
    *f = R.transpose() * (a + 2 * g.w_IN_N().cross(v) - g.g_N(m.p_OU_N(s)));
  };
  // ∫ω dt, as a rate gyro gives it (the INS adds the coning term that makes it a rotation vector).
  ImuIncrement in;
  in.dt_s = tau;
  for (int i = 0; i <= 2 * panels; ++i) {
    Eigen::Vector3d w, f;
    rate(t + tau * i / (2.0 * panels), &w, &f);
    const double weight = (i == 0 || i == 2 * panels) ? 1 : (i % 2 ? 4 : 2);
    in.dtheta_rad += weight * w * tau / (6.0 * panels);
    in.dv_mps += weight * f * tau / (6.0 * panels);
  }
  return in;
}


constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// ADIS16488 datasheet figures (Rev. G): ARW 0.26 °/√h, VRW 0.029 m/s/√h, in-run
/// bias 5.1 °/h and 0.1 mg, bias repeatability ±0.2 °/s and ±16 mg (taken as 1σ).
inline ImuNoiseFigures Adis16488() {
  ImuNoiseFigures f;
  f.gyro_noise_density = 0.26 * kDeg / 60.0;
  f.accel_noise_density = 0.029 / 60.0;
  f.gyro_bias_instability = 5.1 * kDeg / 3600.0;
  f.accel_bias_instability = 0.1e-3 * 9.80665;
  f.gyro_turn_on_bias = 0.2 * kDeg;
  f.accel_turn_on_bias = 16e-3 * 9.80665;
  return f;
}

/// A simulated IMU of those figures: constant turn-on biases drawn once, white noise.
struct NoisyImu {
  ImuNoiseFigures f;
  core::RandomStream rng;
  Eigen::Vector3d b_g, b_a;
  NoisyImu(const ImuNoiseFigures& figures, std::uint64_t seed) : f(figures), rng(seed) {
    for (int i = 0; i < 3; ++i) b_g[i] = f.gyro_turn_on_bias * rng.Normal();
    for (int i = 0; i < 3; ++i) b_a[i] = f.accel_turn_on_bias * rng.Normal();
  }
  ImuIncrement Corrupt(ImuIncrement in) {
    const double tau = in.dt_s;
    for (int i = 0; i < 3; ++i) in.dtheta_rad[i] += b_g[i] * tau + f.gyro_noise_density * std::sqrt(tau) * rng.Normal();
    for (int i = 0; i < 3; ++i) in.dv_mps[i] += b_a[i] * tau + f.accel_noise_density * std::sqrt(tau) * rng.Normal();
    return in;
  }
};

/// Attitude error ψ (C_true = C_estimate·exp(ψ)) as a rotation vector in U.
inline Eigen::Vector3d AttitudeError(const Eigen::Matrix3d& R_true, const Eigen::Quaterniond& q_est) {
  const Eigen::AngleAxisd a(q_est.toRotationMatrix().transpose() * R_true);
  return a.angle() * a.axis();
}

/// The mean rate and specific force of the IMU over the first second of `m`,
/// in which the vehicle stands still (the levelling window), at 200 Hz.
inline std::pair<Eigen::Vector3d, Eigen::Vector3d> LevellingSecond(NoisyImu& imu, const Motion& m, const core::LocalGravity& g,
                                                            double tau) {
  Eigen::Vector3d w_mean = Eigen::Vector3d::Zero(), f_mean = Eigen::Vector3d::Zero();
  for (int k = 0; k < 200; ++k) {
    const ImuIncrement raw = imu.Corrupt(IdealIncrement(m, g, k * tau, tau, 1));
    w_mean += raw.dtheta_rad / tau / 200.0;
    f_mean += raw.dv_mps / tau / 200.0;
  }
  return {w_mean, f_mean};
}

}  // namespace marssim::estimation::testing
