#include "marssim/estimation/surface_map.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <unordered_set>

#include "marssim/core/error.hpp"

namespace marssim::estimation {

void SurfaceMapConfig::Validate() const {
  core::RequireInside("registration", "voxel_m", voxel_m, kVoxel);
  core::RequireInside("registration", "max_points_per_voxel", max_points_per_voxel, kMaxPoints);
  core::RequireInside("registration", "max_distance_m", max_distance_m, kMaxDistance);
  core::RequireInside("registration", "min_points_per_plane", min_points_per_plane, kMinPoints);
  core::RequireInside("registration", "max_flatness_ratio", max_flatness_ratio, kFlatness);
  core::RequireInside("registration", "min_plane_width_m", min_plane_width_m, kWidth);
  if (min_points_per_plane > max_points_per_voxel) {
    throw core::InputError("registration: min_points_per_plane (" + std::to_string(min_points_per_plane) +
                           ") must not exceed max_points_per_voxel (" + std::to_string(max_points_per_voxel) + ")");
  }
}

SurfaceMap::SurfaceMap(const SurfaceMapConfig& config) : config_(config) { config_.Validate(); }

void SurfaceMap::Insert(const std::vector<Eigen::Vector3d>& points) {
  std::vector<Key> changed;  // in the order of the points, so that nothing depends on the hash
  std::unordered_set<Key, VoxelKeyHash> seen;
  for (const Eigen::Vector3d& p : points) {
    const Key k = KeyOf(p);
    Voxel& v = voxels_[k];
    if (v.count >= config_.max_points_per_voxel) continue;
    // Moments about the voxel's corner, so that far from N's origin the
    // covariance does not lose its millimetres to cancellation.
    const Eigen::Vector3d d = p - Corner(k);
    ++v.count;
    v.sum += d;
    v.sum_outer += d * d.transpose();
    if (seen.insert(k).second) changed.push_back(k);
  }
  for (const Key& k : changed) Refit(k, voxels_.at(k));
}

Eigen::Vector3d SurfaceMap::Corner(const Key& k) const { return k.cast<double>() * config_.voxel_m; }

void SurfaceMap::Refit(const Key& k, Voxel& v) const {
  v.patch.reset();
  if (v.count < config_.min_points_per_plane) return;
  const Eigen::Vector3d mean = v.sum / v.count;
  const Eigen::Matrix3d cov = v.sum_outer / v.count - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);  // eigenvalues ascending
  const Eigen::Vector3d l = eig.eigenvalues().cwiseMax(0.0);
  if (!(l(0) <= config_.max_flatness_ratio * l(1))) return;  // a corner, an edge, a rock
  if (!(l(1) >= config_.min_plane_width_m * config_.min_plane_width_m)) return;  // a line of points
  v.patch = SurfacePatch{Corner(k) + mean, eig.eigenvectors().col(0), std::sqrt(l(0))};
}

void SurfaceMap::RemoveFarFrom(const Eigen::Vector3d& p) {
  const double r2 = config_.max_distance_m * config_.max_distance_m;
  const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * config_.voxel_m);
  for (auto it = voxels_.begin(); it != voxels_.end();) {
    if ((Corner(it->first) + half - p).squaredNorm() > r2) {
      it = voxels_.erase(it);
    } else {
      ++it;
    }
  }
}

std::optional<SurfacePatch> SurfaceMap::PatchNear(const Eigen::Vector3d& q) const {
  const Key centre = KeyOf(q);
  const SurfacePatch* best = nullptr;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        const auto it = voxels_.find(centre + Key(dx, dy, dz));
        if (it == voxels_.end() || !it->second.patch) continue;
        const double d2 = (it->second.patch->point - q).squaredNorm();
        // Ties go to the first in this fixed order, never to the hash's.
        if (d2 < best_d2) {
          best_d2 = d2;
          best = &*it->second.patch;
        }
      }
    }
  }
  if (best == nullptr) return std::nullopt;
  return *best;
}

std::size_t SurfaceMap::planes() const {
  std::size_t n = 0;
  for (const auto& [key, v] : voxels_) n += v.patch.has_value();
  return n;
}

std::vector<Eigen::Vector3d> VoxelDownsample(const std::vector<Eigen::Vector3d>& points, double cell_m) {
  std::unordered_set<VoxelKey, VoxelKeyHash> taken;
  std::vector<Eigen::Vector3d> kept;
  for (const Eigen::Vector3d& p : points) {
    if (taken.insert(VoxelKeyOf(p, cell_m)).second) kept.push_back(p);
  }
  return kept;
}

}  // namespace marssim::estimation
