#pragma once
// Fixed-size records of the sensor messages, for clients that read a fixed
// number of bytes per step with no framing — Simulink's TCP/IP Client
// Receive block, a PLC, a microcontroller. Every field is an IEEE-754 double
// (one data type to declare), in the byte order the port was given, so a
// record is a vector of doubles of a known length (docs/protocol.md):
//
//   IMU             7: stamp_s, gx, gy, gz [rad/s], ax, ay, az [m/s²] (case axes U)
//   barometer       2: stamp_s, pressure_pa
//   wheel encoders  5: stamp_s, counts FL, FR, RL, RR
//   laser        1449: stamp_s, scan_period_s, steps_per_revolution, front_step,
//                      first_step, beam_count, then the turret's last sync pulse
//                      (stamp_s, angle_rad, rate_radps; NaN before one, or
//                      without a turret), then 1440 ranges [m]: NaN no return,
//                      −1 too near, NaN past beam_count
#include <cstdint>
#include <optional>
#include <vector>

#include "marssim/comm/messages.hpp"

namespace marssim::comm {

enum class ByteOrder { kLittle, kBig };

/// The doubles of one record of a sensor's messages; 0 for a source without one.
std::size_t FixedRecordDoubles(std::uint16_t source);
constexpr std::size_t kFixedLaserBeams = 1440;

/// Turns one sensor's messages into its fixed-size records. A laser's turret
/// sync pulses make no record of their own: each scan's record carries the last.
class FixedRecordEncoder {
 public:
  explicit FixedRecordEncoder(ByteOrder order) : order_(order) {}
  /// The record of `message`, or nothing (a sync pulse, a truth pose).
  std::optional<std::vector<std::uint8_t>> Encode(const Message& message);

 private:
  std::vector<std::uint8_t> Bytes(const std::vector<double>& values) const;
  ByteOrder order_;
  std::optional<TurretSync> sync_;
};

}  // namespace marssim::comm
