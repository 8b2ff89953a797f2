#pragma once
// How messages reach a vehicle's on-board stack inside the simulator: through
// the wire encoding, exactly as they will over TCP or from a record, and in
// stamp order.
#include <cstdint>
#include <vector>

#include "marssim/comm/message_sink.hpp"

namespace marssim::comm {

/// The readout-unit stamp of a message (a truth pose: its true time).
core::Time StampOf(const Message& message);

/// Encodes each delivery to its wire frame and hands the decoded frame on, so
/// the next sink sees only what crosses a link: no true time.
class WireLink : public MessageSink {
 public:
  explicit WireLink(MessageSink& next) : next_(next) {}
  void Consume(const Delivery& delivery) override;

 private:
  MessageSink& next_;
};

/// Holds deliveries from several sensors and hands them on in stamp order once
/// no earlier stamp can still arrive: the caller says so with
/// Release(watermark). Equal stamps go by source, then message type, then
/// arrival: the order is a function of the frames and their order per sensor,
/// which is all that a receiver of per-sensor links has.
class StampOrder : public MessageSink {
 public:
  explicit StampOrder(MessageSink& next) : next_(next) {}
  void Consume(const Delivery& delivery) override;
  /// Hands on every held delivery stamped before `watermark`.
  void Release(core::Time watermark);
  /// Hands on everything held (the run has ended).
  void Flush();
  std::size_t held() const { return held_.size(); }

 private:
  struct Held {
    std::uint16_t source;
    std::optional<core::Time> t_true;
    Message message;
  };
  MessageSink& next_;
  std::vector<Held> held_;
};

}  // namespace marssim::comm
