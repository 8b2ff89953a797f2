#include "marssim/terrain/raster_write.hpp"

#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "marssim/core/error.hpp"
#include "marssim/terrain/dem_io.hpp"
#include "test_support.hpp"

namespace marssim::terrain {
namespace {

using marssim::testing::TempDir;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// 3 columns, 2 rows from the south: elevation, and a count band.
std::vector<RasterBand> TwoBands() {
  return {{"elevation", {-2600.0f, -2600.5f, kNaN, -2601.0f, -2601.5f, -2602.0f}},
          {"point_count", {4, 5, 0, 7, 8, 9}}};
}

}  // namespace

TEST(WriteRaster, KeepsBandsDescriptionsRowOrderGeoreferenceAndHoles) {
  TempDir dir;
  const std::string path = dir / "product.tif";
  const GridGeoref g{1000.0, 2000.0, 0.25, 0.25, CrsToWkt("IAU_2015:49910")};
  WriteRaster(path, g, 3, 2, TwoBands());

  const HeightGrid elevation = LoadDem(path, 1), count = LoadDem(path, 2);
  ASSERT_EQ(elevation.width(), 3);
  ASSERT_EQ(elevation.height(), 2);
  EXPECT_NEAR(elevation.georef().west_m, 1000.0, 1e-9);
  EXPECT_NEAR(elevation.georef().south_m, 2000.0, 1e-9);
  EXPECT_NE(CrsName(elevation.georef().crs_wkt).find("Mars"), std::string::npos);
  EXPECT_NEAR(elevation.elevation_m(1, 0), -2600.5, 1e-3);  // row 0 is the south row
  EXPECT_NEAR(elevation.elevation_m(2, 1), -2602.0, 1e-3);
  EXPECT_FALSE(elevation.valid(2, 0));
  EXPECT_NEAR(count.elevation_m(0, 1), 7.0, 1e-4);

  GDALAllRegister();
  std::unique_ptr<GDALDataset> ds(static_cast<GDALDataset*>(GDALOpen(path.c_str(), GA_ReadOnly)));
  ASSERT_TRUE(ds);
  ASSERT_EQ(ds->GetRasterCount(), 2);
  EXPECT_STREQ(ds->GetRasterBand(1)->GetDescription(), "elevation");
  EXPECT_STREQ(ds->GetRasterBand(2)->GetDescription(), "point_count");
  EXPECT_EQ(ds->GetRasterBand(2)->GetRasterDataType(), GDT_Float32);
}

TEST(WriteRaster, ABandOfTheWrongSizeNamesThePathAndTheBand) {
  TempDir dir;
  std::vector<RasterBand> bands = TwoBands();
  bands[1].posts.pop_back();
  try {
    WriteRaster(dir / "bad.tif", GridGeoref{}, 3, 2, bands);
    FAIL() << "expected an InputError";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.tif"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("point_count"), std::string::npos) << e.what();
  }
}

}  // namespace marssim::terrain
