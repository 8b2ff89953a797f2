#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "marssim/core/yaml_override.hpp"
#include "marssim/estimation/scan_registration.hpp"
#include "marssim/terrain/height_grid.hpp"

namespace marssim::app {

/// `marssim presets`: the vehicle and sensor presets, with the figures each sets.
void PrintPresets();

/// `marssim terrain info FILE`: one JSON object on stdout.
void TerrainInfo(const std::string& path);

struct GenerateOptions {
  std::string out;
  double size_m = 200.0;
  double resolution_m = 0.25;
  std::uint64_t seed = 1;
};
/// `marssim terrain generate`: a Mars-like GeoTIFF at real Mars map coordinates.
void TerrainGenerate(const GenerateOptions& options);

struct ScanOptions {
  std::string dem;
  std::string pose;  // "E,N,U,YAW,PITCH,ROLL", degrees
  bool noise = true;
  std::uint64_t seed = 1;
  std::string out;   // CSV; stdout when empty
  int sub_rays = 0;  // the footprint's sub-rays; 0: the laser's default
};
/// `marssim scan`: one UTM-30LX scan from a pose in map coordinates.
void ScanProbe(const ScanOptions& options);

/// The benchmarks' terrain: `dem` if given, else a generated size × size Mars DEM at 1 m posts.
terrain::HeightGrid BenchTerrain(const std::string& dem, int size);

struct BenchRaycastOptions {
  std::string dem;
  int size = 4096;
  std::int64_t rays = 1'000'000;
  int sub_rays = 0;  // the footprint's sub-rays; 0: the laser's default
};
/// `marssim bench raycast`: Embree vs Bullet heightfield, and the end-to-end laser rate.
void BenchRaycast(const BenchRaycastOptions& options);

struct BenchPhysicsOptions {
  double seconds = 60.0;
  double rate_hz = 500.0;
};
/// `marssim bench physics`: 4 UGVs and 2 UAVs on Mars terrain, no sensors; prints the real-time factor.
void BenchPhysics(const BenchPhysicsOptions& options);

struct BenchNavigationOptions {
  double seconds = 600.0;      // simulated, of one vehicle
  double imu_rate_hz = 200.0;
  double fleet_seconds = 60.0;  // simulated, of the closed-loop six-vehicle fleet
};
/// `marssim bench navigation`: the on-board INS and navigation filter's cost per
/// simulated second of one vehicle (IMU intervals, and a UGV's aids at 10 Hz),
/// and the closed-loop six-vehicle fleet's physics + navigation real-time factor.
void BenchNavigation(const BenchNavigationOptions& options);

struct BenchMappingOptions {
  double seconds = 10.0;         // of recorded scans per scanner
  std::string scanner = "both";  // turret, uav or both
};
/// `marssim bench mapping`: plain OcTree::insertPointCloud against the mapper, same scans; rates, ratio, tree check.
void BenchMapping(const BenchMappingOptions& options);

struct BenchSlamOptions {
  double seconds = 60.0;  // of scans per scanner (the UAV flies this twice: there and back)
  double min_normal_rms = estimation::RegistrationConfig{}.min_normal_rms;  // the degeneracy test's threshold
};
/// `marssim bench slam`: laser odometry's registration time per sweep, points per second and residual error.
void BenchSlam(const BenchSlamOptions& options);

struct RunCommandOptions {
  std::string scene;
  std::vector<core::YamlOverride> overrides;  // --set KEY=VALUE
  std::string out;
  std::optional<std::uint64_t> seed;
  bool progress = true;
  bool force = false;  // replace an earlier run's outputs in a non-empty --out
};
void RunCommand(const RunCommandOptions& options);
/// `marssim serve SCENE --out DIR`: runs the scene as `run` does, with every
/// sensor of every vehicle streamed on its own TCP port and a control port
/// (docs/protocol.md); paced by the wall clock, or stepped by a controller.
/// The ports of `serve` and `replay` (docs/protocol.md).
struct NetworkOptions {
  std::string bind = "127.0.0.1";
  int port_base = 10900;          // the control port; the streams follow. 0: the system picks every port
  int scip_port = 10940;          // the first laser's SCIP 2.0 port; the others follow. 0: the system picks
  double queue_mb = 8.0;          // per client; a client further behind loses frames
  std::vector<std::string> fixed_byte_order;  // the fixed-layout ports': "little" | "big" | "VEHICLE/SENSOR=little|big"
};
struct ServeOptions {
  RunCommandOptions run;
  NetworkOptions network;
  bool lockstep = false;          // false: real time
  double wait_report_s = 10.0;    // lock-step: a waiting line on stderr after this long with no step
};
void ServeCommand(const ServeOptions& options);
/// `marssim replay RECORD...`: message records served again over the ports
/// serve would open, paced by their stamps (docs/protocol.md).
struct ReplayOptions {
  std::vector<std::string> records;  // RUN/records/<vehicle>.msgs, one per vehicle
  NetworkOptions network;
  double speed = 1.0;               // stamp seconds per wall second; 0: as fast as the slowest client reads
  std::size_t wait_clients = 0;     // start once this many clients are on the sensor ports
  std::string ports_json;           // the port map, written here when set
};
void ReplayCommand(const ReplayOptions& options);
/// `marssim bridge SCENE --vehicle V`: vehicle V's on-board stack run live on
/// the wire-frame streams of a rover (or of serve or replay) over TCP; writes
/// its record, estimate and map as a run does (docs/protocol.md).
struct BridgeOptions {
  std::string scene;                         // describes the rover: its sensors' datasheets, mounts, start pose
  std::vector<core::YamlOverride> overrides;
  std::string vehicle;
  std::string out;
  bool force = false;
  std::string ports_json;                    // take the vehicle's streams from serve's or replay's port map
  std::vector<std::string> streams;          // HOST:PORT, one per link of the rover
  std::vector<std::string> scip;             // LASER=HOST:PORT: that laser's scans read over SCIP 2.0
  std::string times;                         // a run's records/<v>.times: the estimate on the truth's time axis
  double connect_timeout_s = 10.0;           // how long a link may refuse before the bridge gives up
  double stall_s = 2.0;                      // a link silent this long is no longer waited for
};
void BridgeCommand(const BridgeOptions& options);
struct NavigateOptions {
  std::string record;  // RUN/records/<vehicle>.msgs
  std::string out;
  bool force = false;  // replace an earlier run's outputs in a non-empty --out
};
/// `marssim navigate RECORD --out DIR`: the vehicle's on-board stack run again on
/// its message record; writes DIR/trajectories/<v>_estimate.tum and
/// DIR/estimates/<v>.csv, byte for byte the run's.
void NavigateCommand(const NavigateOptions& options);

/// `marssim check SCENE`: loads and validates the scene (every key, as `run` does
/// first) and prints what a run would simulate; builds and runs nothing.
void CheckCommand(const std::string& scene, const std::vector<core::YamlOverride>& overrides);

struct SweepOptions {
  std::string scene;
  std::string out;
  std::optional<std::string> seeds;            // "A-B" or "S1,S2,..."; default: the scene's seed
  std::vector<core::YamlOverride> set;         // --set, every run
  std::vector<std::string> vary;               // --vary KEY=V1,V2,...: one variant per combination
  int jobs = 1;                                // runs at a time
  bool slurm = false;                          // a Slurm job array instead of the local pool
  std::vector<std::string> sbatch_options;     // what follows --slurm on the command line
  std::string version;                         // written to sweep.json
};
/// `marssim sweep`: every (variant, seed) run of a scene into OUT/<run>/, then
/// OUT/aggregate.csv and .json (docs/sweeps.md). Runs already complete are skipped.
void SweepCommand(const SweepOptions& options);
/// `marssim aggregate DIR`: the aggregate of a sweep folder, from its folders alone.
void AggregateCommand(const std::string& dir);

/// `marssim report DIR --out FILE.html`: a run's or a sweep's self-contained report.
void ReportCommand(const std::string& dir, const std::string& out);
/// `marssim export mcap RUN_DIR --out FILE`: the run as an MCAP file for Foxglove.
void ExportMcapCommand(const std::string& run_dir, const std::string& out);

struct ImuStaticOptions {
  std::string model = "adis16488";
  double seconds = 60.0;
  double rate_hz = 200.0;
  std::string out;
  std::string planet = "mars";
  double lat_deg = 18.4;
  std::uint64_t seed = 1;
  bool errors = true;
};
/// `marssim imu static`: a motionless, level IMU with axes north, east, down.
void ImuStatic(const ImuStaticOptions& options);
/// `marssim imu allan FILE.csv`: Allan deviations and the fitted ARW, VRW, bias instability.
void ImuAllan(const std::string& path);

struct BaroOptions {
  std::string planet = "mars";
  double altitude_m = 0.0;
  bool errors = true;
  std::uint64_t seed = 1;
};
/// `marssim baro`: one reading at an altitude and the altitude recovered from it.
void Baro(const BaroOptions& options);

}  // namespace marssim::app
