#include "marssim/terrain/dem_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "marssim/core/error.hpp"
#include "test_support.hpp"

namespace marssim::terrain {
namespace {

using marssim::testing::SharedDtmDir;
using marssim::testing::TempDir;

HeightGrid MarsPlane() {
  GridGeoref g{4598800.5, 1089500.5, 2.0, 2.0, CrsToWkt("IAU_2015:49910")};
  HeightGrid grid(20, 10, g, -2600.0);
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 20; ++i) grid.at(i, j) = 0.1f * i - 0.05f * j;
  grid.at(3, 4) = std::numeric_limits<float>::quiet_NaN();
  return grid;
}

std::string ErrorOf(const std::string& path) {
  try {
    LoadDem(path);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

class DemRoundTrip : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(DemRoundTrip, KeepsGeoreferenceValuesAndHoles) {
  TempDir dir;
  const std::string path = dir / ("plane." + GetParam().second);
  const HeightGrid a = MarsPlane();
  WriteDem(a, path, GetParam().first);
  const HeightGrid b = LoadDem(path);
  ASSERT_EQ(b.width(), a.width());
  ASSERT_EQ(b.height(), a.height());
  EXPECT_NEAR(b.georef().west_m, a.georef().west_m, 1e-6);
  EXPECT_NEAR(b.georef().south_m, a.georef().south_m, 1e-6);
  EXPECT_DOUBLE_EQ(b.georef().spacing_y_m, 2.0);
  EXPECT_NE(CrsName(b.georef().crs_wkt).find("Mars"), std::string::npos) << CrsName(b.georef().crs_wkt);
  EXPECT_FALSE(b.valid(3, 4));
  for (int j = 0; j < 10; ++j) {
    for (int i = 0; i < 20; ++i) {
      if (a.valid(i, j)) {
        EXPECT_NEAR(b.elevation_m(i, j), a.elevation_m(i, j), 1e-4);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, DemRoundTrip,
                         ::testing::Values(std::make_pair("GTiff", "tif"), std::make_pair("ISIS3", "cub"),
                                           std::make_pair("PDS4", "xml")));

TEST(LoadDem, RealIsis3CubeLoadsWithItsHoles) {
  const HeightGrid g = LoadDem(SharedDtmDir() + "/Ares4_Marth_Crater_3557E_126N_ngate_03_lowres.cub");
  EXPECT_EQ(g.width(), 8);
  EXPECT_EQ(g.height(), 23);
  const ElevationStats s = g.Stats();
  EXPECT_NEAR(s.min_m, -1884.1655, 1e-3);
  EXPECT_NEAR(s.max_m, -1324.1248, 1e-3);
  EXPECT_EQ(s.nodata_count, 76u);  // GDAL: 58.7 % of 184 posts valid
}

// One absurd post (1e30 in a GeoTIFF) used to become the datum's mean and move
// every elevation to about 1e18; now it is a hole, counted as no-data.
TEST(LoadDem, ImpossibleElevationsAreNoDataAndLeaveTheDatumAlone) {
  TempDir dir;
  HeightGrid a = MarsPlane();
  a.at(7, 2) = 1e30f;
  a.at(8, 2) = -5e4f;  // below any planet's lowest point, relative to −2600 m
  WriteDem(a, dir / "outlier.tif");
  const HeightGrid g = LoadDem(dir / "outlier.tif");
  EXPECT_NEAR(g.datum_m(), -2600.0, 1.0);
  EXPECT_TRUE(std::isnan(g.at(7, 2)));
  EXPECT_TRUE(std::isnan(g.at(8, 2)));
  const ElevationStats s = g.Stats();
  EXPECT_EQ(s.nodata_count, 3u);  // the two outliers and the plane's own hole
  EXPECT_LT(s.max_m, -2597.0);
  EXPECT_GT(s.min_m, -2602.0);
}

TEST(LoadDem, AllNoDataCubesAreRefused) {
  for (const char* f : {"Ares4_Marth_Crater_3557E_126N_ngate_03_lowres_sinusoidal.cub",
                        "DTM_Zumba_1m_forPDS_lowres.cub", "Polar_Crater_1_1m_ngate_edited2_forPDS_lowres.cub"}) {
    const std::string e = ErrorOf(SharedDtmDir() + "/" + f);
    EXPECT_NE(e.find("no valid post"), std::string::npos) << f << ": " << e;
  }
}

TEST(LoadDem, MissingFakeAndTruncatedFilesAreRefused) {
  TempDir dir;
  EXPECT_NE(ErrorOf(dir / "absent.tif").find("does not exist"), std::string::npos);
  marssim::testing::WriteFile(dir / "fake.tif", "this is not a TIFF\n");
  EXPECT_NE(ErrorOf(dir / "fake.tif").find("not a readable DEM"), std::string::npos);
  WriteDem(MarsPlane(), dir / "full.tif");
  const auto size = std::filesystem::file_size(dir / "full.tif");
  std::filesystem::copy_file(dir / "full.tif", dir / "cut.tif");
  std::filesystem::resize_file(dir / "cut.tif", size / 2);
  EXPECT_FALSE(ErrorOf(dir / "cut.tif").empty());
}

}  // namespace marssim::terrain

namespace marssim::terrain {

// Posts in degrees used to be taken as metres (0.1° posts reported as 0.1 m):
// a geographic DEM, or a geographic CRS asked for a generated one, is refused,
// naming the CRS and the fix.
TEST(LoadDem, GeographicDemsAreRefusedNamingTheCrsAndTheFix) {
  TempDir dir;
  GridGeoref g{77.5, 18.4, 0.1, 0.1,
               "GEOGCS[\"WGS 84\",DATUM[\"WGS_1984\",SPHEROID[\"WGS 84\",6378137,298.257223563]],"
               "PRIMEM[\"Greenwich\",0],UNIT[\"degree\",0.0174532925199433]]"};
  HeightGrid grid(8, 8, g, -2600.0);
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) grid.at(i, j) = 0.0f;
  WriteDem(grid, dir / "lonlat.tif");
  const std::string e = ErrorOf(dir / "lonlat.tif");
  EXPECT_NE(e.find("geographic coordinates (CRS 'WGS 84'"), std::string::npos) << e;
  EXPECT_NE(e.find("gdalwarp"), std::string::npos) << e;
  try {
    CrsToWkt("EPSG:4326");
    ADD_FAILURE() << "EPSG:4326 accepted";
  } catch (const core::InputError& x) {
    EXPECT_NE(std::string(x.what()).find("is geographic"), std::string::npos) << x.what();
  }
}

}  // namespace marssim::terrain
