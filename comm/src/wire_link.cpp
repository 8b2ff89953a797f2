#include "marssim/comm/wire_link.hpp"

#include <algorithm>
#include <limits>
#include <tuple>

#include "marssim/comm/wire.hpp"

namespace marssim::comm {

core::Time StampOf(const Message& message) {
  return std::visit(
      [](const auto& m) -> core::Time {
        if constexpr (std::is_same_v<std::decay_t<decltype(m)>, TruthPose>) {
          return m.t_true;
        } else {
          return m.stamp;
        }
      },
      message);
}

void WireLink::Consume(const Delivery& d) {
  const Frame f = Decode(Encode(d.message, d.source));
  next_.Consume({f.source, std::nullopt, f.message});
}

void StampOrder::Consume(const Delivery& d) { held_.push_back({d.source, d.t_true, d.message}); }

void StampOrder::Release(core::Time watermark) {
  // Equal stamps (a coarse readout clock) go by source, then message type,
  // then arrival: never by true time, so that a receiver of the per-sensor
  // streams (marssim bridge) rebuilds this order from the frames alone.
  auto key = [](const Held& h) { return std::make_tuple(StampOf(h.message), h.source, h.message.index()); };
  std::stable_sort(held_.begin(), held_.end(), [&](const Held& a, const Held& b) { return key(a) < key(b); });
  std::size_t n = 0;
  while (n < held_.size() && StampOf(held_[n].message) < watermark) {
    next_.Consume({held_[n].source, held_[n].t_true, held_[n].message});
    ++n;
  }
  held_.erase(held_.begin(), held_.begin() + static_cast<std::ptrdiff_t>(n));
}

void StampOrder::Flush() { Release(std::numeric_limits<core::Time>::max()); }

}  // namespace marssim::comm
