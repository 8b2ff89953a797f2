#include "marssim/estimation/strapdown_ins.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>

#include "marssim/core/rotation.hpp"
#include "synthetic_motion.hpp"

namespace marssim::estimation {
namespace {

using testing::IdealIncrement;
using testing::Motion;

double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) { return a.angularDistance(b); }

/// A vehicle turning circles of 10 m while it rocks ±3° in roll and pitch at 2 Hz
/// (a coning and sculling motion), integrated for 30 s at `rate_hz`; the final
/// position and attitude errors against the exact motion.
std::pair<double, double> CircleErrors(double rate_hz) {
  const core::LocalGravity g(core::Mars(), 0.5, 0.0);
  const double r = 10.0, w = 0.2, rock = 0.05, omega = 2 * 3.14159265358979 * 2.0;
  Motion m;
  m.R_NU = [=](double t) {
    return core::RotationFromYawPitchRoll(w * t + 1.5707963267948966, rock * std::cos(omega * t), rock * std::sin(omega * t));
  };
  m.p_OU_N = [=](double t) { return Eigen::Vector3d(r * std::cos(w * t), r * std::sin(w * t), -0.1 * std::sin(0.5 * t)); };
  const double tau = 1.0 / rate_hz, h = 1e-6;
  InertialState s0{Eigen::Quaterniond(m.R_NU(0)), (m.p_OU_N(h) - m.p_OU_N(-h)) / (2 * h), m.p_OU_N(0)};
  StrapdownIns ins(g, s0);
  const int steps = static_cast<int>(std::lround(30.0 * rate_hz));
  for (int k = 0; k < steps; ++k) ins.Propagate(IdealIncrement(m, g, k * tau, tau));
  const double t = steps * tau;
  return {(ins.state().p_OU_N - m.p_OU_N(t)).norm(), AngleBetween(ins.state().q_NU, Eigen::Quaterniond(m.R_NU(t)))};
}

}  // namespace

// Ideal increments of a vehicle standing still for 10 min on Mars: the planet's
// rotation and gravity are what the INS removes, to a millimetre and a microradian.
TEST(StrapdownIns, AtRestForTenMinutesItStaysPut) {
  for (const double lat : {0.0, 0.4, -1.2}) {
    const core::LocalGravity g(core::Mars(), lat, -3000.0);
    const Eigen::Matrix3d R_NU = core::RotationFromYawPitchRoll(0.7, 0.05, -0.03);
    const Eigen::Vector3d p(12.0, -5.0, 1.5);
    InertialState s0{Eigen::Quaterniond(R_NU), Eigen::Vector3d::Zero(), p};
    StrapdownIns ins(g, s0);
    const double tau = 1.0 / 200.0;
    ImuIncrement in;
    in.dt_s = tau;
    in.dtheta_rad = R_NU.transpose() * g.w_IN_N() * tau;
    in.dv_mps = -R_NU.transpose() * g.g_N(p) * tau;
    for (int k = 0; k < 200 * 600; ++k) ins.Propagate(in);
    EXPECT_LT((ins.state().p_OU_N - p).norm(), 1e-3) << lat;
    EXPECT_LT(AngleBetween(ins.state().q_NU, s0.q_NU), 1e-6) << lat;
  }
}

// The two-sample coning and sculling algorithms leave an error of second order
// in the interval (Savage 1998): 5 times the rate must give about 25 times less.
// At 200 Hz it is a few millimetres over 30 s of this harsh motion.
TEST(StrapdownIns, FollowsACircleWithConingMotionToSecondOrder) {
  const auto [p200, a200] = CircleErrors(200.0);
  const auto [p1000, a1000] = CircleErrors(1000.0);
  std::printf("circle, 30 s: 200 Hz %.2f mm %.2g rad; 1000 Hz %.3f mm %.2g rad\n", 1e3 * p200, a200, 1e3 * p1000, a1000);
  EXPECT_LT(p200, 0.005);
  EXPECT_LT(a200, 1e-6);
  EXPECT_LT(p1000, p200 / 15);
  EXPECT_LT(a1000, a200 / 15);
}

TEST(StrapdownIns, ARotationVectorIsItsQuaternion) {
  const Eigen::Vector3d phi(0.3, -0.2, 0.9);
  const Eigen::Quaterniond q = RotationVectorToQuaternion(phi);
  EXPECT_TRUE(q.isApprox(Eigen::Quaterniond(Eigen::AngleAxisd(phi.norm(), phi.normalized())), 1e-15));
  EXPECT_EQ(RotationVectorToQuaternion(Eigen::Vector3d::Zero()).coeffs(), Eigen::Quaterniond::Identity().coeffs());
  EXPECT_NEAR(RotationVectorToQuaternion(Eigen::Vector3d(1e-12, 0, 0)).x(), 0.5e-12, 1e-28);
}

}  // namespace marssim::estimation
