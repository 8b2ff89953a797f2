#pragma once
#include <Eigen/Core>

#include "marssim/core/planet.hpp"

namespace marssim::core {

/// The gravity of a rotating oblate planet (gravitation with its J2 term plus the
/// centrifugal acceleration of the planet's rotation: what a plumb bob feels) and
/// the planet's rotation, both in the scene's navigation frame N: local-level NED
/// at the scene origin O, fixed to the planet (a local tangent plane, Groves 2013
/// §2.1.4). Shared by the simulated IMU's truth and the on-board INS, so that a
/// vehicle at rest feels exactly what its INS expects.
///
/// Because N is fixed to the planet, its transport rate is zero by construction;
/// the planet's curvature shows instead as the direction of g_N changing with the
/// horizontal position (about 0.3 mrad per km on Mars), which this model keeps.
class LocalGravity {
 public:
  /// O at geodetic latitude `latitude_rad` and height `height_m` above the ellipsoid.
  LocalGravity(const Planet& planet, double latitude_rad, double height_m);

  /// Gravity at the point p_OP_N (position from O, in N) [m/s²]; its z is about +g.
  Eigen::Vector3d g_N(const Eigen::Vector3d& p_OP_N) const;
  /// The planet's rotation rate relative to inertial space, in N [rad/s]: ω_IE·(cos φ, 0, −sin φ).
  const Eigen::Vector3d& w_IN_N() const { return w_IN_N_; }

 private:
  Planet planet_;
  Eigen::Vector3d p_EO_E_;    // O in the planet-fixed frame E (x to longitude 0, z to the north pole)
  Eigen::Matrix3d R_EN_;      // N's axes in E
  Eigen::Vector3d w_IN_N_;
};

}  // namespace marssim::core
