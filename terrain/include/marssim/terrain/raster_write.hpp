#pragma once
// Writing georeferenced float32 rasters of several bands through GDAL: map
// products such as a refined DEM with its point count and spread.
#include <string>
#include <vector>

#include "marssim/terrain/height_grid.hpp"

namespace marssim::terrain {

/// One band: its description (GDAL's band description, which gdalinfo and
/// QGIS show) and its posts, row-major from the southern row as a HeightGrid
/// holds them. NaN posts are written as no-data (kNoDataValue).
struct RasterBand {
  std::string description;
  std::vector<float> posts;
};

/// Writes `width` × `height` posts placed by `georef` (post centres, and its
/// CRS when it has one), one float32 band each, with `driver` ("GTiff" by
/// default). An InputError names the path when GDAL cannot create or write
/// it, or when a band's size is not width × height.
void WriteRaster(const std::string& path, const GridGeoref& georef, int width, int height,
                 const std::vector<RasterBand>& bands, const std::string& driver = "GTiff");

}  // namespace marssim::terrain
