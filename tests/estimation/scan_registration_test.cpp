#include "marssim/estimation/scan_registration.hpp"

#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include "marssim/core/error.hpp"
#include "marssim/estimation/prior_map.hpp"
#include "surface_sampling.hpp"

namespace marssim::estimation {
namespace {

using testing::Outcrop;
using testing::Rectangle;
using testing::SampleRectangles;

const Eigen::Vector3d kCenter(10.0, 5.0, -1.0);

/// A bare plain: nothing fixes x, y or the heading.
std::vector<Rectangle> Plain() { return {{{-20, -20, 0}, {60, 0, 0}, {0, 50, 0}}}; }
/// A plain beside one straight canyon wall along x: nothing fixes x.
std::vector<Rectangle> CanyonWall() { return {{{-20, -20, 0}, {60, 0, 0}, {0, 32, 0}}, {{-20, 12, 0}, {60, 0, 0}, {0, 0, -30}}}; }

Eigen::Isometry3d About(const Eigen::Vector3d& c, const Eigen::Vector3d& t, const Eigen::Vector3d& w) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  X.translation() = c - X.linear() * c + t;
  return X;
}

std::vector<Eigen::Vector3d> Moved(const std::vector<Eigen::Vector3d>& points, const Eigen::Isometry3d& X) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : points) out.push_back(X * p);
  return out;
}

struct Case {
  SurfaceMap map{SurfaceMapConfig{}};
  std::vector<Eigen::Vector3d> sweep;  // truth, before any pose error
};

/// The map's points and the sweep's have their own noise.
Case Build(const std::vector<Rectangle>& scene, std::uint64_t seed, double map_noise_m = 0.01, double sweep_noise_m = 0.01) {
  std::mt19937_64 rng(seed);
  Case c;
  c.map.Insert(SampleRectangles(scene, 0.15, map_noise_m, rng));
  c.sweep = VoxelDownsample(SampleRectangles(scene, 0.2, sweep_noise_m, rng), 0.4);
  return c;
}

std::set<std::string> FreeAxes(const Registration& r) {
  std::set<std::string> axes;
  std::string status = r.Status();
  const std::string prefix = "degenerate: free ";
  if (status.rfind(prefix, 0) != 0) return axes;
  std::stringstream list(status.substr(prefix.size()));
  for (std::string a; std::getline(list, a, ',');) axes.insert(a.substr(a.find_first_not_of(' ')));
  return axes;
}

}  // namespace

TEST(ScanRegistration, UndoesASweepsPoseErrorWhereTheSceneConstrainsEveryDirection) {
  Case c = Build(Outcrop(), 1);
  const Eigen::Vector3d t(0.3, -0.2, 0.1), w(0.004, -0.006, 0.015);  // 30 cm and about 1°
  const Registration r = RegisterSweep(c.map, Moved(c.sweep, About(kCenter, t, w)), kCenter, RegistrationConfig{});
  ASSERT_EQ(r.Status(), "full");
  EXPECT_TRUE(r.converged);
  const Eigen::Isometry3d residual = r.correction * About(kCenter, t, w);
  EXPECT_LT((residual * kCenter - kCenter).norm(), 0.01);
  EXPECT_LT(Eigen::AngleAxisd(residual.linear()).angle(), 0.05 * M_PI / 180);
  EXPECT_LT(r.rms_m, 0.02);
  // Each direction's σ is the planes' bias over its normal RMS, plus the
  // points' noise, which 20 000 points average to a few millimetres.
  const Eigen::VectorXd sigma = r.covariance.diagonal().cwiseSqrt();
  for (int i = 0; i < 6; ++i) {
    const double bias = RegistrationConfig{}.plane_bias_m / r.normal_rms(i);
    EXPECT_GT(sigma(i), bias);
    EXPECT_LT(sigma(i), bias + 0.003);
  }
}

TEST(ScanRegistration, OnABarePlainFixesHeightAndTiltOnlyAndDoesNotSlide) {
  Case c = Build(Plain(), 2);
  const Eigen::Vector3d t(0.3, -0.2, 0.1), w(0.004, -0.006, 0.015);
  const Registration r = RegisterSweep(c.map, Moved(c.sweep, About(kCenter, t, w)), kCenter, RegistrationConfig{});
  EXPECT_EQ(r.constrained(), 3);
  EXPECT_EQ(FreeAxes(r), (std::set<std::string>{"x", "y", "yaw"})) << r.Status();
  // Height, roll and pitch undone; x, y and the heading left where they were.
  EXPECT_NEAR(r.delta(2), -0.1, 0.01);
  EXPECT_NEAR(r.delta(0), 0.0, 1e-3);
  EXPECT_NEAR(r.delta(1), 0.0, 1e-3);
  EXPECT_NEAR(r.delta(5), 0.0, 1e-3);
  const Eigen::Matrix3d R_err = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  const Eigen::Vector3d up_after = r.correction.linear() * R_err * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::acos(std::min(1.0, up_after.z())), 0.05 * M_PI / 180);
}

TEST(ScanRegistration, BesideASingleWallLeavesOnlyTheAlongWallDirectionFree) {
  Case c = Build(CanyonWall(), 3);
  const Eigen::Vector3d t(0.3, -0.2, 0.1), w(0.004, -0.006, 0.015);
  const Registration r = RegisterSweep(c.map, Moved(c.sweep, About(kCenter, t, w)), kCenter, RegistrationConfig{});
  EXPECT_EQ(r.constrained(), 5);
  EXPECT_EQ(FreeAxes(r), (std::set<std::string>{"x"})) << r.Status();
  EXPECT_NEAR(r.delta(0), 0.0, 1e-3);
  EXPECT_NEAR(r.delta(1), 0.2, 0.02);
  EXPECT_NEAR(r.delta(2), -0.1, 0.02);
}

/// The average NEES of the six-axis fix over `trials` independent scenes and pose errors.
double AverageNees(double map_noise_m, double plane_bias_m, int trials) {
  std::mt19937_64 draw(99);
  std::normal_distribution<double> unit;
  RegistrationConfig config;
  config.range_sigma_m = 0.01;  // the sweep's noise, as the config should say it
  config.plane_bias_m = plane_bias_m;
  double nees = 0.0;
  for (int k = 0; k < trials; ++k) {
    Case c = Build(Outcrop(), 100 + k, map_noise_m, 0.01);
    const Eigen::Vector3d t(0.1 * unit(draw), 0.1 * unit(draw), 0.05 * unit(draw));
    const Eigen::Vector3d w(0.003 * unit(draw), 0.003 * unit(draw), 0.005 * unit(draw));
    const Registration r = RegisterSweep(c.map, Moved(c.sweep, About(kCenter, t, w)), kCenter, config);
    EXPECT_EQ(r.constrained(), 6);
    if (r.constrained() != 6) return -1.0;
    // The error left: the correction composed with the pose error, as a δ about kCenter.
    const Eigen::Isometry3d left = r.correction * About(kCenter, t, w);
    const Eigen::AngleAxisd a(left.linear());
    Registration::Vector6 e;
    e << left * kCenter - kCenter, a.angle() * a.axis();
    const Eigen::VectorXd z = r.basis.transpose() * e;
    nees += z.dot(r.covariance.ldlt().solve(z));
  }
  return nees / trials;
}

TEST(ScanRegistration, ItsCovarianceHoldsItsErrorsWhenOnlyTheSweepIsNoisy) {
  // An exact map and independent point noise, the Hessian's assumptions: the
  // average NEES over 40 trials lies in χ²(6·40)/40's 99 % band, [4.5, 7.7].
  const double nees = AverageNees(0.0, 0.0, 40);
  EXPECT_GT(nees, 4.5);
  EXPECT_LT(nees, 7.7);
}

TEST(ScanRegistration, ANoisyMapMakesTheBareHessianOverconfident) {
  // The map's own noise is shared by every point that meets a plane, which the
  // Hessian cannot know: with 1 cm in the map as in the sweep, the NEES is
  // several times its mean of 6. The planes' bias term, at what 1 cm does to
  // a centroid of 30 points (1.8 mm), brings it back under χ²'s 99 % bound.
  EXPECT_GT(AverageNees(0.01, 0.0, 10), 12.0);
  EXPECT_LT(AverageNees(0.01, 0.0018, 10), 8.9);
}

TEST(ScanRegistration, GivesNoFixWhenTooFewPointsFindAPlane) {
  Case c = Build(Outcrop(), 4);
  const std::vector<Eigen::Vector3d> far = Moved(c.sweep, About(kCenter, {0, 0, -50}, {0, 0, 1e-9}));
  const Registration r = RegisterSweep(c.map, far, kCenter, RegistrationConfig{});
  EXPECT_EQ(r.constrained(), 0);
  EXPECT_EQ(r.Status(), "none (0 partners)");
  EXPECT_TRUE(r.correction.isApprox(Eigen::Isometry3d::Identity()));
}

TEST(ScanRegistration, RefusesABadConfigNamingTheKey) {
  RegistrationConfig config;
  config.kernel_m = -1.0;
  Case c = Build(Plain(), 5);
  try {
    RegisterSweep(c.map, c.sweep, kCenter, config);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("kernel_m"), std::string::npos) << e.what();
  }
}

// A flat elevation grid with 5 cm of noise per post: its triangles tilt at
// random (0.07 RMS per axis, 0.087 along north-east, where a triangle's two slopes share a post), which the normals' RMS reads as x and y
// constraint unless the target's noise is taken out of it. What is taken out
// is the noise's expectation; its sampling spread over these 961 points
// (about 0.03 in RMS) stays below the threshold of 0.05. One linearisation, at
// the points as given: iterating would move them to where the noise fits best.
TEST(ScanRegistration, ANoisyFlatTargetConstrainsNothingHorizontallyOnceItsNoiseIsTakenOut) {
  ElevationPrior grid;
  grid.columns = grid.rows = 41;
  grid.north0_m = grid.east0_m = -20.0;
  grid.vertical_sigma_m = 0.05;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, grid.vertical_sigma_m);
  for (int k = 0; k < grid.columns * grid.rows; ++k) grid.height_m.push_back(static_cast<float>(noise(rng)));
  const PriorSurface target(grid);
  std::vector<Eigen::Vector3d> points;
  for (int j = -15; j <= 15; ++j) {
    for (int i = -15; i <= 15; ++i) points.emplace_back(j + 0.5, i + 0.5, 0.0);
  }
  RegistrationConfig config;
  config.min_normal_rms = 0.05;
  config.max_iterations = 1;
  EXPECT_GT(RegisterSweep(target, points, Eigen::Vector3d::Zero(), config).constrained(), 3);
  config.target_tilt_covariance << 2.0, 1.0, 1.0, 2.0;
  config.target_tilt_covariance *= grid.vertical_sigma_m * grid.vertical_sigma_m;
  const Registration r = RegisterSweep(target, points, Eigen::Vector3d::Zero(), config);
  EXPECT_EQ(r.constrained(), 3) << r.Status();  // height, roll and pitch
  EXPECT_EQ(r.Status(), "degenerate: free x, y, yaw");
}

}  // namespace marssim::estimation
