// The loosely coupled filter on synthetic IMU data with the ADIS16488's
// datasheet errors: static alignment on Mars, then aided driving.
#include "marssim/estimation/navigation_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <functional>
#include <utility>

#include "marssim/core/rotation.hpp"
#include "marssim/estimation/alignment.hpp"
#include "marssim/estimation/navigation_aids.hpp"
#include "synthetic_motion.hpp"

namespace marssim::estimation {
namespace {

using testing::Adis16488;
using testing::AttitudeError;
using testing::IdealIncrement;
using testing::LevellingSecond;
using testing::Motion;
using testing::NoisyImu;
using testing::kDeg;

/// What a drive gives the filter: the motion, the planet, the IMU and its interval.
struct DriveSetting {
  const Motion& drive;
  const core::LocalGravity& gravity;
  const ImuNoiseFigures& fig;
  double tau;
};

/// Runs the filter on the drive's IMU from interval k to `end` with aids every
/// 0.1 s: standing still (ZUPT and ZARU) up to 20 s, then the non-holonomic
/// constraints and an odometry speed(t) with 1 cm/s noise; `epoch(t)` after each.
void DriveWithAids(NavigationFilter& filter, NoisyImu& imu, const DriveSetting& d, int k, int end,
                   const std::function<double(double)>& speed, core::RandomStream& odometry_noise,
                   const std::function<void(double)>& epoch) {
  Eigen::Vector3d gyro_sum = Eigen::Vector3d::Zero();
  for (; k < end; ++k) {
    const double t = (k + 1) * d.tau;
    const ImuIncrement raw = imu.Corrupt(IdealIncrement(d.drive, d.gravity, k * d.tau, d.tau, 2));
    filter.Propagate(raw);
    gyro_sum += raw.dtheta_rad / d.tau;
    if ((k + 1) % 20 != 0) continue;
    if (t <= 20.0) {
      filter.Still();
      ZeroVelocity(filter, 0.001);
      ZeroAngularRate(filter, gyro_sum / 20.0, d.fig.gyro_noise_density / std::sqrt(0.1));
    } else {
      filter.Moving();
      BodyVelocity(filter, ImuMounting{}, Eigen::Vector3i(1, 1, 1),
                   Eigen::Vector3d(speed(t) + 0.01 * odometry_noise.Normal(), 0, 0), Eigen::Vector3d(0.01, 0.02, 0.02));
    }
    gyro_sum.setZero();
    epoch(t);
  }
}

}  // namespace

// Two minutes standing still: zero-velocity and zero-rate updates find the gyro
// biases (±0.2 °/s, 50 times the planet's rotation) to a thousandth of a degree
// per second, and the vertical accelerometer bias, while the horizontal ones
// stay hidden in the tilt — which the covariance must say, at b/g.
TEST(NavigationFilter, StaticAlignmentFindsTheGyroBiasesAndOwnsTheTiltItCannotSee) {
  const core::LocalGravity gravity(core::Mars(), 0.3, -2000.0);
  const ImuNoiseFigures fig = Adis16488();
  const double g = gravity.g_N(Eigen::Vector3d::Zero()).norm();
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    NoisyImu imu(fig, seed);
    const Eigen::Matrix3d R_true = core::RotationFromYawPitchRoll(0.5, 0.02, -0.01);
    Motion still{[&](double) { return R_true; }, [](double) { return Eigen::Vector3d::Zero(); }};
    const double tau = 1.0 / 200.0;
    const ImuIncrement ideal = IdealIncrement(still, gravity, 0.0, tau, 1);
    // Level from the first second's mean specific force, heading 1° off (σ 2°).
    Eigen::Vector3d w_mean = Eigen::Vector3d::Zero(), f_mean = Eigen::Vector3d::Zero();
    for (int k = 0; k < 200; ++k) {
      const ImuIncrement raw = imu.Corrupt(ideal);
      w_mean += raw.dtheta_rad / tau / 200.0;
      f_mean += raw.dv_mps / tau / 200.0;
    }
    InitialUncertainty u;
    u.heading_rad = 2.0 * kDeg;
    const AlignmentPrior prior = CoarseAlignment(w_mean, f_mean, 1.0, 0.5 + 1.0 * kDeg, Eigen::Vector3d::Zero(), u, fig, gravity);
    NavigationFilter filter(gravity, fig, prior.state, prior.covariance, 0.0, prior.gyro_bias, prior.accel_bias);
    filter.Still();
    Eigen::Vector3d gyro_sum = Eigen::Vector3d::Zero();
    for (int k = 1; k <= 200 * 120; ++k) {
      const ImuIncrement raw = imu.Corrupt(ideal);
      filter.Propagate(raw);
      gyro_sum += raw.dtheta_rad / tau;
      if (k % 20 == 0) ZeroVelocity(filter, 0.001);
      if (k % 200 == 0) {
        ZeroAngularRate(filter, gyro_sum / 200.0, fig.gyro_noise_density);
        gyro_sum.setZero();
      }
    }
    const NavigationFilter::Covariance& P = filter.covariance();
    const Eigen::Vector3d bg_err = imu.b_g - filter.gyro_bias();
    const Eigen::Vector3d psi = AttitudeError(R_true, filter.state().q_NU);
    std::printf("seed %llu: gyro bias error %.2g %.2g %.2g deg/s (sigma %.2g); tilt error %.3g %.3g mrad, sigma %.3g "
                "(b/g %.3g)\n",
                static_cast<unsigned long long>(seed), bg_err.x() / kDeg, bg_err.y() / kDeg, bg_err.z() / kDeg,
                std::sqrt(P(9, 9)) / kDeg, 1e3 * psi.x(), 1e3 * psi.y(), 1e3 * std::sqrt(P(6, 6)), 1e3 * fig.accel_turn_on_bias / g);
    for (int i = 0; i < 3; ++i) {
      EXPECT_LT(std::abs(bg_err[i]), 3 * std::sqrt(P(9 + i, 9 + i))) << seed << " axis " << i;
      EXPECT_LT(std::sqrt(P(9 + i, 9 + i)), 0.005 * kDeg) << seed << " axis " << i;
    }
    for (int i = 0; i < 2; ++i) {
      // The tilt stays as uncertain as the accelerometer bias makes it, and the truth lies inside.
      EXPECT_NEAR(std::sqrt(P(6 + i, 6 + i)) / (fig.accel_turn_on_bias / g), 1.0, 0.1) << seed;
      EXPECT_LT(std::abs(psi[i]), 3 * std::sqrt(P(6 + i, 6 + i))) << seed;
    }
    // The vertical accelerometer bias is seen through the zero vertical velocity.
    EXPECT_LT(std::sqrt(P(14, 14)), 0.05 * fig.accel_turn_on_bias);
  }
}

/// A level drive in N: still for 20 s, then speeding up over 5 s to 0.5 m/s on a
/// circle of 25 m, turning right. `speed` gives the forward speed at t.
Motion CircleDrive(std::function<double(double)>* speed) {
  auto arc = [](double t) {
    if (t < 20) return 0.0;
    const double x = std::min(1.0, (t - 20) / 5);
    return 2.5 * (x * x * x - 0.5 * x * x * x * x) + (t > 25 ? 0.5 * (t - 25) : 0.0);
  };
  *speed = [](double t) {
    const double x = std::clamp((t - 20) / 5, 0.0, 1.0);
    return 0.5 * x * x * (3 - 2 * x);
  };
  const double r = 25.0;
  return Motion{[=](double t) { return core::RotZ(arc(t) / r); },
                [=](double t) { return Eigen::Vector3d(r * std::sin(arc(t) / r), r * (1 - std::cos(arc(t) / r)), 0.0); }};
}

// Aligned for 20 s, then driven 160 m round a circle with the non-holonomic
// constraints and a wheel-odometry speed (1 cm/s noise) at 10 Hz: the final
// horizontal error stays under 1 % of the distance and inside 3σ of the filter.
TEST(NavigationFilter, NonHolonomicConstraintsAndOdometryHoldTheDriveToAPercent) {
  const core::LocalGravity gravity(core::Mars(), 0.3, 0.0);
  const ImuNoiseFigures fig = Adis16488();
  std::function<double(double)> speed;
  const Motion drive = CircleDrive(&speed);
  const double tau = 1.0 / 200.0;
  for (std::uint64_t seed : {21u, 22u, 23u}) {
    NoisyImu imu(fig, seed);
    core::RandomStream odometry_noise(seed + 100);
    int k = 200;
    const auto [w_mean, f_mean] = LevellingSecond(imu, drive, gravity, tau);
    // The landing site's pose as the scene states it: drawn from its own σ.
    InitialUncertainty u;
    u.heading_rad = 0.5 * kDeg;
    const double heading = u.heading_rad * odometry_noise.Normal();
    Eigen::Vector3d p0 = drive.p_OU_N(k * tau);
    for (int i = 0; i < 3; ++i) p0[i] += u.position_m[i] * odometry_noise.Normal();
    const AlignmentPrior prior = CoarseAlignment(w_mean, f_mean, 1.0, heading, p0, u, fig, gravity);
    NavigationFilter filter(gravity, fig, prior.state, prior.covariance, 0.0, prior.gyro_bias, prior.accel_bias);
    double nees_sum = 0.0;
    int epochs = 0;
    const int end = static_cast<int>(345.0 / tau);
    DriveWithAids(filter, imu, {drive, gravity, fig, tau}, k, end, speed, odometry_noise, [&](double t) {
      const Eigen::Vector3d e = drive.p_OU_N(t) - filter.state().p_OU_N;
      nees_sum += e.dot(filter.covariance().block<3, 3>(0, 0).ldlt().solve(e));
      ++epochs;
    });
    const double t_end = end * tau;
    const double distance = 2.5 * 0.5 + 0.5 * (t_end - 25);
    const Eigen::Vector2d e = (drive.p_OU_N(t_end) - filter.state().p_OU_N).head<2>();
    const double sigma = std::sqrt(filter.covariance().block<2, 2>(0, 0).trace());
    std::printf("seed %llu: %.0f m driven, horizontal error %.3f m (%.2f %%), 1σ %.3f m, mean position NEES %.2f\n",
                static_cast<unsigned long long>(seed), distance, e.norm(), 100 * e.norm() / distance, sigma, nees_sum / epochs);
    EXPECT_LT(e.norm(), 0.01 * distance) << seed;
    EXPECT_LT(e.norm(), 3 * sigma) << seed;
  }
}

// A straight drive cannot show the heading: no aid here sees a turn of the
// whole solution about the plumb line. Aligned for 20 s with the ADIS16488's
// errors (the levelled tilt b/g off by degrees), then driven 60 m north on
// the non-holonomic constraints and odometry: the heading's σ never falls
// below what the alignment left (less 1 %), and the heading's error stays
// inside it. (With the attitude error in U and its reset turned by each
// correction, the σ fell while the tilt was being corrected.)
TEST(NavigationFilter, AStraightDriveLeavesTheHeadingAsUncertainAsTheAlignmentDid) {
  const core::LocalGravity gravity(core::Mars(), 0.3, 0.0);
  const ImuNoiseFigures fig = Adis16488();
  const double tau = 0.005;
  auto along = [](double t) {
    const double x = std::clamp((t - 20) / 5, 0.0, 1.0);
    return t < 20 ? 0.0 : 2.5 * (x * x * x - 0.5 * x * x * x * x) + (t > 25 ? 0.5 * (t - 25) : 0.0);
  };
  const Motion drive{[](double) { return Eigen::Matrix3d::Identity(); },
                     [=](double t) { return Eigen::Vector3d(along(t), 0.0, 0.0); }};
  for (const std::uint64_t seed : {7u, 8u, 9u}) {
    NoisyImu imu(fig, seed);
    core::RandomStream odometry_noise(seed + 100);
    int k = 200;
    const auto [w_mean, f_mean] = LevellingSecond(imu, drive, gravity, tau);
    InitialUncertainty u;
    u.heading_rad = 1.0 * kDeg;
    const AlignmentPrior prior = CoarseAlignment(w_mean, f_mean, 1.0, 0.0, drive.p_OU_N(k * tau), u, fig, gravity);
    NavigationFilter filter(gravity, fig, prior.state, prior.covariance, 0.0, prior.gyro_bias, prior.accel_bias);
    // The heading's σ: the attitude error's variance about the vertical of N.
    auto heading_sigma = [&filter] {
      const Eigen::Matrix3d C_NU = filter.state().q_NU.toRotationMatrix();
      const Eigen::Matrix3d P = C_NU * filter.covariance().block<3, 3>(6, 6) * C_NU.transpose();
      return std::sqrt(P(2, 2));
    };
    double aligned_sigma = 0.0, least_sigma = 1.0;
    const auto speed = [](double t) { return 0.5 * std::clamp((t - 20) / 5, 0.0, 1.0); };
    DriveWithAids(filter, imu, {drive, gravity, fig, tau}, k, static_cast<int>(145.0 / tau), speed, odometry_noise,
                  [&](double t) {
                    if (t <= 20.0) aligned_sigma = heading_sigma();
                    else least_sigma = std::min(least_sigma, heading_sigma());
                  });
    const double heading_error = (filter.state().q_NU.toRotationMatrix() * AttitudeError(Eigen::Matrix3d::Identity(), filter.state().q_NU)).z();
    std::printf("seed %llu: heading σ %.3f° after the alignment, least %.3f° while driving; error %.3f°\n",
                static_cast<unsigned long long>(seed), aligned_sigma / kDeg, least_sigma / kDeg, heading_error / kDeg);
    EXPECT_GE(least_sigma, 0.99 * aligned_sigma) << seed;
    EXPECT_LT(std::abs(heading_error), 3.0 * heading_sigma()) << seed;
  }
}

}  // namespace marssim::estimation

namespace marssim::estimation {

TEST(NavigationFilter, AnAnchorChangesNoEstimateOfTheStates) {
  // The anchor rides beside the filter: the same intervals and aids give the
  // same solution and covariance with or without it (to rounding).
  const core::LocalGravity gravity(core::Mars(), 0.3, 0.0);
  const ImuNoiseFigures fig = testing::Adis16488();
  InertialState s;
  s.p_OU_N = Eigen::Vector3d(10, -5, -1);
  NavigationFilter plain(gravity, fig, s, NavigationFilter::StateVector::Constant(0.01).asDiagonal());
  NavigationFilter anchored = plain;
  anchored.AnchorMap();
  const Eigen::Matrix<double, 6, 6> anchor_at_start = anchored.anchor_covariance();
  for (int k = 0; k < 400; ++k) {
    const ImuIncrement in{Eigen::Vector3d(1e-5, -2e-5, 3e-4), (Eigen::Vector3d(0.01, 0, 0) - gravity.g_N(s.p_OU_N)) * 0.005, 0.005};
    plain.Propagate(in);
    anchored.Propagate(in);
    if (k % 20 == 0) {
      ZeroVelocity(plain, 0.05);
      ZeroVelocity(anchored, 0.05);
    }
  }
  EXPECT_LT((plain.state().p_OU_N - anchored.state().p_OU_N).norm(), 1e-9);
  EXPECT_LT((plain.covariance() - anchored.covariance()).norm(), 1e-12);
  // The anchor (the start's pose error) only learns from the updates, through
  // its correlation with the states they see: its variances never grow.
  EXPECT_LE((anchored.anchor_covariance().diagonal() - anchor_at_start.diagonal()).maxCoeff(), 1e-15);
  EXPECT_LT(anchored.anchor_covariance().trace(), anchor_at_start.trace());
}

// A vehicle standing level at O swings its heading ±90° every 20 s on a gyro
// whose z scale factor is 0.4 % off (no bias, no noise). A turn of Δψ grows the
// heading's σ by σ_s·|Δψ|, and heading fixes (0.01°, each second) find the
// scale factor: the swings tell it from a bias, which a constant rate would not.
TEST(NavigationFilter, TurnsWithHeadingFixesFindTheGyroScaleFactor) {
  const core::LocalGravity gravity(core::Mars(), 0.3, 0.0);
  ImuNoiseFigures fig;
  fig.gyro_scale_factor = 0.005;
  const Motion swing{[](double t) { return core::RotZ(0.5 * M_PI * std::sin(2.0 * M_PI * t / 20.0)); },
                     [](double) { return Eigen::Vector3d::Zero(); }};
  const double tau = 0.005, true_scale = 0.004, fix_sigma = 0.01 * kDeg;
  NavigationFilter::StateVector sigma = NavigationFilter::StateVector::Constant(1e-6);
  sigma.segment<3>(NavigationFilter::kGyroScale).setConstant(fig.gyro_scale_factor);
  InertialState s;
  NavigationFilter filter(gravity, fig, s, sigma.cwiseAbs2().asDiagonal());
  auto heading_variance = [&filter] {
    const Eigen::Matrix3d C_NU = filter.state().q_NU.toRotationMatrix();
    return (C_NU * filter.covariance().block<3, 3>(NavigationFilter::kAttitude, NavigationFilter::kAttitude) *
            C_NU.transpose())(2, 2);
  };
  for (int k = 0; k < static_cast<int>(60.0 / tau); ++k) {
    ImuIncrement raw = IdealIncrement(swing, gravity, k * tau, tau, 2);
    raw.dtheta_rad.z() *= 1.0 + true_scale;
    filter.Propagate(raw);
    const double t = (k + 1) * tau;
    if (k + 1 == static_cast<int>(5.0 / tau)) {  // the first quarter swing, 90°, before any fix
      EXPECT_NEAR(std::sqrt(heading_variance()), fig.gyro_scale_factor * 0.5 * M_PI, 1e-4);
    }
    if (t < 5.0 || (k + 1) % 200 != 0) continue;
    const Eigen::Matrix3d C_NU = filter.state().q_NU.toRotationMatrix();
    const Eigen::Vector3d psi_N = C_NU * AttitudeError(swing.R_NU(t), filter.state().q_NU);
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(1, NavigationFilter::kStates);
    H.block<1, 3>(0, NavigationFilter::kAttitude) = C_NU.row(2);
    filter.Update(Eigen::VectorXd::Constant(1, psi_N.z()), H, Eigen::MatrixXd::Constant(1, 1, fix_sigma * fix_sigma));
  }
  const double estimated = filter.gyro_scale_factor().z();
  const double scale_sigma = std::sqrt(filter.covariance()(NavigationFilter::kGyroScale + 2, NavigationFilter::kGyroScale + 2));
  std::printf("z scale factor %.5f (true %.5f), 1σ %.5f\n", estimated, true_scale, scale_sigma);
  EXPECT_LT(scale_sigma, 0.1 * fig.gyro_scale_factor);
  EXPECT_NEAR(estimated, true_scale, 3.0 * scale_sigma + 1e-5);
}

}  // namespace marssim::estimation
