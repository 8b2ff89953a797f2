#include "marssim/sensors/readout_clock.hpp"

#include <cmath>
#include <string>

#include "marssim/core/error.hpp"

namespace marssim::sensors {

void ReadoutClockConfig::Validate() const {
  if (!(resolution_s >= 1e-9 && resolution_s <= 1.0)) {
    throw core::InputError("clock: resolution_s must be in [1e-9, 1], got " + std::to_string(resolution_s));
  }
  if (std::abs(drift_ppm) > 1e4) throw core::InputError("clock: |drift_ppm| must be <= 1e4");
}

ReadoutClock::ReadoutClock(const ReadoutClockConfig& config) : config_(config) { config_.Validate(); }

std::int64_t ReadoutClock::Count(core::Time t) const {
  const long double local = config_.offset_s + core::ToSeconds(t) * (1.0L + config_.drift_ppm * 1e-6L);
  return static_cast<std::int64_t>(std::floor(local / config_.resolution_s));
}

long double ReadoutClock::SlewStart(std::int64_t k) const {
  const std::lock_guard<std::mutex> lock(slew_->mutex);
  std::vector<long double>& slew_start = slew_->s;
  const std::int64_t c0 = Count(0);
  if (slew_start.empty()) slew_start.push_back(0.0L);  // S_0: locked to the first pulse
  while (static_cast<std::int64_t>(slew_start.size()) <= k) {
    const std::int64_t j = static_cast<std::int64_t>(slew_start.size()) - 1;  // extend from S_j to S_(j+1)
    const std::int64_t cj = Count(j * core::kNanosecondsPerSecond), cn = Count((j + 1) * core::kNanosecondsPerSecond);
    const long double s_j = slew_start.back();
    long double next;
    if (j == 0) {
      next = static_cast<long double>(cn - c0) * config_.resolution_s;  // nominal rate
    } else {
      const long double rate = static_cast<long double>(cj - c0) / j;  // measured ticks per second
      next = s_j + static_cast<long double>(cn - cj) / rate * ((j + 1) - s_j);
    }
    slew_start.push_back(next);
  }
  return slew_start[static_cast<std::size_t>(k)];
}

core::Time ReadoutClock::Stamp(core::Time t) const {
  if (!config_.pps) return core::FromSeconds(static_cast<double>(Count(t)) * config_.resolution_s);
  const std::int64_t k = t / core::kNanosecondsPerSecond;  // pulses so far (at 0, 1, …, k s)
  const std::int64_t c0 = Count(0), ck = Count(k * core::kNanosecondsPerSecond);
  const long double s_k = SlewStart(k);
  long double stamp;
  if (k == 0) {
    stamp = static_cast<long double>(Count(t) - c0) * config_.resolution_s;
  } else {
    const long double rate = static_cast<long double>(ck - c0) / k;
    stamp = s_k + static_cast<long double>(Count(t) - ck) / rate * ((k + 1) - s_k);
  }
  return static_cast<core::Time>(std::llround(stamp * 1e9L));
}

}  // namespace marssim::sensors
