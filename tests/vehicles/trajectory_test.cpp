#include "marssim/vehicles/trajectory.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "marssim/core/error.hpp"
#include "marssim/core/rotation.hpp"

namespace marssim::vehicles {

TEST(Trajectory, StraightLinesAndHoldsAtTheEnds) {
  Waypoint a, b;
  b.t = core::FromSeconds(10);
  b.X_NB.translation() = Eigen::Vector3d(10, 0, 0);
  b.X_NB.linear() = core::RotZ(1.0);
  const Trajectory tr({a, b});
  EXPECT_NEAR(tr.X_NB(core::FromSeconds(2.5)).translation().x(), 2.5, 1e-12);
  EXPECT_TRUE(tr.X_NB(core::FromSeconds(5)).linear().isApprox(core::RotZ(0.5), 1e-12));
  EXPECT_NEAR(tr.X_NB(core::FromSeconds(-1)).translation().x(), 0.0, 1e-12);
  EXPECT_NEAR(tr.X_NB(core::FromSeconds(99)).translation().x(), 10.0, 1e-12);
}

// The velocity is each straight line's slope, the next line's on a pose, and
// zero where the pose is held.
TEST(Trajectory, VelocityIsTheSlopeOfTheLineAndZeroWhereHeld) {
  Waypoint a, b, c;
  b.t = core::FromSeconds(10);
  b.X_NB.translation() = Eigen::Vector3d(10, 0, 0);
  c.t = core::FromSeconds(12);
  c.X_NB.translation() = Eigen::Vector3d(10, 4, -1);
  Trajectory tr({a, b, c});
  EXPECT_TRUE(tr.v_NB_N(core::FromSeconds(0)).isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));
  EXPECT_TRUE(tr.v_NB_N(core::FromSeconds(9.9)).isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));
  EXPECT_TRUE(tr.v_NB_N(core::FromSeconds(10)).isApprox(Eigen::Vector3d(0, 2, -0.5), 1e-12));
  EXPECT_EQ(tr.v_NB_N(core::FromSeconds(-1)), Eigen::Vector3d::Zero());
  EXPECT_EQ(tr.v_NB_N(core::FromSeconds(12)), Eigen::Vector3d::Zero());
  tr.DropBefore(core::FromSeconds(11));
  EXPECT_TRUE(tr.v_NB_N(core::FromSeconds(11)).isApprox(Eigen::Vector3d(0, 2, -0.5), 1e-12));
  EXPECT_THROW(tr.v_NB_N(core::FromSeconds(9)), std::logic_error);
}

TEST(Trajectory, AppendingLeavesThePastAsItWasAndMovesTheHeldEnd) {
  Waypoint a, b, c;
  b.t = core::FromSeconds(1);
  b.X_NB.translation() = Eigen::Vector3d(1, 0, 0);
  c.t = core::FromSeconds(2);
  c.X_NB.translation() = Eigen::Vector3d(1, 4, 0);
  Trajectory grown({a, b});
  const Eigen::Isometry3d before = grown.X_NB(core::FromSeconds(0.3));
  EXPECT_NEAR(grown.X_NB(core::FromSeconds(1.5)).translation().y(), 0.0, 1e-12);  // held at the end
  grown.Append(c);
  EXPECT_EQ(grown.end_time(), c.t);
  EXPECT_TRUE(grown.X_NB(core::FromSeconds(0.3)).matrix() == before.matrix());
  EXPECT_NEAR(grown.X_NB(core::FromSeconds(1.5)).translation().y(), 2.0, 1e-12);
  const Trajectory whole({a, b, c});
  EXPECT_TRUE(grown.X_NB(core::FromSeconds(1.7)).matrix() == whole.X_NB(core::FromSeconds(1.7)).matrix());
  EXPECT_THROW(grown.Append(b), std::logic_error);
}

TEST(Trajectory, DroppingThePastLeavesEveryPoseFromThenOnBitForBit) {
  std::vector<Waypoint> poses;
  for (int k = 0; k < 6; ++k) {
    Waypoint w;
    w.t = core::FromSeconds(k);
    w.X_NB.translation() = Eigen::Vector3d(k, k * k, 0);
    w.X_NB.linear() = core::RotZ(0.3 * k);
    poses.push_back(w);
  }
  const Trajectory whole(poses);
  Trajectory kept(poses);
  kept.DropBefore(core::FromSeconds(2.5));
  EXPECT_EQ(kept.first_index(), 2u);  // the pose at 2 s stays: X_NB(2.5 s) reads it
  ASSERT_EQ(kept.waypoints().size(), 4u);
  kept.DropBefore(core::FromSeconds(3));  // on a pose: that pose is the first kept
  EXPECT_EQ(kept.first_index(), 3u);
  EXPECT_EQ(kept.waypoints().front().t, core::FromSeconds(3));
  for (const double t_s : {3.0, 3.2, 4.0, 4.9, 5.0, 7.0}) {
    const core::Time t = core::FromSeconds(t_s);
    EXPECT_TRUE(kept.X_NB(t).matrix() == whole.X_NB(t).matrix()) << t_s;
  }
  EXPECT_THROW(kept.X_NB(core::FromSeconds(2.9)), std::logic_error);  // no longer held
  kept.DropBefore(core::FromSeconds(99));  // the last pose always stays
  EXPECT_EQ(kept.first_index(), 5u);
  EXPECT_TRUE(kept.X_NB(core::FromSeconds(99)).matrix() == whole.X_NB(core::FromSeconds(99)).matrix());
}

TEST(Trajectory, TimesMustIncrease) {
  Waypoint a, b;
  EXPECT_THROW(Trajectory({a, b}), core::InputError);
  EXPECT_THROW(Trajectory({}), core::InputError);
}

}  // namespace marssim::vehicles
