#include "marssim/terrain/orbital_prior.hpp"

#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "marssim/core/error.hpp"

namespace marssim::terrain {

MapRect PostExtent(const DemHeader& h) {
  const double* gt = h.geotransform;
  const double x0 = gt[0] + 0.5 * gt[1], x1 = gt[0] + (h.width - 0.5) * gt[1];
  const double y0 = gt[3] + 0.5 * gt[5], y1 = gt[3] + (h.height - 0.5) * gt[5];
  return MapRect{std::min(x0, x1), std::min(y0, y1), std::max(x0, x1), std::max(y0, y1)};
}

MapRect PostExtent(const HeightGrid& g) { return MapRect{g.east_m(0), g.north_m(0), g.east_edge_m(), g.north_edge_m()}; }

bool SameCrs(const std::string& a_wkt, const std::string& b_wkt) {
  if (a_wkt.empty() || b_wkt.empty()) return true;
  OGRSpatialReference a, b;
  if (a.importFromWkt(a_wkt.c_str()) != OGRERR_NONE || b.importFromWkt(b_wkt.c_str()) != OGRERR_NONE) return a_wkt == b_wkt;
  return a.IsSame(&b) != 0;
}

namespace {

/// The mean of the truth's valid posts within [e ± h] × [n ± h]; where the
/// cell is finer than the truth's posts (none inside), the truth's surface at its centre.
double CellMean(const HeightGrid& truth, double e, double n, double half) {
  const GridGeoref& g = truth.georef();
  const int i0 = std::max(0, static_cast<int>(std::ceil((e - half - g.west_m) / g.spacing_x_m)));
  const int i1 = std::min(truth.width() - 1, static_cast<int>(std::floor((e + half - g.west_m) / g.spacing_x_m)));
  const int j0 = std::max(0, static_cast<int>(std::ceil((n - half - g.south_m) / g.spacing_y_m)));
  const int j1 = std::min(truth.height() - 1, static_cast<int>(std::floor((n + half - g.south_m) / g.spacing_y_m)));
  double sum = 0.0;
  int count = 0;
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      if (!truth.valid(i, j)) continue;
      sum += truth.at(i, j);
      ++count;
    }
  }
  if (count > 0) return sum / count;
  const std::optional<double> h = truth.ElevationAt(e, n);
  return h ? *h - truth.datum_m() : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

HeightGrid DeriveOrbitalPrior(const HeightGrid& truth, const MapRect& area, double post_m, double vertical_sigma_m,
                              const Eigen::Vector2d& m, core::RandomStream& noise) {
  if (!(post_m > 0.0)) throw core::InputError("prior: post_m must be positive");
  // The product's posts show the truth at p − m, which must lie on the truth.
  const MapRect reach = PostExtent(truth);
  const double west = std::max(area.west_m, reach.west_m + m.x()), east = std::min(area.east_m, reach.east_m + m.x());
  const double south = std::max(area.south_m, reach.south_m + m.y()), north = std::min(area.north_m, reach.north_m + m.y());
  const int columns = static_cast<int>(std::floor((east - west) / post_m)) + 1;
  const int rows = static_cast<int>(std::floor((north - south) / post_m)) + 1;
  if (!(east > west && north > south) || columns < 2 || rows < 2) {
    throw core::InputError("prior: the area it is derived over leaves the terrain (misregistration too large?)");
  }
  GridGeoref georef{west, south, post_m, post_m, truth.georef().crs_wkt};
  HeightGrid prior(columns, rows, georef, truth.datum_m());
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < columns; ++i) {
      const double h = CellMean(truth, prior.east_m(i) - m.x(), prior.north_m(j) - m.y(), 0.5 * post_m);
      prior.at(i, j) = static_cast<float>(h + vertical_sigma_m * noise.Normal());
    }
  }
  return prior;
}

}  // namespace marssim::terrain
