#pragma once
// Incremental encoders on a skid-steer UGV's four wheels.
#include <array>
#include <cstdint>

#include "marssim/comm/messages.hpp"
#include "marssim/core/interval.hpp"
#include "marssim/core/time.hpp"

namespace marssim::sensors {

/// An ideal incremental (quadrature) encoder on each wheel: it never misses a
/// count, so its only error is the count's quantisation, 2π/N of wheel angle.
/// What it cannot tell is whether the wheel rolled or slipped.
struct WheelEncoderConfig {
  static constexpr core::Interval kCountsPerRevolution{1, 1 << 24}, kRateHz{1.0, 1000.0};
  std::int32_t counts_per_revolution = 4096;  // a 1024-line encoder read on all four edges
  double rate_hz = 50.0;                      // how often the readout unit latches the four counters
  void Validate() const;                      // InputError naming the field
  core::Time period() const;
};

/// The count of an encoder whose wheel has turned `angle_rad` since power-on:
/// floor(θ·N/2π), the way an up/down counter truncates (negative angles count down).
std::int64_t EncoderCount(double angle_rad, std::int32_t counts_per_revolution);

/// The four counters latched together (FL, FR, RL, RR), stamped `stamp`.
comm::WheelEncoderSample LatchEncoders(const WheelEncoderConfig& config, const std::array<double, 4>& angle_rad,
                                       core::Time stamp);

}  // namespace marssim::sensors
