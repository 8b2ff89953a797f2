#include "marssim/sensors/laser_mount.hpp"

#include <cmath>

#include "marssim/core/rotation.hpp"

namespace marssim::sensors {

LaserMount LaserMount::Fixed(const Eigen::Isometry3d& X_BL) { return Fixed(comm::LaserMountGeometry::Fixed(X_BL)); }

LaserMount LaserMount::Fixed(const comm::LaserMountGeometry& geometry) {
  LaserMount m;
  m.geometry_ = geometry;
  m.geometry_.turret = false;
  return m;
}

LaserMount LaserMount::Turret(const comm::LaserMountGeometry& geometry, const TurretMotion& motion) {
  LaserMount m;
  m.geometry_ = geometry;
  m.geometry_.turret = true;
  m.motion_ = motion;
  return m;
}

double LaserMount::turret_rate_radps() const { return is_turret() ? 2.0 * core::kPi / motion_.period_s : 0.0; }

double LaserMount::TurretAngle(core::Time t) const {
  if (!is_turret()) return 0.0;
  return motion_.initial_angle_rad + turret_rate_radps() * core::ToSeconds(t);
}

double LaserMount::EncoderAngle(core::Time t) const {
  if (!is_turret()) return 0.0;
  const double wrapped = std::fmod(TurretAngle(t), 2.0 * core::kPi);
  const double a = wrapped < 0.0 ? wrapped + 2.0 * core::kPi : wrapped;
  return std::floor(a / geometry_.encoder_resolution_rad) * geometry_.encoder_resolution_rad;
}

}  // namespace marssim::sensors
