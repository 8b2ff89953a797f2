#pragma once
// The truth-pose reference products of a run, made from the simulated scans:
// each vehicle's cloud (streamed to clouds/<vehicle>.ply) and OctoMap, the
// merged cloud and map, the bounded cloud samples for the overlap evaluator
// and viewers, the surface-distance statistics, and each laser's latest scan.
// Private to the runner.
#include <filesystem>
#include <memory>
#include <vector>

#include "marssim/app/evaluation.hpp"
#include "marssim/app/latest_scan.hpp"
#include "marssim/app/outputs.hpp"
#include "marssim/app/world.hpp"
#include "marssim/estimation/occupancy_mapper.hpp"
#include "scans.hpp"

namespace marssim::app {

/// What the reference products hold for one vehicle.
struct VehicleProducts {
  explicit VehicleProducts(const EvaluationConfig& e)
      : sample(e.sample_cell_m, e.sample_points_per_cell, e.sample_max_points) {}
  std::unique_ptr<PlyStream> cloud;  // with an output folder
  CloudSample sample;
  StreamingErrorStats surface, on_terrain, on_meshes;
  std::size_t scans = 0, points = 0;
};

class ReferenceProducts {
 public:
  /// `out` empty: nothing streams to disk and no surface distances are measured (a viewer).
  ReferenceProducts(const World& world, const std::filesystem::path& out);

  /// The surface distances of a scan's points (evaluation.hpp); thread-safe.
  std::vector<float> SurfaceDistancesOf(const SimulatedScan& scan) const;
  /// Maps a batch of scans in time order: the ray keys of each scan in
  /// parallel, then their updates applied in order to the vehicle's map and the
  /// merged map (different trees, filled in parallel).
  void Map(const std::vector<ScanJob>& jobs, const std::vector<SimulatedScan>& scans);
  /// Adds one scan (after Map) to the clouds, samples, statistics and latest scans; takes its points.
  void Add(const ScanJob& job, SimulatedScan& scan, const std::vector<float>& distances);

  const VehicleProducts& vehicle(std::size_t v) const { return vehicles_.at(v); }
  const estimation::OccupancyMapper& map(std::size_t v) const { return maps_.at(v); }
  const estimation::OccupancyMapper& merged_map() const { return maps_.back(); }
  const std::vector<std::vector<LatestScan>>& latest() const { return latest_; }

  /// Closes vehicle v's cloud and writes its map, maps/<vehicle>.bt.
  void WriteVehicle(std::size_t v);
  /// Closes the merged cloud and writes maps/merged.bt.
  void WriteMerged();

 private:
  const World& w_;
  std::filesystem::path out_;
  std::vector<VehicleProducts> vehicles_;
  std::unique_ptr<PlyStream> merged_cloud_;
  std::vector<estimation::OccupancyMapper> maps_;  // per vehicle, then the merged one
  std::vector<std::vector<LatestScan>> latest_;    // [vehicle][laser]
};

}  // namespace marssim::app
