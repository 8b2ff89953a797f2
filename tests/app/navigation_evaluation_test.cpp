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

}  // namespace

TEST(NavigationEvaluator, AnEstimateOneMetreEastIsOneMetreOffWhereverTheTruthIs) {
  NavigationEvaluator e;
  e.AddTruth(Truth(0.0));
  e.AddTruth(Truth(1.0));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = core::RotZ(core::DegToRad(2.0));
  for (const double t : {0.25, 0.5, 1.5}) {  // the last one waits for the truth to reach it
    X.translation() = Eigen::Vector3d(t, 1.0, 0.0);
    e.AddEstimate(core::FromSeconds(t), X, Eigen::Matrix3d::Identity());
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
  EXPECT_NEAR(f.position_nees_mean, 1.0, 1e-12);  // δpᵀ·I⁻¹·δp
  EXPECT_DOUBLE_EQ(f.position_nees_in_band, 1.0);
}

TEST(NavigationEvaluator, AnOverconfidentEstimateFallsOutsideTheBandAndNoEstimatesScoreNothing) {
  NavigationEvaluator e;
  EXPECT_EQ(e.Figures(1.0).epochs, 0u);
  e.AddTruth(Truth(0.0));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.0, 1.0, 0.0);
  e.AddEstimate(0, X, 0.01 * Eigen::Matrix3d::Identity());  // 1 m off with a 10 cm σ: NEES 100
  e.AddEstimate(0, X, Eigen::Matrix3d::Zero());             // no covariance: scored, but no NEES
  e.Finish();
  const NavigationFigures f = e.Figures(0.0);
  EXPECT_EQ(f.epochs, 2u);
  EXPECT_NEAR(f.position_nees_mean, 100.0, 1e-9);
  EXPECT_DOUBLE_EQ(f.position_nees_in_band, 0.0);
  EXPECT_DOUBLE_EQ(f.final_error_percent_of_distance, 0.0);  // no distance travelled
}

namespace {

/// 200 m north at 1 m/s, estimated every 5 cm as `believe(t)`.
NavigationFigures ScoreStraightPath(const std::function<Eigen::Isometry3d(double)>& believe) {
  NavigationEvaluator e;
  for (int k = 0; k <= 4000; ++k) {
    const double t = 0.05 * k;
    e.AddTruth(Truth(t));
    e.AddEstimate(core::FromSeconds(t), believe(t), Eigen::Matrix3d::Identity());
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
  short_path.AddEstimate(0, Eigen::Isometry3d::Identity(), Eigen::Matrix3d::Identity());
  short_path.AddEstimate(core::FromSeconds(5.0), Eigen::Isometry3d::Identity(), Eigen::Matrix3d::Identity());
  short_path.Finish();
  EXPECT_DOUBLE_EQ(short_path.Figures(5.0).rpe_10m_rms_m, 0.0);  // no 10 m segment in 5 m
}

}  // namespace marssim::app
