#include "refined_dem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "marssim/core/parallel.hpp"
#include "marssim/terrain/raster_write.hpp"

namespace marssim::app {
namespace {

/// The N offset of the post nearest O when posts sit at multiples of `s` in map coordinates.
double PostOffset(double origin_m, double s) { return s * std::round(origin_m / s) - origin_m; }

/// The height above O of the top truth surface at each of the DEM's valid
/// posts (NaN where none is within reach): a ray cast straight down from above
/// the post's height, whether the DEM's or the terrain's (a post placed far
/// too low). Empty posts get no ray: on a square traverse they are most of
/// the bounding box.
std::vector<float> TruthTops(const World& w, const estimation::ElevationPrior& g, const std::vector<std::size_t>& posts) {
  const Eigen::Vector3d& o = w.frame.origin_M();
  const std::size_t n = posts.size();
  std::vector<float> top(n, std::numeric_limits<float>::quiet_NaN());
  constexpr std::size_t kChunk = 1 << 14;
  constexpr double kAbove_m = 100.0;
  core::ParallelFor((n + kChunk - 1) / kChunk, [&](std::size_t c) {
    const std::size_t m0 = c * kChunk, m1 = std::min(n, m0 + kChunk);
    terrain::RayBatch rays;
    rays.Resize(m1 - m0);
    std::vector<double> start(m1 - m0);  // height above O each ray starts at
    for (std::size_t m = m0; m < m1; ++m) {
      const std::size_t k = posts[m];
      const int i = static_cast<int>(k % g.columns), j = static_cast<int>(k / g.columns);
      const double north = g.north0_m + j * g.spacing_m, east = g.east0_m + i * g.spacing_m;
      const std::optional<double> terrain = w.grid->ElevationAt(o.x() + east, o.y() + north);
      start[m - m0] = std::max<double>(g.height_m[k], terrain ? *terrain - o.z() : g.height_m[k]) + kAbove_m;
      rays.Set(m - m0, Eigen::Vector3d(north, east, -start[m - m0]), Eigen::Vector3d::UnitZ(), 2.0 * kAbove_m);
    }
    w.scene->Cast(rays);
    for (std::size_t m = m0; m < m1; ++m) {
      const float t = rays.t_hit[m - m0];
      if (std::isfinite(t)) top[m] = static_cast<float>(start[m - m0] - t);
    }
  });
  return top;
}

}  // namespace

RefinedDem::RefinedDem(const World& w)
    : w_(w),
      cells_(PostOffset(w.frame.origin_M().y(), w.config.dem.post_m), PostOffset(w.frame.origin_M().x(), w.config.dem.post_m),
             w.config.dem.post_m) {}

DemFigures RefinedDem::Write(const std::string& path) const {
  const estimation::HeightCells::Rasters r = cells_.Raster(w_.config.dem.min_points);
  const estimation::ElevationPrior& g = r.height;
  DemFigures f;
  if (g.columns == 0) return f;
  const Eigen::Vector3d& o = w_.frame.origin_M();
  const double s = g.spacing_m;
  terrain::GridGeoref georef{s * std::round((o.x() + g.east0_m) / s), s * std::round((o.y() + g.north0_m) / s), s, s,
                             w_.grid->georef().crs_wkt};
  std::vector<float> elevation(g.height_m.size());
  for (std::size_t k = 0; k < elevation.size(); ++k) elevation[k] = static_cast<float>(o.z() + g.height_m[k]);
  terrain::WriteRaster(path, georef, g.columns, g.rows,
                       {{"elevation_m", std::move(elevation)}, {"point_count", r.count}, {"height_sigma_m", r.sigma_m}});

  std::vector<std::size_t> posts;
  for (std::size_t k = 0; k < g.height_m.size(); ++k)
    if (std::isfinite(g.height_m[k])) posts.push_back(k);
  const std::vector<float> top = TruthTops(w_, g, posts);
  double sum = 0.0, sum2 = 0.0, prior_sum2 = 0.0;
  for (std::size_t m = 0; m < posts.size(); ++m) {
    const std::size_t k = posts[m];
    if (!std::isfinite(top[m])) continue;
    const double e = g.height_m[k] - top[m];
    ++f.posts;
    sum += e;
    sum2 += e * e;
    f.max_abs_m = std::max(f.max_abs_m, std::abs(e));
    if (!w_.prior_M) continue;
    const int i = static_cast<int>(k % g.columns), j = static_cast<int>(k / g.columns);
    const std::optional<double> prior = w_.prior_M->ElevationAt(georef.west_m + i * s, georef.south_m + j * s);
    if (!prior) continue;
    const double ep = *prior - o.z() - top[m];
    ++f.prior_posts;
    prior_sum2 += ep * ep;
  }
  if (f.posts > 0) {
    f.bias_m = sum / f.posts;
    f.rms_m = std::sqrt(sum2 / f.posts);
  }
  if (f.prior_posts > 0) f.prior_rms_m = std::sqrt(prior_sum2 / f.prior_posts);
  return f;
}

}  // namespace marssim::app
