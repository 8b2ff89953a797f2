#include "marssim/terrain/dem_io.hpp"

#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <filesystem>
#include <fstream>

#include "marssim/core/error.hpp"
#include "marssim/terrain/procedural.hpp"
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

// The streaming statistics see the posts LoadDem sees, and give the same
// figures with one worker thread as with several (chunk sums in row order).
TEST(DemStatistics, AgreesWithTheLoadedGridWithAnyThreadCount) {
  TempDir dir;
  terrain::TerrainGeneration c;
  c.size_x_m = 200;
  c.size_y_m = 600;  // 1201 rows: three chunks of rows
  c.resolution_m = 0.5;
  HeightGrid a = terrain::GenerateTerrain(c);
  a.at(3, 1000) = std::numeric_limits<float>::quiet_NaN();
  a.at(4, 20) = 1e30f;
  WriteDem(a, dir / "g.tif");
  const ElevationStats loaded = LoadDem(dir / "g.tif").Stats();
  std::vector<ElevationStats> streamed;
  for (const char* threads : {"1", "2", "3"}) {
    setenv("MARSSIM_THREADS", threads, 1);
    streamed.push_back(DemStatistics(dir / "g.tif"));
  }
  unsetenv("MARSSIM_THREADS");
  EXPECT_EQ(streamed[0].nodata_count, 2u);
  EXPECT_EQ(streamed[0].nodata_count, loaded.nodata_count);
  EXPECT_EQ(streamed[0].valid_count, loaded.valid_count);
  EXPECT_NEAR(streamed[0].min_m, loaded.min_m, 1e-3);
  EXPECT_NEAR(streamed[0].max_m, loaded.max_m, 1e-3);
  EXPECT_NEAR(streamed[0].mean_m, loaded.mean_m, 1e-6);
  for (const ElevationStats& s : streamed) {
    EXPECT_EQ(s.min_m, streamed[0].min_m);
    EXPECT_EQ(s.max_m, streamed[0].max_m);
    EXPECT_EQ(s.mean_m, streamed[0].mean_m);  // bit for bit
  }
  const ElevationStats cube = DemStatistics(SharedDtmDir() + "/Ares4_Marth_Crater_3557E_126N_ngate_03_lowres.cub");
  EXPECT_NEAR(cube.min_m, -1884.1655, 1e-3);
  EXPECT_EQ(cube.nodata_count, 76u);
  try {
    DemStatistics(SharedDtmDir() + "/DTM_Zumba_1m_forPDS_lowres.cub");
    ADD_FAILURE() << "an all-no-data cube gave statistics";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no valid post"), std::string::npos) << e.what();
  }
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

namespace marssim::terrain {
namespace {

/// A GeoTIFF of `type` (with a scale and offset when given), written through GDAL.
void WriteTyped(const std::string& path, GDALDataType type, const std::vector<double>& values, int w, int h,
                double scale = 1.0, double offset = 0.0, char** options = nullptr) {
  GDALAllRegister();
  GDALDataset* ds = GetGDALDriverManager()->GetDriverByName("GTiff")->Create(path.c_str(), w, h, 1, type, options);
  ASSERT_NE(ds, nullptr);
  double gt[6] = {1000.0, 1.0, 0, 2000.0, 0, -1.0};
  ds->SetGeoTransform(gt);
  ds->SetProjection(CrsToWkt("IAU_2015:49910").c_str());
  GDALRasterBand* band = ds->GetRasterBand(1);
  if (scale != 1.0 || offset != 0.0) {
    band->SetScale(scale);
    band->SetOffset(offset);
  }
  std::vector<double> v = values;
  ASSERT_EQ(band->RasterIO(GF_Write, 0, 0, w, h, v.data(), w, h, GDT_Float64, 0, 0), CE_None);
  GDALClose(ds);
}

}  // namespace

// The grid keeps heights relative to the datum in float32. Float32 sources are
// read straight into that buffer; float64 and scaled sources are read twice so
// that each height is rounded once, relative to the datum, keeping their precision.
TEST(LoadDem, Float64AndScaledSourcesKeepTheirPrecisionRelativeToTheDatum) {
  TempDir dir;
  std::vector<double> v(4 * 3);
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = -2600.0 + 0.123456789 * static_cast<double>(k);
  WriteTyped(dir / "f64.tif", GDT_Float64, v, 4, 3);
  const HeightGrid g = LoadDem(dir / "f64.tif");
  const double datum = g.datum_m();
  EXPECT_EQ(datum, std::round(-2600.0 + 0.123456789 * 5.5));
  for (int r = 0; r < 3; ++r) {
    for (int i = 0; i < 4; ++i) {  // file row r is grid row 2 - r (north up)
      EXPECT_EQ(g.at(i, 2 - r), static_cast<float>(v[static_cast<std::size_t>(r) * 4 + i] - datum)) << r << "," << i;
    }
  }
  std::vector<double> counts(4 * 3);
  for (std::size_t k = 0; k < counts.size(); ++k) counts[k] = 1000.0 + 7.0 * static_cast<double>(k);
  WriteTyped(dir / "i16.tif", GDT_Int16, counts, 4, 3, 0.01, -3000.0);
  const HeightGrid s = LoadDem(dir / "i16.tif");
  EXPECT_EQ(s.at(1, 2), static_cast<float>(counts[1] * 0.01 - 3000.0 - s.datum_m()));
}

// A header may claim more posts than memory holds: refused, naming both sizes,
// before anything is allocated.
TEST(LoadDem, ADemTooLargeForMemoryIsRefusedNamingItsSizeAndTheLimit) {
  TempDir dir;
  WriteDem(MarsPlane(), dir / "plane.tif");
  DemLimits limits;
  limits.max_posts = 100;
  try {
    LoadDem(dir / "plane.tif", 1, limits);
    ADD_FAILURE() << "200 posts loaded against a limit of 100";
  } catch (const core::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("20 x 10 posts"), std::string::npos) << m;
    EXPECT_NE(m.find("GB allowed"), std::string::npos) << m;
  }
}

// Blocks that fail to read midway (here: a deflate stream cut short) name the
// file and the rows and block row that failed.
TEST(LoadDem, BlocksThatFailToReadNameTheFileAndTheBlock) {
  TempDir dir;
  std::vector<double> v(64 * 64);
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = -2600.0 + std::sin(0.37 * static_cast<double>(k)) * 50.0;
  const char* options[] = {"COMPRESS=DEFLATE", "BLOCKYSIZE=8", nullptr};
  WriteTyped(dir / "strips.tif", GDT_Float32, v, 64, 64, 1.0, 0.0, const_cast<char**>(options));
  // Overwrite the middle of the file, which holds the strips' compressed data.
  std::string bytes = marssim::testing::ReadFile(dir / "strips.tif");
  for (std::size_t k = bytes.size() / 2; k < bytes.size() / 2 + 64; ++k) bytes[k] = '\x55';
  marssim::testing::WriteFile(dir / "strips.tif", bytes);
  const std::string e = ErrorOf(dir / "strips.tif");
  EXPECT_NE(e.find("strips.tif: cannot read rows"), std::string::npos) << e;
  EXPECT_NE(e.find("block row"), std::string::npos) << e;
}

}  // namespace marssim::terrain

namespace marssim::terrain {

// A crop reads only the posts under its window (with one post of margin):
// they hold the same elevations as the whole DEM there, and only they count
// against the memory limit.
TEST(LoadDem, ACoveringWindowReadsOnlyThePostsUnderIt) {
  TempDir dir;
  const HeightGrid whole = MarsPlane();  // posts every 2 m from (4598800.5, 1089500.5) to (4598838.5, 1089518.5)
  WriteDem(whole, dir / "plane.tif");
  const MapRect rect{4598810.0, 1089504.0, 4598818.0, 1089510.0};
  DemLimits limits;
  limits.max_posts = 100;  // the whole DEM (200 posts) would be refused
  const HeightGrid part = LoadDem(dir / "plane.tif", 1, limits, nullptr, rect);
  EXPECT_LT(part.width() * part.height(), 100);
  EXPECT_LE(part.georef().west_m, rect.west_m - 2.0);  // one post of margin
  EXPECT_GE(part.east_edge_m(), rect.east_m + 2.0);
  EXPECT_LE(part.georef().south_m, rect.south_m - 2.0);
  EXPECT_GE(part.north_edge_m(), rect.north_m + 2.0);
  const HeightGrid full = LoadDem(dir / "plane.tif");
  for (int j = 0; j < part.height(); ++j) {
    for (int i = 0; i < part.width(); ++i) {
      const auto a = part.ElevationAt(part.east_m(i), part.north_m(j));
      const auto b = full.ElevationAt(part.east_m(i), part.north_m(j));
      ASSERT_EQ(a.has_value(), b.has_value()) << i << " " << j;
      if (a) {
        EXPECT_NEAR(*a, *b, 1e-3) << i << " " << j;
      }
    }
  }
}

TEST(LoadDem, ACoveringWindowThatLeavesTheDemNamesBothExtents) {
  TempDir dir;
  WriteDem(MarsPlane(), dir / "plane.tif");
  try {
    LoadDem(dir / "plane.tif", 1, DemLimits{}, nullptr, MapRect{4598790.0, 1089504.0, 4598818.0, 1089510.0});
    ADD_FAILURE() << "a window west of the DEM loaded";
  } catch (const core::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("leaves the DEM, whose posts span [4598800.5, 1089500.5, 4598838.5, 1089518.5]"), std::string::npos)
        << m;
  }
}

// A run writes only the region its vehicles reached: the posts inside the
// rectangle, with their georeference, and nothing copied.
TEST(WriteDem, WithinARectangleWritesOnlyThePostsInsideIt) {
  TempDir dir;
  const HeightGrid whole = MarsPlane();
  WriteDem(whole, dir / "part.tif", "GTiff", MapRect{4598806.0, 1089503.0, 4598816.9, 1089511.0});
  const HeightGrid part = LoadDem(dir / "part.tif");
  EXPECT_EQ(part.width(), 6);   // posts 3 … 8 of the whole: 4598806.5 … 4598816.5
  EXPECT_EQ(part.height(), 4);  // posts 2 … 5: 1089504.5 … 1089510.5
  EXPECT_DOUBLE_EQ(part.georef().west_m, 4598806.5);
  EXPECT_DOUBLE_EQ(part.georef().south_m, 1089504.5);
  for (int j = 0; j < part.height(); ++j) {
    for (int i = 0; i < part.width(); ++i) {
      ASSERT_EQ(part.valid(i, j), whole.valid(i + 3, j + 2)) << i << " " << j;  // the hole (3, 4) comes along
      if (part.valid(i, j)) {
        EXPECT_NEAR(part.elevation_m(i, j), whole.elevation_m(i + 3, j + 2), 1e-3);
      }
    }
  }
  // A rectangle off the grid still writes a valid DEM: the 2 x 2 posts at its nearest corner.
  WriteDem(whole, dir / "corner.tif", "GTiff", MapRect{4599000.0, 1089600.0, 4599100.0, 1089700.0});
  EXPECT_EQ(LoadDem(dir / "corner.tif").width(), 2);
}

}  // namespace marssim::terrain
