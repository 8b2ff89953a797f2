#pragma once
// A refined DEM: placed points binned about posts at multiples of the post
// spacing in map coordinates (paper §5.3), written as a GeoTIFF of elevation,
// point count and height spread in the map CRS, and scored against the truth
// surfaces and the orbital prior. Private to the runner.
#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

#include "marssim/app/world.hpp"
#include "marssim/estimation/height_cells.hpp"

namespace marssim::app {

/// How a refined DEM's posts lie from the top of the truth surfaces (terrain
/// and meshes) under them, and how the orbital prior's do at the same posts.
struct DemFigures {
  std::size_t posts = 0;
  double rms_m = 0.0, bias_m = 0.0, max_abs_m = 0.0;  // DEM − truth
  std::size_t prior_posts = 0;                        // of those, the posts the prior covers
  double prior_rms_m = 0.0;                           // prior − truth there
};

class RefinedDem {
 public:
  explicit RefinedDem(const World& world);
  void Add(const std::vector<Eigen::Vector3d>& points_N) { cells_.Add(points_N); }
  /// Writes the DEM to `path` (nothing when no post has dem.min_points) and scores it.
  DemFigures Write(const std::string& path) const;

 private:
  const World& w_;
  estimation::HeightCells cells_;
};

}  // namespace marssim::app
