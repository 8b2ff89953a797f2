#include "marssim/terrain/orbital_prior.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "marssim/core/error.hpp"

namespace marssim::terrain {
namespace {

/// A 0.25 m truth grid over [0, 40]², height f(e, n) above a datum of 100 m.
template <typename F>
HeightGrid Truth(F f) {
  HeightGrid g(161, 161, GridGeoref{0.0, 0.0, 0.25, 0.25, "IAU_2015:49910"}, 100.0);
  for (int j = 0; j < g.height(); ++j) {
    for (int i = 0; i < g.width(); ++i) g.at(i, j) = static_cast<float>(f(g.east_m(i), g.north_m(j)));
  }
  return g;
}

double Ramp(double e, double n) { return 0.1 * e - 0.05 * n; }
double Bumps(double e, double n) { return std::sin(e / 2.0) * std::cos(n / 3.0); }

}  // namespace

TEST(OrbitalPrior, EachPostIsItsCellsMeanOfTheTruth) {
  const HeightGrid truth = Truth(Bumps);
  core::RandomStream noise(1);
  const HeightGrid prior = DeriveOrbitalPrior(truth, MapRect{5, 5, 35, 35}, 2.0, 0.0, Eigen::Vector2d::Zero(), noise);
  EXPECT_EQ(prior.width(), 16);
  EXPECT_DOUBLE_EQ(prior.east_m(0), 5.0);
  EXPECT_DOUBLE_EQ(prior.georef().spacing_x_m, 2.0);
  EXPECT_EQ(prior.georef().crs_wkt, truth.georef().crs_wkt);
  // Post (3, 4) at east 11, north 13: the mean of the truth's 9 x 9 posts within ±1 m.
  double sum = 0.0;
  for (int j = 48; j <= 56; ++j) {
    for (int i = 40; i <= 48; ++i) sum += truth.at(i, j);
  }
  EXPECT_NEAR(prior.elevation_m(3, 4), 100.0 + sum / 81.0, 1e-5);
  // The average smooths: not the truth at the post centre.
  EXPECT_GT(std::abs(prior.elevation_m(3, 4) - *truth.ElevationAt(11.0, 13.0)), 1e-3);
}

TEST(OrbitalPrior, AMisregisteredProductShowsTheTruthDisplaced) {
  const HeightGrid truth = Truth(Ramp);  // a ramp is its own cell mean
  core::RandomStream noise(1);
  const Eigen::Vector2d m(1.5, -2.0);
  const HeightGrid prior = DeriveOrbitalPrior(truth, MapRect{5, 5, 35, 35}, 1.0, 0.0, m, noise);
  for (const auto& [e, n] : {std::pair{10.0, 10.0}, {20.0, 30.0}}) {
    EXPECT_NEAR(*prior.ElevationAt(e, n), 100.0 + Ramp(e - m.x(), n - m.y()), 1e-4) << e << ", " << n;
  }
}

TEST(OrbitalPrior, TheVerticalNoiseHasTheGivenSigmaAndTheSeedFixesIt) {
  const HeightGrid truth = Truth(Ramp);
  core::RandomStream a(7), b(7);
  const HeightGrid one = DeriveOrbitalPrior(truth, MapRect{0, 0, 40, 40}, 0.5, 0.3, Eigen::Vector2d::Zero(), a);
  const HeightGrid two = DeriveOrbitalPrior(truth, MapRect{0, 0, 40, 40}, 0.5, 0.3, Eigen::Vector2d::Zero(), b);
  double sum2 = 0.0;
  int n = 0;
  for (int j = 1; j < one.height() - 1; ++j) {
    for (int i = 1; i < one.width() - 1; ++i) {
      const double r = one.elevation_m(i, j) - 100.0 - Ramp(one.east_m(i), one.north_m(j));
      sum2 += r * r;
      ++n;
      ASSERT_EQ(one.at(i, j), two.at(i, j));
    }
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.3, 0.01);  // 6 241 posts: the RMS estimate has σ 0.9 %, this is 3.7σ
}

TEST(OrbitalPrior, AnAreaOffTheTerrainIsRefused) {
  const HeightGrid truth = Truth(Ramp);
  core::RandomStream noise(1);
  EXPECT_THROW(DeriveOrbitalPrior(truth, MapRect{50, 50, 60, 60}, 1.0, 0.0, Eigen::Vector2d::Zero(), noise), core::InputError);
  EXPECT_THROW(DeriveOrbitalPrior(truth, MapRect{0, 0, 40, 40}, 1.0, 0.0, Eigen::Vector2d(45, 0), noise), core::InputError);
}

TEST(OrbitalPrior, ExtentsAndCrsComparison) {
  const HeightGrid truth = Truth(Ramp);
  const MapRect r = PostExtent(truth);
  EXPECT_DOUBLE_EQ(r.east_m, 40.0);
  EXPECT_DOUBLE_EQ(r.south_m, 0.0);
  DemHeader h;
  h.width = 10;
  h.height = 20;
  const double gt[6] = {100.0, 2.0, 0.0, 500.0, 0.0, -2.0};  // north-up: the origin is the north-west corner
  std::copy(gt, gt + 6, h.geotransform);
  const MapRect d = PostExtent(h);
  EXPECT_DOUBLE_EQ(d.west_m, 101.0);
  EXPECT_DOUBLE_EQ(d.east_m, 119.0);
  EXPECT_DOUBLE_EQ(d.north_m, 499.0);
  EXPECT_DOUBLE_EQ(d.south_m, 461.0);
  const std::string mars = CrsToWkt("IAU_2015:49910"), utm = CrsToWkt("EPSG:32632");
  EXPECT_TRUE(SameCrs(mars, mars));
  EXPECT_FALSE(SameCrs(mars, utm));
  EXPECT_TRUE(SameCrs("", utm));  // a product without a CRS is taken in the terrain's
}

}  // namespace marssim::terrain
