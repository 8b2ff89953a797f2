#include "scip_stamps.hpp"

#include <cstdlib>

namespace marssim::app {
namespace {

constexpr std::size_t kSyncsKept = 256;                   // 6.4 s of pulses at 40 Hz
constexpr core::Time kGiveUp = 1'000'000'000;             // a scan waits at most 1 s of pulses for its own

}  // namespace

std::vector<comm::LaserScan> ScipStamps::AddScan(comm::LaserScan&& scan) {
  if (!turret_) return {std::move(scan)};
  waiting_.push_back(std::move(scan));
  return Match();
}

std::vector<comm::LaserScan> ScipStamps::AddSync(core::Time stamp) {
  if (!turret_) return {};
  syncs_.push_back(stamp);
  if (syncs_.size() > kSyncsKept) syncs_.pop_front();
  return Match();
}

std::vector<comm::LaserScan> ScipStamps::Match() {
  std::vector<comm::LaserScan> ready;
  while (!waiting_.empty()) {
    comm::LaserScan& s = waiting_.front();
    const core::Time half = s.scan_period / 2;
    bool matched = false;
    for (const core::Time pulse : syncs_) {
      if (std::llabs(pulse - s.stamp) < half) {
        s.stamp = pulse;
        matched = true;
        break;
      }
    }
    if (!matched && (syncs_.empty() || syncs_.back() < s.stamp + kGiveUp)) break;  // its pulse may still come
    if (matched) ready.push_back(std::move(s));
    unmatched_ += matched ? 0 : 1;
    waiting_.pop_front();
  }
  return ready;
}

}  // namespace marssim::app
