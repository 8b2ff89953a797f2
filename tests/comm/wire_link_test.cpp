// Inside the simulator, a stack's messages cross the wire encoding (so no
// true time reaches it) and arrive in stamp order.
#include "marssim/comm/wire_link.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace marssim::comm {
namespace {

struct Collect : MessageSink {
  struct Got {
    std::uint16_t source;
    std::optional<core::Time> t_true;
    Message message;
  };
  std::vector<Got> got;
  void Consume(const Delivery& d) override { got.push_back({d.source, d.t_true, d.message}); }
};

Message Baro(core::Time stamp) { return BaroSample{stamp, 700.0 + static_cast<double>(stamp)}; }

}  // namespace

TEST(WireLink, PassesTheMessageAndItsSourceButNoTrueTime) {
  Collect out;
  WireLink link(out);
  const Message imu = ImuSample{42, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6)};
  link.Consume({kImuSource, core::Time{41}, imu});
  ASSERT_EQ(out.got.size(), 1u);
  EXPECT_EQ(out.got[0].source, kImuSource);
  EXPECT_FALSE(out.got[0].t_true);
  EXPECT_TRUE(out.got[0].message == imu);
}

TEST(StampOrder, HandsOnInStampOrderOnlyWhatTheWatermarkHasPassed) {
  Collect out;
  StampOrder order(out);
  for (const core::Time stamp : {30, 10, 20, 10, 50}) order.Consume({kBarometerSource, std::nullopt, Baro(stamp)});
  order.Release(30);
  ASSERT_EQ(out.got.size(), 3u);
  EXPECT_EQ(StampOf(out.got[0].message), 10);
  EXPECT_EQ(StampOf(out.got[1].message), 10);
  EXPECT_EQ(StampOf(out.got[2].message), 20);
  EXPECT_EQ(order.held(), 2u);
  order.Consume({kBarometerSource, std::nullopt, Baro(40)});
  order.Flush();
  ASSERT_EQ(out.got.size(), 6u);
  EXPECT_EQ(StampOf(out.got[3].message), 30);
  EXPECT_EQ(StampOf(out.got[4].message), 40);
  EXPECT_EQ(StampOf(out.got[5].message), 50);
}

TEST(StampOrder, EqualStampsGoBySourceThenTypeThenArrivalNeverByTrueTime) {
  Collect out;
  StampOrder order(out);
  order.Consume({LaserSource(0), core::Time{1}, TurretSync{}});
  order.Consume({LaserSource(0), core::Time{2}, LaserScan{}});
  order.Consume({kImuSource, core::Time{9}, ImuSample{}});
  order.Consume({kImuSource, core::Time{3}, ImuSample{}});
  order.Flush();
  ASSERT_EQ(out.got.size(), 4u);
  EXPECT_EQ(out.got[0].t_true, core::Time{9});  // the IMU's first, in arrival order
  EXPECT_EQ(out.got[1].t_true, core::Time{3});
  EXPECT_TRUE(std::holds_alternative<LaserScan>(out.got[2].message));
  EXPECT_TRUE(std::holds_alternative<TurretSync>(out.got[3].message));
}

}  // namespace marssim::comm
