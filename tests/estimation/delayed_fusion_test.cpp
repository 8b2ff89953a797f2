#include "marssim/estimation/delayed_fusion.hpp"

#include <gtest/gtest.h>

#include "marssim/estimation/navigation_aids.hpp"

namespace marssim::estimation {
namespace {

NavigationFilter StillFilter() {
  const core::LocalGravity gravity(core::Mars(), 0.2, 0.0);
  ImuNoiseFigures f;
  f.gyro_noise_density = 7.6e-5;
  f.accel_noise_density = 4.8e-4;
  NavigationFilter::StateVector s = NavigationFilter::StateVector::Constant(0.1);
  return NavigationFilter(gravity, f, InertialState{}, s.cwiseAbs2().asDiagonal());
}

/// An IMU interval of a body accelerating gently north, level.
ImuIncrement Interval(const NavigationFilter& f, int k) {
  const double tau = 0.005;
  ImuIncrement in;
  in.dt_s = tau;
  in.dtheta_rad = f.gravity().w_IN_N() * tau;
  in.dv_mps = (Eigen::Vector3d(0.01 * std::sin(0.01 * k), 0, 0) - f.gravity().g_N(Eigen::Vector3d::Zero())) * tau;
  return in;
}

core::Time Stamp(int k) { return core::FromSeconds(0.005 * k); }

FilterUpdate Fix(const Eigen::Vector3d& p) {
  return [p](NavigationFilter& f) { BodyPosition(f, ImuMounting{}, p, 0.01 * Eigen::Matrix3d::Identity()); };
}

bool SameBits(const NavigationFilter& a, const NavigationFilter& b) {
  return a.state().p_OU_N == b.state().p_OU_N && a.state().v_NU_N == b.state().v_NU_N &&
         a.state().q_NU.coeffs() == b.state().q_NU.coeffs() && a.covariance() == b.covariance();
}

}  // namespace

// A position fix stamped at interval 300 that arrives at interval 350, and a
// velocity update in between, give bit for bit what they give in stamp order.
TEST(DelayedFusion, ALateMeasurementLandsAtItsOwnStampExactly) {
  DelayedFusion in_order(StillFilter(), core::FromSeconds(2.0), 7), late(StillFilter(), core::FromSeconds(2.0), 7);
  const Eigen::Vector3d p(0.3, -0.2, 0.1);
  for (int k = 1; k <= 400; ++k) {
    for (DelayedFusion* d : {&in_order, &late}) d->Propagate(Stamp(k), Interval(d->filter(), k));
    if (k == 300) {
      ASSERT_TRUE(in_order.Measure(Stamp(300), Fix(p)));
    }
    if (k == 320) {
      for (DelayedFusion* d : {&in_order, &late}) d->Measure(Stamp(320), [](NavigationFilter& f) { ZeroVelocity(f, 0.05); });
    }
    if (k == 350) {
      ASSERT_TRUE(late.Measure(Stamp(300), Fix(p)));
    }
  }
  EXPECT_EQ(late.replays(), 1);
  EXPECT_EQ(in_order.replays(), 0);
  EXPECT_TRUE(SameBits(in_order.filter(), late.filter()));
  EXPECT_NE(in_order.filter().state().p_OU_N, DelayedFusion(StillFilter(), 0).filter().state().p_OU_N);
}

TEST(DelayedFusion, AMeasurementOlderThanTheWindowIsRefusedAndChangesNothing) {
  DelayedFusion d(StillFilter(), core::FromSeconds(1.0), 10);
  for (int k = 1; k <= 1000; ++k) d.Propagate(Stamp(k), Interval(d.filter(), k));
  const NavigationFilter before = d.filter();
  EXPECT_FALSE(d.Measure(Stamp(1000) - core::FromSeconds(1.5), Fix(Eigen::Vector3d(1, 1, 1))));
  EXPECT_TRUE(SameBits(before, d.filter()));
  EXPECT_TRUE(d.Measure(Stamp(1000) - core::FromSeconds(0.9), Fix(Eigen::Vector3d(1, 1, 1))));
  EXPECT_FALSE(SameBits(before, d.filter()));
}

}  // namespace marssim::estimation
