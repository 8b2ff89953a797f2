#pragma once
// An orbital prior map as the rover holds it: a plain elevation grid in N
// (the app reads the product with GDAL; estimation stays GDAL-free), and the
// surface scan registration sees in it.
#include <Eigen/Core>

#include <optional>
#include <vector>

#include "marssim/estimation/surface_map.hpp"

namespace marssim::estimation {

/// Heights on a regular north-up grid of posts, in N: post (i, j) sits at
/// north = north0_m + j·spacing_m, east = east0_m + i·spacing_m, its height
/// above the scene origin O (up, so z_N = −height). NaN posts are holes.
struct ElevationPrior {
  double north0_m = 0.0, east0_m = 0.0;
  double spacing_m = 1.0;
  int columns = 0, rows = 0;        // along east, along north
  std::vector<float> height_m;      // row-major, j·columns + i
  /// The product's stated vertical noise per post (1σ) [m]: the planes' thickness.
  double vertical_sigma_m = 0.0;
  float at(int i, int j) const { return height_m[static_cast<std::size_t>(j) * columns + i]; }
  void Validate() const;            // core::InputError: a size that does not match, no valid post
};

/// The prior's surface for point-to-plane registration: the plane under a
/// point is the grid's triangle there (cells split along the diagonal from
/// post (i+1, j) to (i, j+1), as the simulator's height grid is).
class PriorSurface : public SurfaceModel {
 public:
  explicit PriorSurface(const ElevationPrior& prior);
  std::optional<SurfacePatch> PatchNear(const Eigen::Vector3d& q) const override;
  /// The height above O under (north, east) on the triangles; none outside or in a hole.
  std::optional<double> HeightAt(double north_m, double east_m) const;

 private:
  struct Triangle {
    double height, dh_dnorth, dh_deast;
  };
  std::optional<Triangle> TriangleAt(double north_m, double east_m) const;
  const ElevationPrior& prior_;
};

}  // namespace marssim::estimation
