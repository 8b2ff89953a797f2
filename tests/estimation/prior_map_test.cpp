#include "marssim/estimation/prior_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "marssim/core/error.hpp"

namespace marssim::estimation {
namespace {

/// 3 x 3 posts 2 m apart from (north 10, east 20), height a·north + b·east + c.
ElevationPrior Plane(double a, double b, double c) {
  ElevationPrior p;
  p.north0_m = 10.0;
  p.east0_m = 20.0;
  p.spacing_m = 2.0;
  p.columns = p.rows = 3;
  p.vertical_sigma_m = 0.1;
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) p.height_m.push_back(static_cast<float>(a * (10.0 + 2 * j) + b * (20.0 + 2 * i) + c));
  }
  return p;
}

}  // namespace

TEST(PriorSurface, APlaneIsItsOwnInterpolantWithItsNormalInN) {
  const ElevationPrior p = Plane(0.1, -0.2, 3.0);
  const PriorSurface s(p);
  for (const auto& [n, e] : {std::pair{10.0, 20.0}, {11.3, 20.4}, {13.9, 23.9}, {12.0, 22.0}, {14.0, 24.0}}) {
    ASSERT_TRUE(s.HeightAt(n, e).has_value()) << n << ", " << e;
    EXPECT_NEAR(*s.HeightAt(n, e), 0.1 * n - 0.2 * e + 3.0, 1e-5);
  }
  const std::optional<SurfacePatch> patch = s.PatchNear(Eigen::Vector3d(11.0, 21.0, 5.0));
  ASSERT_TRUE(patch.has_value());
  // z_N = −h: the point under q on the plane, the normal ∝ (∂h/∂north, ∂h/∂east, 1).
  EXPECT_NEAR(patch->point.z(), -(0.1 * 11.0 - 0.2 * 21.0 + 3.0), 1e-5);
  EXPECT_TRUE(patch->normal.isApprox(Eigen::Vector3d(0.1, -0.2, 1.0).normalized(), 1e-6));
  EXPECT_NEAR(patch->thickness_m, 0.1 * patch->normal.z(), 1e-9);
}

TEST(PriorSurface, SplitsEachCellAlongTheDiagonalFromSouthEastToNorthWest) {
  ElevationPrior p = Plane(0.0, 0.0, 0.0);
  p.height_m[4] = 1.0f;  // the middle post (i = 1, j = 1)
  const PriorSurface s(p);
  // Cell (0, 0): its north-east corner is the raised post, in the upper triangle only.
  EXPECT_NEAR(*s.HeightAt(10.5, 20.5), 0.0, 1e-6);               // lower: u + v = 0.5
  EXPECT_NEAR(*s.HeightAt(11.5, 21.5), 0.5, 1e-6);               // upper: u = v = 0.75
  EXPECT_NEAR(*s.HeightAt(11.0, 21.0), 0.0, 1e-6);               // on the diagonal
}

TEST(PriorSurface, OutsideOrBesideAHoleThereIsNoSurface) {
  ElevationPrior p = Plane(0.0, 0.0, 0.0);
  p.height_m[0] = std::numeric_limits<float>::quiet_NaN();
  const PriorSurface s(p);
  EXPECT_FALSE(s.HeightAt(10.5, 20.5).has_value());  // the lower triangle uses the hole
  EXPECT_TRUE(s.HeightAt(11.9, 21.9).has_value());   // the upper one does not
  EXPECT_FALSE(s.HeightAt(9.9, 21.0).has_value());
  EXPECT_FALSE(s.HeightAt(12.0, 24.1).has_value());
  EXPECT_FALSE(s.PatchNear(Eigen::Vector3d(std::nan(""), 21.0, 0.0)).has_value());
}

TEST(ElevationPrior, ARefusedGridNamesWhatIsWrong) {
  ElevationPrior p = Plane(0.0, 0.0, 0.0);
  p.height_m.pop_back();
  EXPECT_THROW(p.Validate(), core::InputError);
  p = Plane(0.0, 0.0, 0.0);
  for (float& h : p.height_m) h = std::numeric_limits<float>::quiet_NaN();
  try {
    p.Validate();
    FAIL() << "a prior of holes only was taken";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no valid post"), std::string::npos) << e.what();
  }
}

}  // namespace marssim::estimation
