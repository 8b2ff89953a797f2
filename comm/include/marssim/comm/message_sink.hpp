#pragma once
// The one seam through which messages are consumed: a vehicle's on-board
// stack, the sensor-stream recorders, the message records, and TCP links all
// take the same deliveries.
#include <cstddef>
#include <cstdint>
#include <optional>

#include "marssim/comm/messages.hpp"
#include "marssim/core/time.hpp"

namespace marssim::comm {

/// Which sensor of a vehicle a message comes from: the wire frame's source id.
/// A turret's sync pulses come from the source of the laser it carries.
constexpr std::uint16_t kImuSource = 1;
constexpr std::uint16_t kBarometerSource = 2;
constexpr std::uint16_t kWheelEncoderSource = 3;
constexpr std::uint16_t kFirstLaserSource = 16;  // laser k of a vehicle is kFirstLaserSource + k
constexpr std::uint16_t LaserSource(std::size_t laser) { return static_cast<std::uint16_t>(kFirstLaserSource + laser); }

/// One message as it is handed on. `t_true`, the simulator's time of the event
/// the message describes, exists only inside the simulator, for recorders and
/// evaluators: it never crosses the wire, so what reaches a vehicle's stack
/// (through the wire, from a record or over TCP) has none.
struct Delivery {
  std::uint16_t source = 0;
  std::optional<core::Time> t_true;
  const Message& message;
};

class MessageSink {
 public:
  virtual ~MessageSink() = default;
  /// Each sensor's deliveries arrive in the order of their stamps.
  virtual void Consume(const Delivery& delivery) = 0;
};

}  // namespace marssim::comm
