#include "marssim/vehicles/trajectory.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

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
  EXPECT_NEAR(tr.PathLength(), 10.0, 1e-12);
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

TEST(Trajectory, TimesMustIncrease) {
  Waypoint a, b;
  EXPECT_THROW(Trajectory({a, b}), core::InputError);
  EXPECT_THROW(Trajectory({}), core::InputError);
}

}  // namespace marssim::vehicles
