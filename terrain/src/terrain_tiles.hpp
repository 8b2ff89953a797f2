#pragma once
#include <embree3/rtcore.h>

#include <atomic>
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>

#include "marssim/core/frames.hpp"
#include "marssim/terrain/height_grid.hpp"

namespace marssim::terrain {

/// Throws an InputError naming `what` if Embree reports an error on `device`.
void ThrowIfEmbreeError(RTCDevice device, const char* what);

/// The DEM as square Embree scenes of kTileCells × kTileCells cells, attached to
/// the ray scene as one user geometry whose primitives are the tiles' boxes.
///
/// Why tiles, and why lazy: a grid BVH over a HiRISE-size DTM (400 M posts) took
/// 38 s and 10 GB to build, though a run reads the ground around its vehicles
/// only. A tile is built the first time a ray reaches its box, so start-up costs
/// one pass over the posts for the boxes.
///
/// Why each tile has its own origin (its south-west post): float32 vertices and
/// intersection arithmetic 10 km from the scene origin round to 1 mm; within a
/// tile they stay below 2^-15 m. Heights keep the scene's datum, so z is not shifted.
///
/// The grid must outlive the tiles: they read its posts when they are built.
class TerrainTiles {
 public:
  static constexpr int kTileCells = 256;  // one Embree grid primitive: 257 × 257 posts

  TerrainTiles(RTCDevice device, const HeightGrid& grid, const core::MapFrame& frame);
  ~TerrainTiles();
  TerrainTiles(const TerrainTiles&) = delete;
  TerrainTiles& operator=(const TerrainTiles&) = delete;

  /// Attaches the tiles to `scene` as user geometry `geom_id`; a hit on a tile
  /// with no-data posts reports `geom_id + 1`.
  void AttachTo(RTCScene scene, unsigned geom_id);
  /// Builds every tile not built yet, on all cores.
  void BuildAll();
  std::size_t count() const { return count_; }
  std::size_t built() const { return built_.load(); }
  /// Throws the first failure to build a tile (a callback cannot throw through Embree).
  void ThrowIfBuildFailed() const;

 private:
  struct Tile;

  static void Bounds(const RTCBoundsFunctionArguments* args);
  static void Intersect(const RTCIntersectFunctionNArguments* args);
  /// The tile's scene, built on first use; nullptr if its build failed.
  RTCScene Built(Tile& tile);
  RTCScene BuildScene(const Tile& tile) const;

  RTCDevice device_;
  const HeightGrid& grid_;
  core::MapFrame frame_;
  std::unique_ptr<Tile[]> tiles_;
  std::size_t count_ = 0;
  unsigned geom_id_ = 0;
  std::atomic<std::size_t> built_{0};
  mutable std::mutex failure_mutex_;
  std::string failure_;
};

}  // namespace marssim::terrain
