// The inertial sensors read a truth that grows step by step: what they read
// while it grows is what they would read from the whole truth, and a reading
// is only taken once it is final.
#include "inertial_sensors.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "marssim/core/planet.hpp"
#include "marssim/core/rotation.hpp"

namespace marssim::app {
namespace {

/// A body turning and accelerating along a curve, sampled every 2 ms for 1 s.
std::vector<vehicles::Waypoint> Curve() {
  std::vector<vehicles::Waypoint> w;
  for (int k = 0; k <= 500; ++k) {
    const double t = 0.002 * k;
    vehicles::Waypoint p;
    p.t = core::FromSeconds(t);
    p.X_NB.translation() = Eigen::Vector3d(t * t, std::sin(t), 0.1 * t);
    p.X_NB.linear() = core::RotationFromYawPitchRoll(0.5 * t * t, 0.1 * std::sin(3 * t), 0.05 * t);
    w.push_back(p);
  }
  return w;
}

bool Same(const sensors::ImuKinematics& a, const sensors::ImuKinematics& b) {
  return a.w_IB_B == b.w_IB_B && a.dw_IB_B == b.dw_IB_B && a.f_B == b.f_B;
}

}  // namespace

TEST(VehicleKinematics, WhatIsFinalWhileTheTruthGrowsIsWhatTheWholeTruthGives) {
  const std::vector<vehicles::Waypoint> all = Curve();
  VehicleKinematics whole(core::Mars(), 0.3);
  whole.Update(vehicles::Trajectory(all), true);
  VehicleKinematics growing(core::Mars(), 0.3);
  vehicles::Trajectory truth({all.front()});
  std::size_t checked = 0;
  for (std::size_t k = 1; k < all.size(); ++k) {
    truth.Append(all[k]);
    growing.Update(truth, false);
    // Every 0.7 ms up to the newest pose: where it says final, it must equal the whole.
    for (core::Time t = 0; t <= all[k].t; t += 700'000) {
      if (!growing.IsFinal(t)) continue;
      ASSERT_TRUE(Same(growing.At(t), whole.At(t))) << "t = " << t << " with " << k + 1 << " poses";
      ++checked;
    }
    EXPECT_FALSE(growing.IsFinal(all[k].t)) << k;  // the newest pose has no successor yet
  }
  growing.Update(truth, true);
  EXPECT_TRUE(growing.IsFinal(all.back().t));
  EXPECT_TRUE(Same(growing.At(all.back().t), whole.At(all.back().t)));
  EXPECT_GT(checked, 100000u);
}

TEST(VehicleKinematics, AtRestItFeelsThePlanetsRotationAndGravity) {
  VehicleKinematics k(core::Mars(), 0.0);
  k.Update(vehicles::Trajectory({vehicles::Waypoint{0, Eigen::Isometry3d::Identity()},
                                 vehicles::Waypoint{core::FromSeconds(1.0), Eigen::Isometry3d::Identity()}}),
           true);
  const sensors::ImuKinematics q = k.At(core::FromSeconds(0.5));
  EXPECT_NEAR(q.w_IB_B.x(), core::Mars().rotation_rate_radps, 1e-15);  // at the equator, along north
  EXPECT_NEAR(q.f_B.z(), -core::Mars().surface_gravity_mps2, 1e-12);   // specific force up: −g along z down
}

}  // namespace marssim::app
