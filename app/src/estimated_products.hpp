#pragma once
// The vehicles' own clouds and OctoMaps: each scan placed by its vehicle's
// stack on the poses it estimated (clouds/<vehicle>.ply, maps/<vehicle>.bt and
// the merged ones), and how far that placement lies from the truth-pose
// reference. A vehicle that does not navigate has no estimate; its scans are
// placed on its true poses. Private to the runner.
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "clouds_and_maps.hpp"
#include "marssim/estimation/scan_placer.hpp"
#include "scans.hpp"

namespace marssim::app {

/// How one vehicle's placed scans compare with their truth-pose placement,
/// beam by beam.
struct PlacementFigures {
  std::size_t scans_placed = 0, scans_unplaced = 0, points = 0;
  double displacement_rms_m = 0.0, displacement_max_m = 0.0;
};

class EstimatedProducts {
 public:
  /// `navigates[v]`: vehicle v's stack places its scans. The maps of the others
  /// are the reference's (`reference`), and so is the merged map if none does.
  EstimatedProducts(const World& world, const std::filesystem::path& out, const std::vector<bool>& navigates,
                    const CloudsAndMaps& reference);

  /// Scan `index` (its place in the run's scan plan) was simulated; its
  /// vehicle's stack will place it if it navigates, else its reference is its placement.
  void Expect(std::size_t index, const ScanJob& job, const SimulatedScan& scan);
  /// The map update of scan `index` as the reference computed it, for a
  /// vehicle that does not navigate (the same placement), so it is not cast again.
  void ShareUpdate(std::size_t index, estimation::ScanUpdate&& update);
  /// Vehicle v's stack placed (or could not place) one of its scans.
  void Resolve(std::size_t vehicle, estimation::PlacedScan&& placed);
  /// Maps, in plan order, every scan before the first one still waiting for its
  /// placement, so that the maps do not depend on when they are called;
  /// `all`: every scan, those still waiting as unplaced.
  void MapPlaced(bool all);

  const CloudsAndMaps& clouds_and_maps() const { return clouds_and_maps_; }
  CloudsAndMaps& clouds_and_maps() { return clouds_and_maps_; }
  /// Vehicle v's figures; only for a vehicle that navigates and scans.
  std::optional<PlacementFigures> figures(std::size_t v) const;

 private:
  struct Entry {
    std::size_t vehicle, laser;
    core::Time stamp;  // on the vehicle's clock
    bool resolved;  // placed or not by its vehicle (at once for one that does not navigate)
    std::optional<estimation::PlacedPoints> placed;
    std::vector<Eigen::Vector3d> reference_points_N;  // of a vehicle that navigates, until placed
    std::optional<estimation::ScanUpdate> update;     // of one that does not, from the reference
  };
  struct Displacement {
    PlacementFigures figures;
    double sum_squares = 0.0;
  };

  CloudsAndMaps clouds_and_maps_;
  std::map<std::size_t, Entry> waiting_;  // by plan index
  std::vector<Displacement> displacement_;  // per vehicle
  std::vector<bool> navigates_;
};

}  // namespace marssim::app
