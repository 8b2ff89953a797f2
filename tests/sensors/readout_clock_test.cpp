#include "marssim/sensors/readout_clock.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "marssim/core/error.hpp"

namespace marssim::sensors {

TEST(ReadoutClock, FiftyPpmRuns180msAheadAfterAnHour) {
  ReadoutClockConfig c;
  c.drift_ppm = 50.0;
  const ReadoutClock clock(c);
  const core::Time hour = 3600 * core::kNanosecondsPerSecond;
  EXPECT_NEAR(core::ToSeconds(clock.Stamp(hour) - hour), 0.180, 1e-6);
}

TEST(ReadoutClock, OffsetAndResolution) {
  ReadoutClockConfig c;
  c.offset_s = 2.5;
  c.resolution_s = 1e-3;
  const ReadoutClock clock(c);
  EXPECT_EQ(clock.Stamp(core::FromSeconds(1.0004)), core::FromSeconds(3.500));
  EXPECT_EQ(clock.Stamp(core::FromSeconds(1.0016)), core::FromSeconds(3.501));
}

// PPS-disciplined, the clock slews: its stamps never run backwards (they used
// to step back by the offset at the second pulse, 0.25 s in the bus scene),
// err by at most the drift over the first second, and stay within two ticks of
// true time from the third pulse on.
TEST(ReadoutClock, WithPpsNeverRunsBackwardsAndStaysWithinItsResolution) {
  ReadoutClockConfig c;
  c.drift_ppm = 50.0;
  c.offset_s = 0.37;
  c.pps = true;
  const ReadoutClock clock(c);
  const core::Time res = core::FromSeconds(c.resolution_s);
  core::Time worst = 0, previous = -1;
  for (core::Time t = 0; t <= core::FromSeconds(3600.0); t += t < core::FromSeconds(3.0) ? 50'000 : 7'777'777) {
    const core::Time stamp = clock.Stamp(t);
    ASSERT_GE(stamp, previous) << core::ToSeconds(t);
    previous = stamp;
    const core::Time err = std::llabs(stamp - t);
    ASSERT_LE(err, t < core::FromSeconds(2.0) ? core::FromSeconds(c.drift_ppm * 1e-6) + res : 2 * res)
        << core::ToSeconds(t);
    if (t >= core::FromSeconds(2.0)) worst = std::max(worst, err);
  }
  std::printf("PPS: worst |stamp - t| from 2 s to an hour: %lld ns (resolution %lld ns)\n",
              static_cast<long long>(worst), static_cast<long long>(res));
}

TEST(ReadoutClock, BadConfigIsRefused) {
  ReadoutClockConfig c;
  c.resolution_s = 0.0;
  EXPECT_THROW(ReadoutClock{c}, core::InputError);
}

}  // namespace marssim::sensors
