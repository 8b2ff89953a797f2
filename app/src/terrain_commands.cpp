#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>

#include "marssim/app/commands.hpp"
#include "marssim/core/error.hpp"
#include "marssim/terrain/dem_io.hpp"
#include "marssim/terrain/procedural.hpp"

namespace marssim::app {

// The header first, so that a DEM marssim cannot run on (geographic) is still
// described, with the reason; a file that is no DEM at all is an error.
void TerrainInfo(const std::string& path) {
  const terrain::DemHeader header = terrain::ReadDemHeader(path);
  nlohmann::ordered_json j;
  j["file"] = path;
  j["driver"] = header.driver;
  j["width"] = header.width;
  j["height"] = header.height;
  j["bands"] = header.bands;
  j["crs"] = terrain::CrsName(header.crs_wkt);
  j["crs_geographic"] = header.crs_geographic;
  if (header.crs_geographic) {
    try {
      terrain::CheckDem(path);
    } catch (const core::InputError& e) {
      j["usable"] = false;
      j["problem"] = e.what();
      std::cout << j.dump() << "\n";
      return;
    }
  }
  const terrain::ElevationStats s = terrain::DemStatistics(path);  // checks the header as a run would, but for its size
  const double* gt = header.geotransform;
  try {
    terrain::CheckDem(path);  // a run holds the posts: the memory limit
    j["usable"] = true;
  } catch (const core::InputError& e) {
    j["usable"] = false;
    j["problem"] = e.what();
  }
  j["post_spacing_m"] = {gt[1], std::abs(gt[5])};
  // Upper-left corner of the upper-left pixel (GDAL's geotransform origin for a north-up DEM).
  j["origin"] = {gt[0], gt[5] < 0.0 ? gt[3] : gt[3] + header.height * gt[5]};
  j["elevation_min_m"] = s.min_m;
  j["elevation_max_m"] = s.max_m;
  j["elevation_mean_m"] = s.mean_m;
  j["nodata_count"] = s.nodata_count;
  std::cout << j.dump() << "\n";
}

void TerrainGenerate(const GenerateOptions& o) {
  terrain::TerrainGeneration c;
  c.size_x_m = c.size_y_m = o.size_m;
  c.resolution_m = o.resolution_m;
  c.detail.seed = o.seed;
  // Jezero crater floor (18.4° N, 77.6° E) in Mars 2000 equirectangular (IAU_2015:49910).
  c.west_m = 4598800.0;
  c.south_m = 1089500.0;
  c.base_elevation_m = -2600.0;
  const terrain::HeightGrid grid = terrain::GenerateTerrain(c);
  terrain::WriteDem(grid, o.out);
  std::cout << "wrote " << o.out << " (" << grid.width() << " x " << grid.height() << " posts at "
            << o.resolution_m << " m)\n";
}

}  // namespace marssim::app
