#include "marssim/sensors/wheel_encoders.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "marssim/core/error.hpp"

namespace marssim::sensors {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;

TEST(WheelEncoders, OneRevolutionIsTheConfiguredCountAndBackwardsCountsDown) {
  EXPECT_EQ(EncoderCount(kTwoPi, 4096), 4096);
  EXPECT_EQ(EncoderCount(-kTwoPi, 4096), -4096);
  EXPECT_EQ(EncoderCount(0.0, 4096), 0);
  // Truncation, as an up/down counter: just short of one count is still 0, just past −0 is −1.
  EXPECT_EQ(EncoderCount(kTwoPi / 4096 * 0.999, 4096), 0);
  EXPECT_EQ(EncoderCount(-kTwoPi / 4096 * 0.001, 4096), -1);
}

TEST(WheelEncoders, TheQuantisationErrorIsBelowOneCountOverManyTurns) {
  const int n = 1000;
  for (int k = 0; k < 2000; ++k) {
    const double angle = 0.0137 * k * k - 3.0;
    const double counted = static_cast<double>(EncoderCount(angle, n)) * kTwoPi / n;
    EXPECT_LE(counted, angle + 1e-12);
    EXPECT_GT(counted, angle - kTwoPi / n);
  }
}

TEST(WheelEncoders, LatchesFourWheelsInOrderWithTheStamp) {
  WheelEncoderConfig c;
  c.counts_per_revolution = 100;
  const comm::WheelEncoderSample s = LatchEncoders(c, {kTwoPi, -kTwoPi, 0.5 * kTwoPi, 0.0}, 1234);
  EXPECT_EQ(s.stamp, 1234);
  EXPECT_EQ(s.counts[0], 100);
  EXPECT_EQ(s.counts[1], -100);
  EXPECT_EQ(s.counts[2], 50);
  EXPECT_EQ(s.counts[3], 0);
}

TEST(WheelEncoders, RejectsAZeroCountPerRevolutionAndABadRate) {
  WheelEncoderConfig c;
  c.counts_per_revolution = 0;
  EXPECT_THROW(c.Validate(), core::InputError);
  c = {};
  c.rate_hz = 0.0;
  EXPECT_THROW(c.Validate(), core::InputError);
  c.rate_hz = std::nan("");
  EXPECT_THROW(c.Validate(), core::InputError);
  EXPECT_NO_THROW(WheelEncoderConfig{}.Validate());
  EXPECT_EQ(WheelEncoderConfig{}.period(), core::FromSeconds(0.02));
}

}  // namespace
}  // namespace marssim::sensors
