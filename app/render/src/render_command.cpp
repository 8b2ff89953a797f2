#include <cstdio>
#include <iostream>

#include "marssim/app/outputs.hpp"
#include "marssim/app/runner.hpp"
#include "marssim/app/scene_config.hpp"
#include "marssim/app/world.hpp"
#include "marssim/core/error.hpp"
#include "marssim/core/text_fields.hpp"
#include "marssim/render/commands.hpp"
#include "marssim/render/frame_writer.hpp"

namespace marssim::render {
void RenderCommand(const RenderOptions& o) {
  int width = 0, height = 0;
  ParseFrameSize(o.size, &width, &height);
  if (o.scene.empty() == o.run_dir.empty()) {
    throw core::InputError("render: give a scene file or --run RUN_DIR, not both and not neither");
  }
  if (!o.run_dir.empty()) {
    if (!o.at.empty() || o.every_s != 0.0 || !o.camera.empty()) {
      throw core::InputError("render --run draws the fixed side, top and octomap views: --at, --every and --camera are for a scene");
    }
    RenderRunViews(o.run_dir, o.out, width, height, o.layers);
    return;
  }
  FrameSpec spec;
  spec.width = width;
  spec.height = height;
  if (!o.at.empty()) spec.at_s = core::ParseNumberList(o.at, "--at", "sim times T[,T...] in seconds");
  spec.every_s = o.every_s;
  if (!o.camera.empty()) spec.camera = CameraSpec::Parse(o.camera);
  if (!o.layers.empty()) spec.layers = LayerSet::Parse(o.layers);

  const app::SceneConfig config = app::LoadScene(o.scene);
  const std::vector<core::Time> times = FrameTimes(spec, config.duration_s);  // before the costly world build
  const app::World world = app::BuildWorld(config);
  FrameWriter frames(world, spec, o.out);
  app::Simulation sim(world, "", o.progress);
  for (const core::Time t : times) {
    sim.AdvanceTo(t);
    frames.Write(sim);
  }
  app::ReportFaults(sim);
  app::ProgressLine(o.progress).Done();
  std::printf("wrote %d frame(s) to %s (%.2f s drawing)\n", frames.frames_written(), o.out.c_str(),
              frames.render_wall_s());
}

}  // namespace marssim::render
