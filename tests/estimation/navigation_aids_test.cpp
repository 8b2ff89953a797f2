// The laser registration aid against an anchored map (MapRegistration with
// NavigationFilter::AnchorMap): it sees the drift since the map, never more.
#include "marssim/estimation/navigation_aids.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace marssim::estimation {
namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Basis = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// A filter standing level at 40 m north and 25 m east of O, 1 m and 1° uncertain.
NavigationFilter Filter() {
  const core::LocalGravity gravity(core::Mars(), 0.2, 0.0);
  ImuNoiseFigures f;
  f.gyro_noise_density = 7.6e-5;
  f.accel_noise_density = 4.8e-4;
  InertialState s;
  s.p_OU_N = Eigen::Vector3d(40, 25, -2);
  NavigationFilter::StateVector sigma = NavigationFilter::StateVector::Constant(1e-3);
  sigma.segment<3>(NavigationFilter::kPosition).setConstant(1.0);
  sigma.segment<3>(NavigationFilter::kVelocity).setConstant(0.01);
  sigma.segment<3>(NavigationFilter::kAttitude).setConstant(M_PI / 180);
  return NavigationFilter(gravity, f, s, sigma.cwiseAbs2().asDiagonal());
}

/// The body pose moved by δ = [t; ω] about its own origin, as a registration gives it.
Eigen::Isometry3d Moved(const Eigen::Isometry3d& X, const Eigen::Vector3d& t, const Eigen::Vector3d& w) {
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  D.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  D.translation() = X.translation() - D.linear() * X.translation() + t;
  return D * X;
}

double Sigma(const NavigationFilter& f, int i) { return std::sqrt(f.covariance()(i, i)); }

/// `seconds` of an ideal IMU standing still, no aids: the solution's uncertainty grows.
void Stand(NavigationFilter& f, double seconds) {
  for (int k = 0; k < static_cast<int>(seconds / 0.005); ++k) {
    f.Propagate({f.gravity().w_IN_N() * 0.005, -f.gravity().g_N(f.state().p_OU_N) * 0.005, 0.005});
  }
}

const Matrix6 kFixCovariance = (Eigen::Matrix<double, 6, 1>() << 1e-4, 1e-4, 1e-4, 1e-8, 1e-8, 1e-8).finished().asDiagonal();

}  // namespace

TEST(MapRegistration, RightAfterAnchoringTheMapSaysNothingNew) {
  NavigationFilter f = Filter();
  f.AnchorMap();
  const Eigen::Isometry3d X = BodyPose(f, ImuMounting{});
  // The map was laid down on this very estimate, so whatever it is off by, the
  // pose is off by the same: a registration that agrees moves nothing.
  const double nis = MapRegistration(f, ImuMounting{}, X, X.translation(), Basis(Matrix6::Identity()), kFixCovariance,
                                     std::numeric_limits<double>::infinity());
  EXPECT_NEAR(nis, 0.0, 1e-12);
  EXPECT_NEAR(Sigma(f, NavigationFilter::kPosition), 1.0, 1e-9);
}

TEST(MapRegistration, CorrectsTheDriftSinceTheMapButNotTheMapsOwnError) {
  NavigationFilter f = Filter();
  f.AnchorMap();
  Stand(f, 10.0);  // the drift since the map: metres
  const double sigma_drifted = Sigma(f, NavigationFilter::kPosition + 1);
  ASSERT_GT(sigma_drifted, 2.0);
  const Eigen::Isometry3d X_est = BodyPose(f, ImuMounting{});
  // The map puts the body 0.5 m west of the estimate.
  MapRegistration(f, ImuMounting{}, Moved(X_est, {0.0, -0.5, 0.0}, Eigen::Vector3d::Zero()), X_est.translation(),
                  Basis(Matrix6::Identity()), kFixCovariance, std::numeric_limits<double>::infinity());
  const Eigen::Isometry3d after = BodyPose(f, ImuMounting{});
  // Most of the way to the map, since the drift is the larger uncertainty...
  EXPECT_LT(after.translation().y(), X_est.translation().y() - 0.35);
  // ...but never surer than the map itself: the anchor's 1 m stays.
  EXPECT_GE(Sigma(f, NavigationFilter::kPosition + 1), 0.99);
  EXPECT_LT(Sigma(f, NavigationFilter::kPosition + 1), 1.2);
}

TEST(MapRegistration, FusesOnlyTheDirectionsItIsGiven) {
  NavigationFilter f = Filter();
  f.AnchorMap();
  Stand(f, 10.0);
  const Eigen::Isometry3d X_est = BodyPose(f, ImuMounting{});
  const double sigma_z = Sigma(f, NavigationFilter::kPosition + 2);
  // A bare plain: height, roll and pitch only. What the measured pose says
  // along x, here 3 m off, must not matter at all.
  Basis z_roll_pitch = Basis::Zero(6, 3);
  z_roll_pitch(2, 0) = z_roll_pitch(3, 1) = z_roll_pitch(4, 2) = 1.0;
  auto fused = [&](double x_offset) {
    NavigationFilter g = f;
    MapRegistration(g, ImuMounting{}, Moved(X_est, {x_offset, 0.0, 0.1}, Eigen::Vector3d::Zero()), X_est.translation(),
                    z_roll_pitch, 1e-4 * Eigen::Matrix3d::Identity(), std::numeric_limits<double>::infinity());
    return g;
  };
  const NavigationFilter with_x = fused(3.0), without_x = fused(0.0);
  EXPECT_LT((with_x.state().p_OU_N - without_x.state().p_OU_N).norm(), 1e-9);
  EXPECT_NEAR(BodyPose(with_x, ImuMounting{}).translation().z() - X_est.translation().z(), 0.1, 0.02);
  EXPECT_LT(Sigma(with_x, NavigationFilter::kPosition + 2), sigma_z);
  EXPECT_GT(Sigma(with_x, NavigationFilter::kPosition + 2), 0.99);  // the anchor's 1 m
}

TEST(MapRegistration, AGateRefusesAnImplausibleFixAndChangesNothing) {
  NavigationFilter f = Filter();
  f.AnchorMap();
  Stand(f, 1.0);
  const NavigationFilter before = f;
  const Eigen::Isometry3d X_est = BodyPose(f, ImuMounting{});
  const double nis = MapRegistration(f, ImuMounting{}, Moved(X_est, {5.0, 0, 0}, Eigen::Vector3d::Zero()), X_est.translation(),
                                     Basis(Matrix6::Identity()), kFixCovariance, 22.46);  // χ²₆ at 99.9 %
  EXPECT_GT(nis, 22.46);
  EXPECT_EQ(f.state().p_OU_N, before.state().p_OU_N);
  EXPECT_EQ(f.covariance(), before.covariance());
  EXPECT_EQ(f.anchor_covariance(), before.anchor_covariance());
}

}  // namespace marssim::estimation
