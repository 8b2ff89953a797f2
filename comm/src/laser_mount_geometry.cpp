#include "marssim/comm/laser_mount_geometry.hpp"

#include "marssim/core/rotation.hpp"

namespace marssim::comm {

LaserMountGeometry LaserMountGeometry::Fixed(const Eigen::Isometry3d& X_BL) {
  LaserMountGeometry g;
  g.X_BL = X_BL;
  return g;
}

Eigen::Isometry3d LaserMountGeometry::X_BL_AtAngle(double angle_rad) const {
  if (!turret) return X_BL;
  Eigen::Isometry3d X_T0T = Eigen::Isometry3d::Identity();
  X_T0T.linear() = core::RotZ(angle_rad);
  return X_BT0 * X_T0T * X_TL;
}

LaserMountGeometry UavVerticalMount(const Eigen::Vector3d& p_BL_B) {
  // Columns: x_L = +z_B (front step down), y_L = +y_B, z_L = −x_B (top faces aft).
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << 0, 0, -1,  //
      0, 1, 0,             //
      1, 0, 0;
  X.translation() = p_BL_B;
  return LaserMountGeometry::Fixed(X);
}

LaserMountGeometry UgvTurret(const Eigen::Vector3d& p_BT0_B, double height_m) {
  LaserMountGeometry g;
  g.turret = true;
  // T0: x forward, y left, z up (a rotation of π about x_B).
  g.X_BT0.linear() = core::RotX(core::kPi);
  g.X_BT0.translation() = p_BT0_B;
  // L on the turret: x_L = x_T (front step horizontal), y_L = z_T (up), z_L = −y_T.
  g.X_TL.linear() << 1, 0, 0,  //
      0, 0, -1,                //
      0, 1, 0;
  g.X_TL.translation() = Eigen::Vector3d(0, 0, height_m);
  return g;
}

}  // namespace marssim::comm
