#include "wheel_encoder_sampler.hpp"

#include <algorithm>

namespace marssim::app {

WheelEncoderSampler::WheelEncoderSampler(const sensors::WheelEncoderConfig& config, core::Time end)
    : config_(config), end_(end) {}

std::array<double, 4> WheelEncoderSampler::AnglesAt(const vehicles::WheelAngleLog& log, core::Time t) {
  // The last step at or before t (the first if t precedes them all); the log is a few steps long.
  const auto after = std::upper_bound(log.t.begin(), log.t.end(), t);
  const std::size_t k = after == log.t.begin() ? 0 : static_cast<std::size_t>(after - log.t.begin()) - 1;
  if (k + 1 >= log.t.size() || t <= log.t[k]) return log.angle_rad[k];
  const double s = static_cast<double>(t - log.t[k]) / static_cast<double>(log.t[k + 1] - log.t[k]);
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
