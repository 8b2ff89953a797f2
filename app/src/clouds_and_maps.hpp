#pragma once
// One set of a run's clouds, OctoMaps and refined DEMs, made of placed scans:
// each vehicle's and the merged ones. A run keeps two such sets: the vehicles'
// own (on their estimated poses) and the truth-pose reference. Private to the runner.
#include <Eigen/Core>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "marssim/app/outputs.hpp"
#include "marssim/app/world.hpp"
#include "marssim/estimation/occupancy_mapper.hpp"
#include "refined_dem.hpp"

namespace marssim::app {

class CloudsAndMaps {
 public:
  /// Streams to clouds/<vehicle><suffix>.ply and clouds/merged<suffix>.ply,
  /// and writes maps/<vehicle><suffix>.bt, maps/merged<suffix>.bt and the
  /// DEMs maps/<vehicle><suffix>_dem.tif and maps/merged<suffix>_dem.tif;
  /// `out` empty: keeps the maps only (a viewer). With a `mirror`, it builds
  /// only the vehicle maps `builds[v]` says, and the merged one if any, and
  /// takes the others from the mirror, whose scans are the same.
  CloudsAndMaps(const World& world, const std::filesystem::path& out, const std::string& suffix,
                const CloudsAndMaps* mirror = nullptr, std::vector<bool> builds = {});

  /// A scan placed in N: its laser's position and its points, and its map
  /// update when another set already computed it from the same placement.
  struct Scan {
    std::size_t vehicle;
    const Eigen::Vector3d* origin_N;
    const std::vector<Eigen::Vector3d>* points_N;
    const estimation::ScanUpdate* update = nullptr;
  };
  /// Maps scans in the order given: the ray keys of each scan without an update
  /// in parallel, then the updates applied in order to each vehicle's map and DEM
  /// and to the merged ones (different trees, filled in parallel), and appends
  /// them to the clouds. Returns the updates it computed (empty for those given).
  std::vector<estimation::ScanUpdate> Add(const std::vector<Scan>& scans);

  const estimation::OccupancyMapper& map(std::size_t v) const {
    return builds_.at(v) ? maps_.at(v) : mirror_->map(v);
  }
  const estimation::OccupancyMapper& merged_map() const { return builds_.back() ? maps_.back() : mirror_->merged_map(); }
  /// Closes vehicle v's cloud and writes its map and DEM; returns the DEM's figures.
  DemFigures WriteVehicle(std::size_t v);
  /// Closes the merged cloud and writes the merged map and DEM; returns the DEM's figures.
  DemFigures WriteMerged();

 private:
  const World& w_;
  std::filesystem::path out_;
  std::string suffix_;
  const CloudsAndMaps* mirror_;
  std::vector<bool> builds_;  // per vehicle, then the merged map: built here, or the mirror's
  std::vector<std::unique_ptr<PlyStream>> clouds_;  // per vehicle, then the merged one; with an output folder
  std::vector<estimation::OccupancyMapper> maps_;   // per vehicle, then the merged one
  std::vector<RefinedDem> dems_;                    // per vehicle, then the merged one
  const RefinedDem& dem(std::size_t k) const { return builds_.at(k) ? dems_.at(k) : mirror_->dem(k); }
};

}  // namespace marssim::app
