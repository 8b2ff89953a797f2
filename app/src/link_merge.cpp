#include "link_merge.hpp"

#include <algorithm>
#include <sstream>

namespace marssim::app {

LinkMerge::LinkMerge(std::vector<std::string> names, comm::MessageSink& next, Clock::duration stall, Log log)
    : order_(next), stall_(stall), log_(std::move(log)) {
  const Clock::time_point now = Clock::now();
  for (std::string& n : names) {
    links_.push_back({});
    links_.back().name = std::move(n);
    links_.back().last_heard = now;
  }
}

void LinkMerge::Add(std::size_t link, const comm::Frame& frame, Clock::time_point now) {
  Link& l = links_.at(link);
  const core::Time stamp = comm::StampOf(frame.message);
  ++l.stats.frames;
  if (released_ && stamp < *released_) ++l.stats.late;
  if (l.stalled) {
    l.stalled = false;
    log_(l.name + ": sends again; it is waited for again");
  }
  l.last_stamp = std::max(stamp, l.last_stamp.value_or(stamp));
  l.last_heard = now;
  order_.Consume({frame.source, std::nullopt, frame.message});
}

void LinkMerge::Close(std::size_t link) { links_.at(link).open = false; }

void LinkMerge::Release(Clock::time_point now) {
  // Each link's frames come in stamp order, so none of it can still come
  // stamped before its latest; StampOrder holds back the stamp that equals it.
  std::optional<core::Time> watermark;  // none while no link is live: nothing new to pass
  bool blocked = false;                 // a live link has sent nothing yet: anything may still precede
  for (Link& l : links_) {
    if (!l.open || l.stalled) continue;
    if (now - l.last_heard >= stall_) {
      l.stalled = true;
      ++l.stats.stalls;
      std::ostringstream line;
      line << l.name << ": silent for " << std::chrono::duration<double>(stall_).count()
           << " s; no longer waited for (what it sends late goes on out of order)";
      log_(line.str());
      continue;
    }
    if (!l.last_stamp) {
      blocked = true;
      continue;
    }
    watermark = std::min(*l.last_stamp, watermark.value_or(*l.last_stamp));
  }
  if (blocked || !watermark) return;
  order_.Release(*watermark);
  released_ = std::max(*watermark, released_.value_or(*watermark));
}

}  // namespace marssim::app
