#pragma once
// The vehicle's local surface map for scan registration: a voxel hash (the
// map of KISS-ICP, Vizzo et al. 2023, §III-C) whose voxels keep the moments of
// the points they took, so that each gives a plane for point-to-plane ICP.
#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "marssim/core/interval.hpp"

namespace marssim::estimation {

struct SurfaceMapConfig {
  double voxel_m = 1.0;            // edge of a voxel, the extent of one plane
  int max_points_per_voxel = 30;   // a full voxel takes no more: the map's density stays bounded
  double max_distance_m = 60.0;    // voxels farther than this from the vehicle are dropped
  int min_points_per_plane = 6;    // fewer points give no plane
  /// A voxel is a plane when its points' smallest covariance eigenvalue is at
  /// most this fraction of the middle one (flat, not a corner or a rock's edge).
  double max_flatness_ratio = 0.1;
  /// And when they spread across it: the RMS width along the middle axis is at
  /// least this. Points of one scan line (a line, with range noise along the
  /// beams) would otherwise pass as a plane through the beams, not the ground.
  double min_plane_width_m = 0.1;
  static constexpr core::Interval kVoxel{0.05, 20.0}, kMaxPoints{3, 100000}, kMaxDistance{1.0, 100000.0};
  static constexpr core::Interval kMinPoints{3, 100000}, kFlatness{0.0, 1.0}, kWidth{0.0, 10.0};
  void Validate() const;  // core::InputError naming the key
};

/// A voxel's integer coordinates, floor(p / edge), and their spatial hash
/// (Teschner et al. 2003: three large primes, xor).
using VoxelKey = Eigen::Matrix<std::int32_t, 3, 1>;
struct VoxelKeyHash {
  std::size_t operator()(const VoxelKey& k) const {
    return static_cast<std::size_t>((static_cast<std::uint64_t>(k.x()) * 73856093u) ^
                                    (static_cast<std::uint64_t>(k.y()) * 19349669u) ^
                                    (static_cast<std::uint64_t>(k.z()) * 83492791u));
  }
};
inline VoxelKey VoxelKeyOf(const Eigen::Vector3d& p, double edge_m) {
  return (p / edge_m).array().floor().cast<std::int32_t>();
}

/// A plane of the map: a point on it (its voxel's centroid), its unit normal
/// and its thickness, the RMS distance of its points from it [m].
struct SurfacePatch {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double thickness_m = 0.0;
};

/// What scan registration registers against: a surface that gives the plane
/// near a point (the vehicle's own map, or an orbital prior's elevation grid).
class SurfaceModel {
 public:
  virtual ~SurfaceModel() = default;
  virtual std::optional<SurfacePatch> PatchNear(const Eigen::Vector3d& q) const = 0;
};

class SurfaceMap : public SurfaceModel {
 public:
  explicit SurfaceMap(const SurfaceMapConfig& config);

  /// Adds points (in the map's frame, N) to the voxels that hold them and
  /// refits the planes of the voxels they changed.
  void Insert(const std::vector<Eigen::Vector3d>& points);
  /// Drops the voxels whose centre is farther than max_distance_m from `p`.
  void RemoveFarFrom(const Eigen::Vector3d& p);
  /// The plane whose centroid is nearest `q` among the voxel holding `q` and
  /// its 26 neighbours, or none when none of them is a plane.
  std::optional<SurfacePatch> PatchNear(const Eigen::Vector3d& q) const override;

  bool empty() const { return voxels_.empty(); }
  std::size_t voxels() const { return voxels_.size(); }
  std::size_t planes() const;
  const SurfaceMapConfig& config() const { return config_; }

 private:
  using Key = VoxelKey;
  struct Voxel {
    int count = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d sum_outer = Eigen::Matrix3d::Zero();
    std::optional<SurfacePatch> patch;
  };
  Key KeyOf(const Eigen::Vector3d& p) const { return VoxelKeyOf(p, config_.voxel_m); }
  Eigen::Vector3d Corner(const Key& k) const;
  void Refit(const Key& k, Voxel& v) const;

  SurfaceMapConfig config_;
  std::unordered_map<Key, Voxel, VoxelKeyHash> voxels_;
};

/// The first point in each cell of `cell_m` (in the order given): the sweep a
/// registration uses, with its density evened out (KISS-ICP's downsampling).
std::vector<Eigen::Vector3d> VoxelDownsample(const std::vector<Eigen::Vector3d>& points, double cell_m);

}  // namespace marssim::estimation
