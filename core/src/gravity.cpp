#include "marssim/core/gravity.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace marssim::core {

LocalGravity::LocalGravity(const Planet& planet, double lat, double h) : planet_(planet) {
  const double a = planet.equatorial_radius_m, b = planet.polar_radius_m;
  const double e2 = 1.0 - (b * b) / (a * a);
  const double s = std::sin(lat), c = std::cos(lat);
  // Geodetic to planet-fixed Cartesian at longitude 0 (Groves 2013, eq. 2.112);
  // the longitude does not matter to a zonal gravity field and a rotation about z.
  const double R_E = a / std::sqrt(1.0 - e2 * s * s);  // transverse radius of curvature
  p_EO_E_ = Eigen::Vector3d((R_E + h) * c, 0.0, ((1.0 - e2) * R_E + h) * s);
  // NED axes at O in E (Groves eq. 2.150 with λ = 0): north, east, down as columns.
  R_EN_.col(0) = Eigen::Vector3d(-s, 0.0, c);
  R_EN_.col(1) = Eigen::Vector3d(0.0, 1.0, 0.0);
  R_EN_.col(2) = Eigen::Vector3d(-c, 0.0, -s);
  w_IN_N_ = R_EN_.transpose() * Eigen::Vector3d(0.0, 0.0, planet.rotation_rate_radps);
}

Eigen::Vector3d LocalGravity::g_N(const Eigen::Vector3d& p_OP_N) const {
  const Eigen::Vector3d r = p_EO_E_ + R_EN_ * p_OP_N;
  const double a = planet_.equatorial_radius_m, w = planet_.rotation_rate_radps;
  const double r2 = r.squaredNorm(), rn = std::sqrt(r2);
  const double z2 = r.z() * r.z() / r2;
  // Gravitational acceleration to J2 (Groves eq. 2.142).
  const double k = 1.5 * planet_.j2 * a * a / r2;
  const Eigen::Vector3d gamma =
      -planet_.gm_m3ps2 / (r2 * rn) *
      Eigen::Vector3d(r.x() * (1.0 + k * (1.0 - 5.0 * z2)), r.y() * (1.0 + k * (1.0 - 5.0 * z2)), r.z() * (1.0 + k * (3.0 - 5.0 * z2)));
  // Plus the centrifugal acceleration −ω×(ω×r) of the rotating planet (Groves eq. 2.133).
  const Eigen::Vector3d g_E = gamma + w * w * Eigen::Vector3d(r.x(), r.y(), 0.0);
  return R_EN_.transpose() * g_E;
}

}  // namespace marssim::core
