#include "marssim/estimation/occupancy_mapper.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "marssim/core/error.hpp"
#include "marssim/core/random.hpp"
#include "test_support.hpp"

namespace marssim::estimation {
namespace {

/// A scan of 1081 beams over 270° in a plane tilted by `tilt` about the
/// vertical at `heading`, hitting a rough ground, a wall and open sky (beyond
/// the map's range): end points as a scanner would give them.
std::vector<Eigen::Vector3d> SyntheticScan(const Eigen::Vector3d& origin, double heading, double tilt,
                                           core::RandomStream& rng) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i <= 1080; ++i) {
    const double a = (i - 540) * 2.0 * M_PI / 1440.0;
    const Eigen::Vector3d d(std::cos(heading) * std::cos(a) * std::cos(tilt), std::sin(heading) * std::cos(a),
                            std::sin(a) * std::cos(tilt) - std::sin(tilt));
    const Eigen::Vector3d u = d.normalized();
    double r = 40.0;  // sky: beyond max range
    if (u.z() < -1e-3) r = std::min(r, (origin.z() + 0.05 * std::sin(origin.x())) / -u.z());
    if (u.x() > 1e-3) r = std::min(r, (6.0 - origin.x()) / u.x());  // the wall x = 6 m
    r += 0.01 * rng.Normal();
    points.push_back(origin + r * u);
  }
  return points;
}

std::string Serialised(const octomap::OcTree& tree) {
  std::stringstream s;
  tree.writeData(s);
  return s.str();
}

octomap::OcTree PlainTree(const OccupancyMapConfig& c) {
  octomap::OcTree t(c.resolution_m);
  t.setProbHit(c.prob_hit);
  t.setProbMiss(c.prob_miss);
  t.setClampingThresMin(c.clamp_min);
  t.setClampingThresMax(c.clamp_max);
  return t;
}

void InsertPlain(octomap::OcTree& tree, const Eigen::Vector3d& origin, const std::vector<Eigen::Vector3d>& points,
                 double max_range, const Eigen::Vector3d& offset = Eigen::Vector3d::Zero()) {
  octomap::Pointcloud cloud;
  for (const auto& p : points) {
    const Eigen::Vector3f q = (p - offset).cast<float>();
    cloud.push_back(q.x(), q.y(), q.z());
  }
  const Eigen::Vector3f o = (origin - offset).cast<float>();
  tree.insertPointCloud(cloud, octomap::point3d(o.x(), o.y(), o.z()), max_range, /*lazy_eval=*/false,
                        /*discretize=*/false);
}

}  // namespace

TEST(MortonCode, RoundTripsAndOrdersChildrenLikeOctomap) {
  core::RandomStream rng(3);
  for (int k = 0; k < 1000; ++k) {
    const std::uint16_t a = rng.NextU64() & 0xffff, b = rng.NextU64() & 0xffff, c = rng.NextU64() & 0xffff;
    const auto key = MortonKey(MortonCode(a, b, c));
    EXPECT_EQ(key[0], a);
    EXPECT_EQ(key[1], b);
    EXPECT_EQ(key[2], c);
    for (int depth = 0; depth < 16; ++depth) {
      EXPECT_EQ((MortonCode(a, b, c) >> (3 * depth)) & 7u,
                octomap::computeChildIdx(octomap::OcTreeKey(a, b, c), depth));
    }
  }
}

// The fast path's contract: node by node, inner nodes and pruning included, the
// tree plain OcTree::insertPointCloud builds from the same scans. Scans sweep
// the same ground again and again so that voxels clamp and subtrees prune.
TEST(OccupancyMapper, IdenticalToPlainInsertPointCloud) {
  OccupancyMapConfig config;
  config.max_range_m = 20.0;
  OccupancyMapper fast(config);
  octomap::OcTree plain = PlainTree(config);
  core::RandomStream rng(11);
  for (int s = 0; s < 120; ++s) {
    const Eigen::Vector3d origin(0.02 * s, 0.3 * std::sin(0.1 * s), 1.0);
    const auto points = SyntheticScan(origin, 0.05 * s, s % 2 ? 1.2 : 0.3, rng);
    fast.InsertScan(origin, points);
    InsertPlain(plain, origin, points, config.max_range_m);
    if (s % 40 == 39) {
      ASSERT_TRUE(fast.tree() == plain) << "after scan " << s;
      ASSERT_EQ(Serialised(fast.tree()), Serialised(plain)) << "after scan " << s;
    }
  }
  EXPECT_GT(plain.size(), 10000u);
  EXPECT_EQ(fast.tiles().size(), 1u);
}

/// A direction whose axes are each zero, ±1 or random: axis-aligned beams,
/// exact diagonals (every step a tie) and general ones.
Eigen::Vector3d AwkwardDirection(core::RandomStream& rng) {
  Eigen::Vector3d d;
  for (int a = 0; a < 3; ++a) {
    const double pick = rng.Uniform();
    d[a] = pick < 0.2 ? 0.0 : (pick < 0.5 ? (rng.Uniform() < 0.5 ? -1.0 : 1.0) : rng.Uniform(-1.0, 1.0));
  }
  return d.norm() < 1e-6 ? Eigen::Vector3d::UnitX() : d.normalized();
}

TEST(OccupancyMapper, EachBeamCarvesTheVoxelsOctomapsRayKeysGive) {
  OccupancyMapConfig config;
  config.max_range_m = 40.0;
  const OccupancyMapper mapper(config);
  const octomap::OcTree keyer(config.resolution_m);
  core::RandomStream rng(23);
  for (int i = 0; i < 20000; ++i) {
    // Origins at voxel corners, centres and anywhere.
    Eigen::Vector3d origin(rng.Uniform(-3, 3), rng.Uniform(-3, 3), rng.Uniform(-3, 3));
    if (i % 3 == 0) origin = (origin / config.resolution_m).array().round() * config.resolution_m;
    if (i % 3 == 1) origin = ((origin / config.resolution_m).array().floor() + 0.5) * config.resolution_m;
    const Eigen::Vector3d end = origin + rng.Uniform(0.01, 35.0) * AwkwardDirection(rng);
    const Eigen::Vector3f o = origin.cast<float>(), e = end.cast<float>();
    octomap::KeyRay ray;
    ASSERT_TRUE(keyer.computeRayKeys(octomap::point3d(o.x(), o.y(), o.z()), octomap::point3d(e.x(), e.y(), e.z()), ray));
    const octomap::OcTreeKey k_end = keyer.coordToKey(octomap::point3d(e.x(), e.y(), e.z()));
    std::vector<std::uint64_t> expected;
    for (const octomap::OcTreeKey& k : ray) {
      if (!(k == k_end)) expected.push_back(MortonCode(k[0], k[1], k[2]) << 1);
    }
    expected.push_back((MortonCode(k_end[0], k_end[1], k_end[2]) << 1) | 1u);
    std::sort(expected.begin(), expected.end());
    expected.erase(std::unique(expected.begin(), expected.end()), expected.end());
    const ScanUpdate update = mapper.ComputeUpdate(origin, {end}, false);
    ASSERT_EQ(update.tiles.size(), 1u);
    ASSERT_EQ(update.tiles[0].codes, expected) << "beam " << i << " from " << origin.transpose() << " to " << end.transpose();
  }
}

TEST(OccupancyMapper, SameTreeSerialAndParallelAndSharedUpdate) {
  OccupancyMapConfig config;
  OccupancyMapper a(config), b(config);
  core::RandomStream rng(5);
  for (int s = 0; s < 20; ++s) {
    const Eigen::Vector3d origin(0.1 * s, 0.0, 1.5);
    const auto points = SyntheticScan(origin, 0.3 * s, 0.5, rng);
    const ScanUpdate serial = a.ComputeUpdate(origin, points, false);
    const ScanUpdate parallel = a.ComputeUpdate(origin, points, true);
    ASSERT_EQ(serial.tiles.size(), parallel.tiles.size());
    for (std::size_t t = 0; t < serial.tiles.size(); ++t) ASSERT_EQ(serial.tiles[t].codes, parallel.tiles[t].codes);
    a.Apply(serial);
    b.Apply(parallel);
  }
  EXPECT_TRUE(a.tree() == b.tree());
}

// 5 km from the scene origin, beyond one OctoMap's ±3.3 km: the map tiles
// itself, each tile is the plain tree in its own frame, and nothing is lost.
TEST(OccupancyMapper, FarFromTheOriginTilesAreExactAndComplete) {
  OccupancyMapConfig config;
  OccupancyMapper fast(config);
  const Eigen::Vector3d far(5000.0, -4000.0, 0.0);
  core::RandomStream rng(7);
  std::vector<std::pair<Eigen::Vector3d, std::vector<Eigen::Vector3d>>> scans;
  for (int s = 0; s < 10; ++s) {
    const Eigen::Vector3d origin = far + Eigen::Vector3d(0.05 * s, 0, 1.0);
    scans.emplace_back(origin, SyntheticScan(origin, 0.2 * s, 0.4, rng));
    fast.InsertScan(scans.back().first, scans.back().second);
  }
  ASSERT_EQ(fast.tiles().size(), 1u);
  const TileIndex index = fast.tiles().begin()->first;
  EXPECT_EQ(index, (TileIndex{2, -1, 0}));
  const Eigen::Vector3d offset = fast.tile_origin(index);
  octomap::OcTree plain = PlainTree(config);
  for (const auto& [origin, points] : scans) InsertPlain(plain, origin, points, config.max_range_m, offset);
  EXPECT_TRUE(*fast.tiles().begin()->second == plain);
  EXPECT_EQ(fast.tree().size(), 0u);  // nothing at the origin tile
}

TEST(OccupancyMapper, ScansAcrossATileBorderReachBothTiles) {
  OccupancyMapConfig config;
  OccupancyMapper map(config);
  const double border = 0.5 * kTileVoxels * config.resolution_m;  // 1638.4 m at 0.1 m
  std::vector<Eigen::Vector3d> wall;
  for (double y = -1; y <= 1; y += 0.05)
    for (double z = 0; z <= 1; z += 0.05) wall.emplace_back(border + 3.0, y, z);
  for (int k = 0; k < 3; ++k) map.InsertScan(Eigen::Vector3d(border - 3.0, 0, 0.5), wall);
  ASSERT_EQ(map.tiles().size(), 2u);
  const octomap::OcTree& near = *map.tiles().at({0, 0, 0});
  const octomap::OcTree& beyond = *map.tiles().at({1, 0, 0});
  const Eigen::Vector3d o1 = map.tile_origin({1, 0, 0});
  const auto* wall_node = beyond.search(border + 3.0 - o1.x(), 0.0, 0.5);
  ASSERT_NE(wall_node, nullptr);
  EXPECT_TRUE(beyond.isNodeOccupied(wall_node));
  const auto* free_beyond = beyond.search(border + 1.5 - o1.x(), 0.0, 0.5);
  ASSERT_NE(free_beyond, nullptr);
  EXPECT_FALSE(beyond.isNodeOccupied(free_beyond));
  const auto* free_near = near.search(border - 1.5, 0.0, 0.5);
  ASSERT_NE(free_near, nullptr);
  EXPECT_FALSE(near.isNodeOccupied(free_near));
  // Each voxel lives in one tile only: the near tile holds nothing past the border.
  for (auto it = near.begin_leafs(); it != near.end_leafs(); ++it) ASSERT_LT(it.getX(), border + 0.05);

  marssim::testing::TempDir dir;
  map.WriteBinary(dir / "m.bt");
  octomap::OcTree read(0.1);
  ASSERT_TRUE(read.readBinary(dir / "m.tile_1_0_0.bt"));
  EXPECT_EQ(read.size(), beyond.size());
  EXPECT_TRUE(std::filesystem::exists(dir / "m.tiles.json"));
}

TEST(OccupancyMapper, EndPointsOccupiedRaysFreeFileReadable) {
  OccupancyMapper map(OccupancyMapConfig{});
  std::vector<Eigen::Vector3d> wall;
  for (double y = -1; y <= 1; y += 0.02)
    for (double z = 0; z <= 1; z += 0.02) wall.emplace_back(3.0, y, z);
  for (int k = 0; k < 3; ++k) map.InsertScan(Eigen::Vector3d(0, 0, 0.5), wall);
  const auto* wall_node = map.tree().search(3.0, 0.0, 0.5);
  ASSERT_NE(wall_node, nullptr);
  EXPECT_TRUE(map.tree().isNodeOccupied(wall_node));
  const auto* free_node = map.tree().search(1.5, 0.0, 0.5);
  ASSERT_NE(free_node, nullptr);
  EXPECT_FALSE(map.tree().isNodeOccupied(free_node));
  EXPECT_GT(map.occupied_leaf_count(), 100u);

  marssim::testing::TempDir dir;
  map.WriteBinary(dir / "m.bt");
  octomap::OcTree read(0.1);
  ASSERT_TRUE(read.readBinary(dir / "m.bt"));
  EXPECT_EQ(read.size(), map.tree().size());
  EXPECT_FALSE(std::filesystem::exists(dir / "m.tiles.json"));  // one tile: one file
}

TEST(OccupancyMapper, BadConfigIsRefused) {
  OccupancyMapConfig c;
  c.resolution_m = 0.0;
  EXPECT_THROW(OccupancyMapper{c}, core::InputError);
  c = OccupancyMapConfig{};
  c.resolution_m = 0.01;
  c.max_range_m = 500.0;  // past one tile's reach at 1 cm
  EXPECT_THROW(OccupancyMapper{c}, core::InputError);
}

}  // namespace marssim::estimation
