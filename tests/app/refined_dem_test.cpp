// The refined DEM: posts at multiples of the post spacing in map coordinates,
// three bands read back through GDAL, and its figures against the truth and the prior.
#include "refined_dem.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "marssim/app/scene_config.hpp"
#include "marssim/terrain/dem_io.hpp"
#include "test_support.hpp"

namespace marssim::app {
namespace {

using marssim::testing::TempDir;

/// A 40 m tilted plane whose south-west post is off the 0.25 m multiples, with a 2 m-post prior.
World TiltedPlane(const TempDir& dir, const std::string& prior) {
  marssim::testing::WriteFile(dir / "s.yaml", R"(name: t
duration_s: 1
terrain:
  generate: {size_m: [40, 40], resolution_m: 0.5, south_west_m: [1000.1, 2000.3], slope_east_deg: 5, base_elevation_m: -2500}
)" + prior + R"(
vehicles:
  - name: rover
    kind: ugv
    trajectory: [{t_s: 0, east_north_m: [1020, 2020]}, {t_s: 1, east_north_m: [1021, 2020]}]
)");
  return BuildWorld(LoadScene(dir / "s.yaml"));
}

/// 2 x 2 points on the truth surface in each of 16 x 16 cells of the 0.25 m
/// posts, from the post nearest O + (c, c) north and east, raised by `offset_m`.
std::vector<Eigen::Vector3d> OnTheSurface(const World& w, double c, double offset_m) {
  const Eigen::Vector3d o = w.frame.ToMap(Eigen::Vector3d(c, c, 0.0));
  const double west = 0.25 * std::round(o.x() / 0.25), south = 0.25 * std::round(o.y() / 0.25);
  std::vector<Eigen::Vector3d> p;
  for (int j = 0; j < 32; ++j) {
    for (int i = 0; i < 32; ++i) {
      // Cell i / 2, a sixteenth of a metre either side of its post.
      const double x = west + 0.25 * (i / 2) + (i % 2 ? 0.0625 : -0.0625);
      const double y = south + 0.25 * (j / 2) + (j % 2 ? 0.0625 : -0.0625);
      p.push_back(w.frame.ToNav(Eigen::Vector3d(x, y, *w.grid->ElevationAt(x, y) + offset_m)));
    }
  }
  return p;
}

}  // namespace

TEST(RefinedDem, PostsAtMultiplesOfTheSpacingWithElevationCountAndSpread) {
  TempDir dir;
  const World w = TiltedPlane(dir, "");
  RefinedDem dem(w);
  dem.Add(OnTheSurface(w, 3.0, 0.0));
  const DemFigures f = dem.Write(dir / "dem.tif");
  EXPECT_EQ(f.posts, 16u * 16u);
  EXPECT_LT(f.rms_m, 0.01);  // a plane's mean over a cell is its height at the centre
  EXPECT_EQ(f.prior_posts, 0u);

  const terrain::HeightGrid elevation = terrain::LoadDem(dir / "dem.tif", 1), count = terrain::LoadDem(dir / "dem.tif", 2),
                            sigma = terrain::LoadDem(dir / "dem.tif", 3);
  const double west = elevation.georef().west_m, south = elevation.georef().south_m;
  EXPECT_NEAR(west / 0.25, std::round(west / 0.25), 1e-6) << west;
  EXPECT_NEAR(south / 0.25, std::round(south / 0.25), 1e-6) << south;
  EXPECT_NE(terrain::CrsName(elevation.georef().crs_wkt).find("Mars"), std::string::npos);
  for (int j = 0; j < elevation.height(); ++j) {
    for (int i = 0; i < elevation.width(); ++i) {
      if (!elevation.valid(i, j)) continue;
      EXPECT_NEAR(elevation.elevation_m(i, j), *w.grid->ElevationAt(elevation.east_m(i), elevation.north_m(j)), 0.01);
      EXPECT_GE(count.elevation_m(i, j), 3.0);
      // Four points spread over a 0.25 m cell on a 5° slope: a centimetre of spread.
      EXPECT_LT(sigma.elevation_m(i, j), 0.02);
    }
  }
}

TEST(RefinedDem, ARaisedDemShowsItsBiasAndThePriorItsOwnError) {
  TempDir dir;
  const World w = TiltedPlane(dir, "prior: {post_m: 2, vertical_sigma_m: 0.2}");
  RefinedDem dem(w);
  dem.Add(OnTheSurface(w, 0.0, 0.1));
  const DemFigures f = dem.Write(dir / "dem.tif");
  ASSERT_EQ(f.posts, 256u);
  EXPECT_NEAR(f.bias_m, 0.1, 0.005);
  EXPECT_NEAR(f.rms_m, 0.1, 0.005);
  EXPECT_EQ(f.prior_posts, f.posts);
  EXPECT_GT(f.prior_rms_m, 0.1);  // 0.2 m of noise per post, interpolated
  EXPECT_LT(f.prior_rms_m, 0.3);
}

TEST(RefinedDem, TooFewPointsWriteNoFile) {
  TempDir dir;
  const World w = TiltedPlane(dir, "");
  RefinedDem dem(w);
  dem.Add({Eigen::Vector3d(1.0, 1.0, 0.0), Eigen::Vector3d(1.0, 1.0, 0.0)});  // 2 < dem_min_points (3)
  EXPECT_EQ(dem.Write(dir / "dem.tif").posts, 0u);
  EXPECT_FALSE(std::filesystem::exists(dir / "dem.tif"));
}

}  // namespace marssim::app
