#include "wheel_encoder_sampler.hpp"

#include <algorithm>

namespace marssim::app {

WheelEncoderSampler::WheelEncoderSampler(const sensors::WheelEncoderConfig& config, core::Time end)
    : config_(config), end_(end) {}

std::array<double, 4> WheelEncoderSampler::AnglesAt(const vehicles::WheelAngleLog& log, core::Time t) {
  while (cursor_ + 1 < log.t.size() && log.t[cursor_ + 1] <= t) ++cursor_;
  if (cursor_ + 1 >= log.t.size() || t <= log.t[cursor_]) return log.angle_rad[cursor_];
  const double s = static_cast<double>(t - log.t[cursor_]) / static_cast<double>(log.t[cursor_ + 1] - log.t[cursor_]);
  std::array<double, 4> a{};
  for (int w = 0; w < 4; ++w) a[w] = (1.0 - s) * log.angle_rad[cursor_][w] + s * log.angle_rad[cursor_ + 1][w];
  return a;
}

void WheelEncoderSampler::EmitUntil(const vehicles::WheelAngleLog& log, bool complete, core::Time t,
                                    const sensors::ReadoutClock& clock, comm::MessageSink& sink) {
  if (log.t.empty()) return;
  t = std::min(t, end_);
  for (; next_ <= t && (complete || next_ <= log.t.back()); next_ += config_.period()) {
    const comm::Message m = sensors::LatchEncoders(config_, AnglesAt(log, next_), clock.Stamp(next_));
    sink.Consume({comm::kWheelEncoderSource, next_, m});
  }
}

}  // namespace marssim::app
