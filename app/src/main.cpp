// marssim: the command line. Every command reports bad input as one line
// "marssim: error: ..." and exits 2; usage errors exit with CLI11's code.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <vector>

#include "marssim/core/sanitizer_options.hpp"
#include "marssim/app/commands.hpp"
#include "marssim/core/error.hpp"
#include "marssim/core/text_fields.hpp"
#include "marssim/render/commands.hpp"
#include "marssim/sensors/beam_footprint.hpp"
#include "cli_options.hpp"

namespace {

using namespace marssim::app;
using namespace marssim::app::cli;

struct Cli {
  RunCommandOptions run;
  SweepOptions sweep;
  std::string aggregate_dir;
  std::string export_run, export_out;
  std::string report_dir, report_out;
  ScanOptions scan;
  std::string noise = "on";
  std::string info_file;
  GenerateOptions generate;
  BenchRaycastOptions bench;
  BenchPhysicsOptions bench_physics;
  BenchMappingOptions bench_mapping;
  BenchSlamOptions bench_slam;
  BenchNavigationOptions bench_navigation;
  NavigateOptions navigate;
  ServeOptions serve;
  ReplayOptions replay;
  BridgeOptions bridge;
  ImuStaticOptions imu;
  std::string imu_errors = "on";
  std::string allan_file;
  BaroOptions baro;
  std::string baro_errors = "on";
  marssim::render::RenderOptions render;
  marssim::render::BenchRenderOptions bench_render;
};

void AddImu(CLI::App& app, Cli& cli) {
  auto* imu = app.add_subcommand("imu", "IMU characterisation tools")->require_subcommand(1);
  auto* s = imu->add_subcommand("static", "Record a motionless, level IMU (axes north, east, down) as CSV");
  s->add_option("--model", cli.imu.model, "adis16488 or adis16375")->check(CLI::IsMember({"adis16488", "adis16375"}));
  s->add_option("--seconds", cli.imu.seconds, "Length of the recording [s]")->required()->check(Bounded(0, 86400, true));
  s->add_option("--rate", cli.imu.rate_hz, "Output rate [Hz]: 2460/D with D = round(2460/rate)")->required()->check(Bounded(1, 2460));
  s->add_option("--out", cli.imu.out, "CSV file: t_s,gx,gy,gz,ax,ay,az (rad/s, m/s²)")->required();
  s->add_option("--planet", cli.imu.planet, "mars or earth")->check(CLI::IsMember({"mars", "earth"}));
  s->add_option("--lat-deg", cli.imu.lat_deg, "Latitude [deg]")->check(Bounded(-90, 90))->capture_default_str();
  AddSeed(s, cli.imu.seed, "Seed of the error model (default 1)");
  s->add_option("--errors", cli.imu_errors, "off gives the ideal sensor")->check(CLI::IsMember({"on", "off"}));
  s->callback([&] {
    cli.imu.errors = cli.imu_errors == "on";
    ImuStatic(cli.imu);
  });
  auto* a = imu->add_subcommand("allan", "Allan deviations of a static recording; fitted ARW, VRW, bias instability");
  a->add_option("file", cli.allan_file, "CSV written by 'marssim imu static'")->required();
  a->callback([&] { ImuAllan(cli.allan_file); });
}

void AddBaro(CLI::App& app, Cli& cli) {
  auto* b = app.add_subcommand("baro", "One barometer reading at an altitude, and the altitude recovered from it");
  b->add_option("--planet", cli.baro.planet, "mars or earth")->check(CLI::IsMember({"mars", "earth"}));
  b->add_option("--altitude-m", cli.baro.altitude_m, "Altitude above the datum [m]")->required()->check(Bounded(-1e4, 5e4));
  b->add_option("--errors", cli.baro_errors, "off gives the ideal sensor")->check(CLI::IsMember({"on", "off"}));
  AddSeed(b, cli.baro.seed, "Seed of the noise (default 1)");
  b->callback([&] {
    cli.baro.errors = cli.baro_errors == "on";
    Baro(cli.baro);
  });
}

void AddRun(CLI::App& app, Cli& cli) {
  auto* c = app.add_subcommand("run", "Run a scene headless and write its outputs (docs/outputs.md)");
  AddSceneRun(c, cli.run, "Output folder (created)");
  c->add_flag("!--no-progress", cli.run.progress, "No progress line on the terminal");
  c->callback([&] { RunCommand(cli.run); });
}

void AddNavigate(CLI::App& app, Cli& cli) {
  auto* c = app.add_subcommand("navigate", "Run a vehicle's on-board stack again on its message record (docs/outputs.md)");
  c->add_option("record", cli.navigate.record, "A run's records/<vehicle>.msgs")->required();
  c->add_option("--out", cli.navigate.out, "Output folder (created)")->required();
  AddForce(c, cli.navigate.force);
  c->callback([&] { NavigateCommand(cli.navigate); });
}

void AddSweep(CLI::App& app, Cli& cli) {
  auto* c = app.add_subcommand("sweep", "Run a scene over seeds and variants on a process pool, then aggregate (docs/sweeps.md)");
  c->add_option("scene", cli.sweep.scene, "Scene file (docs/scene-format.md)")->required();
  c->add_option("--out", cli.sweep.out, "Sweep folder: one run folder per (variant, seed), sweep.json, aggregate.csv/.json")
      ->required();
  c->add_option_function<std::string>("--seeds", [&](const std::string& s) { cli.sweep.seeds = s; },
                                      "A-B or S1,S2,... (default: the scene's seed)")
      ->type_name("SEEDS");
  AddOverrides(c, cli.sweep.set);
  c->add_option("--vary", cli.sweep.vary, "KEY=V1,V2,...: one variant per value (several --vary: every combination)")
      ->type_name("KEY=V1,V2,...")
      ->take_all()
      ->allow_extra_args(false);
  auto* jobs = c->add_option("--jobs", cli.sweep.jobs, "Runs at a time; each gets MARSSIM_THREADS = cores / jobs (default 1)")
                   ->check(CLI::Range(1, 1024));
  c->add_flag("--slurm", cli.sweep.slurm,
              "Submit the runs as one Slurm job array and an aggregation job; must come last: every argument after it "
              "goes to sbatch")
      ->excludes(jobs);
  c->callback([&] {
    cli.sweep.version = MARSSIM_VERSION;
    SweepCommand(cli.sweep);
  });
  std::string* dir = &cli.aggregate_dir;
  app.add_subcommand("aggregate", "Recompute a sweep folder's aggregate.csv and aggregate.json from its run folders")
      ->callback([dir] { AggregateCommand(*dir); })
      ->add_option("dir", *dir, "Sweep folder (written by marssim sweep)")
      ->required();
}

void AddExport(CLI::App& app, Cli& cli) {
  auto* e = app.add_subcommand("export", "Convert a finished run to another format")->require_subcommand(1);
  auto* m = e->add_subcommand("mcap", "The run as one MCAP file that Foxglove opens (docs/outputs.md, MCAP export)");
  m->add_option("run_dir", cli.export_run, "Run folder (written by marssim run)")->required();
  m->add_option("--out", cli.export_out, "MCAP file to write")->required();
  m->callback([&] { ExportMcapCommand(cli.export_run, cli.export_out); });
}

void AddReport(CLI::App& app, Cli& cli) {
  auto* r = app.add_subcommand("report", "One self-contained HTML report of a run folder or a sweep folder");
  r->add_option("dir", cli.report_dir, "Run folder (marssim run) or sweep folder (marssim sweep)")->required();
  r->add_option("--out", cli.report_out, "HTML file to write")->required();
  r->callback([&] { ReportCommand(cli.report_dir, cli.report_out); });
}

void AddScan(CLI::App& app, Cli& cli) {
  auto* c = app.add_subcommand("scan", "Cast one UTM-30LX scan from a pose in map coordinates; CSV out");
  c->add_option("--dem", cli.scan.dem, "DEM file (GeoTIFF, ISIS3, PDS3, PDS4, ...)")->required();
  c->add_option("--pose", cli.scan.pose, "E,N,U,YAW,PITCH,ROLL: map position [m], R_ML = Rz·Ry·Rx [deg]")
      ->required();
  c->add_option("--noise", cli.noise, "Range noise on or off")->check(CLI::IsMember({"on", "off"}));
  AddSeed(c, cli.scan.seed, "Seed of the range noise (default 1)");
  c->add_option("--out", cli.scan.out, "CSV file; - or none: stdout");
  c->add_option("--sub-rays", cli.scan.sub_rays, "Sub-rays per beam footprint; 1: the ideal ray (default: the laser's, 48)")
      ->check(Bounded(1, marssim::sensors::BeamFootprintConfig::kMaxSubRays));
  c->callback([&] {
    cli.scan.noise = cli.noise == "on";
    ScanProbe(cli.scan);
  });
}

void AddTerrain(CLI::App& app, Cli& cli) {
  auto* t = app.add_subcommand("terrain", "DEM tools")->require_subcommand(1);
  auto* info = t->add_subcommand("info", "Print a DEM's size, spacing, CRS, origin and elevations as JSON");
  info->add_option("file", cli.info_file, "DEM file")->required();
  info->callback([&] { TerrainInfo(cli.info_file); });
  auto* gen = t->add_subcommand("generate", "Write a procedural Mars-like GeoTIFF (Jezero crater floor)");
  gen->add_option("--out", cli.generate.out, "GeoTIFF file")->required();
  gen->add_option("--size-m", cli.generate.size_m, "Side length [m]")->check(Bounded(1.0, 1e6))->capture_default_str();
  gen->add_option("--resolution-m", cli.generate.resolution_m, "Post spacing [m]")->check(Bounded(0.01, 1e4))->capture_default_str();
  AddSeed(gen, cli.generate.seed, "Seed of the procedural detail (default 1)");
  gen->callback([&] { TerrainGenerate(cli.generate); });
}

void AddBench(CLI::App& app, Cli& cli) {
  auto* b = app.add_subcommand("bench", "Benchmarks that print figures")->require_subcommand(1);
  auto* r = b->add_subcommand("raycast", "Embree vs Bullet heightfield raycasts; end-to-end laser rate");
  auto* dem = r->add_option("--dem", cli.bench.dem, "DEM file (default: a generated one)");
  r->add_option("--size", cli.bench.size, "Posts per side of the generated DEM")->excludes(dem)->check(Bounded(64, 16384))->capture_default_str();
  r->add_option("--rays", cli.bench.rays, "Number of rays")->check(Bounded(1, 1e9))->capture_default_str();
  r->add_option("--sub-rays", cli.bench.sub_rays, "Sub-rays per beam of the footprint measured beside the ideal beam (default: the laser's default)")
      ->check(Bounded(1, marssim::sensors::BeamFootprintConfig::kMaxSubRays));
  r->callback([&] { BenchRaycast(cli.bench); });
  auto* p = b->add_subcommand("physics", "Physics cost of 4 UGVs and 2 UAVs without sensors, as a real-time factor");
  p->add_option("--seconds", cli.bench_physics.seconds, "Simulated seconds")->check(Bounded(0.1, 3600))->capture_default_str();
  p->add_option("--rate", cli.bench_physics.rate_hz, "Physics rate [Hz]")->check(Bounded(100, 10000))->capture_default_str();
  p->callback([&] { BenchPhysics(cli.bench_physics); });
  auto* m = b->add_subcommand("mapping", "OctoMap insertPointCloud vs the mapper's fast path on the same scans; trees compared");
  m->add_option("--seconds", cli.bench_mapping.seconds, "Seconds of scans per scanner (a turret sweep, a vertical UAV scan)")
      ->check(Bounded(0.1, 600))->capture_default_str();
  m->add_option("--scanner", cli.bench_mapping.scanner, "turret (a UGV's turret sweep), uav (a vertical UAV scan) or both")
      ->capture_default_str();
  m->callback([&] { BenchMapping(cli.bench_mapping); });
  auto* sl = b->add_subcommand("slam", "Laser odometry's registration time per sweep, points per second and residual error, UGV turret and UAV");
  sl->add_option("--seconds", cli.bench_slam.seconds, "Seconds of scans per scanner (the UAV flies them there and back)")
      ->check(Bounded(4, 600))->capture_default_str();
  sl->add_option("--min-normal-rms", cli.bench_slam.min_normal_rms, "The degeneracy test's threshold (navigation.laser_odometry.min_normal_rms)")
      ->check(Bounded(0, 1))->capture_default_str();
  sl->callback([&] { BenchSlam(cli.bench_slam); });
  auto* n = b->add_subcommand("navigation", "The on-board INS and navigation filter's cost per simulated second of one vehicle, and a closed-loop six-vehicle fleet's real-time factor");
  n->add_option("--seconds", cli.bench_navigation.seconds, "Simulated seconds")->check(Bounded(1, 86400))->capture_default_str();
  n->add_option("--imu-rate", cli.bench_navigation.imu_rate_hz, "IMU output rate [Hz]")->check(Bounded(10, 2460))->capture_default_str();
  n->add_option("--fleet-seconds", cli.bench_navigation.fleet_seconds, "Simulated seconds of the closed-loop six-vehicle fleet")
      ->check(Bounded(10, 86400))
      ->capture_default_str();
  n->callback([&] { BenchNavigation(cli.bench_navigation); });
  auto* g = b->add_subcommand("render", "Off-screen frame times of a large DEM with Mesa's software renderer");
  auto* gdem = g->add_option("--dem", cli.bench_render.dem, "DEM file (default: a generated one)");
  g->add_option("--size", cli.bench_render.size, "Posts per side of the generated DEM")->excludes(gdem)->check(Bounded(64, 16384))->capture_default_str();
  g->add_option("--frame", cli.bench_render.frame, "Frame size WxH in pixels");
  g->add_option("--frames", cli.bench_render.frames, "Warm frames per camera")->check(Bounded(1, 1000))->capture_default_str();
  g->callback([&] { marssim::render::BenchRender(cli.bench_render); });
}

void AddRender(CLI::App& app, Cli& cli) {
  auto* c = app.add_subcommand("render", "Draw PNG frames off-screen (no display, no GPU): of a scene as it runs, or of a finished run");
  c->add_option("scene", cli.render.scene, "Scene file (docs/scene-format.md)");
  c->add_option("--run", cli.render.run_dir, "Output folder of a finished 'marssim run': writes side.png, top.png, octomap.png");
  c->add_option("--out", cli.render.out, "Folder for the PNGs (created)")->required();
  c->add_option("--at", cli.render.at, "Sim times of the frames, T[,T...] seconds (default: the scene's end)");
  c->add_option("--every", cli.render.every_s, "A frame every S sim seconds from 0")->check(Bounded(0, 86400, true));
  c->add_option("--camera", cli.render.camera, "orbit (default), top, side, follow:VEHICLE or E,N,U:E,N,U (eye:target, map metres)");
  c->add_option("--size", cli.render.size, "Frame size WxH in pixels (default 1280x720)");
  c->add_option("--layers", cli.render.layers, "Comma-separated layers (default all): terrain,meshes,vehicles,beams,clouds,octomap,trajectories,hud");
  c->add_flag("!--no-progress", cli.render.progress, "No progress line on the terminal");
  c->callback([&] { marssim::render::RenderCommand(cli.render); });
}

/// `marssim view ...` is the marssim-view program beside this one (it needs GLX;
/// this process draws through OSMesa).
[[noreturn]] void ExecViewer(int argc, char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string viewer = (ec ? std::filesystem::path(argv[0]).parent_path() : self.parent_path()) / "marssim-view";
  std::vector<char*> args{const_cast<char*>(viewer.c_str())};
  for (int k = 2; k < argc; ++k) args.push_back(argv[k]);
  args.push_back(nullptr);
  execv(viewer.c_str(), args.data());
  std::cerr << "marssim: error: cannot run " << viewer << " (" << std::strerror(errno) << ")\n";
  std::exit(1);
}

}  // namespace

MARSSIM_SANITIZER_DEFAULT_OPTIONS()

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "view") == 0) ExecViewer(argc, argv);
  CLI::App app{"marssim: physics-based simulator of a Mars rover swarm and its on-board navigation and mapping"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("marssim ") + MARSSIM_VERSION + " (git " + MARSSIM_GIT_REVISION + ")");
  Cli cli;
  AddRun(app, cli);
  AddNavigate(app, cli);
  AddServe(app, cli.serve);
  AddReplay(app, cli.replay);
  AddBridge(app, cli.bridge);
  AddSweep(app, cli);
  AddExport(app, cli);
  AddReport(app, cli);
  std::string check_scene;
  std::vector<marssim::core::YamlOverride> check_overrides;
  auto* check = app.add_subcommand("check", "Load and validate a scene and print what it would run; runs nothing");
  check->callback([&] { CheckCommand(check_scene, check_overrides); });
  check->add_option("scene", check_scene, "Scene file (docs/scene-format.md)")->required();
  AddOverrides(check, check_overrides);
  app.add_subcommand("presets", "List the vehicle and sensor presets a scene can name, with their figures")
      ->callback(PrintPresets);
  AddScan(app, cli);
  AddTerrain(app, cli);
  AddBench(app, cli);
  AddImu(app, cli);
  AddBaro(app, cli);
  AddRender(app, cli);
  app.add_subcommand("view", "Watch and steer a scene in a window (marssim view SCENE --help for its options)")
      ->allow_extras();
  // `sweep ... --slurm [SBATCH OPTIONS]`: what follows --slurm is sbatch's, not ours.
  if (argc > 1 && std::string(argv[1]) == "sweep") {
    for (int i = 2; i < argc; ++i) {
      if (std::string(argv[i]) != "--slurm") continue;
      cli.sweep.sbatch_options.assign(argv + i + 1, argv + argc);
      argc = i + 1;
      break;
    }
  }
  // CLI11 alone would say "A subcommand is required", which names nothing: an
  // unknown command, or an unknown command of a group (imu, terrain, bench, export), is named.
  const CLI::App* group = &app;
  std::string path = "command";
  for (int level = 1; level < argc && argv[level][0] != '-'; ++level) {
    const auto commands = group->get_subcommands([](const CLI::App*) { return true; });
    if (commands.empty()) break;
    std::string names;
    const CLI::App* found = nullptr;
    for (const CLI::App* c : commands) {
      names += (names.empty() ? "" : ", ") + c->get_name();
      if (c->get_name() == argv[level]) found = c;
    }
    if (!found) {
      std::cerr << "marssim: error: unknown " << path << " '" << argv[level] << "' (" << path << "s: " << names
                << "; marssim --help)\n";
      return 2;
    }
    path = "'" + found->get_name() + "' command";
    group = found;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line and exit 2, as for every other bad input (CLI11 would add a
    // second line and exit 1xx).
    std::string what = e.what();
    std::replace(what.begin(), what.end(), '\n', ' ');
    std::cerr << "marssim: error: " << what << " (marssim --help)\n";
    return 2;
  } catch (const marssim::core::InputError& e) {
    std::cerr << "marssim: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "marssim: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
