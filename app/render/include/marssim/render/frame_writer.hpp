#pragma once
#include <memory>
#include <string>

#include "marssim/app/runner.hpp"
#include "marssim/app/simulation_scene.hpp"
#include "marssim/render/frame_spec.hpp"
#include "marssim/render/offscreen_renderer.hpp"

namespace marssim::render {

/// Writes PNG frames of a running simulation off-screen:
/// DIR/frame_<k>_t<seconds>.png, k counting from 0 (docs/outputs.md).
class FrameWriter {
 public:
  /// Creates `dir`; an InputError for a follow camera naming no vehicle, or an unwritable folder.
  FrameWriter(const app::World& world, const FrameSpec& spec, const std::string& dir);
  /// Draws the simulation as it is now.
  void Write(app::Simulation& sim);
  int frames_written() const { return count_; }
  double render_wall_s() const { return render_wall_s_; }

 private:
  FrameSpec spec_;
  std::string dir_;
  app::SimulationScene scene_;
  OffscreenRenderer renderer_;
  int count_ = 0;
  double render_wall_s_ = 0;
};

}  // namespace marssim::render
