#pragma once
// Exact IMU increments of a motion given as functions of time: what a perfect
// IMU on that motion would integrate. For the estimation tests.
#include <Eigen/Geometry>

#include <functional>

#include "marssim/core/gravity.hpp"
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


/// The velocity of the motion at t (central difference of 1 µs).
inline Eigen::Vector3d Velocity(const Motion& m, double t) { return (m.p_OU_N(t + 1e-6) - m.p_OU_N(t - 1e-6)) / 2e-6; }

}  // namespace marssim::estimation::testing
