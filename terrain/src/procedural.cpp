#include "marssim/terrain/procedural.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "marssim/core/error.hpp"
#include "marssim/core/parallel.hpp"
#include "marssim/core/random.hpp"
#include "marssim/core/rotation.hpp"
#include "marssim/terrain/dem_io.hpp"

namespace marssim::terrain {
namespace {

using core::RandomStream;

double SmoothStep(double x) { return x * x * (3.0 - 2.0 * x); }

/// Hash of a lattice point to a gradient angle (integer hash, stable).
double LatticeGradient(std::int64_t x, std::int64_t y, std::uint64_t seed) {
  std::uint64_t h = seed ^ (static_cast<std::uint64_t>(x) * 0x9E3779B185EBCA87ULL) ^
                    (static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4FULL);
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  return static_cast<double>(h >> 11) * 0x1.0p-53 * 2.0 * core::kPi;
}

/// 2-D gradient noise (Perlin 1985), zero at lattice points, roughly unit
/// amplitude, along one row of posts (fixed y, x from 0 to max_x). The
/// gradients (cos, sin of the hashed angle) of the two lattice rows the posts
/// fall between are computed once per lattice point, not four times per post;
/// the arithmetic per post is unchanged, so the noise is too.
class GradientNoiseRow {
 public:
  GradientNoiseRow(double y, double max_x, std::uint64_t seed) : y_(y) {
    fy_ = std::floor(y);
    iy_ = static_cast<std::int64_t>(fy_);
    const auto n = static_cast<std::size_t>(std::floor(max_x)) + 2;
    for (int row = 0; row < 2; ++row) {
      cos_[row].resize(n);
      sin_[row].resize(n);
      for (std::size_t cx = 0; cx < n; ++cx) {
        const double a = LatticeGradient(static_cast<std::int64_t>(cx), iy_ + row, seed);
        cos_[row][cx] = std::cos(a);
        sin_[row][cx] = std::sin(a);
      }
    }
  }

  /// The noise at (x, y), 0 <= x <= max_x.
  double operator()(double x) const {
    const double fx = std::floor(x);
    const auto ix = static_cast<std::int64_t>(fx);
    const auto c = static_cast<std::size_t>(ix);
    const double u = x - fx, v = y_ - fy_;
    auto dot = [&](int row, std::size_t k, std::int64_t cx, std::int64_t cy) {
      return cos_[row][k] * (x - cx) + sin_[row][k] * (y_ - cy);
    };
    const double d00 = dot(0, c, ix, iy_), d10 = dot(0, c + 1, ix + 1, iy_);
    const double d01 = dot(1, c, ix, iy_ + 1), d11 = dot(1, c + 1, ix + 1, iy_ + 1);
    const double su = SmoothStep(u), sv = SmoothStep(v);
    const double n0 = d00 + su * (d10 - d00);
    const double n1 = d01 + su * (d11 - d01);
    return n0 + sv * (n1 - n0);
  }

 private:
  double y_, fy_;
  std::int64_t iy_;
  std::vector<double> cos_[2], sin_[2];
};

/// Fractal roughness: octaves of wavelength λ_k and amplitude λ_k^H (Hurst
/// exponent H), summed per post. Row j into out[0, width).
class Roughness {
 public:
  Roughness(const HeightGrid& grid, const ProceduralDetail& d) : grid_(grid), d_(d) {
    const double post = std::min(grid.georef().spacing_x_m, grid.georef().spacing_y_m);
    for (double l = d.roughness_max_wavelength_m; l >= 2.0 * post; l *= 0.5) {
      wavelengths_.push_back(l);
      amplitudes_.push_back(std::pow(l, d.roughness_hurst));
    }
  }
  bool empty() const { return wavelengths_.empty(); }

  void Row(std::size_t j, double* out) const {
    // Position relative to the grid so the pattern does not depend on map offsets' precision.
    const double y = static_cast<double>(j) * grid_.georef().spacing_y_m;
    const double max_x = (grid_.width() - 1) * grid_.georef().spacing_x_m;
    std::vector<GradientNoiseRow> octaves;
    for (std::size_t k = 0; k < wavelengths_.size(); ++k) {
      octaves.emplace_back(y / wavelengths_[k], max_x / wavelengths_[k], d_.seed * 131 + k);
    }
    for (int i = 0; i < grid_.width(); ++i) {
      const double x = i * grid_.georef().spacing_x_m;
      double z = 0.0;
      for (std::size_t k = 0; k < wavelengths_.size(); ++k) z += amplitudes_[k] * octaves[k](x / wavelengths_[k]);
      out[i] = z;
    }
  }

 private:
  const HeightGrid& grid_;
  const ProceduralDetail& d_;
  std::vector<double> wavelengths_, amplitudes_;
};

/// Adds roughness scaled to the requested RMS. Two passes over the rows, so no
/// full-size buffer is held: the first sums z and z² (in post order, so the
/// sums do not depend on the thread count), the second recomputes z and adds it.
void AddRoughness(HeightGrid& grid, const ProceduralDetail& d) {
  if (d.roughness_rms_m <= 0.0) return;
  const Roughness roughness(grid, d);
  if (roughness.empty()) return;
  const auto w = static_cast<std::size_t>(grid.width());
  const auto h = static_cast<std::size_t>(grid.height());
  const std::size_t batch = std::max<std::size_t>(1, (std::size_t{1} << 22) / w);  // rows per 32 MB
  std::vector<double> rows(batch * w);
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t j0 = 0; j0 < h; j0 += batch) {
    const std::size_t n = std::min(batch, h - j0);
    core::ParallelFor(n, [&](std::size_t r) { roughness.Row(j0 + r, rows.data() + r * w); });
    for (std::size_t k = 0; k < n * w; ++k) {
      sum += rows[k];
      sum2 += rows[k] * rows[k];
    }
  }
  const double count = static_cast<double>(w * h);
  const double rms = std::sqrt(std::max(1e-30, sum2 / count - (sum / count) * (sum / count)));
  const double gain = d.roughness_rms_m / rms, mean = sum / count;
  core::ParallelFor(h, [&](std::size_t j) {
    std::vector<double> z(w);
    roughness.Row(j, z.data());
    float* heights = grid.heights().data() + j * w;
    for (std::size_t i = 0; i < w; ++i) heights[i] += static_cast<float>((z[i] - mean) * gain);
  });
}

/// Simple-crater profile relative to the pre-impact surface, r = distance/radius:
/// a parabolic bowl of depth 0.2·D below the rim (Pike 1977), rim height 0.04·D,
/// ejecta falling off as r^-3 (McGetchin et al. 1973), tapered to zero at r = 2.5.
double CraterProfile(double r, double diameter, double freshness) {
  const double depth = 0.2 * diameter * freshness;
  const double rim = 0.04 * diameter * freshness;
  if (r <= 1.0) return rim + depth * (r * r - 1.0);
  if (r >= 2.5) return 0.0;
  return rim / (r * r * r) * (1.0 - SmoothStep((r - 1.0) / 1.5));
}

template <typename Shape>
void Stamp(HeightGrid& grid, double ce, double cn, double reach_m, Shape shape) {
  const GridGeoref& g = grid.georef();
  const int i0 = std::max(0, static_cast<int>(std::floor((ce - reach_m - g.west_m) / g.spacing_x_m)));
  const int i1 = std::min(grid.width() - 1, static_cast<int>(std::ceil((ce + reach_m - g.west_m) / g.spacing_x_m)));
  const int j0 = std::max(0, static_cast<int>(std::floor((cn - reach_m - g.south_m) / g.spacing_y_m)));
  const int j1 = std::min(grid.height() - 1, static_cast<int>(std::ceil((cn + reach_m - g.south_m) / g.spacing_y_m)));
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      const double dist = std::hypot(grid.east_m(i) - ce, grid.north_m(j) - cn);
      if (dist < reach_m && grid.valid(i, j)) grid.at(i, j) += static_cast<float>(shape(dist));
    }
  }
}

void AddCraters(HeightGrid& grid, const ProceduralDetail& d, RandomStream& rng) {
  const GridGeoref& g = grid.georef();
  const double width = grid.east_edge_m() - g.west_m, height = grid.north_edge_m() - g.south_m;
  const double area_km2 = width * height * 1e-6;
  const std::uint64_t count = rng.Poisson(d.crater_density_per_km2 * area_km2);
  for (std::uint64_t k = 0; k < count; ++k) {
    // Inverse-CDF sample of the truncated power law N(>D) ∝ D^-b.
    const double b = d.crater_sfd_slope;
    const double lo = std::pow(d.crater_min_diameter_m, -b), hi = std::pow(d.crater_max_diameter_m, -b);
    const double diameter = std::pow(lo - rng.Uniform() * (lo - hi), -1.0 / b);
    const double ce = g.west_m + rng.Uniform() * width, cn = g.south_m + rng.Uniform() * height;
    const double freshness = rng.Uniform(0.3, 1.0);
    const double radius = 0.5 * diameter;
    Stamp(grid, ce, cn, 2.5 * radius,
          [&](double dist) { return CraterProfile(dist / radius, diameter, freshness); });
  }
}

void AddRocks(HeightGrid& grid, const ProceduralDetail& d, RandomStream& rng) {
  const double k = d.rock_area_fraction;
  if (k <= 0.0) return;
  const GridGeoref& g = grid.georef();
  const double width = grid.east_edge_m() - g.west_m, height = grid.north_edge_m() - g.south_m;
  const double q = 1.79 + 0.152 / k;
  auto cumulative_area = [&](double D) { return k * std::exp(-q * D); };
  const double d_min = 2.0 * std::max(g.spacing_x_m, g.spacing_y_m);
  const double bin = 0.05;
  for (double D = d_min; D < d.rock_max_diameter_m; D += bin) {
    const double mid = D + 0.5 * bin;
    const double fraction = cumulative_area(D) - cumulative_area(D + bin);
    const double expected = fraction * width * height / (core::kPi * mid * mid / 4.0);
    const std::uint64_t n = rng.Poisson(expected);
    for (std::uint64_t r = 0; r < n; ++r) {
      const double diameter = D + rng.Uniform() * bin;
      const double radius = 0.5 * diameter;
      const double rock_height = diameter * rng.Uniform(0.3, 0.6);  // H ≈ D/2 (Golombek 2003)
      const double ce = g.west_m + rng.Uniform() * width, cn = g.south_m + rng.Uniform() * height;
      Stamp(grid, ce, cn, radius, [&](double dist) {
        const double s = dist / radius;
        return rock_height * std::sqrt(std::max(0.0, 1.0 - s * s));
      });
    }
  }
}

}  // namespace

void AddProceduralDetail(HeightGrid& grid, const ProceduralDetail& detail) {
  RandomStream rng = RandomStream::Derive(detail.seed, "terrain", "procedural");
  AddRoughness(grid, detail);
  AddCraters(grid, detail, rng);
  AddRocks(grid, detail, rng);
}

int TerrainGeneration::width() const { return static_cast<int>(std::llround(size_x_m / resolution_m)) + 1; }
int TerrainGeneration::height() const { return static_cast<int>(std::llround(size_y_m / resolution_m)) + 1; }

void TerrainGeneration::Validate() const {
  const double w = std::llround(size_x_m / resolution_m) + 1.0, h = std::llround(size_y_m / resolution_m) + 1.0;
  auto text = [](double v) { return std::to_string(static_cast<long long>(v)); };
  if (w < 2 || h < 2) {
    throw core::InputError("a size of " + std::to_string(size_x_m) + " x " + std::to_string(size_y_m) +
                           " m at this resolution gives " + text(w) + " x " + text(h) +
                           " posts; a terrain needs at least 2 x 2");
  }
  if (w * h > kMaxPosts) {
    throw core::InputError(text(w) + " x " + text(h) + " posts is too large (limit 1.2e9 posts)");
  }
}

HeightGrid GenerateTerrain(const TerrainGeneration& c) {
  c.Validate();
  const int w = c.width();
  const int h = c.height();
  GridGeoref georef{c.west_m, c.south_m, c.resolution_m, c.resolution_m, CrsToWkt(c.crs)};
  HeightGrid grid(w, h, georef, c.base_elevation_m);
  const double ge = std::tan(core::DegToRad(c.slope_east_deg));
  const double gn = std::tan(core::DegToRad(c.slope_north_deg));
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      grid.at(i, j) = static_cast<float>(ge * (i * c.resolution_m - 0.5 * c.size_x_m) +
                                         gn * (j * c.resolution_m - 0.5 * c.size_y_m));
    }
  }
  AddProceduralDetail(grid, c.detail);
  return grid;
}

void CheckWindowInside(double west, double south, double east, double north, const MapRect& span) {
  if (!(east > west && north > south)) throw core::InputError("terrain crop: empty window");
  if (west >= span.west_m && east <= span.east_m && south >= span.south_m && north <= span.north_m) return;
  auto fixed = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.1f", v);
    return std::string(b);
  };
  throw core::InputError("terrain crop window [" + fixed(west) + ", " + fixed(south) + ", " + fixed(east) + ", " +
                         fixed(north) + "] (west, south, east, north) leaves the DEM, whose posts span [" +
                         fixed(span.west_m) + ", " + fixed(span.south_m) + ", " + fixed(span.east_m) + ", " +
                         fixed(span.north_m) + "]");
}

HeightGrid Resample(const HeightGrid& coarse, double west, double south, double east, double north,
                    double resolution) {
  CheckWindowInside(west, south, east, north,
                    MapRect{coarse.georef().west_m, coarse.georef().south_m, coarse.east_edge_m(), coarse.north_edge_m()});
  const int w = static_cast<int>(std::floor((east - west) / resolution)) + 1;
  const int h = static_cast<int>(std::floor((north - south) / resolution)) + 1;
  if (static_cast<double>(w) * h > 1.2e9) throw core::InputError("terrain crop: too many posts");
  GridGeoref georef{west, south, resolution, resolution, coarse.georef().crs_wkt};
  HeightGrid fine(std::max(w, 2), std::max(h, 2), georef, coarse.datum_m());
  for (int j = 0; j < fine.height(); ++j) {
    for (int i = 0; i < fine.width(); ++i) {
      const auto z = coarse.ElevationAt(fine.east_m(i), fine.north_m(j));
      if (!z) throw core::InputError("terrain crop window touches a no-data hole of the DEM");
      fine.at(i, j) = static_cast<float>(*z - fine.datum_m());
    }
  }
  return fine;
}

}  // namespace marssim::terrain
