#pragma once
// How a laser sits on its vehicle, as the vehicle's designers know it: the
// description the on-board stack uses to place beams (sensors/ simulates the
// hardware that moves along it).
#include <Eigen/Geometry>

#include "marssim/core/rotation.hpp"

namespace marssim::comm {

/// A fixed mount X_BL, or a turret: its base frame T0 sits at X_BT0 on the
/// body, the turret frame T turns about z_T0 by the turret angle, the laser sits
/// at X_TL on the turret, and an encoder reads the angle in steps of
/// encoder_resolution_rad (0.1° on the paper's turret).
struct LaserMountGeometry {
  bool turret = false;
  Eigen::Isometry3d X_BL = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_BT0 = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_TL = Eigen::Isometry3d::Identity();
  double encoder_resolution_rad = core::DegToRad(0.1);

  static LaserMountGeometry Fixed(const Eigen::Isometry3d& X_BL);
  /// X_BL with the turret at `angle_rad`: X_BT0·Rz(angle)·X_TL (a fixed mount ignores it).
  Eigen::Isometry3d X_BL_AtAngle(double angle_rad) const;
};

/// The UAV's vertical scanner (paper eq. 2–3): the scan plane is the body y–z
/// plane, the front step (540) points down (+z_B) and the scanner's top faces
/// aft, so beam α lies along (0, sin α, cos α) in B and
/// X_N = X_0 + R_NB·(X_L + X_S) with X_S = d·(0, sin α, cos α), X_L = p_BL_B.
LaserMountGeometry UavVerticalMount(const Eigen::Vector3d& p_BL_B);

/// The UGV's turret (paper eq. 5–6, typo fixed): turret axis up (−z_B) through
/// p_BT0_B, laser `height_m` above the turret base with its scan plane vertical
/// and the front step horizontal at turret angle θ_t. Beam α then points along
/// X_t = d·(sin φ_s·cos θ_t, sin φ_s·sin θ_t, cos φ_s) in T0 with φ_s = π/2 − α
/// (φ_s measured from the turret axis), so |X_t| = d.
LaserMountGeometry UgvTurret(const Eigen::Vector3d& p_BT0_B, double height_m);

}  // namespace marssim::comm
