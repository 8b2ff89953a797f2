#pragma once
// The scans a laser's SCIP 2.0 link brings (comm/scip_reader.hpp), put on the
// vehicle's clock. Private to `marssim bridge`.
//
// A turret laser's sync pulse latches the scan's start on the readout unit
// (sensors/turret): that stamp is the scan's. So each SCIP scan takes the
// stamp of the pulse nearest its own timer reading, within half a scan
// period, from the pulses the laser's wire link brings; the SCIP timer (1 ms,
// its own clock) only says which pulse. A laser without a turret has no
// pulses: its scans keep the timer's reading, taken as the vehicle clock's
// milliseconds (what marssim's emulation sends; a rover must set the timer so).
#include <cstdint>
#include <deque>
#include <vector>

#include "marssim/comm/laser_scan.hpp"

namespace marssim::app {

class ScipStamps {
 public:
  explicit ScipStamps(bool turret) : turret_(turret) {}
  /// A scan from the SCIP link: the scans now on the vehicle's clock, in order.
  std::vector<comm::LaserScan> AddScan(comm::LaserScan&& scan);
  /// A sync pulse from the wire link: the waiting scans it gives a stamp.
  std::vector<comm::LaserScan> AddSync(core::Time stamp);
  /// Scans no pulse came for within a second: dropped.
  std::uint64_t unmatched() const { return unmatched_; }

 private:
  std::vector<comm::LaserScan> Match();
  bool turret_;
  std::deque<core::Time> syncs_;          // the latest pulses
  std::deque<comm::LaserScan> waiting_;   // scans whose pulse has not come yet
  std::uint64_t unmatched_ = 0;
};

}  // namespace marssim::app
