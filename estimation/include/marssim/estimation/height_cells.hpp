#pragma once
// Points binned into square cells about the posts of a north-up grid in N,
// each keeping the count and moments of its points: the local elevation model
// prior matching searches with, and the refined DEM a vehicle maps from its
// placed scans (paper §5.3, after Carle & Barfoot 2010).
#include <Eigen/Core>

#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "marssim/estimation/prior_map.hpp"

namespace marssim::estimation {

struct HeightCell {
  int count = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();  // of the points, in N
  double sum_z2 = 0.0;
  double sum_time_s = 0.0;  // of the times its points were added at (HeightCells::Add)
  Eigen::Vector3d mean() const { return sum / count; }
  double mean_time_s() const { return sum_time_s / count; }
  /// The spread of the points' z about their mean (population variance) [m²].
  double variance_z() const;
};

/// A cell's column (along east) and row (along north) about the grid's post (0, 0).
using CellIndex = Eigen::Vector2i;

/// Cells centred on the posts north0_m + j·spacing_m, east0_m + i·spacing_m:
/// a point belongs to its nearest post.
class HeightCells {
 public:
  HeightCells(double north0_m, double east0_m, double spacing_m);

  /// Points seen at `time_s` (on any time axis the caller keeps; prior
  /// matching uses it to know when each cell was seen).
  void Add(const std::vector<Eigen::Vector3d>& points_N, double time_s = 0.0);
  void clear() { cells_.clear(); }
  std::size_t size() const { return cells_.size(); }

  /// The cells of at least `min_points` points, row by row from the south (in
  /// a row, in a fixed order of their columns), not in the hash's order, which
  /// differs between library builds.
  std::vector<std::pair<CellIndex, const HeightCell*>> Sorted(int min_points) const;

  /// The cells of at least `min_points` points as rasters over their bounding
  /// posts. Empty (no column) when no cell has that many.
  struct Rasters {
    ElevationPrior height;           // each cell's mean height above O at its post; NaN elsewhere
    std::vector<float> count;        // its points, 0 elsewhere (as height.height_m)
    std::vector<float> sigma_m;      // their heights' standard deviation, NaN elsewhere
  };
  Rasters Raster(int min_points) const;

 private:
  /// j·2³² + the column's 32 bits: rows in order, negative ones too (a
  /// multiplication, since shifting a negative value left is undefined).
  static std::int64_t Key(int i, int j) { return static_cast<std::int64_t>(j) * (std::int64_t{1} << 32) + static_cast<std::uint32_t>(i); }
  double north0_m_, east0_m_, spacing_m_;
  std::unordered_map<std::int64_t, HeightCell> cells_;
};

}  // namespace marssim::estimation
