#pragma once
#include <cstdint>
#include <string>

#include "marssim/terrain/height_grid.hpp"

namespace marssim::terrain {

/// Mars-like sub-post detail, seeded. Defaults give a moderately cratered,
/// rock-strewn plain like the Viking/Pathfinder landing sites.
struct ProceduralDetail {
  std::uint64_t seed = 1;
  /// Craters with D >= crater_min_diameter_m per km². Diameters follow a
  /// cumulative power law N(>D) ∝ D^-crater_sfd_slope (slope ≈ 2 for small,
  /// young craters; Hartmann 2005).
  double crater_density_per_km2 = 300.0;
  double crater_min_diameter_m = 2.0;
  double crater_max_diameter_m = 40.0;
  double crater_sfd_slope = 2.0;
  /// Rocks: cumulative fractional area F(D) = k·exp(-q(k)·D), q = 1.79 + 0.152/k
  /// (Golombek & Rapp 1997); k = rock_area_fraction (0.05–0.2 on Mars). Rocks
  /// narrower than two posts cannot be represented on the grid and are skipped.
  double rock_area_fraction = 0.05;
  double rock_max_diameter_m = 2.0;
  /// Fractal roughness: gradient noise octaves from roughness_max_wavelength_m
  /// down to two posts, amplitude ∝ wavelength^hurst, scaled to this RMS.
  double roughness_rms_m = 0.05;
  double roughness_max_wavelength_m = 50.0;
  double roughness_hurst = 0.8;
};

/// A generated DEM: a plane (optionally tilted) plus ProceduralDetail.
struct TerrainGeneration {
  double size_x_m = 200.0;
  double size_y_m = 200.0;
  double resolution_m = 0.25;
  double west_m = 0.0;    // map easting of the south-west post
  double south_m = 0.0;   // map northing of the south-west post
  std::string crs = "IAU_2015:49910";  // Mars 2000 equirectangular
  double base_elevation_m = 0.0;
  double slope_east_deg = 0.0;   // tilt: elevation rises eastward at tan(slope)
  double slope_north_deg = 0.0;  // and northward at tan(slope)
  ProceduralDetail detail;

  /// Posts per side: size / resolution + 1.
  int width() const;
  int height() const;
  /// Throws an InputError unless the grid has 2 x 2 to kMaxPosts posts.
  void Validate() const;
  static constexpr double kMaxPosts = 1.2e9;
};

/// Throws an InputError when `config` does not Validate().
HeightGrid GenerateTerrain(const TerrainGeneration& config);

/// Adds craters, rocks and roughness to an existing grid (in place).
void AddProceduralDetail(HeightGrid& grid, const ProceduralDetail& detail);

/// Throws the InputError of a crop window [west, east] × [south, north] that
/// leaves posts spanning `span` (both extents named: the user has only the numbers).
void CheckWindowInside(double west_m, double south_m, double east_m, double north_m, const MapRect& span);

/// Resamples `coarse` onto a finer grid covering [west, east] × [south, north]
/// (map coordinates of the new posts) at `resolution_m`, on the coarse grid's
/// triangles. Throws an InputError when the window leaves the coarse DEM or
/// touches one of its holes.
HeightGrid Resample(const HeightGrid& coarse, double west_m, double south_m, double east_m,
                    double north_m, double resolution_m);

}  // namespace marssim::terrain
