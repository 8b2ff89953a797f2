#pragma once
#include <Eigen/Core>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "marssim/app/latest_scan.hpp"
#include "marssim/app/world.hpp"
#include "marssim/comm/message_sink.hpp"
#include "marssim/core/time.hpp"
#include "marssim/estimation/occupancy_mapper.hpp"
#include "marssim/vehicles/fleet.hpp"

namespace marssim::app {

/// The mutable state of one run of a world (MuJoCo's mjData; the World is its
/// mjModel): the vehicles' bodies and truth, their clocks, the scans simulated
/// so far, each vehicle's cloud sample and map, and the merged map. Physics
/// steps at the physics rate; the scans whose beams have all fired by then
/// follow. It advances in time so that viewers and frame writers can look at it
/// between steps; how far it is stepped at a time does not change any output.
class Simulation {
 public:
  /// `out_dir` empty: nothing is written (a viewer); otherwise the sensor streams
  /// are written as scans are simulated and WriteOutputs() writes the rest.
  /// Input errors that only the vehicles' start reveals (a scripted route off
  /// the DEM, a quadrotor that cannot hover) are thrown before anything is written.
  Simulation(const World& world, const std::string& out_dir, bool progress);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Simulates every scan that starts before `t` (clamped to the scene's end).
  void AdvanceTo(core::Time t);
  core::Time time() const;
  core::Time end() const;
  double wall_s() const;  // since construction

  const World& world() const;
  /// Vehicle v's true pose X_NB, final up to time(), from the time() the last
  /// AdvanceTo began at on: what no one reads any more is forgotten as the run
  /// goes (trajectories/<vehicle>_truth.tum holds all of it).
  const vehicles::Trajectory& truth(std::size_t vehicle) const;
  /// Runtime faults so far (vehicles that left the DEM, tipped over or stalled).
  std::vector<Fault> faults() const;
  /// The vehicle's bounded cloud sample (evaluation.sample_*) of its truth-pose
  /// reference, append-only; the whole cloud streams to
  /// clouds/<vehicle>_truth_poses.ply and is not kept.
  const std::vector<Eigen::Vector3d>& cloud_N(std::size_t vehicle) const;
  /// [vehicle][laser]
  const std::vector<std::vector<LatestScan>>& latest_scans() const;
  /// The vehicles' own merged map (maps/merged.bt): each scan on the poses its vehicle estimated.
  const estimation::OccupancyMapper& merged_map() const;

  /// `listener` hears every message vehicle v's on-board stack is handed, as
  /// records/<vehicle>.msgs holds it: after the wire, in delivery order (what
  /// `marssim serve` streams). Only with an output folder, before the first AdvanceTo.
  void Listen(std::size_t vehicle, comm::MessageSink& listener);

  /// Vehicle v drives on `command` from the next physics step, instead of its
  /// pilot; nullopt gives it back to its pilot. An InputError naming the
  /// vehicle when it follows a script or the command does not fit it.
  void Command(std::size_t vehicle, std::optional<vehicles::ExternalCommand> command);
  /// Vehicle v's pilot goes from where it is told it is straight to map
  /// (east, north) at `speed_mps` (a UAV at `agl_m` above the ground there)
  /// and stays: its mission from the next physics step on, once its INS has
  /// aligned. An InputError naming the vehicle and the point when it is off
  /// the DEM, or a value out of range.
  void Redirect(std::size_t vehicle, double east_m, double north_m, double speed_mps, double agl_m);

  /// Clouds, maps, trajectories, truth and summary.json (docs/outputs.md);
  /// advances to the end first.
  void WriteOutputs();

 private:
  struct State;
  std::unique_ptr<State> s_;
};

struct RunOptions {
  std::string out_dir;
  bool progress = true;  // a progress line on stderr when it is a terminal
  /// Called at each of `frame_times` (ascending, within the scene) with the state then.
  std::vector<core::Time> frame_times;
  std::function<void(Simulation&)> on_frame;
};

/// Prints each of the simulation's faults so far as one line on stderr.
void ReportFaults(const Simulation& sim);

/// Runs a world headless and writes every output of docs/outputs.md under
/// out_dir. The seed is the world's (the CLI's --seed overrides the scene's).
void RunScene(const World& world, const RunOptions& options);
/// The same on a Simulation the caller owns (made with options.out_dir and options.progress).
void RunSimulation(Simulation& sim, const RunOptions& options);

}  // namespace marssim::app
