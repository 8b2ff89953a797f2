#include "marssim/terrain/dem_io.hpp"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <vector>

#include "marssim/core/error.hpp"
#include "marssim/core/parallel.hpp"
#include "marssim/terrain/procedural.hpp"
#include "gdal_handle.hpp"

namespace marssim::terrain {
namespace {

using core::InputError;

bool IsNoData(double v, bool has_nodata, double nodata) {
  // ISIS3 and PDS special pixels (NULL, LRS, LIS, HIS, HRS) all lie below -1e30.
  return !std::isfinite(v) || (has_nodata && v == nodata) || v < -1e30;
}

DatasetPtr OpenDem(const std::string& path) {
  InitGdal();
  VSIStatBufL stat;
  if (VSIStatL(path.c_str(), &stat) != 0) throw InputError(path + ": DEM file does not exist");
  if (VSI_ISDIR(stat.st_mode)) throw InputError(path + ": is a folder, expected a DEM file");
  CPLErrorReset();
  DatasetPtr ds(static_cast<GDALDataset*>(
      GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
  if (!ds) {
    const char* msg = CPLGetLastErrorMsg();
    throw InputError(path + ": not a readable DEM (" +
                     (msg && *msg ? std::string(msg) : std::string("no raster format GDAL reads matches its content")) +
                     ")");
  }
  return ds;
}

DemHeader HeaderOf(GDALDataset& ds) {
  DemHeader h;
  h.driver = ds.GetDriver() ? ds.GetDriver()->GetDescription() : "unknown";
  h.width = ds.GetRasterXSize();
  h.height = ds.GetRasterYSize();
  h.bands = ds.GetRasterCount();
  h.has_geotransform = ds.GetGeoTransform(h.geotransform) == CE_None;
  const char* wkt = ds.GetProjectionRef();
  h.crs_wkt = wkt ? wkt : "";
  OGRSpatialReference srs;
  h.crs_geographic = !h.crs_wkt.empty() && srs.importFromWkt(h.crs_wkt.c_str()) == OGRERR_NONE && srs.IsGeographic();
  return h;
}

/// How a band's raw samples become elevations [m]: no-data, ISIS3/PDS special
/// pixels, scale and offset, and the planetary range (anything outside is no-data).
struct PostRules {
  explicit PostRules(GDALRasterBand& band) {
    int has = 0;
    nodata = band.GetNoDataValue(&has);
    has_nodata = has != 0;
    const double s = band.GetScale(&has);
    scale = has ? s : 1.0;
    const double o = band.GetOffset(&has);
    offset = has ? o : 0.0;
  }
  /// The elevation of a raw sample, or NaN for a hole.
  double Elevation(double raw) const {
    if (IsNoData(raw, has_nodata, nodata)) return std::numeric_limits<double>::quiet_NaN();
    const double v = raw * scale + offset;
    if (!(v >= kLowestElevation_m && v <= kHighestElevation_m)) return std::numeric_limits<double>::quiet_NaN();
    return v;
  }
  bool has_nodata = false;
  double nodata = 0.0, scale = 1.0, offset = 0.0;
};

/// Posts in file order: columns [x0, x0 + width), rows [y0, y0 + height) as stored.
struct DemWindow {
  int x0 = 0, y0 = 0, width = 0, height = 0;
};

/// Whether every sample of the band is a float32 exactly: then strips are read
/// as float32, half the bytes of float64 to convert and to walk.
bool SamplesFitFloat(GDALRasterBand& band) {
  const GDALDataType type = band.GetRasterDataType();
  return type == GDT_Float32 || type == GDT_Byte || type == GDT_Int16 || type == GDT_UInt16;
}

/// Calls row(r, samples) for every row r of the window in order (r from 0),
/// reading strips of whole blocks (about 32 MB) as Sample (float or double):
/// memory stays bounded whatever the DEM's size. `progress` (optional) hears
/// from + span · (rows read / rows) after each strip.
template <typename Sample, typename RowFn>
void ForEachStrip(const std::string& path, GDALRasterBand& band, const DemWindow& win, RowFn row,
                  const std::function<void(double)>& progress, double from, double span) {
  const int w = win.width, h = win.height;
  int block_x = 0, block_y = 0;
  band.GetBlockSize(&block_x, &block_y);
  const int rows_per_32mb = std::max(1, (1 << 22) / w);
  const int strip = std::max(1, block_y) * std::max(1, rows_per_32mb / std::max(1, block_y));
  std::vector<Sample> buffer(static_cast<std::size_t>(w) * std::min(strip, h));
  const GDALDataType type = sizeof(Sample) == 4 ? GDT_Float32 : GDT_Float64;
  for (int r0 = 0; r0 < h; r0 += strip) {
    const int n = std::min(strip, h - r0);
    CPLErrorReset();
    const int first = win.y0 + r0;
    if (band.RasterIO(GF_Read, win.x0, first, w, n, buffer.data(), w, n, type, 0, 0) != CE_None) {
      throw InputError(path + ": cannot read rows " + std::to_string(first) + " to " + std::to_string(first + n - 1) +
                       " (block row " + std::to_string(first / std::max(1, block_y)) + " of " + std::to_string(block_x) +
                       " x " + std::to_string(block_y) + " blocks): " + LastGdalError());
    }
    for (int r = 0; r < n; ++r) row(r0 + r, buffer.data() + static_cast<std::size_t>(r) * w);
    if (progress) progress(from + span * static_cast<double>(r0 + n) / h);
  }
}

// Everything a header can get wrong, refused before a post is read.
/// The posts whose cells cover `rect` with one post of margin, clamped to the
/// DEM; an InputError when `rect` leaves the DEM's posts. Needs a geotransform
/// with positive x spacing and non-zero y spacing.
DemWindow WindowCovering(const DemHeader& header, const MapRect& rect) {
  const double* gt = header.geotransform;
  const int W = header.width, H = header.height;
  const double y_first = gt[3] + 0.5 * gt[5], y_last = gt[3] + (H - 0.5) * gt[5];
  CheckWindowInside(rect.west_m, rect.south_m, rect.east_m, rect.north_m,
                    MapRect{gt[0] + 0.5 * gt[1], std::min(y_first, y_last), gt[0] + (W - 0.5) * gt[1],
                            std::max(y_first, y_last)});
  // Fractional post indices of the rectangle's edges (post k's centre is at index k).
  const double i0 = (rect.west_m - gt[0]) / gt[1] - 0.5, i1 = (rect.east_m - gt[0]) / gt[1] - 0.5;
  const double ra = (rect.north_m - gt[3]) / gt[5] - 0.5, rb = (rect.south_m - gt[3]) / gt[5] - 0.5;
  auto clamp = [](double v, int n) { return std::clamp(static_cast<int>(v), 0, n - 1); };
  const int x0 = clamp(std::floor(i0) - 1, W), x1 = clamp(std::ceil(i1) + 1, W);
  const int y0 = clamp(std::floor(std::min(ra, rb)) - 1, H), y1 = clamp(std::ceil(std::max(ra, rb)) + 1, H);
  return DemWindow{x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

void ValidateHeader(const std::string& path, GDALDataset& ds, const DemHeader& header, int band_index,
                    const DemLimits& limits, std::int64_t posts_to_read) {
  if (band_index < 1 || band_index > header.bands) {
    throw InputError(path + ": has " + std::to_string(header.bands) + " band(s), band " +
                     std::to_string(band_index) + " requested");
  }
  const int w = header.width;
  const int h = header.height;
  if (w < 2 || h < 2) throw InputError(path + ": a DEM needs at least 2 x 2 posts");
  if (posts_to_read > limits.max_posts) {
    std::ostringstream m;
    m.precision(3);
    const bool whole = posts_to_read == static_cast<std::int64_t>(w) * h;
    m << path << ": ";
    if (!whole) m << "the crop window's " << posts_to_read << " of ";
    m << "its " << w << " x " << h << " posts need about " << static_cast<double>(posts_to_read) * DemLimits::kRunBytesPerPost / 1e9
      << " GB in a run, more than the " << static_cast<double>(limits.max_posts) * DemLimits::kRunBytesPerPost / 1e9
      << " GB allowed (physical memory); " << (whole ? "crop it (terrain.crop_m)" : "crop less");
    throw InputError(m.str());
  }
  // GDAL reads whole blocks: a header may claim one block of gigabytes for a few posts.
  int block_x = 0, block_y = 0;
  GDALRasterBand* band = ds.GetRasterBand(band_index);
  band->GetBlockSize(&block_x, &block_y);
  const double block_bytes = static_cast<double>(block_x) * block_y * GDALGetDataTypeSizeBytes(band->GetRasterDataType()) *
                             std::max(1, header.bands);  // pixel-interleaved files read every band's samples
  const double budget_bytes = static_cast<double>(limits.max_posts) * DemLimits::kRunBytesPerPost;
  if (block_bytes > budget_bytes) {
    std::ostringstream m;
    m.precision(3);
    m << path << ": its " << block_x << " x " << block_y << " blocks need " << block_bytes / 1e9
      << " GB each, more than the " << budget_bytes / 1e9 << " GB allowed (physical memory)";
    throw InputError(m.str());
  }
  if (!header.has_geotransform) throw InputError(path + ": DEM has no geotransform");
  const double* gt = header.geotransform;
  for (int k = 0; k < 6; ++k) {
    if (!std::isfinite(gt[k])) throw InputError(path + ": the geotransform has a value that is not finite");
  }
  if (gt[2] != 0.0 || gt[4] != 0.0) throw InputError(path + ": rotated DEMs are not supported");
  if (gt[1] <= 0.0 || gt[5] == 0.0) throw InputError(path + ": invalid post spacing in geotransform");
  if (header.crs_geographic) {
    // Posts in degrees would be taken as metres: 0.1° posts as 0.1 m, 1° of travel as 1 m.
    throw InputError(path + ": the DEM is in geographic coordinates (CRS '" + CrsName(header.crs_wkt) +
                     "', posts in degrees); marssim needs a projected CRS in metres: reproject it first, e.g. "
                     "gdalwarp -t_srs IAU_2015:49910 (Mars equirectangular) or to a UTM zone (Earth)");
  }
}

}  // namespace

DemHeader ReadDemHeader(const std::string& path) { return HeaderOf(*OpenDem(path)); }

ElevationStats DemStatistics(const std::string& path, int band_index) {
  DemHeader header;
  {
    const DatasetPtr ds = OpenDem(path);
    header = HeaderOf(*ds);
    ValidateHeader(path, *ds, header, band_index, DemLimits{}, /*posts_to_read=*/0);
  }
  struct Partial {
    double min = std::numeric_limits<double>::infinity(), max = -std::numeric_limits<double>::infinity(), sum = 0.0;
    std::size_t valid = 0, holes = 0;
  };
  constexpr int kChunkRows = 512;
  const int chunks = (header.height + kChunkRows - 1) / kChunkRows;
  std::vector<Partial> parts(static_cast<std::size_t>(chunks));
  const int workers = std::max(1, std::min(core::WorkerCount(), chunks));
  core::ParallelFor(static_cast<std::size_t>(workers), [&](std::size_t worker) {
    const DatasetPtr ds = OpenDem(path);  // a GDAL handle is not shared between threads
    GDALRasterBand& band = *ds->GetRasterBand(band_index);
    const PostRules rules(band);
    for (int c = static_cast<int>(worker); c < chunks; c += workers) {
      const DemWindow win{0, c * kChunkRows, header.width, std::min(kChunkRows, header.height - c * kChunkRows)};
      Partial& p = parts[static_cast<std::size_t>(c)];
      auto add_row = [&](int, const auto* posts) {
        for (int i = 0; i < header.width; ++i) {
          const double v = rules.Elevation(posts[i]);
          if (v != v) {
            ++p.holes;
            continue;
          }
          p.min = std::min(p.min, v);
          p.max = std::max(p.max, v);
          p.sum += v;
          ++p.valid;
        }
      };
      if (SamplesFitFloat(band)) {
        ForEachStrip<float>(path, band, win, add_row, nullptr, 0.0, 0.0);
      } else {
        ForEachStrip<double>(path, band, win, add_row, nullptr, 0.0, 0.0);
      }
    }
  });
  Partial all;
  for (const Partial& p : parts) {  // in row order
    all.min = std::min(all.min, p.min);
    all.max = std::max(all.max, p.max);
    all.sum += p.sum;
    all.valid += p.valid;
    all.holes += p.holes;
  }
  if (all.valid == 0) {
    throw InputError(path + ": DEM has no valid post (all " + std::to_string(all.holes) + " posts are no-data)");
  }
  return {all.min, all.max, all.sum / static_cast<double>(all.valid), all.valid, all.holes};
}

DemHeader CheckDem(const std::string& path, int band, const DemLimits& limits) {
  const DatasetPtr ds = OpenDem(path);
  const DemHeader header = HeaderOf(*ds);
  ValidateHeader(path, *ds, header, band, limits, static_cast<std::int64_t>(header.width) * header.height);
  return header;
}

std::string CrsName(const std::string& wkt) {
  if (wkt.empty()) return "unknown";
  OGRSpatialReference srs;
  if (srs.importFromWkt(wkt.c_str()) != OGRERR_NONE) return "unknown";
  const char* name = srs.GetName();
  return name ? name : "unknown";
}

std::string CrsToWkt(const std::string& user_text) {
  InitGdal();
  OGRSpatialReference srs;
  if (srs.SetFromUserInput(user_text.c_str()) != OGRERR_NONE) {
    throw InputError("unknown CRS '" + user_text +
                     "': expected e.g. EPSG:32632, IAU_2015:49910, a PROJ string or WKT");
  }
  if (srs.IsGeographic()) {
    throw InputError("CRS '" + user_text + "' is geographic (latitude and longitude in degrees): a DEM needs a projected " +
                     "CRS in metres, e.g. IAU_2015:49910 (Mars equirectangular) or a UTM zone such as EPSG:32632");
  }
  char* wkt = nullptr;
  srs.exportToWkt(&wkt);
  std::string out = wkt ? wkt : "";
  CPLFree(wkt);
  return out;
}

std::int64_t DemLimits::DefaultMaxPosts() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page_size <= 0) return std::int64_t{1} << 32;
  return static_cast<std::int64_t>(pages) * page_size / kRunBytesPerPost;
}

HeightGrid LoadDem(const std::string& path, int band_index, const DemLimits& limits,
                   const std::function<void(double)>& progress, const std::optional<MapRect>& covering) {
  const DatasetPtr ds = OpenDem(path);
  const DemHeader header = HeaderOf(*ds);
  DemWindow win{0, 0, header.width, header.height};
  // The window needs the geotransform; a header without a usable one is refused below.
  if (covering && header.has_geotransform && header.geotransform[1] > 0.0 && header.geotransform[5] != 0.0) {
    win = WindowCovering(header, *covering);
  }
  ValidateHeader(path, *ds, header, band_index, limits, static_cast<std::int64_t>(win.width) * win.height);
  const int w = win.width;
  const int h = win.height;
  const double* gt = header.geotransform;
  GDALRasterBand* band = ds->GetRasterBand(band_index);
  const PostRules rules(*band);
  const bool north_up = gt[5] < 0.0;
  // Posts go straight into the grid's one float buffer, as absolute elevations
  // while the datum (the mean of the valid posts, summed in file order) is not
  // known yet. That is exact when every elevation is a float already (float32,
  // 8- and 16-bit integers, unscaled: the HiRISE DTMs); otherwise the file is
  // read twice, once for the datum and once for the heights relative to it, so
  // that float32 keeps the source's precision.
  const bool exact_in_float = SamplesFitFloat(*band) && rules.scale == 1.0 && rules.offset == 0.0;
  const auto width = static_cast<std::size_t>(w);
  auto grid_row = [&](int file_row) { return static_cast<std::size_t>(north_up ? h - 1 - file_row : file_row); };
  HeightBuffer heights(width * h);  // every post is written below
  double sum = 0.0;
  std::size_t valid = 0;
  auto absolute_row = [&](int r, const auto* posts) {
    float* row = heights.data() + grid_row(r) * width;
    for (std::size_t i = 0; i < width; ++i) {
      const double v = rules.Elevation(posts[i]);
      if (v == v) {
        sum += v;
        ++valid;
      }
      row[i] = static_cast<float>(v);
    }
  };
  const double first_span = exact_in_float ? 1.0 : 0.5;
  if (SamplesFitFloat(*band)) {
    ForEachStrip<float>(path, *band, win, absolute_row, progress, 0.0, first_span);
  } else {
    ForEachStrip<double>(path, *band, win, absolute_row, progress, 0.0, first_span);
  }
  if (valid == 0) {
    throw InputError(path + ": DEM has no valid post (all " + std::to_string(heights.size()) +
                     " posts are no-data)");
  }
  const double datum = std::round(sum / static_cast<double>(valid));
  if (exact_in_float) {
    for (float& v : heights) v = static_cast<float>(static_cast<double>(v) - datum);
  } else {
    ForEachStrip<double>(path, *band, win, [&](int r, const double* posts) {
      float* row = heights.data() + grid_row(r) * width;
      for (std::size_t i = 0; i < width; ++i) row[i] = static_cast<float>(rules.Elevation(posts[i]) - datum);
    }, progress, 0.5, 0.5);
  }

  GridGeoref georef;
  georef.spacing_x_m = gt[1];
  georef.spacing_y_m = std::abs(gt[5]);
  georef.west_m = gt[0] + (win.x0 + 0.5) * gt[1];
  georef.south_m = north_up ? gt[3] + (win.y0 + h - 0.5) * gt[5] : gt[3] + (win.y0 + 0.5) * gt[5];
  georef.crs_wkt = header.crs_wkt;

  return HeightGrid(w, h, georef, datum, std::move(heights));
}

}  // namespace marssim::terrain
