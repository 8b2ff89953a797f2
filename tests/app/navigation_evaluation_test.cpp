// The navigation evaluator scores each estimate against the truth at its true
// time, whichever of the two arrives first; the tilt over the second half of
// the path and the relative pose error over its 10 m and 100 m segments.
#include "navigation_evaluation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "marssim/core/rotation.hpp"

namespace marssim::app {
namespace {

vehicles::Waypoint Truth(double t_s) {
  vehicles::Waypoint w;
  w.t = core::FromSeconds(t_s);
  w.X_NB.translation() = Eigen::Vector3d(t_s, 0.0, 0.0);  // 1 m/s north
  return w;
}

/// An estimate at t_s with position covariance P (velocity and attitude: identity).
ScoredEstimate Estimate(double t_s, const Eigen::Isometry3d& X, const Eigen::Matrix3d& P,
                        const Eigen::Vector3d& v_NB_N = Eigen::Vector3d(1.0, 0.0, 0.0)) {
  ScoredEstimate e;
  e.t = core::FromSeconds(t_s);
  e.X_NB = X;
  e.v_NB_N = v_NB_N;
  e.P.topLeftCorner<3, 3>() = P;
  return e;
}

}  // namespace

TEST(NavigationEvaluator, AnEstimateOneMetreEastIsOneMetreOffWhereverTheTruthIs) {
  NavigationEvaluator e;
  e.AddTruth(Truth(0.0));
  e.AddTruth(Truth(1.0));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = core::RotZ(core::DegToRad(2.0));
  for (const double t : {0.25, 0.5, 1.5}) {  // the last one waits for the truth to reach it
    X.translation() = Eigen::Vector3d(t, 1.0, 0.0);
    // 0.5 m/s east too fast with a σ of 0.5 m/s; 2° of yaw with a σ of 1°.
    ScoredEstimate estimate = Estimate(t, X, Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.0, 0.5, 0.0));
    estimate.P.block<3, 3>(3, 3) *= 0.25;
    estimate.P.bottomRightCorner<3, 3>() *= std::pow(core::DegToRad(1.0), 2);
    e.AddEstimate(estimate);
  }
  EXPECT_EQ(e.Figures(10.0).epochs, 2u);
  e.AddTruth(Truth(2.0));
  e.Finish();
  const NavigationFigures f = e.Figures(10.0);
  EXPECT_EQ(f.epochs, 3u);
  EXPECT_NEAR(f.final_horizontal_error_m, 1.0, 1e-12);
  EXPECT_NEAR(f.final_vertical_error_m, 0.0, 1e-12);
  EXPECT_NEAR(f.final_error_percent_of_distance, 10.0, 1e-10);
  EXPECT_NEAR(f.position_ate_rms_m, 1.0, 1e-12);
  EXPECT_NEAR(f.vertical_rms_m, 0.0, 1e-12);
  EXPECT_NEAR(f.final_horizontal_sigma_m, std::sqrt(2.0), 1e-12);  // P = I
  EXPECT_NEAR(f.attitude_rms_deg, 2.0, 1e-9);
  EXPECT_NEAR(f.position_nees.mean, 1.0, 1e-12);  // δpᵀ·I⁻¹·δp
  EXPECT_DOUBLE_EQ(f.position_nees.in_band, 1.0);
  EXPECT_NEAR(f.velocity_nees.mean, 1.0, 1e-12);  // against the true path's 1 m/s north
  EXPECT_NEAR(f.attitude_nees.mean, 4.0, 1e-9);   // (2°/1°)², about B's z axis
  EXPECT_DOUBLE_EQ(f.attitude_nees.in_band, 1.0);
}

TEST(NavigationEvaluator, AnOverconfidentEstimateFallsOutsideTheBandAndNoEstimatesScoreNothing) {
  NavigationEvaluator e;
  EXPECT_EQ(e.Figures(1.0).epochs, 0u);
  e.AddTruth(Truth(0.0));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.0, 1.0, 0.0);
  e.AddEstimate(Estimate(0.0, X, 0.01 * Eigen::Matrix3d::Identity()));  // 1 m off with a 10 cm σ: NEES 100
  ScoredEstimate unsure = Estimate(0.0, X, Eigen::Matrix3d::Zero());     // no covariance: scored, but no NEES
  unsure.P.setZero();
  e.AddEstimate(unsure);
  e.Finish();
  const NavigationFigures f = e.Figures(0.0);
  EXPECT_EQ(f.epochs, 2u);
  EXPECT_NEAR(f.position_nees.mean, 100.0, 1e-9);
  EXPECT_DOUBLE_EQ(f.position_nees.in_band, 0.0);
  // The truth holds still at its one pose; the estimate moves at 1 m/s with σ 1 m/s.
  EXPECT_NEAR(f.velocity_nees.mean, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(f.final_error_percent_of_distance, 0.0);  // no distance travelled
}

namespace {

/// 200 m north at 1 m/s, estimated every 5 cm as `believe(t)`.
NavigationFigures ScoreStraightPath(const std::function<Eigen::Isometry3d(double)>& believe) {
  NavigationEvaluator e;
  for (int k = 0; k <= 4000; ++k) {
    const double t = 0.05 * k;
    e.AddTruth(Truth(t));
    e.AddEstimate(Estimate(t, believe(t), Eigen::Matrix3d::Identity()));
  }
  e.Finish();
  return e.Figures(200.0);
}

}  // namespace

// Rolled 1° over the first half of the path and 0.1° over the second, pitched 0.2°.
TEST(NavigationEvaluator, TheTiltIsScoredOverTheSecondHalfOfThePath) {
  const NavigationFigures f = ScoreStraightPath([](double t) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(t, 0.0, 0.0);
    X.linear() = (Eigen::AngleAxisd(core::DegToRad(t < 100.0 ? 1.0 : 0.1), Eigen::Vector3d::UnitX()) *
                  Eigen::AngleAxisd(core::DegToRad(0.2), Eigen::Vector3d::UnitY()))
                     .toRotationMatrix();
    return X;
  });
  EXPECT_NEAR(f.roll_rms_second_half_deg, 0.1, 1e-3);
  EXPECT_NEAR(f.pitch_rms_second_half_deg, 0.2, 1e-3);
  // Each segment's motion, seen from its start's believed attitude, tilts 0.2°.
  EXPECT_NEAR(f.rpe_10m_rms_m, 10.05 * std::sin(core::DegToRad(0.2)), 1e-3);
}

// 0.3 m east over the first half of the path, 0.6 m over the second, turned 0.5° to the east of north.
TEST(NavigationEvaluator, TheHalvesPositionErrorsAndTheHeadingAreScored) {
  const NavigationFigures f = ScoreStraightPath([](double t) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(t, t < 100.0 ? 0.3 : 0.6, 0.0);
    X.linear() = Eigen::AngleAxisd(core::DegToRad(0.5), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return X;
  });
  EXPECT_NEAR(f.position_ate_rms_first_half_m, 0.3, 1e-6);
  EXPECT_NEAR(f.position_ate_rms_second_half_m, 0.6, 1e-6);
  EXPECT_NEAR(f.heading_rms_deg, 0.5, 1e-6);
}

// Believed 1 % longer: every segment's motion 1 % too long.
TEST(NavigationEvaluator, TheRelativeErrorOfEachSegmentIsItsMotionsError) {
  const NavigationFigures f = ScoreStraightPath([](double t) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(1.01 * t, 0.0, 0.0);
    return X;
  });
  // Segments start at the newest pose d or more behind, 0.1 m apart: d to d + 0.1 m long.
  EXPECT_NEAR(f.rpe_10m_rms_m, 0.01 * 10.05, 0.0006);
  EXPECT_NEAR(f.rpe_100m_rms_m, 0.01 * 100.05, 0.0006);
  NavigationEvaluator short_path;
  short_path.AddTruth(Truth(0.0));
  short_path.AddTruth(Truth(5.0));
  short_path.AddEstimate(Estimate(0.0, Eigen::Isometry3d::Identity(), Eigen::Matrix3d::Identity()));
  short_path.AddEstimate(Estimate(5.0, Eigen::Isometry3d::Identity(), Eigen::Matrix3d::Identity()));
  short_path.Finish();
  EXPECT_DOUBLE_EQ(short_path.Figures(5.0).rpe_10m_rms_m, 0.0);  // no 10 m segment in 5 m
}

}  // namespace marssim::app
