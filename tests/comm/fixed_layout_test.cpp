#include "marssim/comm/fixed_layout.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "marssim/comm/message_sink.hpp"

namespace marssim::comm {
namespace {

double DoubleAt(const std::vector<std::uint8_t>& bytes, std::size_t i, ByteOrder order) {
  std::uint64_t bits = 0;
  for (int b = 0; b < 8; ++b) {
    const int shift = order == ByteOrder::kLittle ? 8 * b : 8 * (7 - b);
    bits |= std::uint64_t{bytes[8 * i + static_cast<std::size_t>(b)]} << shift;
  }
  double v;
  std::memcpy(&v, &bits, 8);
  return v;
}

}  // namespace

TEST(FixedLayout, AnImuRecordIsSevenDoublesInEitherByteOrder) {
  ImuSample m{1'500'000'000, Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(1.0, 2.0, -3.71)};
  for (const ByteOrder order : {ByteOrder::kLittle, ByteOrder::kBig}) {
    FixedRecordEncoder encoder(order);
    const auto bytes = encoder.Encode(m);
    ASSERT_TRUE(bytes);
    ASSERT_EQ(bytes->size(), 8 * FixedRecordDoubles(kImuSource));
    EXPECT_EQ(DoubleAt(*bytes, 0, order), 1.5);
    EXPECT_EQ(DoubleAt(*bytes, 2, order), -0.2);
    EXPECT_EQ(DoubleAt(*bytes, 6, order), -3.71);
  }
  // The big-endian record is the little-endian one with each double's bytes reversed.
  const auto little = *FixedRecordEncoder(ByteOrder::kLittle).Encode(m);
  const auto big = *FixedRecordEncoder(ByteOrder::kBig).Encode(m);
  EXPECT_EQ(little[0], big[7]);
  EXPECT_EQ(little[55], big[48]);
}

TEST(FixedLayout, AScanCarriesTheTurretsLastSyncAndMarksWhatIsNoRange) {
  FixedRecordEncoder encoder(ByteOrder::kLittle);
  LaserScan scan;
  scan.stamp = 2'000'000'000;
  scan.first_step = 7;
  scan.range_m = {1.5f, 0.0f, 0.0f};
  scan.status = {BeamStatus::kOk, BeamStatus::kNoReturn, BeamStatus::kTooNear};
  const auto before = *encoder.Encode(scan);
  ASSERT_EQ(before.size(), 8 * FixedRecordDoubles(LaserSource(0)));
  EXPECT_TRUE(std::isnan(DoubleAt(before, 6, ByteOrder::kLittle)));  // no sync pulse yet
  EXPECT_FALSE(encoder.Encode(TurretSync{1'990'000'000, 0.25, 0.6}));  // a sync makes no record
  const auto after = *encoder.Encode(scan);
  EXPECT_EQ(DoubleAt(after, 0, ByteOrder::kLittle), 2.0);
  EXPECT_EQ(DoubleAt(after, 4, ByteOrder::kLittle), 7.0);
  EXPECT_EQ(DoubleAt(after, 5, ByteOrder::kLittle), 3.0);
  EXPECT_EQ(DoubleAt(after, 6, ByteOrder::kLittle), core::ToSeconds(1'990'000'000));
  EXPECT_EQ(DoubleAt(after, 7, ByteOrder::kLittle), 0.25);
  EXPECT_EQ(DoubleAt(after, 9, ByteOrder::kLittle), 1.5);
  EXPECT_TRUE(std::isnan(DoubleAt(after, 10, ByteOrder::kLittle)));  // no return
  EXPECT_EQ(DoubleAt(after, 11, ByteOrder::kLittle), -1.0);           // too near
  EXPECT_TRUE(std::isnan(DoubleAt(after, 9 + kFixedLaserBeams - 1, ByteOrder::kLittle)));  // past the scan
}

TEST(FixedLayout, EverySensorHasARecordAndNothingElseDoes) {
  EXPECT_EQ(FixedRecordDoubles(kBarometerSource), 2u);
  EXPECT_EQ(FixedRecordDoubles(kWheelEncoderSource), 5u);
  EXPECT_EQ(FixedRecordDoubles(9), 0u);
  EXPECT_FALSE(FixedRecordEncoder(ByteOrder::kBig).Encode(TruthPose{}));
  const auto wheels = *FixedRecordEncoder(ByteOrder::kBig).Encode(WheelEncoderSample{0, {1, -2, 3, 1LL << 40}});
  EXPECT_EQ(DoubleAt(wheels, 4, ByteOrder::kBig), std::ldexp(1.0, 40));
}

}  // namespace marssim::comm
