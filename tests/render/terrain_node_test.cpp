#include "marssim/render/terrain_node.hpp"

#include <gtest/gtest.h>
#include <osg/Group>

#include <cmath>
#include <limits>

#include "image_support.hpp"
#include "marssim/core/error.hpp"
#include "marssim/render/offscreen_renderer.hpp"

namespace marssim::render {
namespace {

terrain::HeightGrid Waves(int n, double spacing) {
  terrain::HeightGrid g(n, n, terrain::GridGeoref{0.0, 0.0, spacing, spacing, ""}, -2600.0);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) g.at(i, j) = static_cast<float>(3.0 * std::sin(0.02 * i) * std::cos(0.03 * j));
  }
  return g;
}

View Looking(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  View v;
  v.eye_W = eye;
  v.target_W = target;
  v.up_W = Eigen::Vector3d::UnitZ();
  v.near_m = 0.5;
  v.far_m = 1e5;
  return v;
}

TEST(TerrainNode, DrawsFarTilesCoarserThanNearOnes) {
  const terrain::HeightGrid grid = Waves(1025, 1.0);
  const Eigen::Vector3d origin(512, 512, -2600);
  osg::ref_ptr<osg::Node> node = MakeTerrainNode(grid, origin);
  OffscreenRenderer r(640, 360);
  const std::size_t full = 2u * 1024u * 1024u;
  // From far above, the whole DEM is a few hundred pixels: strides of 8 or more.
  r.Render(node.get(), Looking(Eigen::Vector3d(0, -1, 3000), Eigen::Vector3d::Zero()));
  const TerrainDrawStats far = LastTerrainDrawStats(*node);
  EXPECT_EQ(far.tiles_drawn, 64u);
  EXPECT_LT(far.triangles, full / 32);
  // 5 m above a corner looking across: the tiles at the feet are finer, those on the horizon coarser.
  r.Render(node.get(), Looking(Eigen::Vector3d(-500, -500, 5), Eigen::Vector3d(0, 0, 0)));
  const TerrainDrawStats near = LastTerrainDrawStats(*node);
  EXPECT_GT(near.triangles, 4 * far.triangles);
  EXPECT_LT(near.triangles, full * 3 / 4);
}

TEST(TerrainNode, LeavesHolesWhereTheDemHasNoData) {
  terrain::HeightGrid grid = Waves(129, 0.5);
  for (int j = 40; j < 90; ++j) {
    for (int i = 40; i < 90; ++i) grid.at(i, j) = std::numeric_limits<float>::quiet_NaN();
  }
  osg::ref_ptr<osg::Node> node = MakeTerrainNode(grid, Eigen::Vector3d(32, 32, -2600));
  OffscreenRenderer r(200, 200);
  const osg::ref_ptr<osg::Image> image =
      r.Render(node.get(), Looking(Eigen::Vector3d(0, -0.01, 120), Eigen::Vector3d::Zero()));
  // The hole's centre shows the sky; a corner of the DEM does not.
  EXPECT_TRUE(testing::IsBackground(testing::PixelAt(*image, 100, 100)));
  EXPECT_FALSE(testing::IsBackground(testing::PixelAt(*image, 30, 30)));
}

TEST(TerrainNode, ShadesSlopesFacingTheSunBrighter) {
  // A ridge running north-south: its west face looks toward the north-west sun.
  terrain::HeightGrid grid(65, 65, terrain::GridGeoref{0, 0, 1, 1, ""}, 0.0);
  for (int j = 0; j < 65; ++j) {
    for (int i = 0; i < 65; ++i) grid.at(i, j) = static_cast<float>(16.0 - std::abs(i - 32) * 0.5);
  }
  osg::ref_ptr<osg::Node> node = MakeTerrainNode(grid, Eigen::Vector3d(32, 32, 0));
  OffscreenRenderer r(200, 200);
  const osg::ref_ptr<osg::Image> image =
      r.Render(node.get(), Looking(Eigen::Vector3d(0, -0.01, 150), Eigen::Vector3d::Zero()));
  const testing::Pixel west = testing::PixelAt(*image, 80, 100), east = testing::PixelAt(*image, 120, 100);
  EXPECT_GT(west.r + west.g + west.b, east.r + east.g + east.b + 30);
}

TEST(TerrainNode, RefusesATileSizeThatIsNotAPowerOfTwo) {
  const terrain::HeightGrid grid = Waves(33, 1.0);
  TerrainStyle style;
  style.tile_quads = 100;
  EXPECT_THROW(MakeTerrainNode(grid, Eigen::Vector3d::Zero(), style), core::InputError);
}

}  // namespace
}  // namespace marssim::render
