#pragma once
// A skid-steer UGV's wheels as its designers know them: the description the
// on-board stack uses to turn encoder counts into wheel travel (sensors/
// simulates the encoders, vehicles/ the wheels).
#include <cstdint>

#include "marssim/core/rotation.hpp"

namespace marssim::comm {

struct WheelOdometryGeometry {
  double wheel_radius_m = 0.135;
  std::int32_t counts_per_revolution = 4096;  // a 1024-line quadrature encoder read on all four edges
  /// The rolling distance of one count, 2π·r/N [m].
  double metres_per_count() const { return 2.0 * core::kPi * wheel_radius_m / counts_per_revolution; }
};

}  // namespace marssim::comm
