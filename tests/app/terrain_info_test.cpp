// `marssim terrain info` against GDAL itself on the real HiRISE-derived cubes.
#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <ogr_spatialref.h>

#include "test_support.hpp"

namespace marssim::app {

using marssim::testing::RunMarssim;
using marssim::testing::SharedDtmDir;

class TerrainInfoOnRealCubes : public ::testing::TestWithParam<std::string> {};

TEST_P(TerrainInfoOnRealCubes, AgreesWithGdal) {
  const std::string path = SharedDtmDir() + "/" + GetParam();
  const auto r = RunMarssim({"terrain", "info", path});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);

  GDALAllRegister();
  GDALDataset* ds = static_cast<GDALDataset*>(GDALOpen(path.c_str(), GA_ReadOnly));
  ASSERT_NE(ds, nullptr);
  double gt[6];
  ASSERT_EQ(ds->GetGeoTransform(gt), CE_None);
  double minmax[2];
  ASSERT_EQ(GDALComputeRasterMinMax(ds->GetRasterBand(1), FALSE, minmax), CE_None);
  EXPECT_EQ(j["width"], ds->GetRasterXSize());
  EXPECT_EQ(j["height"], ds->GetRasterYSize());
  EXPECT_DOUBLE_EQ(j["post_spacing_m"][0].get<double>(), gt[1]);
  EXPECT_DOUBLE_EQ(j["post_spacing_m"][1].get<double>(), -gt[5]);
  EXPECT_NEAR(j["origin"][0].get<double>(), gt[0], 1e-6);
  EXPECT_NEAR(j["origin"][1].get<double>(), gt[3], 1e-6);
  EXPECT_NEAR(j["elevation_min_m"].get<double>(), minmax[0], 1e-3);
  EXPECT_NEAR(j["elevation_max_m"].get<double>(), minmax[1], 1e-3);
  EXPECT_EQ(j["crs"], ds->GetSpatialRef()->GetName());
  EXPECT_EQ(j["bands"], ds->GetRasterCount());
  EXPECT_EQ(j["driver"], ds->GetDriver()->GetDescription());
  EXPECT_EQ(j["crs_geographic"], false);
  EXPECT_EQ(j["usable"], true);
  GDALClose(ds);
}

INSTANTIATE_TEST_SUITE_P(Cubes, TerrainInfoOnRealCubes,
                         ::testing::Values("Ares4_Marth_Crater_3557E_126N_ngate_03_lowres.cub", "DTM_2Bands_cropped.cub"));

TEST(TerrainInfo, AllNoDataCubeIsRefusedWithOneLine) {
  const auto r = RunMarssim({"terrain", "info", SharedDtmDir() + "/Polar_Crater_1_1m_ngate_edited2_forPDS_lowres.cub"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(marssim::testing::LineCount(r.err), 1);
  EXPECT_NE(r.err.find("no valid post"), std::string::npos) << r.err;
}

// A DEM in degrees is described, not refused: its bands, its CRS, that the CRS
// is geographic, and why marssim cannot run on it (with the fix).
TEST(TerrainInfo, GeographicDemIsDescribedWithTheReasonItIsUnusable) {
  marssim::testing::TempDir dir;
  GDALAllRegister();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  GDALDataset* ds = driver->Create((dir / "lonlat.tif").c_str(), 4, 4, 2, GDT_Float32, nullptr);
  double gt[6] = {77.5, 0.1, 0, 18.4, 0, -0.1};
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.SetWellKnownGeogCS("WGS84");
  ds->SetSpatialRef(&srs);
  GDALClose(ds);
  const auto r = RunMarssim({"terrain", "info", dir / "lonlat.tif"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["bands"], 2);
  EXPECT_EQ(j["driver"], "GTiff");
  EXPECT_EQ(j["crs_geographic"], true);
  EXPECT_EQ(j["usable"], false);
  EXPECT_NE(j["problem"].get<std::string>().find("gdalwarp"), std::string::npos) << r.out;
  EXPECT_FALSE(j.contains("post_spacing_m"));
}

}  // namespace marssim::app
