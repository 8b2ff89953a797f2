#pragma once
// The truth-pose reference products of a run, made from the simulated scans:
// each vehicle's cloud and OctoMap and the merged ones (clouds/<vehicle>_truth_poses.ply,
// maps/<vehicle>_truth_poses.bt, …), the bounded cloud samples for the overlap
// evaluator and viewers, the surface-distance statistics, and each laser's
// latest scan. Private to the runner.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "marssim/app/evaluation.hpp"
#include "marssim/app/latest_scan.hpp"
#include "marssim/app/outputs.hpp"
#include "marssim/app/world.hpp"
#include "clouds_and_maps.hpp"
#include "scans.hpp"

namespace marssim::app {

/// A mixed pixel farther than this from the true surface along its normal (or
/// with no surface within the evaluator's ±0.25 m) is a veiling point: off
/// every surface by more than the datasheet's ±30 mm accuracy.
constexpr double kVeilingDistance = 0.030;

/// What the reference products hold for one vehicle.
struct VehicleProducts {
  explicit VehicleProducts(const EvaluationConfig& e)
      : sample(e.sample_cell_m, e.sample_points_per_cell, e.sample_max_points) {}
  CloudSample sample;
  std::optional<CloudSample> unmixed_sample;  // its points that are not mixed pixels, when asked for
  StreamingErrorStats surface, on_terrain, on_meshes;
  std::size_t scans = 0, points = 0, mixed_pixels = 0, dust_points = 0;
  std::size_t veiling_points = 0;  // mixed pixels farther than kVeilingDistance from every surface
};

class ReferenceProducts {
 public:
  /// `out` empty: nothing streams to disk and no surface distances are measured (a viewer).
  ReferenceProducts(const World& world, const std::filesystem::path& out);

  /// The surface distances of a scan's points (evaluation.hpp); thread-safe.
  std::vector<float> SurfaceDistancesOf(const SimulatedScan& scan) const;
  /// Maps a batch of scans in time order and adds them to the clouds
  /// (CloudsAndMaps::Add); returns each scan's map update.
  std::vector<estimation::ScanUpdate> Map(const std::vector<ScanJob>& jobs, const std::vector<SimulatedScan>& scans);
  /// Adds one scan (after Map) to the samples, statistics and latest scans; takes its points.
  void Add(const ScanJob& job, SimulatedScan& scan, const std::vector<float>& distances);

  const VehicleProducts& vehicle(std::size_t v) const { return vehicles_.at(v); }
  /// The agreement of every pair of clouds where they overlap (CloudOverlaps),
  /// of the whole samples or of the points that are not mixed pixels.
  std::vector<CloudOverlap> Overlaps(bool without_mixed_pixels,
                                     const std::function<void(std::size_t, std::size_t)>& progress) const;
  const estimation::OccupancyMapper& map(std::size_t v) const { return clouds_and_maps_.map(v); }
  const estimation::OccupancyMapper& merged_map() const { return clouds_and_maps_.merged_map(); }
  const CloudsAndMaps& clouds_and_maps() const { return clouds_and_maps_; }
  const std::vector<std::vector<LatestScan>>& latest() const { return latest_; }

  /// Closes vehicle v's cloud and writes its map and DEM (CloudsAndMaps::WriteVehicle).
  DemFigures WriteVehicle(std::size_t v) { return clouds_and_maps_.WriteVehicle(v); }
  /// Closes the merged cloud and writes the merged map and DEM.
  DemFigures WriteMerged() { return clouds_and_maps_.WriteMerged(); }

 private:
  const World& w_;
  std::filesystem::path out_;
  std::vector<VehicleProducts> vehicles_;
  CloudsAndMaps clouds_and_maps_;
  std::vector<std::vector<LatestScan>> latest_;    // [vehicle][laser]
};

}  // namespace marssim::app
