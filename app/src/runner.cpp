#include "marssim/app/runner.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>

#include "marssim/app/evaluation.hpp"
#include "marssim/app/outputs.hpp"
#include "marssim/app/sensor_streams.hpp"
#include "marssim/core/error.hpp"
#include "marssim/core/parallel.hpp"
#include "marssim/core/rotation.hpp"
#include "marssim/estimation/occupancy_mapper.hpp"
#include "marssim/terrain/dem_io.hpp"
#include "scans.hpp"

namespace marssim::app {
namespace {

using core::Time;
namespace fs = std::filesystem;

constexpr Time kChunk = core::kNanosecondsPerSecond;  // sim time simulated per parallel batch

/// What a run has gathered for one vehicle so far.
struct VehicleState {
  std::vector<Eigen::Vector3d> cloud_N;
  std::vector<Eigen::Vector3f> normals_N;
  std::vector<std::uint32_t> surfaces;
  std::size_t scans = 0;
};

/// Wall time spent per phase, for summary.json.
class PhaseTimer {
 public:
  void Lap(const std::string& phase) {
    const auto now = std::chrono::steady_clock::now();
    seconds_[phase] += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }
  nlohmann::ordered_json Json() const {
    nlohmann::ordered_json j;
    for (const auto& [phase, s] : seconds_) j[phase] = s;
    return j;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  std::map<std::string, double> seconds_;
};

nlohmann::ordered_json StatsJson(const ErrorStats& s) {
  return {{"count", s.count}, {"rms_m", s.rms_m}, {"mean_m", s.mean_m}, {"p95_m", s.p95_m}};
}

/// Wheel or rotor states of a physics vehicle at 100 Hz.
void WriteStates(const std::string& path, const vehicles::VehicleRun& run) {
  const OutputFile f = CreateOutputFile(path);
  std::fprintf(f.get(), "t_true_s");
  for (const auto& c : run.state_header) std::fprintf(f.get(), ",%s", c.c_str());
  std::fprintf(f.get(), "\n");
  for (const auto& row : run.state_rows) {
    std::fprintf(f.get(), "%.6f", row[0]);
    for (std::size_t k = 1; k < row.size(); ++k) std::fprintf(f.get(), ",%.6g", row[k]);
    std::fprintf(f.get(), "\n");
  }
}

void MakeDirs(const std::string& out) {
  for (const char* sub : {"clouds", "maps", "trajectories", "truth", "states"}) {
    std::error_code ec;
    fs::create_directories(fs::path(out) / sub, ec);
    if (ec) throw core::InputError(out + ": cannot create output folder (" + ec.message() + ")");
  }
}

}  // namespace

struct Simulation::State {
  explicit State(const World& world) : w(world) {}
  const World& w;
  fs::path out;
  std::vector<ScanJob> jobs;
  std::size_t next_job = 0;
  Time now = 0;
  std::vector<VehicleState> gathered;  // per vehicle
  std::vector<std::vector<LatestScan>> latest;
  // Map k < vehicles is that vehicle's own; the last one merges every scan.
  std::vector<estimation::OccupancyMapper> maps;
  std::unique_ptr<ScanStreams> streams;
  std::unique_ptr<ProgressLine> progress;
  PhaseTimer timer;
  std::chrono::steady_clock::time_point wall_start = std::chrono::steady_clock::now();

  double wall() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count(); }
  void SimulateChunk(std::size_t begin, std::size_t end);
  void Write();
};

Simulation::Simulation(const World& w, const std::string& out_dir, bool progress) : s_(std::make_unique<State>(w)) {
  s_->jobs = PlanScans(w);
  s_->gathered.resize(w.vehicles.size());
  for (const VehicleInstance& v : w.vehicles) s_->latest.emplace_back(v.lasers.size());
  for (std::size_t k = 0; k <= w.vehicles.size(); ++k) s_->maps.emplace_back(w.config.mapping);
  s_->progress = std::make_unique<ProgressLine>(progress);
  if (!out_dir.empty()) {
    MakeDirs(out_dir);
    s_->out = out_dir;
    s_->streams = std::make_unique<ScanStreams>(w, s_->out);
  }
}

Simulation::~Simulation() = default;

void Simulation::AdvanceTo(Time t) {
  State& s = *s_;
  s.timer.Lap("frames");  // what the caller did since the last step: drawing frames, or nothing
  t = std::min(t, end());
  while (s.next_job < s.jobs.size() && s.jobs[s.next_job].t_first < t) {
    const Time chunk_end = std::min(t, s.jobs[s.next_job].t_first + kChunk);
    std::size_t stop = s.next_job;
    while (stop < s.jobs.size() && s.jobs[stop].t_first < chunk_end) ++stop;
    s.SimulateChunk(s.next_job, stop);
    s.next_job = stop;
    s.progress->Update("sim", core::ToSeconds(chunk_end), s.w.config.duration_s, s.wall());
  }
  s.now = std::max(s.now, t);
}

void Simulation::State::SimulateChunk(std::size_t begin, std::size_t end) {
  std::vector<ScanOutput> results(end - begin);
  core::ParallelFor(results.size(), [&](std::size_t i) { results[i] = SimulateScan(w, jobs[begin + i]); });
  timer.Lap("lasers");
  // The ray casting of each scan is done once, in parallel over the scans; its
  // updates then go, in time order, to the vehicle's map and to the merged map
  // (different trees, so the two fill in parallel).
  std::vector<estimation::ScanUpdate> updates(results.size());
  core::ParallelFor(results.size(), [&](std::size_t i) {
    std::vector<Eigen::Vector3d> p;
    p.reserve(results[i].points_N.size());
    for (const auto& q : results[i].points_N) p.push_back(core::MapFrame::NavToLocalEnu(q));
    updates[i] = maps.back().ComputeUpdate(core::MapFrame::NavToLocalEnu(results[i].origin_N), p, false);
  });
  core::ParallelFor(2, [&](std::size_t which) {
    for (std::size_t i = 0; i < results.size(); ++i) {
      maps[which == 0 ? jobs[begin + i].vehicle : maps.size() - 1].Apply(updates[i]);
    }
  });
  timer.Lap("mapping");
  for (std::size_t i = 0; i < results.size(); ++i) {
    const ScanJob& job = jobs[begin + i];
    VehicleState& v = gathered[job.vehicle];
    ScanOutput& r = results[i];
    if (streams) streams->Write(w, job, r);
    v.cloud_N.insert(v.cloud_N.end(), r.points_N.begin(), r.points_N.end());
    v.normals_N.insert(v.normals_N.end(), r.normals_N.begin(), r.normals_N.end());
    v.surfaces.insert(v.surfaces.end(), r.surfaces.begin(), r.surfaces.end());
    ++v.scans;
    LatestScan& latest_scan = latest[job.vehicle][job.laser];
    latest_scan.t_first = job.t_first;
    latest_scan.origin_N = r.origin_N;
    latest_scan.points_N = std::move(r.points_N);
  }
}

Time Simulation::time() const { return s_->now; }
Time Simulation::end() const { return core::FromSeconds(s_->w.config.duration_s); }
double Simulation::wall_s() const { return s_->wall(); }
const World& Simulation::world() const { return s_->w; }
const std::vector<Eigen::Vector3d>& Simulation::cloud_N(std::size_t vehicle) const {
  return s_->gathered.at(vehicle).cloud_N;
}
const std::vector<std::vector<LatestScan>>& Simulation::latest_scans() const { return s_->latest; }

const estimation::OccupancyMapper& Simulation::merged_map() const { return s_->maps.back(); }

void Simulation::WriteOutputs() {
  if (!s_->streams) throw std::logic_error("Simulation::WriteOutputs without an output folder");
  AdvanceTo(end());
  s_->progress->Done();
  s_->Write();
}

void Simulation::State::Write() {
  timer.Lap("lasers");
  WriteInertialStreams(w, out);
  timer.Lap("inertial sensors");

  nlohmann::ordered_json summary;
  summary["scene"] = w.config.name;
  summary["scene_file"] = w.config.file;
  summary["seed"] = w.config.seed;
  summary["planet"] = w.planet->name;
  summary["map_crs"] = terrain::CrsName(w.grid->georef().crs_wkt);
  const Eigen::Vector3d& o = w.frame.origin_M();
  summary["octomap_origin_m"] = {o.x(), o.y(), o.z()};
  summary["latitude_deg"] = core::RadToDeg(w.latitude_rad);
  summary["latitude_from_crs"] = w.latitude_known;

  std::vector<ColouredCloud> merged;
  nlohmann::ordered_json vehicles = nlohmann::ordered_json::array();
  for (std::size_t v = 0; v < w.vehicles.size(); ++v) {
    const VehicleInstance& vi = w.vehicles[v];
    const VehicleState& s = gathered[v];
    const ColouredCloud cloud{&s.cloud_N, KindColour(vi.kind)};
    WriteCloudPly((out / "clouds" / (vi.name + ".ply")).string(), w.frame, {cloud});
    merged.push_back(cloud);
    maps[v].WriteBinary((out / "maps" / (vi.name + ".bt")).string());
    WriteTum((out / "trajectories" / (vi.name + "_truth.tum")).string(), w.frame, vi.truth);

    timer.Lap("writing");
    const std::vector<float> d = SurfaceDistances(*w.scene, s.cloud_N, s.normals_N);
    std::vector<float> on_terrain, on_meshes;
    for (std::size_t k = 0; k < d.size(); ++k) {
      (terrain::RayScene::IsTerrain(s.surfaces[k]) ? on_terrain : on_meshes).push_back(d[k]);
    }
    nlohmann::ordered_json j;
    j["name"] = vi.name;
    j["kind"] = vi.kind;
    j["scans"] = s.scans;
    j["points"] = s.cloud_N.size();
    j["distance_travelled_m"] = vi.truth.PathLength();
    j["surface_distance"] = StatsJson(Summarise(d));
    j["surface_distance_terrain"] = StatsJson(Summarise(on_terrain));
    j["surface_distance_meshes"] = StatsJson(Summarise(on_meshes));
    j["map_occupied_voxels"] = maps[v].occupied_leaf_count();
    if (vi.physics) {
      j["mission_complete"] = vi.physics->mission_complete;
      j["cross_track_rms_m"] = vi.physics->cross_track_rms_m;
      j["cross_track_max_m"] = vi.physics->cross_track_max_m;
      j["energy_j"] = vi.physics->energy_j;
      WriteStates((out / "states" / (vi.name + ".csv")).string(), *vi.physics);
    }
    vehicles.push_back(j);
    timer.Lap("evaluation");
  }
  summary["vehicles"] = vehicles;

  nlohmann::ordered_json overlaps = nlohmann::ordered_json::array();
  for (std::size_t a = 0; a < w.vehicles.size(); ++a) {
    for (std::size_t b = a + 1; b < w.vehicles.size(); ++b) {
      const ErrorStats s = CloudAgreement(gathered[a].cloud_N, gathered[b].cloud_N, w.config.evaluation.overlap_radius_m,
                                          w.config.evaluation.overlap_min_neighbours);
      overlaps.push_back({{"a", w.vehicles[a].name},
                          {"b", w.vehicles[b].name},
                          {"radius_m", w.config.evaluation.overlap_radius_m},
                          {"points", s.count},
                          {"rms_m", s.rms_m},
                          {"p95_m", s.p95_m}});
    }
  }
  summary["cloud_overlaps"] = overlaps;
  timer.Lap("evaluation");

  WriteCloudPly((out / "clouds" / "merged.ply").string(), w.frame, merged);
  maps.back().WriteBinary((out / "maps" / "merged.bt").string());
  summary["merged_map_occupied_voxels"] = maps.back().occupied_leaf_count();
  terrain::WriteDem(*w.grid, (out / "truth" / "terrain.tif").string());
  terrain::TriangleMesh all_meshes;
  for (const auto& m : w.meshes_M) terrain::Append(all_meshes, m);
  terrain::WriteMeshPly(all_meshes, (out / "truth" / "meshes.ply").string());

  timer.Lap("writing");
  nlohmann::ordered_json faults = nlohmann::ordered_json::array();
  for (const Fault& f : w.faults) faults.push_back({{"vehicle", f.vehicle}, {"t_s", f.t_s}, {"what", f.what}});
  summary["faults"] = faults;
  summary["sim_time_s"] = w.config.duration_s;
  summary["wall_time_s"] = wall();
  summary["real_time_factor"] = w.config.duration_s / std::max(1e-9, wall());
  summary["wall_time_by_phase_s"] = timer.Json();
  std::ofstream((out / "summary.json").string()) << summary.dump(2) << "\n";
}

void RunScene(const World& w, const RunOptions& options) {
  Simulation sim(w, options.out_dir, options.progress);
  for (const Time t : options.frame_times) {
    sim.AdvanceTo(t);
    if (options.on_frame) options.on_frame(sim);
  }
  sim.WriteOutputs();
}

}  // namespace marssim::app
