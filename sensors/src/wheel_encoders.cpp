#include "marssim/sensors/wheel_encoders.hpp"

#include <cmath>
#include <string>

#include "marssim/core/error.hpp"
#include "marssim/core/rotation.hpp"

namespace marssim::sensors {

void WheelEncoderConfig::Validate() const {
  auto fail = [](const std::string& what) { throw core::InputError("wheel_encoders: " + what); };
  if (!kCountsPerRevolution.Contains(counts_per_revolution)) {
    fail("counts_per_revolution must be in [1, 16777216], got " + std::to_string(counts_per_revolution));
  }
  if (!kRateHz.Contains(rate_hz)) fail("rate_hz must be in [1, 1000] Hz, got " + std::to_string(rate_hz));
}

core::Time WheelEncoderConfig::period() const { return core::FromSeconds(1.0 / rate_hz); }

std::int64_t EncoderCount(double angle_rad, std::int32_t counts_per_revolution) {
  return static_cast<std::int64_t>(std::floor(angle_rad * counts_per_revolution / (2.0 * core::kPi)));
}

comm::WheelEncoderSample LatchEncoders(const WheelEncoderConfig& config, const std::array<double, 4>& angle_rad,
                                       core::Time stamp) {
  comm::WheelEncoderSample s;
  s.stamp = stamp;
  for (int w = 0; w < 4; ++w) s.counts[w] = EncoderCount(angle_rad[w], config.counts_per_revolution);
  return s;
}

}  // namespace marssim::sensors
