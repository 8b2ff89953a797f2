#include "marssim/estimation/surface_map.hpp"

#include <gtest/gtest.h>

#include "marssim/core/error.hpp"
#include "surface_sampling.hpp"

namespace marssim::estimation {
namespace {

using testing::Rectangle;
using testing::SampleRectangles;

SurfaceMapConfig Config() { return SurfaceMapConfig{}; }

}  // namespace

TEST(SurfaceMap, FitsATiltedPlaneWithItsNormalAndThicknessFarFromTheOrigin) {
  std::mt19937_64 rng(1);
  // A 20° slope 50 km from N's origin, 1 cm of noise: the moments about each
  // voxel's corner keep the thickness at the noise.
  const Eigen::Vector3d far(5e4, -3e4, 1200.0);
  const Eigen::Vector3d u(10, 0, 10 * std::tan(20 * M_PI / 180)), v(0, 10, 0);
  SurfaceMap map(Config());
  map.Insert(SampleRectangles({{far, u, v}}, 0.1, 0.01, rng, true));
  const Eigen::Vector3d n = u.cross(v).normalized();
  const std::optional<SurfacePatch> patch = map.PatchNear(far + 0.5 * u + 0.5 * v);
  ASSERT_TRUE(patch.has_value());
  EXPECT_GT(std::abs(patch->normal.dot(n)), 0.999);
  EXPECT_NEAR(patch->thickness_m, 0.01, 0.004);
  EXPECT_LT(std::abs(n.dot(patch->point - far)), 0.01);
}

TEST(SurfaceMap, ACornerOrAnEmptyNeighbourhoodGivesNoPlane) {
  std::mt19937_64 rng(2);
  SurfaceMapConfig config = Config();
  config.max_points_per_voxel = 1000;
  SurfaceMap map(config);
  // Three faces meeting in a voxel's interior: no plane fits that voxel.
  const Eigen::Vector3d o(0.5, 0.5, 0.5);
  map.Insert(SampleRectangles({{o, {0.5, 0, 0}, {0, 0.5, 0}}, {o, {0, 0.5, 0}, {0, 0, 0.5}}, {o, {0, 0, 0.5}, {0.5, 0, 0}}},
                              0.02, 0.0, rng));
  EXPECT_EQ(map.voxels(), 1u);
  EXPECT_EQ(map.planes(), 0u);
  EXPECT_FALSE(map.PatchNear(o).has_value());
  EXPECT_FALSE(map.PatchNear({10, 10, 10}).has_value());
}

TEST(SurfaceMap, AFullVoxelTakesNoMorePoints) {
  std::mt19937_64 rng(3);
  SurfaceMapConfig config = Config();
  config.max_points_per_voxel = 10;
  SurfaceMap map(config);
  map.Insert(SampleRectangles({{{0, 0, 0.5}, {1, 0, 0}, {0, 1, 0}}}, 0.05, 0.0, rng, true));  // 400 points, one voxel
  const SurfacePatch before = *map.PatchNear({0.5, 0.5, 0.5});
  // A later plane 20 cm higher in the same voxel changes nothing.
  map.Insert(SampleRectangles({{{0, 0, 0.7}, {1, 0, 0}, {0, 1, 0}}}, 0.05, 0.0, rng, true));
  EXPECT_EQ(map.PatchNear({0.5, 0.5, 0.5})->point, before.point);
  EXPECT_NEAR(before.point.z(), 0.5, 1e-9);
}

TEST(SurfaceMap, OneScanLineIsNoPlane) {
  // A voxel filled from one scan line across the ground: a line of points
  // with range noise along the beams, flat but one-dimensional. Its "plane"
  // would hold the beams, not the ground, so it is none until more lines come.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> range_noise(0.0, 0.01);
  const Eigen::Vector3d beam = Eigen::Vector3d(1, 0, -1).normalized();  // from a sensor up and to the west
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 30; ++i) line.push_back(Eigen::Vector3d(0.5, 0.02 + 0.032 * i, 0.5) + range_noise(rng) * beam);
  SurfaceMap map(Config());
  map.Insert(line);
  EXPECT_FALSE(map.PatchNear({0.5, 0.5, 0.5}).has_value());
  SurfaceMapConfig lax = Config();
  lax.min_plane_width_m = 0.0;
  SurfaceMap lax_map(lax);
  lax_map.Insert(line);
  const std::optional<SurfacePatch> wrong = lax_map.PatchNear({0.5, 0.5, 0.5});
  ASSERT_TRUE(wrong.has_value());
  EXPECT_LT(std::abs(wrong->normal.z()), 0.9);  // the plane through the beams
}

TEST(SurfaceMap, DropsTheVoxelsFarFromTheVehicle) {
  std::mt19937_64 rng(4);
  SurfaceMapConfig config = Config();
  config.max_distance_m = 10.0;
  SurfaceMap map(config);
  map.Insert(SampleRectangles({{{0, 0, 0}, {40, 0, 0}, {0, 2, 0}}}, 0.1, 0.0, rng, true));
  EXPECT_EQ(map.voxels(), 80u);
  map.RemoveFarFrom({0, 0, 0});
  EXPECT_EQ(map.voxels(), 20u);  // x and y centres within 10 m: x in [0, 10), y in [0, 2)
  EXPECT_TRUE(map.PatchNear({5, 1, 0}).has_value());
  EXPECT_FALSE(map.PatchNear({15, 1, 0}).has_value());
}

TEST(SurfaceMap, RefusesABadConfigNamingTheKey) {
  SurfaceMapConfig config = Config();
  config.voxel_m = 0.0;
  EXPECT_THROW(
      {
        try {
          SurfaceMap map(config);
        } catch (const core::InputError& e) {
          EXPECT_NE(std::string(e.what()).find("voxel_m"), std::string::npos) << e.what();
          throw;
        }
      },
      core::InputError);
  config = Config();
  config.min_points_per_plane = 50;
  config.max_points_per_voxel = 20;
  EXPECT_THROW(SurfaceMap{config}, core::InputError);
}

TEST(SurfaceMap, DownsamplingKeepsTheFirstPointOfEachCell) {
  const std::vector<Eigen::Vector3d> points = {{0.1, 0.1, 0.1}, {0.2, 0.2, 0.2}, {1.1, 0.1, 0.1}, {-0.1, 0.1, 0.1}};
  const std::vector<Eigen::Vector3d> kept = VoxelDownsample(points, 0.5);
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_EQ(kept[0], points[0]);
  EXPECT_EQ(kept[1], points[2]);
  EXPECT_EQ(kept[2], points[3]);
}

}  // namespace marssim::estimation
