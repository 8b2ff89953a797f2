#include "wheel_encoder_sampler.hpp"

#include <algorithm>

namespace marssim::app {

WheelEncoderSampler::WheelEncoderSampler(const sensors::WheelEncoderConfig& config, core::Time end)
    : config_(config), end_(end) {}

std::array<double, 4> WheelEncoderSampler::AnglesAt(const vehicles::WheelAngleLog& log, core::Time t) {
  const auto [k, s] = core::BracketTime(log.t, t, [](core::Time step) { return step; });
  if (s == 0.0) return log.angle_rad[k];
  std::array<double, 4> a{};
  for (int w = 0; w < 4; ++w) a[w] = (1.0 - s) * log.angle_rad[k][w] + s * log.angle_rad[k + 1][w];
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
