#pragma once
#include <string>

namespace marssim::render {

/// `marssim render` options as typed; RenderCommand parses and checks them.
struct RenderOptions {
  std::string scene;      // a scene to simulate and draw; or
  std::string run_dir;    // --run: the output folder of a finished run
  std::string out;
  std::string at;         // "T[,T...]" seconds
  double every_s = 0.0;
  std::string camera;     // default orbit
  std::string size = "1280x720";
  std::string layers;     // default all
  bool progress = true;
};

/// `marssim render SCENE --out DIR ...`: simulates the scene and writes PNG frames
/// at the requested times; `marssim render --run RUN_DIR --out DIR`: the paper's
/// figure 9 views of a finished run (side.png, top.png, octomap.png).
void RenderCommand(const RenderOptions& options);

/// `marssim render --run`: see RenderCommand.
void RenderRunViews(const std::string& run_dir, const std::string& out, int width, int height,
                    const std::string& layers);

}  // namespace marssim::render

namespace marssim::render {

struct BenchRenderOptions {
  std::string dem;             // default: a generated DEM
  int size = 4096;             // posts per side of the generated DEM
  std::string frame = "1280x720";
  int frames = 10;             // warm frames per camera after the first
};
/// `marssim bench render`: scene graph build, first (cold) and warm frame times
/// for an orbit and a top view of a large DEM with Mesa's software renderer.
void BenchRender(const BenchRenderOptions& options);

}  // namespace marssim::render
