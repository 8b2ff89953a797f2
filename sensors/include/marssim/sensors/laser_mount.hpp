#pragma once
#include <Eigen/Geometry>

#include "marssim/core/interval.hpp"
#include "marssim/core/time.hpp"

namespace marssim::sensors {

/// A rotating turret (geared DC motor, slip rings): the turret frame T turns at a
/// constant rate about the z axis of its base frame T0, which sits at X_BT0 on
/// the body. The laser sits at X_TL on the turret. Its encoder reads the angle
/// in steps of encoder_resolution_rad (0.1°).
struct TurretConfig {
  Eigen::Isometry3d X_BT0 = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_TL = Eigen::Isometry3d::Identity();
  double period_s = 4.0;               // seconds per revolution, within kPeriod
  static constexpr core::Interval kPeriod{1.0, 40.0};  // the turret motor's speed range
  double initial_angle_rad = 0.0;
  double encoder_resolution_rad = 0.1 * 3.14159265358979323846 / 180.0;
};

/// How a laser sits on a vehicle: a fixed pose X_BL or a turret.
class LaserMount {
 public:
  static LaserMount Fixed(const Eigen::Isometry3d& X_BL);
  static LaserMount Turret(const TurretConfig& turret);

  bool is_turret() const { return is_turret_; }
  const TurretConfig& turret() const { return turret_; }
  double turret_rate_radps() const;

  /// True turret angle at t (0 for a fixed mount).
  double TurretAngle(core::Time t) const;
  /// What the encoder reports at t: the true angle wrapped to [0, 2π), quantised down.
  double EncoderAngle(core::Time t) const;
  /// X_BL with the turret at `angle_rad`.
  Eigen::Isometry3d X_BL_AtAngle(double angle_rad) const;
  /// True X_BL at t.
  Eigen::Isometry3d X_BL(core::Time t) const { return X_BL_AtAngle(TurretAngle(t)); }

 private:
  bool is_turret_ = false;
  Eigen::Isometry3d X_BL_ = Eigen::Isometry3d::Identity();
  TurretConfig turret_;
};

/// The UAV's vertical scanner (paper eq. 2–3): the scan plane is the body y–z
/// plane, the front step (540) points down (+z_B) and the scanner's top faces
/// aft, so beam α lies along (0, sin α, cos α) in B and
/// X_N = X_0 + R_NB·(X_L + X_S) with X_S = d·(0, sin α, cos α), X_L = p_BL_B.
Eigen::Isometry3d UavVerticalMount(const Eigen::Vector3d& p_BL_B);

/// The UGV's turret (paper eq. 5–6, typo fixed): turret axis up (−z_B) through
/// p_BT0_B, laser `height_m` above the turret base with its scan plane vertical
/// and the front step horizontal at turret angle θ_t. Beam α then points along
/// X_t = d·(sin φ_s·cos θ_t, sin φ_s·sin θ_t, cos φ_s) in T0 with φ_s = π/2 − α
/// (φ_s measured from the turret axis), so |X_t| = d.
TurretConfig UgvTurret(const Eigen::Vector3d& p_BT0_B, double height_m, double period_s);

}  // namespace marssim::sensors
