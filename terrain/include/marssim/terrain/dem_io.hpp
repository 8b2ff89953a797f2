#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "marssim/terrain/height_grid.hpp"

namespace marssim::terrain {

/// What a DEM header may claim before anything is read: a few bytes of header
/// can claim a size no memory holds.
struct DemLimits {
  /// A run holds about this much per post: the float32 height grid (4 bytes,
  /// which Bullet shares) and the raycaster's float3 vertices (12). Loading
  /// itself holds only the grid and a strip of rows.
  static constexpr int kRunBytesPerPost = 16;
  /// The default allows what this machine's physical memory holds at that rate.
  std::int64_t max_posts = DefaultMaxPosts();
  static std::int64_t DefaultMaxPosts();
};

/// Loads band `band` of a DEM through GDAL: GeoTIFF, ISIS3 cubes, PDS3 .IMG with
/// an attached label (the HiRISE DTM layout), PDS4, and anything else GDAL
/// reads. CRS and geotransform are kept. No-data posts — the band's no-data
/// value, NaN/inf, ISIS3/PDS special pixels (all below -1e30), and any
/// elevation outside [kLowestElevation_m, kHighestElevation_m] — become holes,
/// so one outlier post cannot move the datum (the mean of the valid posts).
/// A file that is missing, unreadable, not georeferenced, rotated, or has no
/// valid post is refused with an InputError naming the file.
/// `path` may be any GDAL path, /vsimem/ and /vsizip/ included.
/// `progress` (optional) hears the fraction of the posts read so far.
/// `covering` (optional): read only the posts whose cells cover that rectangle,
/// with one post of margin, and only those count against `limits`; an
/// InputError when the rectangle leaves the DEM's posts. The datum is then
/// the mean of the posts read.
HeightGrid LoadDem(const std::string& path, int band = 1, const DemLimits& limits = DemLimits{},
                   const std::function<void(double fraction)>& progress = nullptr,
                   const std::optional<MapRect>& covering = std::nullopt);

/// What a DEM file's header says, read without its posts (`terrain info`).
struct DemHeader {
  std::string driver;  // GDAL's short name: GTiff, ISIS3, PDS, PDS4, ...
  int width = 0, height = 0, bands = 0;
  bool has_geotransform = false;
  double geotransform[6] = {0, 1, 0, 0, 0, 1};  // GDAL's: origin, pixel size, rotation terms
  std::string crs_wkt;                            // empty when the file has none
  bool crs_geographic = false;                    // latitude/longitude in degrees: LoadDem refuses it
};
DemHeader ReadDemHeader(const std::string& path);

/// The elevation statistics of band `band` (what `marssim terrain info`
/// reports), read strip by strip without holding the posts, so a DEM of any
/// size needs only a few strips of memory. Posts become elevations or holes
/// exactly as LoadDem makes them, but min, max and mean are of the source's
/// elevations, not of float heights about a datum. Chunks of rows go to the
/// worker threads, each with a GDAL handle of its own; their sums are added in
/// row order, so no figure depends on the thread count. The header is checked
/// as LoadDem checks it, but for the size limit (nothing is held); a DEM with
/// no valid post is an InputError.
ElevationStats DemStatistics(const std::string& path, int band = 1);
/// The header, after every check LoadDem makes before it reads a post (band,
/// size, memory, geotransform, CRS); an InputError names the problem.
DemHeader CheckDem(const std::string& path, int band = 1, const DemLimits& limits = DemLimits{});

/// Writes absolute elevations as float32 with the grid's CRS and geotransform.
/// `driver` is a GDAL driver that can create files: "GTiff", "ISIS3" or "PDS4".
/// `within` (optional): only the posts inside that rectangle (at least 2 x 2,
/// clamped to the grid), without copying the grid.
void WriteDem(const HeightGrid& grid, const std::string& path, const std::string& driver = "GTiff",
              const std::optional<MapRect>& within = std::nullopt);

/// The CRS name of a WKT string ("unknown" when empty or unparsable).
std::string CrsName(const std::string& wkt);

/// Turns a user CRS ("EPSG:32632", "IAU_2015:49910", a PROJ string or WKT) into WKT.
std::string CrsToWkt(const std::string& user_text);

/// Elevations no planet this simulator models has (Mars, MOLA: −8.2 to +21.2 km;
/// Earth: −11.0 to +8.8 km), with margin: a post beyond them is no-data.
constexpr double kLowestElevation_m = -12000.0;
constexpr double kHighestElevation_m = 30000.0;

/// The value marssim writes for no-data posts (-FLT_MAX, the ISIS3 convention's neighbour).
constexpr double kNoDataValue = -3.4028234663852886e+38;

}  // namespace marssim::terrain
