#pragma once
// GDAL set up once, its datasets closed by their owner, its last error as
// text (private to terrain/src: the DEM reader and writer).
#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal_priv.h>

#include <memory>
#include <mutex>
#include <string>

namespace marssim::terrain {

inline void InitGdal() {
  static std::once_flag once;
  std::call_once(once, [] {
    GDALAllRegister();
    // GDAL's own messages go to our exceptions, not to stderr.
    CPLSetErrorHandler(CPLQuietErrorHandler);
    // DEMs are read and written in strips, so GDAL's block cache only holds
    // memory: 256 MB instead of its default 5 % of RAM. GDAL_CACHEMAX still wins.
    if (!CPLGetConfigOption("GDAL_CACHEMAX", nullptr)) GDALSetCacheMax64(GIntBig{256} << 20);
  });
}

inline std::string LastGdalError() {
  const char* msg = CPLGetLastErrorMsg();
  return (msg && *msg) ? std::string(msg) : std::string("unknown GDAL error");
}

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

}  // namespace marssim::terrain
