#pragma once
// The start of navigation on Mars: no gyrocompassing (the gyro bias
// repeatability is 50 times the planet's rotation), so the heading comes from
// the landing site's known pose, and roll and pitch from levelling a still IMU.
#include <Eigen/Geometry>

#include "marssim/estimation/navigation_filter.hpp"

namespace marssim::estimation {

/// What is known at the start, as 1σ figures.
struct InitialUncertainty {
  Eigen::Vector3d position_m = Eigen::Vector3d::Constant(0.1);  // of the given start position, in N
  double velocity_mps = 0.01;
  double heading_rad = 0.0;  // of the given heading
  double baro_bias_m = 10.0; // of the barometric altitude against the DEM's datum
};

struct AlignmentPrior {
  InertialState state;
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();
  NavigationFilter::Covariance covariance;
};

/// The gyro biases from the mean rate ω̄_U of the still IMU: b_g = ω̄_U − C_UN·ω_IN,
/// to ARW/√T (the planet's rotation is known from the latitude and the heading).
/// Coarse levelling from the mean specific force f̄_U over `averaging_s`
/// (Groves 2013, eq. 5.101: roll = atan2(−f_y, −f_z), pitch =
/// atan2(f_x, √(f_y² + f_z²)) of the body axes), with the given heading and
/// start position p_OU_N; then turned by the small rotation that takes N's down
/// to the local plumb line g_N (the deflection of the vertical the gravity
/// model holds), so that the levelled attitude is in N. The accelerometer bias
/// b_a offsets the levelled attitude by exactly b/g: the tilt error is
/// ψ⊥ = [f̂_U×]·δb_a/g (ψ in U, NavigationFilter), so the covariance carries
/// that correlation (plus the levelling's own noise, VRW/(g·√T)); only a turn
/// can separate tilt from bias. The bias along f̄ is seen at once, as the mean
/// force's excess over the gravity model: b_a = (|f̄| − g)·f̄/|f̄| (to second
/// order in the tilt), so the filter starts with the specific force it couples
/// the attitude error through (NavigationFilter::Propagate) already right in size.
AlignmentPrior CoarseAlignment(const Eigen::Vector3d& mean_w_U, const Eigen::Vector3d& mean_f_U, double averaging_s,
                               double heading_rad,
                               const Eigen::Vector3d& p_OU_N, const InitialUncertainty& u, const ImuNoiseFigures& imu,
                               const core::LocalGravity& gravity);

}  // namespace marssim::estimation
