#pragma once
#include <Eigen/Geometry>

#include "marssim/core/gravity.hpp"

namespace marssim::estimation {

/// What the INS integrates: the attitude, velocity and position of the IMU
/// case U in the planet-fixed navigation frame N (p from the scene origin O).
struct InertialState {
  Eigen::Quaterniond q_NU = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_NU_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_OU_N = Eigen::Vector3d::Zero();
};

/// One IMU output interval in U: the angle and velocity increments
/// Δθ = ∫ω_IU_U dt and Δv = ∫f_U dt over `dt` seconds (an ADIS16488 outputs
/// rates averaged over the interval: increments are those times the interval).
struct ImuIncrement {
  Eigen::Vector3d dtheta_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d dv_mps = Eigen::Vector3d::Zero();
  double dt_s = 0.0;
};

/// Strapdown inertial navigation in a planet-fixed local tangent frame N
/// (Groves 2013, §5.3 "local-tangent-plane navigation equations"), one IMU
/// interval at a time:
///  attitude  C_NU⁺ = exp(−[ω_IN_N×]·τ) · C_NU⁻ · exp([α×])               (Groves eq. 5.46 exact form)
///  velocity  v⁺ = v⁻ + exp(−[ω_IN_N×]·τ/2)·C_NU⁻·Δv_U + (g_N(p) − 2·ω_IN_N × v⁻)·τ (eq. 5.53)
///  position  p⁺ = p⁻ + (v⁻ + v⁺)·τ/2                                       (eq. 5.56)
/// with the two-sample coning and sculling corrections of the previous
/// interval's increments (Savage 1998, as in Titterton & Weston 2004, eq. 11.9
/// and 11.31):
///  α  = Δθ_k + (1/12)·Δθ_{k−1} × Δθ_k
///  Δv_U = Δv_k + ½·Δθ_k × Δv_k + (1/12)·(Δθ_{k−1} × Δv_k + Δv_{k−1} × Δθ_k).
/// N is fixed to the planet, so there is no transport rate; gravity varies with
/// the position (height, latitude, the planet's curvature) through core::LocalGravity.
class StrapdownIns {
 public:
  StrapdownIns(const core::LocalGravity& gravity, const InertialState& initial);

  /// Advances the state over one IMU interval.
  void Propagate(const ImuIncrement& increment);
  const InertialState& state() const { return state_; }
  /// The error-state filter's corrections go here (and nothing else should).
  InertialState& mutable_state() { return state_; }
  const core::LocalGravity& gravity() const { return gravity_; }

 private:
  core::LocalGravity gravity_;
  InertialState state_;
  ImuIncrement previous_;
  bool has_previous_ = false;
};

/// exp([φ×]) as a unit quaternion: the rotation by |φ| about φ.
Eigen::Quaterniond RotationVectorToQuaternion(const Eigen::Vector3d& phi);

}  // namespace marssim::estimation
