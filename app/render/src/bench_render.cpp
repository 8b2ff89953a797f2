#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <string>
#include <iostream>

#include "marssim/app/commands.hpp"
#include "marssim/app/world.hpp"
#include "marssim/core/error.hpp"
#include "marssim/render/commands.hpp"
#include "marssim/render/frame_spec.hpp"
#include "marssim/render/offscreen_renderer.hpp"
#include "marssim/render/scene_graph.hpp"
#include "marssim/render/terrain_node.hpp"

namespace marssim::render {
namespace {
using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

void BenchRender(const BenchRenderOptions& o) {
  int width = 0, height = 0;
  ParseFrameSize(o.frame, &width, &height);
  if (o.frames < 1) throw core::InputError("--frames must be at least 1, got " + std::to_string(o.frames));
  auto t = Clock::now();
  const terrain::HeightGrid grid = app::BenchTerrain(o.dem, o.size);
  const double terrain_s = Since(t);
  const Eigen::Vector3d origin_M = app::FrameForGrid(grid).origin_M();

  t = Clock::now();
  OffscreenRenderer renderer(width, height);
  SceneGraph graph(&grid, origin_M, {}, {"ugv", "uav"});
  const double build_s = Since(t);
  Eigen::Vector3d lo, hi;
  graph.GetStaticBounds(&lo, &hi);
  CameraContext context{lo, hi, Eigen::Vector3d::Zero(), 0.0, origin_M};

  nlohmann::ordered_json j;
  j["dem_posts"] = {grid.width(), grid.height()};
  j["frame"] = {width, height};
  j["gl_renderer"] = renderer.gl_renderer();
  j["terrain_generation_s"] = terrain_s;
  j["scene_graph_build_s"] = build_s;
  const double aspect = static_cast<double>(width) / height;
  // A rover's-eye view is the LOD's hardest case: full-resolution tiles at the feet, the DEM to the horizon.
  const double ground_m = grid.ElevationAt(origin_M.x(), origin_M.y()).value_or(origin_M.z());
  char ground[160];
  std::snprintf(ground, sizeof ground, "%.3f,%.3f,%.3f:%.3f,%.3f,%.3f", origin_M.x(), origin_M.y(), ground_m + 2.0,
                origin_M.x() + 300.0, origin_M.y() + 300.0, ground_m - 10.0);
  for (const std::string& camera : {std::string("orbit"), std::string("top"), std::string(ground)}) {
    const CameraSpec spec = CameraSpec::Parse(camera);
    t = Clock::now();
    renderer.Render(graph.root(), ViewAt(spec, context, 0.0, aspect));
    const double cold_s = Since(t);
    const TerrainDrawStats stats = LastTerrainDrawStats(*graph.terrain());
    // Warm frames move along the orbit (3° apart), so tiles change stride as in a viewer.
    t = Clock::now();
    for (int k = 1; k <= o.frames; ++k) renderer.Render(graph.root(), ViewAt(spec, context, k, aspect));
    const double warm_s = Since(t) / o.frames;
    j[spec.mode == CameraSpec::Mode::kFixed ? "ground" : camera] = {{"first_frame_s", cold_s},
                 {"warm_frame_s", warm_s},
                 {"tiles_drawn", stats.tiles_drawn},
                 {"triangles_drawn", stats.triangles}};
  }
  std::cout << j.dump(2) << "\n";
}

}  // namespace marssim::render
