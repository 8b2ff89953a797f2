#pragma once
#include <string>
#include <vector>

#include "marssim/core/time.hpp"
#include "marssim/render/camera.hpp"
#include "marssim/render/layers.hpp"

namespace marssim::render {

/// Which frames to draw and how: `marssim render` options, or a scene's `frames` key.
struct FrameSpec {
  std::vector<double> at_s;   // sim times; with every_s = 0 and no times: one frame at the end
  double every_s = 0.0;       // > 0: a frame at 0, every_s, 2·every_s, ... up to the end
  CameraSpec camera;
  int width = 1280, height = 720;
  LayerSet layers = LayerSet::All();
};

/// "WxH" in pixels, each 16 … 8192; an InputError naming the text otherwise.
void ParseFrameSize(const std::string& text, int* width, int* height);

/// The frame times of `spec` in a run of `duration_s`, ascending. A time below 0
/// or past the end is an InputError naming it and the scene's duration.
std::vector<core::Time> FrameTimes(const FrameSpec& spec, double duration_s);

}  // namespace marssim::render
