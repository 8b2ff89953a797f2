#include "marssim/estimation/alignment.hpp"

#include <cmath>

namespace marssim::estimation {

AlignmentPrior CoarseAlignment(const Eigen::Vector3d& w, const Eigen::Vector3d& f, double averaging_s, double heading,
                               const Eigen::Vector3d& p_OU_N, const InitialUncertainty& u, const ImuNoiseFigures& imu,
                               const core::LocalGravity& gravity) {
  const Eigen::Vector3d g_N = gravity.g_N(p_OU_N);
  using F = NavigationFilter;
  const double roll = std::atan2(-f.y(), -f.z());
  const double pitch = std::atan2(f.x(), std::hypot(f.y(), f.z()));
  // ZYX Euler (yaw, pitch, roll) to R_NU.
  const double g = g_N.norm();
  const Eigen::Matrix3d C_NU = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), g_N / g).toRotationMatrix() *
                               (Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  AlignmentPrior out;
  out.state.q_NU = Eigen::Quaterniond(C_NU);
  out.state.p_OU_N = p_OU_N;
  F::Covariance& P = out.covariance;
  P.setZero();
  P.block<3, 3>(F::kPosition, F::kPosition) = u.position_m.cwiseAbs2().asDiagonal();
  P.block<3, 3>(F::kVelocity, F::kVelocity) = std::pow(u.velocity_mps, 2) * Eigen::Matrix3d::Identity();
  const double ba = imu.accel_turn_on_bias;
  out.gyro_bias = w - C_NU.transpose() * gravity.w_IN_N();
  out.accel_bias = (f.norm() - g) * f.normalized();
  // The mean rate's noise, and the planet's rotation seen through the heading's σ.
  const double bg = std::hypot(imu.gyro_noise_density / std::sqrt(averaging_s), gravity.w_IN_N().norm() * u.heading_rad);
  P.block<3, 3>(F::kGyroBias, F::kGyroBias) = bg * bg * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d P_b = ba * ba * Eigen::Matrix3d::Identity();
  P.block<3, 3>(F::kAccelBias, F::kAccelBias) = P_b;
  // The level the biased accelerometers define: C_estimate·(f + b_a) ∥ C_true·f
  // makes ψ × f = b_a⊥ for the true force f (of size g), so ψ⊥ = A·δb_a with
  // A = [f̂_U×]/g (ψ in U): the filter's null space at rest, [f×]·ψ + δb_a = 0,
  // for the bias-corrected force it propagates with. About f itself (the
  // heading) the scene's σ.
  const Eigen::Vector3d f_hat = f.normalized();
  const Eigen::Matrix3d A = Skew(f_hat) / g;
  const double level_noise = imu.accel_noise_density / (g * std::sqrt(averaging_s));
  const Eigen::Matrix3d along = f_hat * f_hat.transpose();
  P.block<3, 3>(F::kAttitude, F::kAttitude) = A * P_b * A.transpose() +
                                              level_noise * level_noise * (Eigen::Matrix3d::Identity() - along) +
                                              u.heading_rad * u.heading_rad * along;
  P.block<3, 3>(F::kAttitude, F::kAccelBias) = A * P_b;
  P.block<3, 3>(F::kAccelBias, F::kAttitude) = (A * P_b).transpose();
  P(F::kBaroBias, F::kBaroBias) = u.baro_bias_m * u.baro_bias_m;
  P.block<3, 3>(F::kGyroScale, F::kGyroScale) = imu.gyro_scale_factor * imu.gyro_scale_factor * Eigen::Matrix3d::Identity();
  return out;
}

}  // namespace marssim::estimation
