#include "marssim/estimation/prior_matching.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "marssim/core/error.hpp"

namespace marssim::estimation {
namespace {

constexpr core::Time kScan = 25'000'000;  // 40 Hz

/// Rolling terrain with relief at several scales, height above O at (north, east).
double Relief(double n, double e) {
  return 0.6 * std::sin(e / 7.0) * std::cos(n / 5.0) + 0.3 * std::sin((e + 2.0 * n) / 3.0) + 0.2 * std::cos(e / 2.3 - n / 4.1);
}
double Flat(double, double) { return 0.0; }

std::shared_ptr<ElevationPrior> Prior(double (*height)(double, double), double spacing_m = 1.0, double half_m = 60.0) {
  auto p = std::make_shared<ElevationPrior>();
  p->north0_m = p->east0_m = -half_m;
  p->spacing_m = spacing_m;
  p->columns = p->rows = static_cast<int>(2 * half_m / spacing_m) + 1;
  p->vertical_sigma_m = 0.05;
  for (int j = 0; j < p->rows; ++j) {
    for (int i = 0; i < p->columns; ++i) p->height_m.push_back(static_cast<float>(height(p->north0_m + j * spacing_m, p->east0_m + i * spacing_m)));
  }
  return p;
}

/// `count` scans of the terrain within 25 m of the body at O, placed on a
/// pose that is off the truth by `error` (X_placed = error·X_true): the points are off by as much.
std::vector<PlacedScan> Scans(double (*height)(double, double), int count, core::Time first, const Eigen::Isometry3d& error,
                              std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-25.0, 25.0);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<PlacedScan> scans(count);
  for (int k = 0; k < count; ++k) {
    PlacedScan& s = scans[k];
    s.stamp = first + k * kScan;
    s.mid_stamp = s.stamp + kScan / 2;
    s.X_NB_mid = error;
    s.placed = PlacedPoints{};
    for (int i = 0; i < 1500; ++i) {
      const double n = u(rng), e = u(rng);
      if (n * n + e * e > 625.0) continue;
      s.placed->points_A.push_back(error * Eigen::Vector3d(n, e, -height(n, e) + noise(rng)));
    }
  }
  return scans;
}

Eigen::Isometry3d Error(double north_m, double east_m, double yaw_deg, double tilt_north_deg = 0.0, double tilt_east_deg = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(tilt_east_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(tilt_north_deg * M_PI / 180.0, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(north_m, east_m, 0.3);
  return X;
}

/// Feeds a 2 s window and the scan that closes it.
PriorFix Match(PriorMatcher& m, const std::vector<PlacedScan>& scans, double sigma_m) {
  std::optional<PriorFix> fix;
  for (const PlacedScan& s : scans) {
    if (auto f = m.AddScan(s, [sigma_m] { return sigma_m; })) fix = std::move(f);
  }
  EXPECT_TRUE(fix.has_value());
  return fix.value_or(PriorFix{});
}

/// A vertical scanner's swath: a body 10 m above O's ground flying north at
/// 2 m/s, one line across its track (east ±25 m) per scan over 4 s, its
/// middle at north 0. The points are placed drifting by `drift_mps` per second
/// from the middle, as a velocity error of the placing pose makes them.
std::vector<PlacedScan> Swath(const Eigen::Vector3d& drift_mps) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<PlacedScan> scans(161);
  for (int k = 0; k < 161; ++k) {
    PlacedScan& s = scans[k];
    s.stamp = k * kScan;
    s.mid_stamp = s.stamp + kScan / 2;
    const double tau = core::ToSeconds(s.mid_stamp) - 2.0 - 0.0125;  // from the window's middle scan
    s.X_NB_mid = Eigen::Isometry3d::Identity();
    s.X_NB_mid.translation() = Eigen::Vector3d(2.0 * tau, 0.0, -10.0) + drift_mps * tau;
    s.placed = PlacedPoints{};
    for (double e = -25.0; e <= 25.0; e += 0.05) {
      const Eigen::Vector3d q(2.0 * tau, e, -Relief(2.0 * tau, e) + noise(rng));
      s.placed->points_A.push_back(q + drift_mps * tau);
    }
  }
  return scans;
}

/// δ of X_measured about c against the truth X (as estimation::PriorRegistration's residual).
Eigen::Matrix<double, 6, 1> Delta(const Eigen::Isometry3d& X_measured, const Eigen::Isometry3d& X, const Eigen::Vector3d& c) {
  const Eigen::Isometry3d D = X_measured * X.inverse();
  const Eigen::AngleAxisd a(D.linear());
  const Eigen::Vector3d phi = a.angle() * a.axis();
  Eigen::Matrix<double, 6, 1> delta;
  delta << D.translation() + phi.cross(c), phi;
  return delta;
}

PriorMatchingConfig Config() {
  PriorMatchingConfig c;
  c.window_s = 2.0;
  return c;
}

}  // namespace

TEST(PriorMatcher, FindsTheWindowInThePriorAndMeasuresTheTruePose) {
  for (const Eigen::Isometry3d& error : {Error(0.3, -0.2, 0.3, 0.8, -0.5), Error(-2.6, 1.7, -0.5), Error(0.0, 0.0, 0.0)}) {
    PriorMatcher m(Config(), Prior(Relief));
    const PriorFix fix = Match(m, Scans(Relief, 81, 0, error, 3), 1.5);
    ASSERT_EQ(fix.basis.cols(), 6) << fix.status;
    // The measured pose is the truth (O, level, heading north).
    EXPECT_NEAR(fix.X_NB_measured.translation().x(), 0.0, 0.03) << fix.status;
    EXPECT_NEAR(fix.X_NB_measured.translation().y(), 0.0, 0.03);
    const Eigen::Matrix3d R = fix.X_NB_measured.linear();
    EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)) * 180.0 / M_PI, 0.0, 0.03);
    EXPECT_NEAR(fix.X_NB_measured.translation().z(), 0.0, 0.01);
    EXPECT_NEAR(std::acos(std::min(1.0, R(2, 2))) * 180.0 / M_PI, 0.0, 0.02);  // level: the tilt error is measured
    EXPECT_EQ(fix.stamp, 40 * kScan + kScan / 2);  // the window's middle scan's middle beam
  }
}

TEST(PriorMatcher, AFlatPriorFixesTheHeightAndTiltAndNothingElse) {
  PriorMatcher m(Config(), Prior(Flat));
  const PriorFix fix = Match(m, Scans(Flat, 81, 0, Error(0.3, -0.2, 0.3, -0.6, 0.4), 3), 1.0);
  EXPECT_EQ(fix.status, "degenerate: free x, y, yaw");
  ASSERT_EQ(fix.basis.cols(), 3);
  // The basis spans down and the rotations about north and east, with no more
  // than traces of north, east and yaw: the local model's noise tilts its
  // planes a little, so its normal leans off the vertical by about a percent.
  const Eigen::MatrixXd B = fix.basis.colwise().normalized();
  for (int k : {0, 1, 5}) EXPECT_LT(B.row(k).norm(), 0.02) << k;
  EXPECT_NEAR(fix.X_NB_measured.translation().z(), 0.0, 0.01);
  const Eigen::Matrix3d R = fix.X_NB_measured.linear();
  EXPECT_NEAR(std::acos(std::min(1.0, R(2, 2))) * 180.0 / M_PI, 0.0, 0.02);
}

// A line scanner's swath is drawn by the motion: a vertical drift of the
// placing pose over the window reads as a slope along the track (δv/v, here
// 2.9°) and a shift along it. The fix's velocity sensitivity predicts what a
// drift along any axis does to it, so the filter can tell a velocity error from a tilt.
TEST(PriorMatcher, TheVelocitySensitivityPredictsWhatADriftOverTheWindowDoesToTheFix) {
  PriorMatchingConfig config = Config();
  config.window_s = 4.0;
  const auto fix_for = [&](const Eigen::Vector3d& drift) {
    PriorMatcher m(config, Prior(Relief));
    return Match(m, Swath(drift), 1.0);
  };
  Eigen::Isometry3d X_true = Eigen::Isometry3d::Identity();  // at the window's middle scan
  X_true.translation() = Eigen::Vector3d(0.0, 0.0, -10.0);
  const PriorFix still = fix_for(Eigen::Vector3d::Zero());
  ASSERT_EQ(still.basis.cols(), 6) << still.status;
  EXPECT_LT(Delta(still.X_NB_measured, X_true, still.center).norm(), 0.03);
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d drift = 0.1 * Eigen::Vector3d::Unit(axis);
    const PriorFix fix = fix_for(drift);
    ASSERT_EQ(fix.basis.cols(), 6) << fix.status;
    // The placed points drift by u·τ when the velocity error is ξ_v = −u.
    const Eigen::VectorXd seen = fix.basis.transpose() * Delta(fix.X_NB_measured, X_true, fix.center);
    const Eigen::VectorXd predicted = fix.basis.transpose() * (fix.velocity_sensitivity * -drift);
    const Eigen::VectorXd sigma = fix.covariance.diagonal().cwiseSqrt();
    if (axis == 2) {
      EXPECT_GT(seen.cwiseQuotient(sigma).cwiseAbs().maxCoeff(), 8.0) << "a vertical drift is plain to see";
    }
    EXPECT_LT((seen - predicted).cwiseQuotient(sigma).cwiseAbs().maxCoeff(), 1.0)
        << "axis " << axis << "\nseen " << seen.transpose() << "\npredicted " << predicted.transpose() << "\nsigma " << sigma.transpose();
  }
}

}  // namespace marssim::estimation
