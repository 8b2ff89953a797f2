#pragma once
#include <cstdint>
#include <deque>
#include <functional>

#include "marssim/core/time.hpp"
#include "marssim/estimation/navigation_filter.hpp"

namespace marssim::estimation {

/// A measurement's effect on the filter (an aid from navigation_aids.hpp, bound
/// to its values).
using FilterUpdate = std::function<void(NavigationFilter&)>;

/// The filter with its recent past, so that a measurement that arrives late
/// (laser odometry, a prior-map fix: stamped before the newest IMU sample) is
/// applied at its own stamp: the filter goes back to a copy taken before that
/// stamp, and the IMU intervals and measurements since are applied again in
/// stamp order with the late one in its place (a retrodiction by re-filtering,
/// exact for a linearised filter). A measurement lands after every IMU interval
/// that ends at or before its stamp.
class DelayedFusion {
 public:
  /// `window`: how late a measurement may be; copies are kept every `copy_every` IMU intervals.
  DelayedFusion(const NavigationFilter& filter, core::Time window, int copy_every = 20);

  /// The IMU interval that ends at `stamp` (stamps do not decrease).
  void Propagate(core::Time stamp, const ImuIncrement& increment);
  /// A measurement of the state at `stamp`. False (and nothing changes) when it
  /// is older than the window.
  bool Measure(core::Time stamp, FilterUpdate update);

  const NavigationFilter& filter() const { return current_; }
  /// The stamp of the newest IMU interval's end.
  core::Time stamp() const { return stamp_; }
  std::int64_t replays() const { return replays_; }

 private:
  struct Event {
    core::Time stamp;
    bool is_imu;
    ImuIncrement imu;
    FilterUpdate update;
  };
  struct Copy {
    std::size_t event;  // index in events_ of the first event it has not seen
    core::Time stamp;
    NavigationFilter filter;
  };
  void Apply(const Event& e);
  void Forget();

  NavigationFilter current_;
  core::Time window_;
  int copy_every_;
  core::Time stamp_ = 0;
  std::deque<Event> events_;  // since the oldest copy
  std::deque<Copy> copies_;
  int since_copy_ = 0;
  std::int64_t replays_ = 0;
};

}  // namespace marssim::estimation
