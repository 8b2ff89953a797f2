// `marssim render scenes/vw_bus.yaml` off-screen (no DISPLAY, Mesa's llvmpipe):
// frames that are not blank, and every layer of the bus scene visible where it is.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "image_support.hpp"
#include "marssim/app/runner.hpp"
#include "marssim/app/scene_config.hpp"
#include "marssim/app/simulation_scene.hpp"
#include "marssim/app/world.hpp"
#include "marssim/render/offscreen_renderer.hpp"
#include "test_support.hpp"

namespace marssim {
namespace {

using render::Layer;
using render::LayerSet;
using testing::CountPixels;
using testing::CountSet;
using testing::DiffMask;
using testing::Dilate;
using testing::LoadPng;
using testing::ShareInside;

std::string BusScene() { return testing::SourceDir() + "/scenes/vw_bus.yaml"; }

TEST(VwBusRender, CommandWritesFramesThatShowTheRun) {
  unsetenv("DISPLAY");
  testing::TempDir dir;
  const auto r = testing::RunMarssim(
      {"render", BusScene(), "--out", dir / "f", "--at", "6,12", "--size", "640x360", "--no-progress"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote 2 frame(s)"), std::string::npos) << r.out;
  for (const char* name : {"f/frame_0000_t00006.000.png", "f/frame_0001_t00012.000.png"}) {
    SCOPED_TRACE(name);
    const osg::ref_ptr<osg::Image> frame = LoadPng(dir / name);
    ASSERT_TRUE(frame.valid());
    const int pixels = frame->s() * frame->t();
    EXPECT_GT(pixels - CountPixels(*frame, testing::IsBackground), pixels / 3);
    EXPECT_GT(CountPixels(*frame, testing::IsRed), 200);
    EXPECT_GT(CountPixels(*frame, testing::IsBlue), 2000);
  }
}

/// Halfway through the UAV's pass: the bus, both vehicles, the UAV's beams on the
/// roof, both clouds so far and the merged map, seen from south-west of the bus.
TEST(VwBusRender, EveryLayerChangesTheFrameWhereItIs) {
  const app::World world = app::BuildWorld(app::LoadScene(BusScene()));
  app::Simulation sim(world, "", false);
  sim.AdvanceTo(core::FromSeconds(6.0));
  app::SimulationScene scene(world);
  scene.Update(sim);
  scene.graph().SetHud(scene.HudText(sim, 1.0), 960, 540);
  const render::CameraSpec camera = render::CameraSpec::Parse("604006,5792004,90:604020,5792020,81");
  const render::View view = render::ViewAt(camera, scene.Context(camera), 6.0, 960.0 / 540.0);
  render::OffscreenRenderer renderer(960, 540);
  auto draw = [&](const LayerSet& layers) {
    scene.graph().SetLayers(layers);
    return renderer.Render(scene.graph().root(), view);
  };
  const osg::ref_ptr<osg::Image> all = draw(LayerSet::All()), none = draw(LayerSet::None());
  const int frame_pixels = all->s() * all->t();
  for (std::size_t k = 0; k < render::kLayerCount; ++k) {
    const Layer l = static_cast<Layer>(k);
    SCOPED_TRACE(render::LayerName(l));
    const osg::ref_ptr<osg::Image> without = draw(LayerSet::All().set(l, false));
    const osg::ref_ptr<osg::Image> changed = DiffMask(*all, *without, 8);
    const osg::ref_ptr<osg::Image> where = Dilate(*DiffMask(*draw(LayerSet::None().set(l, true)), *none), 1);
    const int n = CountSet(*changed);
    const int inside = static_cast<int>(std::lround(ShareInside(*changed, *where) * n));
    EXPECT_GT(inside, 40) << "too little of the layer is visible in the full frame";
    // Elsewhere only rasteriser edge effects (measured: at most 119 pixels, for the octomap).
    EXPECT_LE(n - inside, frame_pixels / 1000) << "pixels changed away from the layer";
    std::printf("%-12s changes %7d pixels, %5d of them away from where it is drawn alone\n", render::LayerName(l), n,
                n - inside);
  }
}

}  // namespace
}  // namespace marssim
