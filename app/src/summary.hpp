#pragma once
// summary.json (docs/outputs.md): what a run reports, assembled from the fixed
// model, the simulation's figures and the evaluators' results, and written
// last and atomically. Private to the runner.
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "estimated_products.hpp"
#include "inertial_sensors.hpp"
#include "navigation_evaluation.hpp"
#include "marssim/app/evaluation.hpp"
#include "marssim/app/world.hpp"
#include "marssim/vehicles/fleet.hpp"

namespace marssim::app {

/// Wall time spent per phase of the stepped run.
class PhaseTimer {
 public:
  /// Adds the time since the last lap to `phase`.
  void Lap(const std::string& phase);
  const std::map<std::string, double>& seconds() const { return seconds_; }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  std::map<std::string, double> seconds_;
};

/// The scene's identity and frame: scene, scene_file, seed, planet, map_crs,
/// octomap_origin_m, latitude_deg, latitude_from_crs.
nlohmann::ordered_json SceneJson(const World& world);
nlohmann::ordered_json StatsJson(const ErrorStats& stats);
/// mission_complete, cross_track_rms_m, cross_track_max_m, energy_j, added to `vehicle`.
void AddMissionJson(const vehicles::MissionFigures& figures, nlohmann::ordered_json* vehicle);
nlohmann::ordered_json NavigationJson(const NavigationFigures& figures);
/// scans_placed, scans_unplaced, points, displacement_rms_m, displacement_max_m.
nlohmann::ordered_json PlacementJson(const PlacementFigures& figures);
/// posts, rms_m, bias_m, max_abs_m, prior_posts, and prior_rms_m when the prior covers a post.
nlohmann::ordered_json DemJson(const DemFigures& figures);
/// `unmixed`: the same pairs' overlaps without their mixed pixels (evaluation.overlap_without_mixed_pixels), or none.
nlohmann::ordered_json OverlapsJson(const World& world, const std::vector<CloudOverlap>& overlaps,
                                    const std::vector<CloudOverlap>& unmixed);
nlohmann::ordered_json FaultsJson(const std::vector<Fault>& faults);
nlohmann::ordered_json SaturationJson(const std::vector<Saturation>& saturation);
/// sim_time_s, wall_time_s, real_time_factor and wall_time_by_phase_s
/// (start-up phases first, then the stepped ones), added to `summary`.
void AddTimingJson(const World& world, const PhaseTimer& timer, double wall_s, nlohmann::ordered_json* summary);
/// Writes OUT/summary.json through a temporary file and a rename: a folder
/// without it is visibly incomplete.
void WriteSummary(const std::filesystem::path& out, const nlohmann::ordered_json& summary);

}  // namespace marssim::app
