#pragma once
// The measurements that aid the INS, each a residual, Jacobian and noise for
// NavigationFilter::Update. Each returns the normalised innovation squared.
#include <Eigen/Geometry>

#include "marssim/estimation/navigation_filter.hpp"

namespace marssim::estimation {

/// Where the IMU case sits on the body: X_BU (the stack's description of its
/// own hardware), so that aids about the body B can be put to the INS's point U.
struct ImuMounting {
  Eigen::Isometry3d X_BU = Eigen::Isometry3d::Identity();
};

/// The body pose X_NB the filter believes (B = U·X_UB).
Eigen::Isometry3d BodyPose(const NavigationFilter& f, const ImuMounting& m);

/// The body's angular rate relative to N, in B: ω_NB_B = C_BU·ω_IU_U − C_BN·ω_IN_N
/// (the gyro's bias-corrected rate less the planet's rotation).
Eigen::Vector3d BodyAngularRate(const NavigationFilter& f, const ImuMounting& m);

/// Zero-velocity update: the vehicle stands still, v = 0 with σ per axis [m/s].
double ZeroVelocity(NavigationFilter& f, double sigma_mps);

/// Zero-angular-rate update: the body does not turn relative to N, so the mean raw
/// gyro reading over a still window is the bias plus the planet's rotation:
/// ω̄ = b_g + C_UN·ω_IN. `sigma_radps`: the mean's noise (ARW/√window).
double ZeroAngularRate(NavigationFilter& f, const Eigen::Vector3d& mean_gyro_U, double sigma_radps);

/// The body-frame velocity of B's origin: v_B = C_BN·(v_U − C_NB·(ω_NB_B × p_BU_B)).
/// `axes` picks the components (x forward, y right, z down) measured as `value`
/// with σ `sigma`: the non-holonomic constraints (y = z = 0, σ covering skid and
/// bounce) and the wheel odometry's forward speed (x, σ covering slip).
double BodyVelocity(NavigationFilter& f, const ImuMounting& m, const Eigen::Vector3i& axes, const Eigen::Vector3d& value,
                    const Eigen::Vector3d& sigma);

/// Barometric altitude of the body origin above the datum, h = h_O − z_B + b_h,
/// with h_O the scene origin's elevation (N's z is down).
double BaroAltitude(NavigationFilter& f, const ImuMounting& m, double altitude_m, double sigma_m, double origin_elevation_m);

/// A position of the body origin in N with its covariance: the general aid
/// (laser odometry, prior-map fixes).
double BodyPosition(NavigationFilter& f, const ImuMounting& m, const Eigen::Vector3d& p_OB_N, const Eigen::Matrix3d& covariance);

/// A registration of a laser sweep against the local map, whose frame is K
/// (NavigationFilter::AnchorMap; the filter must be anchored): the body pose in
/// K, X_KB, measured in the combinations z = basisᵀ·δ with `covariance`, where
/// δ = [t; ω] is a pose change about the point `center_K`,
/// p' = c + exp([ω×])·(p − c) + t (a Registration's basis and covariance).
/// The truth is X_KB = K̂⁻¹·exp(−ζ)·exp(ξ)·X̂_NB, so the measurement sees the
/// drift ξ − ζ through K̂'s adjoint. A NIS above `gate` is refused (returned, nothing changes).
double MapRegistration(NavigationFilter& f, const ImuMounting& m, const Eigen::Isometry3d& X_KB_measured,
                       const Eigen::Vector3d& center_K, const Eigen::Matrix<double, 6, Eigen::Dynamic>& basis,
                       const Eigen::MatrixXd& covariance, double gate);

/// A registration against an orbital prior map, which lies in N itself: the
/// body pose X_NB measured in the combinations z = basisᵀ·δ about `center_N`,
/// as MapRegistration but absolute (the map's anchor plays no part).
/// `velocity_sensitivity` (∂δ/∂δv, 6 × 3): how the measured δ moves with the
/// filter's velocity error, when the registered points were placed over a
/// window on poses that drift with it (PriorFix::velocity_sensitivity).
double PriorRegistration(NavigationFilter& f, const ImuMounting& m, const Eigen::Isometry3d& X_NB_measured,
                         const Eigen::Vector3d& center_N, const Eigen::Matrix<double, 6, Eigen::Dynamic>& basis,
                         const Eigen::MatrixXd& covariance, double gate, const Eigen::Matrix<double, 6, 3>& velocity_sensitivity);

}  // namespace marssim::estimation
