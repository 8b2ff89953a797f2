#include "marssim/render/scene_graph.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "image_support.hpp"
#include "marssim/render/camera.hpp"
#include "marssim/render/offscreen_renderer.hpp"

namespace marssim::render {
namespace {

using testing::CountSet;
using testing::DiffMask;
using testing::Dilate;
using testing::ShareInside;

const Eigen::Vector3d kOrigin(1000.0, 2000.0, 0.0);

terrain::HeightGrid Hill() {
  terrain::HeightGrid g(161, 161, terrain::GridGeoref{980.0, 1980.0, 0.25, 0.25, ""}, 0.0);
  for (int j = 0; j < g.height(); ++j) {
    for (int i = 0; i < g.width(); ++i) {
      const double x = g.east_m(i) - kOrigin.x(), y = g.north_m(j) - kOrigin.y();
      g.at(i, j) = static_cast<float>(1.5 * std::exp(-(x * x + y * y) / 120.0));
    }
  }
  return g;
}

terrain::TriangleMesh Block(const Eigen::Vector3d& lo_M, const Eigen::Vector3d& hi_M) {
  terrain::TriangleMesh m;
  for (int k = 0; k < 8; ++k) {
    m.vertices.emplace_back((k & 1) ? hi_M.x() : lo_M.x(), (k & 2) ? hi_M.y() : lo_M.y(), (k & 4) ? hi_M.z() : lo_M.z());
  }
  m.triangles = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                 {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
  return m;
}

/// Every layer in a 20 m scene, each in its own part of the frame.
class Fixture : public ::testing::Test {
 protected:
  Fixture()
      : grid_(Hill()),
        graph_(&grid_, kOrigin, {Block(kOrigin + Eigen::Vector3d(3, 2, 0.8), kOrigin + Eigen::Vector3d(6, 4, 2.5))},
               {"ugv", "uav"}),
        renderer_(640, 400) {
    VehiclePose ugv, uav;
    ugv.X_WB.translation() = Eigen::Vector3d(-3, -4, 0.4);
    ugv.X_WL.push_back(Eigen::Isometry3d(Eigen::Translation3d(-3, -4, 0.75)));
    uav.X_WB.translation() = Eigen::Vector3d(2, -5, 4);
    uav.X_WL.push_back(Eigen::Isometry3d(Eigen::Translation3d(2, -5, 3.85)));
    graph_.SetVehiclePoses({ugv, uav});
    BeamFan fan{Eigen::Vector3f(2, -5, 3.85), {}};
    for (int k = 0; k <= 20; ++k) fan.ends_W.emplace_back(-1.0f + 0.3f * k, -5.0f, 1.5f);
    graph_.SetBeams({fan});
    std::vector<Eigen::Vector3f> red, blue;
    for (int k = 0; k < 400; ++k) {
      red.emplace_back(-8.0f + 0.015f * k, 3.0f + 0.01f * (k % 50), 1.5f);
      blue.emplace_back(5.0f + 0.02f * (k % 100), -2.0f + 0.1f * (k / 100), 2.5f);
    }
    graph_.AppendCloud(0, red, {{255, 0, 0}});
    graph_.AppendCloud(1, blue, {{0, 0, 255}});
    std::vector<Voxel> voxels;
    for (int k = 0; k < 10; ++k) voxels.push_back({Eigen::Vector3f(-6.0f + 0.3f * k, -7.0f, 0.5f + 0.3f * k), 0.3f});
    graph_.SetVoxels(voxels);
    graph_.SetTrajectories({{Eigen::Vector3f(-8, 6, 2.0), Eigen::Vector3f(-2, 7, 2.0)}, {}});
    graph_.SetHud("hud text", 640, 400);
    view_.eye_W = Eigen::Vector3d(0, -22, 12);
    view_.target_W = Eigen::Vector3d(0, 0, 0);
    view_.up_W = Eigen::Vector3d::UnitZ();
    view_.near_m = 0.05;
    view_.far_m = 1000;
  }

  osg::ref_ptr<osg::Image> Draw(const LayerSet& layers) {
    graph_.SetLayers(layers);
    return renderer_.Render(graph_.root(), view_);
  }

  terrain::HeightGrid grid_;
  SceneGraph graph_;
  OffscreenRenderer renderer_;
  View view_;
};

TEST_F(Fixture, TogglingALayerChangesTheImageOnlyWhereThatLayerIs) {
  const osg::ref_ptr<osg::Image> all = Draw(LayerSet::All()), none = Draw(LayerSet::None());
  const int frame_pixels = all->s() * all->t();
  for (std::size_t k = 0; k < kLayerCount; ++k) {
    const Layer l = static_cast<Layer>(k);
    const osg::ref_ptr<osg::Image> without = Draw(LayerSet::All().set(l, false));
    const osg::ref_ptr<osg::Image> alone = Draw(LayerSet::None().set(l, true));
    // A change is a step of more than 8 levels: llvmpipe may round a colour by a level
    // or two differently when the rest of the frame changes.
    const osg::ref_ptr<osg::Image> changed = DiffMask(*all, *without, 8);
    const osg::ref_ptr<osg::Image> where = Dilate(*DiffMask(*alone, *none), 1);
    const int inside = static_cast<int>(std::lround(ShareInside(*changed, *where) * CountSet(*changed)));
    EXPECT_GT(inside, 20) << LayerName(l) << " changed too few pixels where it is";
    // Elsewhere only rasteriser edge effects: a silhouette edge pixel may flip when other
    // geometry changes the frame (measured: at most 117 pixels, 0.05 %, for the octomap).
    EXPECT_LE(CountSet(*changed) - inside, frame_pixels / 1000) << LayerName(l) << " changed pixels away from itself";
  }
}

TEST_F(Fixture, CloudsAreRedForTheRoverAndBlueForTheQuadrotor) {
  const osg::ref_ptr<osg::Image> clouds = Draw(LayerSet::Parse("clouds"));
  EXPECT_GT(testing::CountPixels(*clouds, testing::IsRed), 100);
  EXPECT_GT(testing::CountPixels(*clouds, testing::IsBlue), 100);
}

TEST_F(Fixture, TheSameStateDrawsTheSamePixels) {
  const osg::ref_ptr<osg::Image> a = Draw(LayerSet::All());
  Draw(LayerSet::Parse("octomap"));
  Draw(LayerSet::All().set(Layer::kOctomap, false));
  const osg::ref_ptr<osg::Image> b = Draw(LayerSet::All());
  EXPECT_EQ(CountSet(*DiffMask(*a, *b)), 0);
}

TEST_F(Fixture, CloudsGrowByAppending) {
  const int before = CountSet(*DiffMask(*Draw(LayerSet::Parse("clouds")), *Draw(LayerSet::None())));
  std::vector<Eigen::Vector3f> more;
  for (int k = 0; k < 400; ++k) more.emplace_back(-4.0f + 0.02f * k, 10.0f, 1.0f);
  graph_.AppendCloud(0, more, {{255, 0, 0}});
  const int after = CountSet(*DiffMask(*Draw(LayerSet::Parse("clouds")), *Draw(LayerSet::None())));
  EXPECT_GT(after, before + 20);
}

TEST(HeightColour, RunsFromBlueLowToRedHigh) {
  EXPECT_EQ(HeightColour(0, 0, 10), osg::Vec4(0, 0, 1, 1));
  EXPECT_EQ(HeightColour(10, 0, 10), osg::Vec4(1, 0, 0, 1));
  EXPECT_EQ(HeightColour(5, 0, 10), osg::Vec4(0, 1, 0, 1));
  EXPECT_EQ(HeightColour(-3, 0, 10), HeightColour(0, 0, 10));
}

}  // namespace
}  // namespace marssim::render
