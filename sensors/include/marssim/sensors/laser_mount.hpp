#pragma once
#include <Eigen/Geometry>

#include "marssim/comm/laser_mount_geometry.hpp"
#include "marssim/core/interval.hpp"
#include "marssim/core/time.hpp"

namespace marssim::sensors {

/// How a turret's geared DC motor turns it (slip rings: continuously): at a
/// constant rate, one revolution per period_s, from initial_angle_rad at t = 0.
struct TurretMotion {
  double period_s = 4.0;                                // seconds per revolution, within kPeriod
  static constexpr core::Interval kPeriod{1.0, 40.0};   // the motor's speed range
  double initial_angle_rad = 0.0;
};

/// The simulated hardware of a laser mount: a fixed mount, or a turret moving
/// along its geometry (comm/laser_mount_geometry.hpp) with its true angle, and
/// the encoder that reads it.
class LaserMount {
 public:
  static LaserMount Fixed(const Eigen::Isometry3d& X_BL);
  static LaserMount Fixed(const comm::LaserMountGeometry& geometry);
  static LaserMount Turret(const comm::LaserMountGeometry& geometry, const TurretMotion& motion);

  bool is_turret() const { return geometry_.turret; }
  /// What the vehicle knows of this mount.
  const comm::LaserMountGeometry& geometry() const { return geometry_; }
  const TurretMotion& motion() const { return motion_; }
  double turret_rate_radps() const;

  /// True turret angle at t (0 for a fixed mount).
  double TurretAngle(core::Time t) const;
  /// What the encoder reports at t: the true angle wrapped to [0, 2π), quantised down.
  double EncoderAngle(core::Time t) const;
  /// True X_BL at t.
  Eigen::Isometry3d X_BL(core::Time t) const { return geometry_.X_BL_AtAngle(TurretAngle(t)); }

 private:
  comm::LaserMountGeometry geometry_;
  TurretMotion motion_;
};

}  // namespace marssim::sensors
