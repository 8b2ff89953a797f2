#pragma once
#include <Eigen/Geometry>

namespace marssim::core {

/// The map frame M (the DEM's projected CRS: x east, y north, z up, millions of
/// metres on Mars) and the navigation frame N (local-level NED at the scene
/// origin, where all internal state lives). Map coordinates are kept in double
/// and only at the edges; N coordinates stay small so float32 geometry (Embree,
/// Bullet) keeps sub-millimetre precision.
class MapFrame {
 public:
  MapFrame() = default;
  /// p_MO_M: the scene origin O in map coordinates (easting, northing, elevation).
  explicit MapFrame(const Eigen::Vector3d& p_MO_M) : p_MO_M_(p_MO_M) {}

  const Eigen::Vector3d& origin_M() const { return p_MO_M_; }

  /// R_NM: ENU map axes to NED navigation axes (a proper rotation, det = +1).
  static const Eigen::Matrix3d& R_NM();

  Eigen::Vector3d ToNav(const Eigen::Vector3d& p_MP_M) const { return R_NM() * (p_MP_M - p_MO_M_); }
  Eigen::Vector3d ToMap(const Eigen::Vector3d& p_NP_N) const {
    return R_NM().transpose() * p_NP_N + p_MO_M_;
  }
  /// W, local ENU: map axes with the origin at O (the physics world, the renderer and
  /// the axes of OctoMap files; see docs/outputs.md).
  static Eigen::Vector3d NavToWorld(const Eigen::Vector3d& p_N) { return R_NM().transpose() * p_N; }

 private:
  Eigen::Vector3d p_MO_M_ = Eigen::Vector3d::Zero();
};

}  // namespace marssim::core
