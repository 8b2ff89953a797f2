#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace marssim::core {

/// Simulation time as int64 nanoseconds since scenario start (Cartographer-style
/// ticks): exact arithmetic, no drift over long runs; seconds only at the edges.
using Time = std::int64_t;

constexpr Time kNanosecondsPerSecond = 1'000'000'000;

constexpr double ToSeconds(Time t) { return static_cast<double>(t) * 1e-9; }

/// Rounds to the nearest nanosecond.
Time FromSeconds(double seconds);

/// Where a time falls among samples at strictly increasing times: sample `a`
/// at or before it and the fraction `s` of the way to sample a + 1, so a
/// quantity linear in time between samples is (1 − s)·v[a] + s·v[a + 1].
/// Before the first sample a = 0, at or after the last a = last; both s = 0.
struct TimeBracket {
  std::size_t a = 0;
  double s = 0.0;
};
/// `time_of(sample)` reads a sample's time; `samples` is not empty.
template <typename Samples, typename TimeOf>
TimeBracket BracketTime(const Samples& samples, Time t, TimeOf time_of) {
  const std::size_t last = samples.size() - 1;
  if (t <= time_of(samples[0])) return {0, 0.0};
  if (t >= time_of(samples[last])) return {last, 0.0};
  const auto next = std::upper_bound(samples.begin(), samples.end(), t,
                                     [&](Time value, const auto& sample) { return value < time_of(sample); });
  const auto b = static_cast<std::size_t>(next - samples.begin());
  const Time t_a = time_of(samples[b - 1]), t_b = time_of(samples[b]);
  return {b - 1, static_cast<double>(t - t_a) / static_cast<double>(t_b - t_a)};
}

}  // namespace marssim::core
