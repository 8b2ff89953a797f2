#pragma once
// The frames of a rover's links — one per sensor, each in its stamps' order —
// merged into the one stamp order its on-board stack is handed, which is the
// order a run's record holds (comm::StampOrder). Private to `marssim bridge`.
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "marssim/comm/wire.hpp"
#include "marssim/comm/wire_link.hpp"

namespace marssim::app {

/// How one link has been merged.
struct MergedLinkStats {
  std::uint64_t frames = 0;
  std::uint64_t late = 0;    // came after the merge had passed their stamp (its link had stalled): handed on out of order
  std::uint64_t stalls = 0;  // times it went silent for the stall time and was no longer waited for
};

class LinkMerge {
 public:
  using Clock = std::chrono::steady_clock;
  using Log = std::function<void(const std::string&)>;
  /// `names[k]` names link k in the log; `stall`: how long a silent link is waited for.
  LinkMerge(std::vector<std::string> names, comm::MessageSink& next, Clock::duration stall, Log log);

  /// A frame of `link`, received at `now`.
  void Add(std::size_t link, const comm::Frame& frame, Clock::time_point now);
  /// `link` has ended: it is not waited for any more.
  void Close(std::size_t link);
  /// Hands on every frame that no open link can still precede: a frame waits
  /// until every other open link has sent one stamped at least as late, or has
  /// been silent for the stall time (logged once, until it sends again).
  void Release(Clock::time_point now);
  /// Hands on everything held (every link has ended).
  void Flush() { order_.Flush(); }

  const MergedLinkStats& stats(std::size_t link) const { return links_.at(link).stats; }

 private:
  struct Link {
    std::string name;
    bool open = true, stalled = false;
    std::optional<core::Time> last_stamp;
    Clock::time_point last_heard{};
    MergedLinkStats stats;
  };
  std::vector<Link> links_;
  comm::StampOrder order_;
  Clock::duration stall_;
  Log log_;
  std::optional<core::Time> released_;  // every stamp below this has been handed on
};

}  // namespace marssim::app
