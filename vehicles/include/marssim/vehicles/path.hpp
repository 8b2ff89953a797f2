#pragma once
#include <Eigen/Core>

#include <algorithm>
#include <vector>

namespace marssim::vehicles {

/// A mission as a polyline in W: closest points, cross-track distance and look-ahead.
class Path {
 public:
  explicit Path(std::vector<Eigen::Vector3d> points) : p_(std::move(points)) {}
  std::size_t segments() const { return p_.size() > 1 ? p_.size() - 1 : 0; }
  const Eigen::Vector3d& point(std::size_t i) const { return p_[i]; }

  /// Closest point on segment k to q and its fraction along the segment.
  Eigen::Vector3d Closest(std::size_t k, const Eigen::Vector3d& q, double* s) const {
    const Eigen::Vector3d d = p_[k + 1] - p_[k];
    const double len2 = std::max(1e-12, d.squaredNorm());
    *s = std::clamp((q - p_[k]).dot(d) / len2, 0.0, 1.0);
    return p_[k] + *s * d;
  }
  /// Distance from q to the whole polyline: horizontal (a ground path, whose
  /// waypoint heights are not the terrain in between) or in 3-D (a flight path).
  double CrossTrack(const Eigen::Vector3d& q, bool three_d) const {
    auto dist = [&](const Eigen::Vector3d& p) { return three_d ? (q - p).norm() : (q - p).head<2>().norm(); };
    double best = dist(p_.front());
    for (std::size_t k = 0; k < segments(); ++k) {
      double s;
      best = std::min(best, dist(Closest(k, q, &s)));
    }
    return best;
  }
  /// The point `ahead` metres further along the path from segment k at fraction s.
  Eigen::Vector3d Ahead(std::size_t k, double s, double ahead) const {
    Eigen::Vector3d at = p_[k] + s * (p_[k + 1] - p_[k]);
    for (; k < segments(); ++k, s = 0.0) {
      const Eigen::Vector3d end = p_[k + 1];
      const double left = (end - at).norm();
      if (left >= ahead) return at + ahead * (end - at) / std::max(left, 1e-9);
      ahead -= left;
      at = end;
    }
    return p_.back();
  }

 private:
  std::vector<Eigen::Vector3d> p_;
};

}  // namespace marssim::vehicles
