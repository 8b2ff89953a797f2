#include "marssim/render/frame_writer.hpp"

#include <chrono>
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "marssim/core/error.hpp"

namespace marssim::render {

FrameWriter::FrameWriter(const app::World& world, const FrameSpec& spec, const std::string& dir)
    : spec_(spec), dir_(dir), scene_(world), renderer_(spec.width, spec.height) {
  scene_.Context(spec.camera);  // refuses an unknown follow vehicle before any simulation
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw core::InputError(dir + ": cannot create the frame folder (" + ec.message() + ")");
  scene_.graph().SetLayers(spec.layers);
}

void FrameWriter::Write(app::Simulation& sim) {
  const auto start = std::chrono::steady_clock::now();
  const double t_s = core::ToSeconds(sim.time());
  scene_.Update(sim);
  // The run's real-time factor so far (so a frame's HUD is the one output that depends on the wall clock).
  scene_.graph().SetHud(scene_.HudText(sim, t_s / std::max(1e-9, sim.wall_s())), spec_.width, spec_.height);
  const double aspect = static_cast<double>(spec_.width) / spec_.height;
  const View view = ViewAt(spec_.camera, scene_.Context(spec_.camera), t_s, aspect);
  const osg::ref_ptr<osg::Image> image = renderer_.Render(scene_.graph().root(), view);
  char name[64];
  std::snprintf(name, sizeof name, "frame_%04d_t%09.3f.png", count_, t_s);
  WritePng(*image, (std::filesystem::path(dir_) / name).string());
  ++count_;
  render_wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace marssim::render
