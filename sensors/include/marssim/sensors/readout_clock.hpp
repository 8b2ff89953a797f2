#pragma once
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "marssim/core/time.hpp"

namespace marssim::sensors {

/// The readout unit's microcontroller clock, which stamps IMU samples, laser
/// scans and turret sync pulses. Free-running, its counter runs at
/// (1 + drift_ppm·1e-6) of true time from offset_s: 50 ppm puts it 180 ms ahead
/// after an hour. With PPS (a GNSS pulse each true second, Earth test fields) it
/// locks to the first pulse, at t = 0 (the offset is gone from the first
/// stamp), counts at its nominal rate until the second pulse lets it measure
/// its own rate, and from pulse k on slews: stamps run linearly from S_k, the
/// stamp it had reached at that pulse, to k + 1 at the count the measured rate
/// predicts for the next pulse. Stamps never decrease; the error is the drift
/// over the first second at most, and within a tick or two of resolution from
/// the third pulse on.
struct ReadoutClockConfig {
  double offset_s = 0.0;
  double drift_ppm = 0.0;
  double resolution_s = 1e-6;  // counter tick
  bool pps = false;
  void Validate() const;
};

class ReadoutClock {
 public:
  explicit ReadoutClock(const ReadoutClockConfig& config);
  /// The stamp the readout unit gives an event at true time t (t ≥ 0).
  core::Time Stamp(core::Time t_true) const;

 private:
  std::int64_t Count(core::Time t_true) const;  // counter ticks at true time t
  long double SlewStart(std::int64_t k) const;  // S_k, k ≥ 1
  ReadoutClockConfig config_;
  // S_k by k, filled in order on demand: a pure function of the config, so
  // copies of the clock may share it; the laser threads stamp concurrently,
  // hence the lock.
  struct SlewStarts {
    std::mutex mutex;
    std::vector<long double> s;
  };
  std::shared_ptr<SlewStarts> slew_ = std::make_shared<SlewStarts>();
};

}  // namespace marssim::sensors
