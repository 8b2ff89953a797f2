#include "marssim/estimation/delayed_fusion.hpp"

#include <algorithm>

namespace marssim::estimation {

DelayedFusion::DelayedFusion(const NavigationFilter& filter, core::Time window, int copy_every)
    : current_(filter), window_(window), copy_every_(std::max(1, copy_every)) {
  copies_.push_back({0, stamp_, current_});
}

void DelayedFusion::Apply(const Event& e) {
  if (e.is_imu) {
    current_.Propagate(e.imu);
    stamp_ = e.stamp;
  } else {
    e.update(current_);
  }
}

void DelayedFusion::Propagate(core::Time stamp, const ImuIncrement& increment) {
  if (++since_copy_ >= copy_every_) {
    copies_.push_back({events_.size(), stamp_, current_});
    since_copy_ = 0;
  }
  events_.push_back({stamp, true, increment, nullptr});
  Apply(events_.back());
  Forget();
}

bool DelayedFusion::Measure(core::Time stamp, FilterUpdate update) {
  if (stamp >= stamp_) {
    events_.push_back({stamp, false, {}, std::move(update)});
    Apply(events_.back());
    return true;
  }
  if (stamp < copies_.front().stamp) return false;
  // After every event stamped at or before it (measurements of the same stamp keep their order).
  const auto at = std::upper_bound(events_.begin(), events_.end(), stamp,
                                   [](core::Time t, const Event& e) { return t < e.stamp; });
  const std::size_t index = static_cast<std::size_t>(at - events_.begin());
  events_.insert(at, {stamp, false, {}, std::move(update)});
  // The newest copy that has seen none of the events from `index` on.
  while (copies_.size() > 1 && copies_.back().event > index) copies_.pop_back();
  current_ = copies_.back().filter;
  stamp_ = copies_.back().stamp;
  since_copy_ = 0;
  for (std::size_t i = copies_.back().event; i < events_.size(); ++i) {
    if (events_[i].is_imu && ++since_copy_ >= copy_every_) {
      copies_.push_back({i, stamp_, current_});
      since_copy_ = 0;
    }
    Apply(events_[i]);
  }
  ++replays_;
  return true;
}

void DelayedFusion::Forget() {
  // Keep the newest copy older than the window, so any measurement inside it can go back.
  while (copies_.size() > 1 && copies_[1].stamp <= stamp_ - window_) {
    copies_.pop_front();
    const std::size_t drop = copies_.front().event;
    events_.erase(events_.begin(), events_.begin() + static_cast<std::ptrdiff_t>(drop));
    for (Copy& c : copies_) c.event -= drop;
  }
}

}  // namespace marssim::estimation
