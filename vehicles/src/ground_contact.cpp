#include "marssim/vehicles/ground_contact.hpp"

#include <cmath>

namespace marssim::vehicles {

std::optional<double> TerrainSurface::Height(double x, double y, Eigen::Vector3d* normal) const {
  const Eigen::Vector3d& o = frame_.origin_M();
  const auto s = grid_.SurfaceAt(x + o.x(), y + o.y());
  if (!s) return std::nullopt;
  if (normal) *normal = Eigen::Vector3d(-s->slope_east, -s->slope_north, 1.0).normalized();
  return s->elevation_m - o.z();
}

std::optional<double> TerrainSurface::Ray(const Eigen::Vector3d& p, const Eigen::Vector3d& u, double max_t,
                                          Eigen::Vector3d* normal) const {
  // Solve g(t) = (p + t·u).z − ground(p + t·u) = 0 by Newton steps on the local plane.
  double t = 0.0;
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d q = p + t * u;
    Eigen::Vector3d n;
    const auto h = Height(q.x(), q.y(), &n);
    if (!h) return std::nullopt;
    const double g = q.z() - *h;
    // d/dt of the plane distance: n·u / n.z (the plane's height changes along u too).
    const double rate = n.dot(u) / n.z();
    if (std::abs(rate) < 1e-9) return std::nullopt;
    t -= g / rate;
    if (normal) *normal = n;
    if (std::abs(g) < 1e-7) break;  // on the plane of the triangle found last
  }
  if (t < -0.5 || t > max_t) return std::nullopt;
  return t;
}

void GroundContact::Reset() {
  bristle_.setZero();
  last_compression_ = 0.0;
  was_touching_ = false;
}

ContactForce GroundContact::Update(const TerrainSurface& ground, const Eigen::Vector3d& mount, const Eigen::Vector3d& down,
                                   double reach, const Eigen::Vector3d& v_mount, const Eigen::Vector3d& forward,
                                   double belt, double max_traction, double dt) {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  const auto d = ground.Ray(mount, down, reach + 0.5, &n);
  return Update(d, n, mount, down, reach, v_mount, forward, belt, max_traction, dt);
}

ContactForce GroundContact::Update(std::optional<double> d, const Eigen::Vector3d& n, const Eigen::Vector3d& mount,
                                   const Eigen::Vector3d& down, double reach, const Eigen::Vector3d& v_mount,
                                   const Eigen::Vector3d& forward, double belt, double max_traction, double dt) {
  ContactForce out;
  const double compression = d ? reach - *d : -1.0;
  if (compression <= 0.0) {
    Reset();
    return out;
  }
  const double rate = was_touching_ ? (compression - last_compression_) / dt : 0.0;
  last_compression_ = compression;
  was_touching_ = true;
  // Spring-damper along the suspension axis (it pushes the body up the mount axis).
  out.normal_n = std::max(0.0, params_.stiffness_npm * compression + params_.damping_nspm * rate);
  out.touching = true;
  out.point_W = mount + *d * down;
  const Eigen::Vector3d f = (forward - forward.dot(n) * n).normalized();
  // Slip: the patch's velocity over the ground minus the wheel's surface speed.
  Eigen::Vector3d slip = v_mount - v_mount.dot(n) * n - belt * f;
  bristle_ += slip * dt;
  bristle_ -= bristle_.dot(n) * n;
  Eigen::Vector3d friction = -params_.bristle_stiffness_npm * bristle_ - params_.bristle_damping_nspm * slip;
  // Drive force is capped by the motor; the total by Coulomb.
  const double traction = friction.dot(f);
  if (std::abs(traction) > max_traction) {
    friction -= (traction - std::copysign(max_traction, traction)) * f;
  }
  const double limit = params_.friction * out.normal_n;
  const double magnitude = friction.norm();
  if (magnitude > limit) {
    friction *= limit / magnitude;
    bristle_ = -friction / params_.bristle_stiffness_npm;  // the bristle slides with the patch
    out.sliding = true;
  }
  out.traction_n = friction.dot(f);
  out.force_W = -out.normal_n * down + friction;
  return out;
}

}  // namespace marssim::vehicles
