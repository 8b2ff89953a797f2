#include "marssim/app/runner.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "marssim/app/evaluation.hpp"
#include "marssim/app/outputs.hpp"
#include "marssim/core/error.hpp"
#include "marssim/core/parallel.hpp"
#include "marssim/estimation/occupancy_mapper.hpp"
#include "marssim/terrain/dem_io.hpp"
#include "inertial_sensors.hpp"
#include "scans.hpp"
#include "sensor_recorder.hpp"
#include "summary.hpp"
#include "vehicle_motion.hpp"

namespace marssim::app {
namespace {

using core::Time;
namespace fs = std::filesystem;

constexpr Time kChunk = core::kNanosecondsPerSecond;  // sim time simulated per parallel batch

/// What a run has gathered for one vehicle so far. Its cloud streams to disk;
/// only a bounded sample of it stays, for the overlap evaluator and viewers.
struct VehicleState {
  explicit VehicleState(const EvaluationConfig& e) : sample(e.sample_cell_m, e.sample_points_per_cell, e.sample_max_points) {}
  std::unique_ptr<PlyStream> cloud;
  CloudSample sample;
  StreamingErrorStats surface, on_terrain, on_meshes;
  std::size_t scans = 0, points = 0;
};

/// Wheel or rotor states of a physics vehicle at 100 Hz.
void WriteStates(const std::string& path, const StateLog& log) {
  const OutputFile f = CreateOutputFile(path);
  std::fprintf(f.get(), "t_true_s");
  for (const auto& c : log.header) std::fprintf(f.get(), ",%s", c.c_str());
  std::fprintf(f.get(), "\n");
  for (const auto& row : log.rows) {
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
  explicit State(const World& world) : w(world), motion(world) {
    for (std::size_t v = 0; v < world.vehicles.size(); ++v) {
      clocks.emplace_back(world.vehicles[v].clock);
      inertial.emplace_back(world, v);
    }
  }
  const World& w;
  VehicleMotion motion;
  std::vector<sensors::ReadoutClock> clocks;  // per vehicle
  std::vector<InertialSensors> inertial;      // per vehicle
  std::vector<std::unique_ptr<SensorRecorder>> recorders;  // per vehicle, with an output folder
  fs::path out;
  std::vector<ScanJob> jobs;
  std::size_t next_job = 0;
  Time now = 0;
  std::vector<VehicleState> gathered;  // per vehicle
  std::unique_ptr<PlyStream> merged_cloud;
  std::vector<std::vector<LatestScan>> latest;
  // Map k < vehicles is that vehicle's own; the last one merges every scan.
  std::vector<estimation::OccupancyMapper> maps;
  std::unique_ptr<ProgressLine> progress;
  PhaseTimer timer;
  std::chrono::steady_clock::time_point wall_start = std::chrono::steady_clock::now();

  double wall() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count(); }
  /// Physics up to t, then the inertial samples whose truth is final by then.
  void StepTo(Time t);
  void Deliver(std::size_t vehicle, const comm::Delivery& d) {
    if (!recorders.empty()) recorders[vehicle]->Consume(d);
  }
  void SimulateChunk(std::size_t begin, std::size_t end);
  void Write();
  std::vector<CloudOverlap> Overlaps();
};

Simulation::Simulation(const World& w, const std::string& out_dir, bool progress) : s_(std::make_unique<State>(w)) {
  s_->jobs = PlanScans(w);
  for (std::size_t v = 0; v < w.vehicles.size(); ++v) s_->gathered.emplace_back(w.config.evaluation);
  for (const VehicleModel& v : w.vehicles) s_->latest.emplace_back(v.lasers.size());
  for (std::size_t k = 0; k <= w.vehicles.size(); ++k) s_->maps.emplace_back(w.config.mapping);
  s_->progress = std::make_unique<ProgressLine>(progress);
  if (!out_dir.empty()) {
    MakeDirs(out_dir);
    s_->out = out_dir;
    for (std::size_t v = 0; v < w.vehicles.size(); ++v) {
      s_->recorders.push_back(std::make_unique<SensorRecorder>(w.vehicles[v], s_->out / "sensors" / w.vehicles[v].name));
      s_->gathered[v].cloud = std::make_unique<PlyStream>((s_->out / "clouds" / (w.vehicles[v].name + ".ply")).string(), w.frame);
    }
    s_->merged_cloud = std::make_unique<PlyStream>((s_->out / "clouds" / "merged.ply").string(), w.frame);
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
    s.StepTo(s.jobs[stop - 1].t_first + kLongestScan);  // every beam of the chunk has fired
    s.SimulateChunk(s.next_job, stop);
    s.next_job = stop;
    s.progress->Update("sim", core::ToSeconds(chunk_end), s.w.config.duration_s, s.wall());
  }
  s.StepTo(t);
  s.now = std::max(s.now, t);
}

void Simulation::State::StepTo(Time t) {
  motion.AdvanceTo(t);
  timer.Lap("physics");
  if (recorders.empty()) return;  // nothing consumes inertial messages
  const bool complete = t >= core::FromSeconds(w.config.duration_s);
  for (std::size_t v = 0; v < w.vehicles.size(); ++v) {
    inertial[v].EmitUntil(motion.truth(v), complete, t, clocks[v], *recorders[v]);
  }
  timer.Lap("inertial sensors");
}

void Simulation::State::SimulateChunk(std::size_t begin, std::size_t end) {
  std::vector<SimulatedScan> results(end - begin);
  std::vector<std::vector<float>> distances(end - begin);
  core::ParallelFor(results.size(), [&](std::size_t i) {
    results[i] = SimulateScan(w, motion.truth(jobs[begin + i].vehicle), clocks[jobs[begin + i].vehicle], jobs[begin + i]);
    if (!recorders.empty()) distances[i] = SurfaceDistances(*w.scene, results[i].points_N, results[i].normals_N);
  });
  timer.Lap("lasers");
  // The ray casting of each scan is done once, in parallel over the scans; its
  // updates then go, in time order, to the vehicle's map and to the merged map
  // (different trees, so the two fill in parallel).
  std::vector<estimation::ScanUpdate> updates(results.size());
  core::ParallelFor(results.size(), [&](std::size_t i) {
    std::vector<Eigen::Vector3d> p;
    p.reserve(results[i].points_N.size());
    for (const auto& q : results[i].points_N) p.push_back(core::MapFrame::NavToWorld(q));
    updates[i] = maps.back().ComputeUpdate(core::MapFrame::NavToWorld(results[i].origin_N), p, false);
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
    SimulatedScan& r = results[i];
    if (!recorders.empty()) {
      Deliver(job.vehicle, {comm::LaserSource(job.laser), job.t_first, r.scan});
      if (r.sync) Deliver(job.vehicle, {comm::LaserSource(job.laser), job.t_first, *r.sync});
      const auto rgb = KindColour(w.vehicles[job.vehicle].kind);
      v.cloud->Append(r.points_N, rgb);
      merged_cloud->Append(r.points_N, rgb);
      v.surface.Add(distances[i]);
      std::vector<float> terrain_part, mesh_part;
      for (std::size_t k = 0; k < distances[i].size(); ++k) {
        (terrain::RayScene::IsTerrain(r.surfaces[k]) ? terrain_part : mesh_part).push_back(distances[i][k]);
      }
      v.on_terrain.Add(terrain_part);
      v.on_meshes.Add(mesh_part);
    }
    v.sample.Add(r.points_N);
    v.points += r.points_N.size();
    ++v.scans;
    LatestScan& latest_scan = latest[job.vehicle][job.laser];
    latest_scan.t_first = job.t_first;
    latest_scan.origin_N = r.origin_N;
    latest_scan.points_N = std::move(r.points_N);
  }
  timer.Lap("writing");
}

Time Simulation::time() const { return s_->now; }
Time Simulation::end() const { return core::FromSeconds(s_->w.config.duration_s); }
double Simulation::wall_s() const { return s_->wall(); }
const World& Simulation::world() const { return s_->w; }
const vehicles::Trajectory& Simulation::truth(std::size_t vehicle) const { return s_->motion.truth(vehicle); }
std::vector<Fault> Simulation::faults() const { return s_->motion.faults(); }
const std::vector<Eigen::Vector3d>& Simulation::cloud_N(std::size_t vehicle) const {
  return s_->gathered.at(vehicle).sample.points();
}
const std::vector<std::vector<LatestScan>>& Simulation::latest_scans() const { return s_->latest; }

const estimation::OccupancyMapper& Simulation::merged_map() const { return s_->maps.back(); }

void Simulation::WriteOutputs() {
  if (s_->recorders.empty() && !s_->w.vehicles.empty()) {
    throw std::logic_error("Simulation::WriteOutputs without an output folder");
  }
  AdvanceTo(end());
  s_->progress->Done();
  s_->Write();
}

void Simulation::State::Write() {
  timer.Lap("lasers");
  recorders.clear();  // closes the sensor streams
  std::vector<Saturation> saturation;
  for (const InertialSensors& s : inertial) {
    for (const Saturation& held : s.saturation()) saturation.push_back(held);
  }
  timer.Lap("inertial sensors");

  nlohmann::ordered_json summary = SceneJson(w);

  nlohmann::ordered_json vehicles = nlohmann::ordered_json::array();
  for (std::size_t v = 0; v < w.vehicles.size(); ++v) {
    const VehicleModel& vi = w.vehicles[v];
    VehicleState& s = gathered[v];
    s.cloud->Close();
    maps[v].WriteBinary((out / "maps" / (vi.name + ".bt")).string());
    WriteTum((out / "trajectories" / (vi.name + "_truth.tum")).string(), w.frame, motion.truth(v));
    nlohmann::ordered_json j;
    j["name"] = vi.name;
    j["kind"] = vi.kind;
    j["scans"] = s.scans;
    j["points"] = s.points;
    j["distance_travelled_m"] = motion.truth(v).PathLength();
    j["surface_distance"] = StatsJson(s.surface.Stats());
    j["surface_distance_terrain"] = StatsJson(s.on_terrain.Stats());
    j["surface_distance_meshes"] = StatsJson(s.on_meshes.Stats());
    j["map_occupied_voxels"] = maps[v].occupied_leaf_count();
    j["map_tiles"] = maps[v].tiles().size();
    j["evaluation_sample_points"] = s.sample.points().size();
    if (motion.has_mission(v)) {
      AddMissionJson(motion.figures(v), &j);
      WriteStates((out / "states" / (vi.name + ".csv")).string(), motion.states(v));
    }
    vehicles.push_back(j);
    progress->Update("writing", static_cast<double>(v + 1), static_cast<double>(w.vehicles.size()), wall(), "vehicles");
  }
  summary["vehicles"] = vehicles;
  timer.Lap("writing");
  summary["cloud_overlaps"] = OverlapsJson(w, Overlaps());
  timer.Lap("evaluation");

  merged_cloud->Close();
  maps.back().WriteBinary((out / "maps" / "merged.bt").string());
  summary["merged_map_occupied_voxels"] = maps.back().occupied_leaf_count();
  terrain::WriteDem(*w.grid, (out / "truth" / "terrain.tif").string());
  if (!w.meshes_M.empty()) {  // an empty PLY would be no mesh at all (mesh readers refuse it)
    terrain::TriangleMesh all_meshes;
    for (const auto& m : w.meshes_M) terrain::Append(all_meshes, m);
    terrain::WriteMeshPly(all_meshes, (out / "truth" / "meshes.ply").string());
  }

  timer.Lap("writing");
  summary["faults"] = FaultsJson(motion.faults());
  summary["saturation"] = SaturationJson(saturation);
  AddTimingJson(w, timer, wall(), &summary);
  WriteSummary(out, summary);
}

std::vector<CloudOverlap> Simulation::State::Overlaps() {
  const EvaluationConfig& e = w.config.evaluation;
  if (!e.cloud_overlap) return {};
  std::vector<const CloudSample*> samples;
  for (const VehicleState& v : gathered) samples.push_back(&v.sample);
  return CloudOverlaps(samples, e.overlap_radius_m, e.overlap_min_neighbours, [&](std::size_t done, std::size_t total) {
    progress->Update("evaluation", static_cast<double>(done), static_cast<double>(total), wall(), "pairs");
  });
}

void ReportFaults(const Simulation& sim) {
  for (const Fault& f : sim.faults()) {
    std::cerr << "marssim: fault: vehicle '" << f.vehicle << "' at t = " << f.t_s << " s " << f.what << "\n";
  }
}

void RunScene(const World& w, const RunOptions& options) {
  Simulation sim(w, options.out_dir, options.progress);
  RunSimulation(sim, options);
}

void RunSimulation(Simulation& sim, const RunOptions& options) {
  for (const Time t : options.frame_times) {
    sim.AdvanceTo(t);
    if (options.on_frame) options.on_frame(sim);
  }
  sim.WriteOutputs();
}

}  // namespace marssim::app
