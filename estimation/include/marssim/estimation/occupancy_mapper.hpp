#pragma once
#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "marssim/core/interval.hpp"

namespace octomap {
class OcTree;
}

namespace marssim::estimation {

/// OctoMap settings (Hornung et al. 2013 defaults for laser scanners).
struct OccupancyMapConfig {
  double resolution_m = 0.1;
  double max_range_m = 20.0;   // free space is carved at most this far along a beam
  double prob_hit = 0.7;
  double prob_miss = 0.4;
  double clamp_min = 0.12;
  double clamp_max = 0.97;
  // Allowed values, for Validate() and the scene loader (docs/scene-format.md, `mapping`).
  static constexpr core::Interval kResolution{0.01, 10.0}, kMaxRange{0.1, 1000.0};
  static constexpr core::Interval kProbHit{0.51, 0.99}, kProbMiss{0.01, 0.49};
  /// InputError naming the bad field; max_range_m must also stay inside one
  /// tile's reach, kTileReachVoxels · resolution_m.
  void Validate() const;
};

/// OctoMap keys are 16 bits per axis, so one tree reaches ±32768 voxels from
/// its origin (±3.3 km at 0.1 m). A map is therefore a grid of tiles, each an
/// OcTree of its own: tile t owns the voxels of the cube of kTileVoxels per
/// side centred on t·kTileVoxels·resolution, and its tree's origin is that
/// centre. A beam may run kTileReachVoxels past its tile's cube and still be
/// inside that tile's tree, which bounds max_range_m.
constexpr std::int64_t kTileVoxels = 1 << 15;
constexpr std::int64_t kTileReachVoxels = (1 << 14) - 2;

using TileIndex = std::array<int, 3>;

/// The voxel updates of one scan, computed once (the ray casting) and applied
/// to any number of maps of the same resolution and range: a vehicle's own map
/// and the merged map share this work.
struct ScanUpdate {
  struct Tile {
    TileIndex index{0, 0, 0};
    /// Morton code of the tile-local OctoMap key shifted left by one, with bit
    /// 0 set for an occupied end point and clear for free space; ascending and
    /// unique by key. A voxel that is both is occupied (as in OctoMap).
    std::vector<std::uint64_t> codes;
  };
  std::vector<Tile> tiles;  // ascending index
};

/// An occupancy map fed with scans (beam origins and end points), in a local
/// frame with map axes (x east, y north, z up) whose origin is the scene
/// origin (docs/outputs.md).
///
/// Each scan changes the map exactly as `octomap::OcTree::insertPointCloud(
/// cloud, origin, max_range)` (plain: lazy_eval and discretize off) does on a
/// tree of the tile, node by node, inner nodes and pruning included
/// (tests/estimation/occupancy_mapper_test.cpp proves it). It is faster
/// because (1) the ray voxels of a scan are computed in parallel, as Morton
/// codes, and deduplicated by a radix sort instead of one std::unordered_set,
/// and (2) the updates are applied in Morton order, walking down from the last
/// common ancestor, with each inner node pruned or given the maximum of its
/// children once, when the walk leaves its subtree, instead of after every voxel.
/// A scan whose rays cross from one tile into the next is cast in the frame of
/// the tile that holds its origin, and every voxel goes to the tile that owns it.
class OccupancyMapper {
 public:
  explicit OccupancyMapper(const OccupancyMapConfig& config);
  ~OccupancyMapper();
  OccupancyMapper(OccupancyMapper&&) noexcept;
  OccupancyMapper& operator=(OccupancyMapper&&) noexcept;

  /// The updates of one scan taken from `origin` (all points seen from there).
  /// `parallel`: spread its rays over the worker threads (core::ParallelFor);
  /// the result does not depend on it.
  ScanUpdate ComputeUpdate(const Eigen::Vector3d& origin, const std::vector<Eigen::Vector3d>& points,
                           bool parallel = true) const;
  /// Applies a scan's updates (computed by any mapper with the same resolution and range).
  void Apply(const ScanUpdate& update);
  void InsertScan(const Eigen::Vector3d& origin, const std::vector<Eigen::Vector3d>& points) {
    Apply(ComputeUpdate(origin, points));
  }

  /// Writes the compact binary .bt format (octovis, octomap tools). A map of
  /// one tile (the origin's) is the single file `path`; a map of several tiles
  /// writes the origin tile there (an empty tree if it has none), each other
  /// tile beside it as `<stem>.tile_<i>_<j>_<k>.bt`, and `<stem>.tiles.json`
  /// listing every tile's file and origin (docs/outputs.md).
  void WriteBinary(const std::string& path) const;

  const OccupancyMapConfig& config() const { return config_; }
  std::size_t occupied_leaf_count() const;
  /// The tiles that hold data, by index; tile_origin() gives each tree's origin.
  const std::map<TileIndex, std::unique_ptr<octomap::OcTree>>& tiles() const { return tiles_; }
  Eigen::Vector3d tile_origin(const TileIndex& index) const;
  /// The origin tile's tree (an empty tree when no scan reached it).
  const octomap::OcTree& tree() const;

 private:
  octomap::OcTree& Tile(const TileIndex& index);

  OccupancyMapConfig config_;
  std::unique_ptr<octomap::OcTree> keyer_;  // an empty tree: key arithmetic and ray casting only
  std::map<TileIndex, std::unique_ptr<octomap::OcTree>> tiles_;
  std::unique_ptr<octomap::OcTree> empty_;
};

/// Applies Morton-ordered updates to one OcTree exactly as updateNode(key,
/// occupied, lazy_eval = false) applied to each would (octree_update.cpp).
void ApplySortedUpdates(octomap::OcTree& tree, const std::vector<std::uint64_t>& codes);

/// Morton code of a 16-bit-per-axis OctoMap key: bits 3i..3i+2 hold the child
/// index at depth 15 − i (octomap::computeChildIdx(key, i)).
std::uint64_t MortonCode(std::uint16_t k0, std::uint16_t k1, std::uint16_t k2);
std::array<std::uint16_t, 3> MortonKey(std::uint64_t code);

}  // namespace marssim::estimation
