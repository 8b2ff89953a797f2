#include "summary.hpp"

#include <algorithm>

#include "marssim/core/atomic_file.hpp"
#include "marssim/core/error.hpp"
#include "marssim/core/rotation.hpp"
#include "marssim/terrain/dem_io.hpp"
#include "marssim/terrain/ray_scene.hpp"

namespace marssim::app {

void PhaseTimer::Lap(const std::string& phase) {
  const auto now = std::chrono::steady_clock::now();
  seconds_[phase] += std::chrono::duration<double>(now - last_).count();
  last_ = now;
}

nlohmann::ordered_json SceneJson(const World& w) {
  nlohmann::ordered_json j;
  j["scene"] = w.config.name;
  j["scene_file"] = w.config.file;
  j["scene_hash"] = w.config.hash;
  j["overrides"] = nlohmann::ordered_json::array();
  for (const core::YamlOverride& o : w.config.overrides) j["overrides"].push_back(o.Text());
  j["seed"] = w.config.seed;
  j["planet"] = w.planet->name;
  j["map_crs"] = terrain::CrsName(w.grid->georef().crs_wkt);
  const Eigen::Vector3d& o = w.frame.origin_M();
  j["octomap_origin_m"] = {o.x(), o.y(), o.z()};
  j["latitude_deg"] = core::RadToDeg(w.latitude_rad);
  j["latitude_from_crs"] = w.latitude_known;
  return j;
}

nlohmann::ordered_json StatsJson(const ErrorStats& s) {
  return {{"count", s.count}, {"rms_m", s.rms_m}, {"mean_m", s.mean_m}, {"p95_m", s.p95_m}};
}

void AddMissionJson(const vehicles::MissionFigures& f, nlohmann::ordered_json* j) {
  (*j)["mission_complete"] = f.mission_complete;
  (*j)["cross_track_rms_m"] = f.cross_track_rms_m;
  (*j)["cross_track_max_m"] = f.cross_track_max_m;
  (*j)["energy_j"] = f.energy_j;
}

nlohmann::ordered_json PlacementJson(const PlacementFigures& f) {
  nlohmann::ordered_json j;
  j["scans_placed"] = f.scans_placed;
  j["scans_unplaced"] = f.scans_unplaced;
  j["points"] = f.points;
  j["displacement_rms_m"] = f.displacement_rms_m;
  j["displacement_max_m"] = f.displacement_max_m;
  return j;
}

nlohmann::ordered_json DemJson(const DemFigures& f) {
  nlohmann::ordered_json j;
  j["posts"] = f.posts;
  j["rms_m"] = f.rms_m;
  j["bias_m"] = f.bias_m;
  j["max_abs_m"] = f.max_abs_m;
  j["prior_posts"] = f.prior_posts;
  if (f.prior_posts > 0) j["prior_rms_m"] = f.prior_rms_m;
  return j;
}

nlohmann::ordered_json NavigationJson(const NavigationFigures& f) {
  nlohmann::ordered_json j;
  j["epochs"] = f.epochs;
  j["final_horizontal_error_m"] = f.final_horizontal_error_m;
  j["final_vertical_error_m"] = f.final_vertical_error_m;
  j["final_horizontal_sigma_m"] = f.final_horizontal_sigma_m;
  j["final_error_percent_of_distance"] = f.final_error_percent_of_distance;
  j["position_ate_rms_m"] = f.position_ate_rms_m;
  j["position_ate_rms_first_half_m"] = f.position_ate_rms_first_half_m;
  j["position_ate_rms_second_half_m"] = f.position_ate_rms_second_half_m;
  j["heading_rms_deg"] = f.heading_rms_deg;
  j["vertical_rms_m"] = f.vertical_rms_m;
  j["attitude_rms_deg"] = f.attitude_rms_deg;
  for (const auto& [name, nees] : {std::pair{"position", f.position_nees}, std::pair{"velocity", f.velocity_nees},
                                    std::pair{"attitude", f.attitude_nees}}) {
    j[std::string(name) + "_nees_mean"] = nees.mean;
    j[std::string(name) + "_nees_in_95_band"] = nees.in_band;
  }
  j["roll_rms_second_half_deg"] = f.roll_rms_second_half_deg;
  j["pitch_rms_second_half_deg"] = f.pitch_rms_second_half_deg;
  j["rpe_10m_rms_m"] = f.rpe_10m_rms_m;
  j["rpe_100m_rms_m"] = f.rpe_100m_rms_m;
  return j;
}

nlohmann::ordered_json OverlapsJson(const World& w, const std::vector<CloudOverlap>& overlaps,
                                    const std::vector<CloudOverlap>& unmixed) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const CloudOverlap& o : overlaps) {
    j.push_back({{"a", w.vehicles[o.a].name},
                 {"b", w.vehicles[o.b].name},
                 {"radius_m", w.config.evaluation.overlap_radius_m},
                 {"points", o.stats.count},
                 {"rms_m", o.stats.rms_m},
                 {"p95_m", o.stats.p95_m}});
    for (const CloudOverlap& u : unmixed) {
      if (u.a != o.a || u.b != o.b) continue;
      j.back()["without_mixed_pixels"] = {{"points", u.stats.count}, {"rms_m", u.stats.rms_m}, {"p95_m", u.stats.p95_m}};
    }
  }
  return j;
}

nlohmann::ordered_json FaultsJson(const std::vector<Fault>& faults) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const Fault& f : faults) j.push_back({{"vehicle", f.vehicle}, {"t_s", f.t_s}, {"what", f.what}});
  return j;
}

nlohmann::ordered_json SaturationJson(const std::vector<Saturation>& saturation) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const Saturation& s : saturation) {
    j.push_back({{"vehicle", s.vehicle}, {"sensor", s.sensor}, {"samples", s.samples}, {"first_t_s", s.first_t_s},
                 {"last_t_s", s.last_t_s}});
  }
  return j;
}

void AddTimingJson(const World& w, const PhaseTimer& timer, double wall_s, nlohmann::ordered_json* summary) {
  (*summary)["sim_time_s"] = w.config.duration_s;
  (*summary)["wall_time_s"] = wall_s;
  (*summary)["real_time_factor"] = w.config.duration_s / std::max(1e-9, wall_s);
  nlohmann::ordered_json phases;
  for (const auto& [phase, s] : w.startup_phases_s) phases[phase] = s;
  for (const auto& [phase, s] : timer.seconds()) phases[phase] = s;
  (*summary)["wall_time_by_phase_s"] = phases;
  // Tiles are built when a beam first reaches them: how much of the DEM the lasers touched.
  (*summary)["terrain_tiles_built"] = {{"built", w.scene->TerrainTilesBuilt()}, {"of", w.scene->TerrainTileCount()}};
}

void WriteSummary(const std::filesystem::path& out, const nlohmann::ordered_json& summary) {
  core::WriteFileAtomically(out / "summary.json", summary.dump(2) + "\n");
}

}  // namespace marssim::app
