#include "marssim/render/frame_spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "marssim/core/error.hpp"

namespace marssim::render {

void ParseFrameSize(const std::string& text, int* width, int* height) {
  int w = 0, h = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 16 || h < 16 || w > 8192 || h > 8192) {
    throw core::InputError("frame size '" + text + "': expected WIDTHxHEIGHT in pixels, each 16 to 8192 (e.g. 1280x720)");
  }
  *width = w;
  *height = h;
}

std::vector<core::Time> FrameTimes(const FrameSpec& spec, double duration_s) {
  std::vector<core::Time> times;
  const core::Time end = core::FromSeconds(duration_s);
  if (spec.every_s > 0.0) {
    if (!spec.at_s.empty()) throw core::InputError("frames: give frame times or an interval, not both");
    const core::Time step = core::FromSeconds(spec.every_s);
    if (step <= 0) throw core::InputError("frame interval " + std::to_string(spec.every_s) + " s: expected > 1 ns");
    for (core::Time t = 0; t <= end; t += step) times.push_back(t);
    return times;
  }
  if (spec.every_s < 0.0 || !std::isfinite(spec.every_s)) {
    throw core::InputError("frame interval " + std::to_string(spec.every_s) + " s: expected a positive number");
  }
  for (const double t : spec.at_s) {
    if (!std::isfinite(t) || t < 0.0 || t > duration_s) {
      char text[160];
      std::snprintf(text, sizeof text, "frame time %g s is outside the scene (0 to %g s, its duration_s)", t,
                    duration_s);
      throw core::InputError(text);
    }
    times.push_back(core::FromSeconds(t));
  }
  if (times.empty()) times.push_back(end);
  std::sort(times.begin(), times.end());
  return times;
}

}  // namespace marssim::render
