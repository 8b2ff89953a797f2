// Fuzz target for DEM sniffing: mutated small DEM files (GeoTIFF, ISIS3 cube,
// PDS3 image) are opened through GDAL, from memory (/vsimem/), by the same
// LoadDem that runs load. Either a grid with at least 2 x 2 posts, positive
// finite spacing and one valid post comes back, or an InputError.
#include <cpl_vsi.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "marssim/core/error.hpp"
#include "marssim/terrain/dem_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = "/vsimem/fuzz_dem";
  VSILFILE* f = VSIFileFromMemBuffer(path.c_str(), const_cast<GByte*>(data), static_cast<vsi_l_offset>(size), FALSE);
  if (!f) std::abort();
  VSIFCloseL(f);
  try {
    marssim::terrain::DemLimits limits;
    limits.max_posts = 1 << 20;  // a header may claim any size; the fuzzer's memory is small
    const marssim::terrain::HeightGrid grid = marssim::terrain::LoadDem(path, 1, limits);
    const auto& g = grid.georef();
    if (grid.width() < 2 || grid.height() < 2) std::abort();
    if (!(std::isfinite(g.spacing_x_m) && g.spacing_x_m > 0 && std::isfinite(g.spacing_y_m) && g.spacing_y_m > 0)) std::abort();
    if (!std::isfinite(g.west_m) || !std::isfinite(g.south_m)) std::abort();
  } catch (const marssim::core::InputError&) {
  }
  VSIUnlink(path.c_str());
  return 0;
}
