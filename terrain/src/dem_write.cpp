// Writing height grids as DEMs through GDAL (GeoTIFF, ISIS3, PDS4, ...).
#include <algorithm>
#include <cmath>
#include <vector>

#include "gdal_handle.hpp"
#include "marssim/core/error.hpp"
#include "marssim/terrain/dem_io.hpp"

namespace marssim::terrain {

using core::InputError;

void WriteDem(const HeightGrid& grid, const std::string& path, const std::string& driver_name,
              const std::optional<MapRect>& within) {
  InitGdal();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName(driver_name.c_str());
  if (!driver) throw InputError("GDAL driver '" + driver_name + "' is not available");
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
  if (driver_name == "ISIS3" && g.spacing_x_m != g.spacing_y_m) {
    throw InputError(path + ": ISIS3 cubes need square posts, got " + std::to_string(g.spacing_x_m) + " x " +
                     std::to_string(g.spacing_y_m) + " m");
  }
  CPLErrorReset();
  DatasetPtr ds(driver->Create(path.c_str(), w, h, 1, GDT_Float32, nullptr));
  if (!ds) throw InputError(path + ": cannot create (" + LastGdalError() + ")");
  double gt[6] = {g.west_m - 0.5 * g.spacing_x_m, g.spacing_x_m, 0.0,
                  g.south_m + (h - 0.5) * g.spacing_y_m, 0.0, -g.spacing_y_m};
  // Projection first: the ISIS3 driver writes its Mapping group from both.
  if (!g.crs_wkt.empty()) ds->SetProjection(g.crs_wkt.c_str());
  ds->SetGeoTransform(gt);
  GDALRasterBand* band = ds->GetRasterBand(1);
  band->SetNoDataValue(kNoDataValue);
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
    if (band->RasterIO(GF_Write, 0, r0, w, n, rows.data(), w, n, GDT_Float32, 0, 0) != CE_None) {
      throw InputError(path + ": cannot write rows " + std::to_string(r0) + " to " + std::to_string(r0 + n - 1) + " (" +
                       LastGdalError() + ")");
    }
  }
}

}  // namespace marssim::terrain
