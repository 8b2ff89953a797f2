#include "marssim/estimation/occupancy_mapper.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "marssim/core/error.hpp"
#include "marssim/core/parallel.hpp"
#include "ray_keys.hpp"

namespace marssim::estimation {
namespace {

constexpr std::int64_t kHalfTile = kTileVoxels / 2;
constexpr std::int64_t kKeyCentre = 1 << 15;  // OctoMap's tree_max_val: key of coordinate 0
constexpr std::size_t kPointsPerThreadMin = 64;

/// Which neighbour of the casting tile owns a key of its tree: −1, 0 or +1 per axis.
int Owner(std::uint16_t key) {
  if (key < kKeyCentre - kHalfTile) return -1;
  if (key >= kKeyCentre + kHalfTile) return 1;
  return 0;
}

std::string TileName(const TileIndex& t) {
  return "tile_" + std::to_string(t[0]) + "_" + std::to_string(t[1]) + "_" + std::to_string(t[2]);
}

void WriteTree(const octomap::OcTree& tree, const std::string& path) {
  // The .bt layout: a text header, then OctoMap's binary node data. Written here
  // rather than by AbstractOccupancyOcTree::writeBinaryConst, which in Debian's
  // build prints " done." to stderr on every call.
  std::ofstream out(path, std::ios::binary);
  out << "# Octomap OcTree binary file\n# written by marssim\nid " << tree.getTreeType() << "\nsize " << tree.size()
      << "\nres " << tree.getResolution() << "\ndata\n";
  tree.writeBinaryData(out);
  if (!out.flush()) throw core::InputError(path + ": cannot write the OctoMap");
}

}  // namespace

void OccupancyMapConfig::Validate() const {
  auto fail = [](const std::string& what) { throw core::InputError("mapping: " + what); };
  auto check = [](const char* key, double value, const core::Interval& allowed) {
    core::RequireInside("mapping", key, value, allowed);
  };
  check("resolution_m", resolution_m, kResolution);
  check("max_range_m", max_range_m, kMaxRange);
  const double reach = static_cast<double>(kTileReachVoxels) * resolution_m;
  if (max_range_m > reach) {
    fail("max_range_m " + std::to_string(max_range_m) + " exceeds what one OctoMap tile reaches at resolution_m " +
         std::to_string(resolution_m) + " (" + std::to_string(reach) + " m)");
  }
  check("prob_hit", prob_hit, kProbHit);
  check("prob_miss", prob_miss, kProbMiss);
  if (!(clamp_min > 0.0 && clamp_min < 0.5 && clamp_max > 0.5 && clamp_max < 1.0)) {
    fail("clamp_min must be in (0, 0.5) and clamp_max in (0.5, 1)");
  }
}

OccupancyMapper::OccupancyMapper(const OccupancyMapConfig& config) : config_(config) {
  config_.Validate();
  keyer_ = std::make_unique<octomap::OcTree>(config_.resolution_m);
  empty_ = std::make_unique<octomap::OcTree>(config_.resolution_m);
}

OccupancyMapper::~OccupancyMapper() = default;
OccupancyMapper::OccupancyMapper(OccupancyMapper&&) noexcept = default;
OccupancyMapper& OccupancyMapper::operator=(OccupancyMapper&&) noexcept = default;

Eigen::Vector3d OccupancyMapper::tile_origin(const TileIndex& t) const {
  const double side = static_cast<double>(kTileVoxels) * config_.resolution_m;
  return Eigen::Vector3d(t[0] * side, t[1] * side, t[2] * side);
}

ScanUpdate OccupancyMapper::ComputeUpdate(const Eigen::Vector3d& origin, const std::vector<Eigen::Vector3d>& points,
                                          bool parallel) const {
  // The tile whose cube holds the origin casts every ray, in its own frame.
  TileIndex home;
  for (int a = 0; a < 3; ++a) {
    const double voxel = std::floor(origin[a] / config_.resolution_m);
    home[a] = static_cast<int>(std::floor((voxel + kHalfTile) / static_cast<double>(kTileVoxels)));
  }
  const Eigen::Vector3d offset = tile_origin(home);
  const Eigen::Vector3f o = (origin - offset).cast<float>();
  std::vector<octomap::point3d> local;
  local.reserve(points.size());
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3f q = (p - offset).cast<float>();
    local.emplace_back(q.x(), q.y(), q.z());
  }
  const octomap::point3d sensor(o.x(), o.y(), o.z());
  const std::size_t parts =
      parallel ? std::clamp<std::size_t>(local.size() / kPointsPerThreadMin, 1, core::WorkerCount()) : 1;
  std::vector<std::vector<std::uint64_t>> found(parts);
  auto cast = [&](std::size_t k) {
    CastRays(*keyer_, sensor, local, local.size() * k / parts, local.size() * (k + 1) / parts, config_.max_range_m,
             &found[k]);
  };
  if (parts > 1) {
    core::ParallelFor(parts, cast);
  } else {
    cast(0);
  }
  std::vector<std::uint64_t> all = std::move(found[0]);
  for (std::size_t k = 1; k < parts; ++k) all.insert(all.end(), found[k].begin(), found[k].end());
  SortUnique(&all);

  // Hand each voxel to the tile that owns it, in that tile's key frame. A key
  // is the casting tile's own when bits 15 and 14 differ on every axis
  // ([16384, 49152)); Morton codes hold those bits at 45–47 and 42–44.
  ScanUpdate update;
  update.tiles.push_back({home, {}});
  std::vector<std::uint64_t>& own = update.tiles.front().codes;
  own.reserve(all.size());
  std::map<TileIndex, std::vector<std::uint64_t>> others;
  for (const std::uint64_t c : all) {
    if ((((c >> 46) ^ (c >> 43)) & 7u) == 7u) {
      own.push_back(c);
      continue;
    }
    const auto key = MortonKey(c >> 1);
    const TileIndex owner{Owner(key[0]), Owner(key[1]), Owner(key[2])};
    auto shift = [&](int a) { return static_cast<std::uint16_t>(key[a] - owner[a] * kTileVoxels); };
    others[{home[0] + owner[0], home[1] + owner[1], home[2] + owner[2]}].push_back(
        (MortonCode(shift(0), shift(1), shift(2)) << 1) | (c & 1u));
  }
  for (auto& [index, codes] : others) {
    SortUnique(&codes);
    update.tiles.push_back({index, std::move(codes)});
  }
  std::sort(update.tiles.begin(), update.tiles.end(),
            [](const ScanUpdate::Tile& a, const ScanUpdate::Tile& b) { return a.index < b.index; });
  return update;
}

octomap::OcTree& OccupancyMapper::Tile(const TileIndex& index) {
  std::unique_ptr<octomap::OcTree>& tree = tiles_[index];
  if (!tree) {
    tree = std::make_unique<octomap::OcTree>(config_.resolution_m);
    tree->setProbHit(config_.prob_hit);
    tree->setProbMiss(config_.prob_miss);
    tree->setClampingThresMin(config_.clamp_min);
    tree->setClampingThresMax(config_.clamp_max);
  }
  return *tree;
}

void OccupancyMapper::Apply(const ScanUpdate& update) {
  for (const ScanUpdate::Tile& t : update.tiles) {
    if (!t.codes.empty()) ApplySortedUpdates(Tile(t.index), t.codes);  // no empty trees for tiles a scan missed
  }
}

const octomap::OcTree& OccupancyMapper::tree() const {
  const auto it = tiles_.find(TileIndex{0, 0, 0});
  return it == tiles_.end() ? *empty_ : *it->second;
}

std::size_t OccupancyMapper::occupied_leaf_count() const {
  std::size_t n = 0;
  for (const auto& [index, tree] : tiles_) {
    for (auto it = tree->begin_leafs(); it != tree->end_leafs(); ++it) {
      if (tree->isNodeOccupied(*it)) ++n;
    }
  }
  return n;
}

void OccupancyMapper::WriteBinary(const std::string& path) const {
  WriteTree(tree(), path);
  const bool tiled = tiles_.size() > 1 || (tiles_.size() == 1 && tiles_.begin()->first != TileIndex{0, 0, 0});
  if (!tiled) return;
  const std::filesystem::path base(path);
  const std::string stem = (base.parent_path() / base.stem()).string();
  std::ofstream index(stem + ".tiles.json");
  index << "{\n  \"resolution_m\": " << config_.resolution_m << ",\n  \"tile_side_m\": "
        << static_cast<double>(kTileVoxels) * config_.resolution_m << ",\n  \"tiles\": [";
  bool first = true;
  for (const auto& [t, tree] : tiles_) {
    const std::string file = t == TileIndex{0, 0, 0} ? base.filename().string()
                                                      : base.stem().string() + "." + TileName(t) + ".bt";
    if (t != TileIndex{0, 0, 0}) WriteTree(*tree, (base.parent_path() / file).string());
    const Eigen::Vector3d o = tile_origin(t);
    char line[256];
    std::snprintf(line, sizeof line, "%s\n    {\"index\": [%d, %d, %d], \"file\": \"%s\", \"origin_m\": [%.6f, %.6f, %.6f]}",
                  first ? "" : ",", t[0], t[1], t[2], file.c_str(), o.x(), o.y(), o.z());
    index << line;
    first = false;
  }
  index << "\n  ]\n}\n";
  if (!index.flush()) throw core::InputError(stem + ".tiles.json: cannot write the tile index");
}

}  // namespace marssim::estimation
