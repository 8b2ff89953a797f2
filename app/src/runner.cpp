// The Simulation: the stepped state of one run of a world, and the loop that
// advances it (physics, then sensors, then what consumes their messages).
#include "marssim/app/runner.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "marssim/app/evaluation.hpp"
#include "marssim/app/outputs.hpp"
#include "marssim/core/error.hpp"
#include "marssim/core/parallel.hpp"
#include "marssim/terrain/dem_io.hpp"
#include "inertial_sensors.hpp"
#include "onboard_navigation.hpp"
#include "scan_pipeline.hpp"
#include "wheel_encoder_sampler.hpp"
#include "summary.hpp"
#include "truth_streams.hpp"
#include "vehicle_motion.hpp"
#include "vehicle_outbox.hpp"

namespace marssim::app {
namespace {

using core::Time;
namespace fs = std::filesystem;

constexpr Time kChunk = core::kNanosecondsPerSecond;  // sim time simulated per parallel batch

void MakeDirs(const std::string& out, bool navigation) {
  for (const char* sub : {"clouds", "maps", "trajectories", "truth", "states", "records", "estimates"}) {
    if (!navigation && std::string(sub) == "estimates") continue;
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
      if (world.vehicles[v].wheel_encoders) {
        encoders.emplace_back(std::in_place, *world.vehicles[v].wheel_encoders, core::FromSeconds(world.config.duration_s));
      } else {
        encoders.emplace_back();
      }
      const auto& n = world.config.vehicles[v].navigation;
      guided_by_estimate.push_back(n && n->guidance == Guidance::kEstimate);
      closed_loop = closed_loop || guided_by_estimate.back();
    }
  }
  const World& w;
  VehicleMotion motion;
  std::vector<sensors::ReadoutClock> clocks;  // per vehicle
  std::vector<InertialSensors> inertial;      // per vehicle
  std::vector<std::optional<WheelEncoderSampler>> encoders;  // per vehicle
  std::vector<TruthStreams> truths;                          // per vehicle
  std::vector<std::unique_ptr<OnboardNavigation>> navigation;  // per vehicle; null for one that does not navigate
  std::vector<std::unique_ptr<VehicleOutbox>> outboxes;  // per vehicle; null for one whose messages no one hears
  std::vector<bool> guided_by_estimate;                  // per vehicle
  bool closed_loop = false;  // some pilot follows its estimate: physics and sensors go one step at a time
  fs::path out;
  Time sensed = 0;  // every sensor has sampled up to here
  Time now = 0;
  std::unique_ptr<ScanPipeline> scans;
  std::unique_ptr<ProgressLine> progress;
  PhaseTimer timer;
  std::chrono::steady_clock::time_point wall_start = std::chrono::steady_clock::now();

  double wall() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count(); }
  /// Physics, sensors and on-board stacks up to t: in leaps of kChunk when every
  /// pilot follows truth, else one physics step at a time, each step's
  /// messages consumed before the pilots follow their estimates into the next.
  void RunUntil(Time t);
  /// What each pilot follows in the next physics step: its estimate, or truth (none).
  std::vector<std::optional<vehicles::FollowedState>> Guidance() const;
  /// The sensors up to t, where the truth is final: inertial samples, wheel
  /// encoders and every scan whose last beam has fired; then the messages go on.
  void SenseUntil(Time t);
  void Deliver(std::size_t vehicle, const comm::Delivery& d) {
    if (outboxes[vehicle]) outboxes[vehicle]->Consume(d);
  }
  /// Lets each vehicle's messages go on up to where all its sensors have emitted.
  void ReleaseMessages();
  /// Hands the scans each stack has placed since the last call to the products.
  void CollectPlacedScans();
  /// Forgets the truth before what its readers still need: the scans not yet
  /// simulated, the inertial sensors and the caller, who may read it from `caller_from` on.
  void DropTruthNoOneNeeds(Time caller_from);
  void Write();
  std::vector<CloudOverlap> Overlaps(bool without_mixed_pixels);
};

Simulation::Simulation(const World& w, const std::string& out_dir, bool progress) : s_(std::make_unique<State>(w)) {
  s_->progress = std::make_unique<ProgressLine>(progress);
  // Every vehicle that navigates does so, in a viewer's run too; with no
  // output folder, only its stack hears its messages.
  bool navigation = false;
  for (std::size_t v = 0; v < w.vehicles.size(); ++v) {
    if (!w.config.vehicles[v].navigation) continue;
    StackConfigFor(w, v);  // input errors before anything is written
    navigation = true;
  }
  if (!out_dir.empty()) {
    MakeDirs(out_dir, navigation);
    s_->out = out_dir;
  }
  s_->navigation.resize(w.vehicles.size());
  for (std::size_t v = 0; v < w.vehicles.size(); ++v) {
    if (w.config.vehicles[v].navigation) s_->navigation[v] = std::make_unique<OnboardNavigation>(w, v, out_dir);
    const bool heard = !out_dir.empty() || s_->navigation[v];
    s_->outboxes.push_back(heard ? std::make_unique<VehicleOutbox>(w.vehicles[v], s_->out, s_->navigation[v].get()) : nullptr);
  }
  s_->truths.reserve(w.vehicles.size());
  for (std::size_t v = 0; v < w.vehicles.size(); ++v) {
    const std::string& name = w.vehicles[v].name;
    const bool files = !out_dir.empty(), states = s_->motion.has_mission(v);
    s_->truths.emplace_back(w.frame, files ? (s_->out / "trajectories" / (name + "_truth.tum")).string() : "",
                            files && states ? (s_->out / "states" / (name + ".csv")).string() : "",
                            states ? s_->motion.state_header(v) : std::vector<std::string>{});
    if (OnboardNavigation* n = s_->navigation[v].get()) {
      s_->truths.back().Listen([n](const vehicles::Waypoint& p) { n->evaluator().AddTruth(p); });
    }
  }
  std::vector<bool> navigates;
  for (std::size_t v = 0; v < w.vehicles.size(); ++v) {
    navigates.push_back(s_->navigation[v] && w.config.vehicles[v].navigation->map_on_estimate);
  }
  s_->scans = std::make_unique<ScanPipeline>(w, s_->out, navigates);
}

Simulation::~Simulation() = default;

void Simulation::AdvanceTo(Time t) {
  State& s = *s_;
  s.timer.Lap("frames");  // what the caller did since the last step: drawing frames, or nothing
  const Time caller_from = s.now;
  t = std::min(t, end());
  s.RunUntil(t);
  s.scans->Map(s.timer);
  s.DropTruthNoOneNeeds(caller_from);
  s.now = std::max(s.now, t);
}

void Simulation::State::RunUntil(Time t) {
  // Open loop, the physics may run ahead of the sensors: the same steps and
  // samples, fewer and larger batches of scans to raycast in parallel.
  while (!closed_loop && sensed < t) {
    const Time to = std::min(t, sensed + kChunk);
    motion.AdvanceTo(to);
    SenseUntil(to);
  }
  // Closed loop, each step's messages reach the stacks before the next step;
  // the sensors go as far as the truth is final, whatever t the caller asked for.
  while (closed_loop && motion.physics_time() < t) {
    motion.Step(Guidance());
    SenseUntil(motion.physics_time());
  }
  if (sensed < t) SenseUntil(t);  // a scene whose vehicles all follow scripts
}

std::vector<std::optional<vehicles::FollowedState>> Simulation::State::Guidance() const {
  std::vector<std::optional<vehicles::FollowedState>> followed(w.vehicles.size());
  for (std::size_t v = 0; v < w.vehicles.size(); ++v) {
    if (guided_by_estimate[v]) followed[v] = navigation[v]->Followed(clocks[v].Stamp(motion.physics_time()));
  }
  return followed;
}

void Simulation::State::DropTruthNoOneNeeds(Time caller_from) {
  for (std::size_t v = 0; v < w.vehicles.size(); ++v) {
    Time from = std::min(caller_from, scans->next_scan_start());
    if (outboxes[v]) from = std::min(from, inertial[v].truth_needed_from());
    motion.DropTruthBefore(v, from);
  }
}

void Simulation::State::ReleaseMessages() {
  constexpr Time kNever = std::numeric_limits<Time>::max();
  const Time scans_until = scans->next_scan_start();
  for (std::size_t v = 0; v < outboxes.size(); ++v) {
    if (!outboxes[v]) continue;
    Time until = std::min(scans_until, inertial[v].emitted_until());
    if (encoders[v]) until = std::min(until, encoders[v]->emitted_until());
    outboxes[v]->Release(until == kNever ? kNever : clocks[v].Stamp(until));
  }
}

void Simulation::State::CollectPlacedScans() {
  for (std::size_t v = 0; v < navigation.size(); ++v) {
    if (!navigation[v]) continue;
    for (auto& p : navigation[v]->TakePlacedScans()) scans->Resolve(v, std::move(p));
  }
}

void Simulation::State::SenseUntil(Time t) {
  for (std::size_t v = 0; v < w.vehicles.size(); ++v) {
    truths[v].TakePoses(motion.truth(v));
    if (motion.has_mission(v)) truths[v].TakeStateRows(motion.TakeStateRows(v));
  }
  timer.Lap("physics");
  const bool complete = t >= core::FromSeconds(w.config.duration_s);
  for (std::size_t v = 0; v < w.vehicles.size(); ++v) {
    if (!outboxes[v]) continue;  // nothing consumes its inertial messages
    inertial[v].EmitUntil(motion.truth(v), complete, t, clocks[v], *outboxes[v]);
    if (encoders[v]) {
      encoders[v]->EmitUntil(motion.wheel_angles(v), complete, t, clocks[v], *outboxes[v]);
      motion.DropWheelAnglesBefore(v, encoders[v]->emitted_until());
    }
  }
  timer.Lap("inertial sensors");
  scans->SimulateUntil(t, motion, clocks, [this](std::size_t v, const comm::Delivery& d) { Deliver(v, d); }, timer);
  ReleaseMessages();
  CollectPlacedScans();
  timer.Lap("navigation");  // the stacks consume what was released, and place their scans
  scans->MapIfBatchIsFull(timer);
  const double whole_s = std::floor(core::ToSeconds(sensed));
  sensed = std::max(sensed, t);
  if (core::ToSeconds(sensed) >= whole_s + 1.0) progress->Update("sim", core::ToSeconds(sensed), w.config.duration_s, wall());
}

Time Simulation::time() const { return s_->now; }
Time Simulation::end() const { return core::FromSeconds(s_->w.config.duration_s); }
double Simulation::wall_s() const { return s_->wall(); }
const World& Simulation::world() const { return s_->w; }
const vehicles::Trajectory& Simulation::truth(std::size_t vehicle) const { return s_->motion.truth(vehicle); }
std::vector<Fault> Simulation::faults() const { return s_->motion.faults(); }
const std::vector<Eigen::Vector3d>& Simulation::cloud_N(std::size_t vehicle) const {
  return s_->scans->reference().vehicle(vehicle).sample.points();
}
const std::vector<std::vector<LatestScan>>& Simulation::latest_scans() const { return s_->scans->reference().latest(); }
const estimation::OccupancyMapper& Simulation::merged_map() const {
  return s_->scans->own().clouds_and_maps().merged_map();
}

void Simulation::Listen(std::size_t vehicle, comm::MessageSink& listener) {
  if (s_->out.empty() || s_->sensed > 0) throw std::logic_error("Simulation::Listen without an output folder or after the start");
  s_->outboxes.at(vehicle)->Listen(listener);
}

void Simulation::Command(std::size_t vehicle, std::optional<vehicles::ExternalCommand> command) {
  s_->motion.Command(vehicle, std::move(command));
}

void Simulation::Redirect(std::size_t vehicle, double east_m, double north_m, double speed_mps, double agl_m) {
  const World& w = s_->w;
  if (!w.grid->ElevationAt(east_m, north_m)) {
    std::ostringstream m;
    m << std::fixed << std::setprecision(2) << "vehicle '" << w.vehicles.at(vehicle).name << "': a waypoint at map ("
      << east_m << ", " << north_m << ") is off the DEM or over a no-data hole";
    throw core::InputError(m.str());
  }
  // A vehicle whose INS still aligns stands still until it is done (its scene's
  // first hold is that wait; the alignment's time counts from the start).
  const auto& navigation = w.config.vehicles.at(vehicle).navigation;
  const double wait_s = navigation ? navigation->alignment_s - core::ToSeconds(time()) : 0.0;
  const Eigen::Vector3d& o = w.frame.origin_M();
  s_->motion.Redirect(vehicle, {Eigen::Vector2d(east_m - o.x(), north_m - o.y()), speed_mps, agl_m, 0.0}, wait_s);
}

void Simulation::WriteOutputs() {
  if (s_->out.empty() && !s_->w.vehicles.empty()) {
    throw std::logic_error("Simulation::WriteOutputs without an output folder");
  }
  // A chunk at a time: each AdvanceTo drops the truth from before it began.
  do {
    AdvanceTo(std::min(end(), time() + kChunk));
  } while (time() < end());
  s_->progress->Done();
  s_->Write();
}

void Simulation::State::Write() {
  timer.Lap("lasers");
  for (auto& o : outboxes) {
    if (o) o->Close();
  }
  outboxes.clear();  // closes the sensor streams
  for (TruthStreams& t : truths) t.Close();
  for (auto& n : navigation) {
    if (!n) continue;
    n->FinishScans();
    n->evaluator().Finish();  // scores the last epochs into the files Close ends
    n->Close();
  }
  CollectPlacedScans();
  scans->Map(timer, true);
  std::vector<Saturation> saturation;
  for (const InertialSensors& s : inertial) {
    for (const Saturation& held : s.saturation()) saturation.push_back(held);
  }
  timer.Lap("inertial sensors");

  nlohmann::ordered_json summary = SceneJson(w);
  ReferenceProducts& reference = scans->reference();
  CloudsAndMaps& own = scans->own().clouds_and_maps();

  nlohmann::ordered_json vehicles = nlohmann::ordered_json::array();
  for (std::size_t v = 0; v < w.vehicles.size(); ++v) {
    const VehicleModel& vi = w.vehicles[v];
    const VehicleProducts& s = reference.vehicle(v);
    const DemFigures reference_dem = reference.WriteVehicle(v), own_dem = own.WriteVehicle(v);
    nlohmann::ordered_json j;
    j["name"] = vi.name;
    j["kind"] = vi.kind;
    j["scans"] = s.scans;
    j["points"] = s.points;
    if (vi.has_footprint()) {
      j["mixed_pixels"] = s.mixed_pixels;
      j["veiling_points"] = s.veiling_points;
    }
    if (vi.has_dust()) j["dust_points"] = s.dust_points;
    j["distance_travelled_m"] = truths[v].path_length_m();
    j["surface_distance"] = StatsJson(s.surface.Stats());
    j["surface_distance_terrain"] = StatsJson(s.on_terrain.Stats());
    j["surface_distance_meshes"] = StatsJson(s.on_meshes.Stats());
    j["map_occupied_voxels"] = own.map(v).occupied_leaf_count();
    j["map_tiles"] = own.map(v).tiles().size();
    j["truth_pose_map_occupied_voxels"] = reference.map(v).occupied_leaf_count();
    j["dem"] = DemJson(own_dem);
    j["truth_pose_dem"] = DemJson(reference_dem);
    if (const auto placement = scans->own().figures(v)) j["placement"] = PlacementJson(*placement);
    j["evaluation_sample_points"] = s.sample.points().size();
    if (motion.has_mission(v)) AddMissionJson(motion.figures(v), &j);
    if (navigation[v]) j["navigation"] = NavigationJson(navigation[v]->evaluator().Figures(truths[v].path_length_m()));
    vehicles.push_back(j);
    progress->Update("writing", static_cast<double>(v + 1), static_cast<double>(w.vehicles.size()), wall(), "vehicles");
  }
  summary["vehicles"] = vehicles;
  timer.Lap("writing");
  const bool unmixed = w.config.evaluation.overlap_without_mixed_pixels;
  summary["cloud_overlaps"] = OverlapsJson(w, Overlaps(false), unmixed ? Overlaps(true) : std::vector<CloudOverlap>{});
  timer.Lap("evaluation");

  summary["merged_truth_pose_dem"] = DemJson(reference.WriteMerged());
  summary["merged_dem"] = DemJson(own.WriteMerged());
  summary["merged_map_occupied_voxels"] = own.merged_map().occupied_leaf_count();
  summary["merged_truth_pose_map_occupied_voxels"] = reference.merged_map().occupied_leaf_count();
  terrain::WriteDem(*w.grid, (out / "truth" / "terrain.tif").string(), "GTiff", TouchedRegion(w, truths));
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

/// The overlaps of the vehicles' truth-pose clouds, or of their samples without mixed pixels.
std::vector<CloudOverlap> Simulation::State::Overlaps(bool without_mixed_pixels) {
  if (!w.config.evaluation.cloud_overlap) return {};
  return scans->reference().Overlaps(without_mixed_pixels, [&](std::size_t done, std::size_t total) {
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
