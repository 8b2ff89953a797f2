// Writing height grids as DEMs through GDAL (GeoTIFF, ISIS3, PDS4, ...).
#include <algorithm>
#include <cmath>
#include <vector>

#include "gdal_handle.hpp"
#include "marssim/core/error.hpp"
#include "marssim/terrain/dem_io.hpp"
#include "marssim/terrain/raster_write.hpp"

namespace marssim::terrain {

using core::InputError;

namespace {

/// A new float32 dataset of `bands` bands, north up, placed by `g` (post
/// centres) with its CRS, every band's no-data value set.
DatasetPtr CreateNorthUp(const std::string& path, const std::string& driver_name, const GridGeoref& g, int w, int h,
                         int bands) {
  InitGdal();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName(driver_name.c_str());
  if (!driver) throw InputError("GDAL driver '" + driver_name + "' is not available");
  if (driver_name == "ISIS3" && g.spacing_x_m != g.spacing_y_m) {
    throw InputError(path + ": ISIS3 cubes need square posts, got " + std::to_string(g.spacing_x_m) + " x " +
                     std::to_string(g.spacing_y_m) + " m");
  }
  CPLErrorReset();
  DatasetPtr ds(driver->Create(path.c_str(), w, h, bands, GDT_Float32, nullptr));
  if (!ds) throw InputError(path + ": cannot create (" + LastGdalError() + ")");
  double gt[6] = {g.west_m - 0.5 * g.spacing_x_m, g.spacing_x_m, 0.0,
                  g.south_m + (h - 0.5) * g.spacing_y_m, 0.0, -g.spacing_y_m};
  // Projection first: the ISIS3 driver writes its Mapping group from both.
  if (!g.crs_wkt.empty()) ds->SetProjection(g.crs_wkt.c_str());
  ds->SetGeoTransform(gt);
  for (int b = 1; b <= bands; ++b) ds->GetRasterBand(b)->SetNoDataValue(kNoDataValue);
  return ds;
}

/// Writes `n` rows of `w` floats from `rows`, starting at raster row `r0` (north first).
void WriteRows(GDALRasterBand* band, const std::string& path, int r0, int n, int w, float* rows) {
  if (band->RasterIO(GF_Write, 0, r0, w, n, rows, w, n, GDT_Float32, 0, 0) != CE_None) {
    throw InputError(path + ": cannot write rows " + std::to_string(r0) + " to " + std::to_string(r0 + n - 1) + " (" +
                     LastGdalError() + ")");
  }
}

}  // namespace

void WriteDem(const HeightGrid& grid, const std::string& path, const std::string& driver_name,
              const std::optional<MapRect>& within) {
  // The posts to write: columns [i0, i0 + w), grid rows [j0, j0 + h).
  int i0 = 0, j0 = 0, w = grid.width(), h = grid.height();
  if (within) {
    const GridGeoref& full = grid.georef();
    auto first = [](double edge, double origin, double step, int n) {
      return std::clamp(static_cast<int>(std::ceil((edge - origin) / step - 1e-9)), 0, n - 2);
    };
    auto last = [](double edge, double origin, double step, int n) {
      return std::clamp(static_cast<int>(std::floor((edge - origin) / step + 1e-9)), 1, n - 1);
    };
    i0 = first(within->west_m, full.west_m, full.spacing_x_m, grid.width());
    j0 = first(within->south_m, full.south_m, full.spacing_y_m, grid.height());
    w = std::max(2, last(within->east_m, full.west_m, full.spacing_x_m, grid.width()) - i0 + 1);
    h = std::max(2, last(within->north_m, full.south_m, full.spacing_y_m, grid.height()) - j0 + 1);
    w = std::min(w, grid.width() - i0);
    h = std::min(h, grid.height() - j0);
  }
  GridGeoref g = grid.georef();
  g.west_m += i0 * g.spacing_x_m;
  g.south_m += j0 * g.spacing_y_m;
  DatasetPtr ds = CreateNorthUp(path, driver_name, g, w, h, 1);
  GDALRasterBand* band = ds->GetRasterBand(1);
  // Strips of rows, north first: no full-size copy of the grid.
  const int strip = std::max(1, (1 << 22) / w);
  std::vector<float> rows(static_cast<std::size_t>(w) * std::min(strip, h));
  for (int r0 = 0; r0 < h; r0 += strip) {
    const int n = std::min(strip, h - r0);
    for (int r = 0; r < n; ++r) {
      const int j = j0 + h - 1 - (r0 + r);
      for (int k = 0; k < w; ++k) {
        const int i = i0 + k;
        rows[static_cast<std::size_t>(r) * w + k] =
            grid.valid(i, j) ? static_cast<float>(grid.elevation_m(i, j)) : static_cast<float>(kNoDataValue);
      }
    }
    WriteRows(band, path, r0, n, w, rows.data());
  }
}

void WriteRaster(const std::string& path, const GridGeoref& georef, int width, int height,
                 const std::vector<RasterBand>& bands, const std::string& driver) {
  const std::size_t posts = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  for (const RasterBand& b : bands) {
    if (width < 1 || height < 1 || b.posts.size() != posts) {
      throw InputError(path + ": band '" + b.description + "' has " + std::to_string(b.posts.size()) +
                       " posts, expected " + std::to_string(width) + " x " + std::to_string(height));
    }
  }
  DatasetPtr ds = CreateNorthUp(path, driver, georef, width, height, static_cast<int>(bands.size()));
  std::vector<float> row(static_cast<std::size_t>(width));
  for (std::size_t b = 0; b < bands.size(); ++b) {
    GDALRasterBand* band = ds->GetRasterBand(static_cast<int>(b) + 1);
    band->SetDescription(bands[b].description.c_str());
    for (int r = 0; r < height; ++r) {  // raster row r is post row height − 1 − r
      const float* source = bands[b].posts.data() + static_cast<std::size_t>(height - 1 - r) * width;
      for (int k = 0; k < width; ++k) row[k] = source[k] == source[k] ? source[k] : static_cast<float>(kNoDataValue);
      WriteRows(band, path, r, 1, width, row.data());
    }
  }
}

}  // namespace marssim::terrain
