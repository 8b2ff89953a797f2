#include "orbital_prior.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "marssim/core/error.hpp"
#include "marssim/core/interval.hpp"
#include "marssim/core/random.hpp"
#include "marssim/terrain/dem_io.hpp"
#include "marssim/terrain/orbital_prior.hpp"

namespace marssim::app {
namespace {

/// How far around its waypoints a vehicle's lasers reach (the UTM-30LX's 30 m, twice).
constexpr double kReach_m = 60.0;

struct Waypoint {
  std::string vehicle;
  std::size_t index;
  double east_m, north_m;
};

std::vector<Waypoint> Waypoints(const SceneConfig& s) {
  std::vector<Waypoint> out;
  for (const VehicleConfig& v : s.vehicles) {
    for (std::size_t k = 0; k < v.mission.size(); ++k) out.push_back({v.name, k, v.mission[k].east_m, v.mission[k].north_m});
    for (std::size_t k = 0; k < v.trajectory.size(); ++k) out.push_back({v.name, k, v.trajectory[k].east_m, v.trajectory[k].north_m});
  }
  return out;
}

/// The waypoints' bounding box, widened by the lasers' reach.
terrain::MapRect Area(const std::vector<Waypoint>& points) {
  terrain::MapRect r{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const Waypoint& p : points) {
    r = {std::min(r.west_m, p.east_m), std::min(r.south_m, p.north_m), std::max(r.east_m, p.east_m), std::max(r.north_m, p.north_m)};
  }
  return {r.west_m - kReach_m, r.south_m - kReach_m, r.east_m + kReach_m, r.north_m + kReach_m};
}

void RequireCovers(const terrain::MapRect& extent, const std::vector<Waypoint>& points, const std::string& who) {
  using core::FormatNumber;
  for (const Waypoint& p : points) {
    if (p.east_m >= extent.west_m && p.east_m <= extent.east_m && p.north_m >= extent.south_m && p.north_m <= extent.north_m) continue;
    throw core::InputError(who + " covers east " + FormatNumber(extent.west_m) + " to " + FormatNumber(extent.east_m) + " m, north " +
                           FormatNumber(extent.south_m) + " to " + FormatNumber(extent.north_m) + " m; vehicle '" + p.vehicle +
                           "' waypoint " + std::to_string(p.index) + " at east " + FormatNumber(p.east_m) + ", north " +
                           FormatNumber(p.north_m) + " m falls outside it");
  }
}

terrain::MapRect Shifted(const terrain::MapRect& r, const Eigen::Vector2d& m) {
  return {r.west_m + m.x(), r.south_m + m.y(), r.east_m + m.x(), r.north_m + m.y()};
}

terrain::HeightGrid LoadProduct(const SceneConfig& s, const terrain::HeightGrid& truth, const std::vector<Waypoint>& points) {
  const PriorConfig& c = *s.prior;
  const std::string who = s.file + ": key 'prior.dem': " + c.dem_path;
  const terrain::DemHeader h = terrain::CheckDem(c.dem_path, c.band);
  if (!terrain::SameCrs(h.crs_wkt, truth.georef().crs_wkt)) {
    throw core::InputError(who + " is in CRS '" + terrain::CrsName(h.crs_wkt) + "', the terrain in '" +
                           terrain::CrsName(truth.georef().crs_wkt) + "': reproject it first (gdalwarp -t_srs)");
  }
  if (std::abs(std::abs(h.geotransform[1]) - std::abs(h.geotransform[5])) > 1e-6 * std::abs(h.geotransform[1])) {
    throw core::InputError(who + " has posts of " + core::FormatNumber(std::abs(h.geotransform[1])) + " x " +
                           core::FormatNumber(std::abs(h.geotransform[5])) + " m; a prior needs square posts (gdalwarp -tr)");
  }
  // The product says the terrain is where its georeference, shifted by the misregistration, puts it.
  const terrain::MapRect extent = Shifted(terrain::PostExtent(h), c.misregistration_m);
  RequireCovers(extent, points, who);
  const terrain::MapRect area = Area(points);
  const terrain::MapRect window = Shifted({std::max(area.west_m, extent.west_m), std::max(area.south_m, extent.south_m),
                                           std::min(area.east_m, extent.east_m), std::min(area.north_m, extent.north_m)},
                                          -c.misregistration_m);
  terrain::HeightGrid read = terrain::LoadDem(c.dem_path, c.band, terrain::DemLimits{}, nullptr, window);
  terrain::GridGeoref g = read.georef();
  g.west_m += c.misregistration_m.x();
  g.south_m += c.misregistration_m.y();
  const double datum = read.datum_m();
  return terrain::HeightGrid(read.width(), read.height(), g, datum, std::move(read.heights()));
}

}  // namespace

terrain::HeightGrid BuildPrior(const SceneConfig& s, const terrain::HeightGrid& truth) {
  const PriorConfig& c = *s.prior;
  const std::vector<Waypoint> points = Waypoints(s);
  if (!c.dem_path.empty()) return LoadProduct(s, truth, points);
  core::RandomStream noise = core::RandomStream::Derive(s.seed, "scene", "prior");
  terrain::HeightGrid prior = terrain::DeriveOrbitalPrior(truth, Area(points), c.post_m, c.vertical_sigma_m, c.misregistration_m, noise);
  const std::string who = s.file + ": key 'prior': the prior derived from the terrain";
  RequireCovers(terrain::PostExtent(prior), points, who);
  if (prior.Stats().valid_count == 0) throw core::InputError(who + " has no valid post under the vehicles' area");
  return prior;
}

estimation::ElevationPrior PriorInNav(const terrain::HeightGrid& g, const core::MapFrame& frame, double vertical_sigma_m) {
  const Eigen::Vector3d& o = frame.origin_M();
  estimation::ElevationPrior p;
  p.north0_m = g.north_m(0) - o.y();
  p.east0_m = g.east_m(0) - o.x();
  p.spacing_m = g.georef().spacing_x_m;
  p.columns = g.width();
  p.rows = g.height();
  p.vertical_sigma_m = vertical_sigma_m;
  p.height_m.resize(static_cast<std::size_t>(g.width()) * g.height());
  const double shift = g.datum_m() - o.z();
  for (int j = 0; j < g.height(); ++j) {
    for (int i = 0; i < g.width(); ++i) p.height_m[static_cast<std::size_t>(j) * g.width() + i] = static_cast<float>(g.at(i, j) + shift);
  }
  return p;
}

}  // namespace marssim::app
