#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "marssim/app/scene_config.hpp"
#include "marssim/core/frames.hpp"
#include "marssim/core/planet.hpp"
#include "marssim/sensors/barometer.hpp"
#include "marssim/sensors/imu.hpp"
#include "marssim/sensors/laser_mount.hpp"
#include "marssim/sensors/readout_clock.hpp"
#include "marssim/sensors/utm30lx.hpp"
#include "marssim/terrain/height_grid.hpp"
#include "marssim/terrain/mesh.hpp"
#include "marssim/terrain/ray_scene.hpp"
#include "marssim/vehicles/fleet.hpp"
#include "marssim/vehicles/scripted_trajectory.hpp"

namespace marssim::app {

struct LaserInstance {
  std::string name;
  sensors::LaserMount mount;
  sensors::Utm30lx model;
};

/// A runtime fault (ARCHITECTURE.md, third error tier): reported, not thrown.
struct Fault {
  std::string vehicle;
  double t_s;
  std::string what;
};

struct VehicleInstance {
  std::string name;
  std::string kind;
  vehicles::ScriptedTrajectory truth;  // dense samples at the scene's truth rate
  std::vector<LaserInstance> lasers;
  std::optional<sensors::ImuConfig> imu;
  std::optional<sensors::BarometerConfig> barometer;
  sensors::ReadoutClock clock{sensors::ReadoutClockConfig{}};
  std::optional<vehicles::VehicleRun> physics;  // for vehicles with a mission: states and figures
};

/// The immutable model of a run (MuJoCo's mjModel): terrain, meshes, the ray
/// scene, and each vehicle's truth trajectory and sensors. Runs read it and keep
/// their mutable state elsewhere.
struct World {
  SceneConfig config;
  const core::Planet* planet = nullptr;
  core::MapFrame frame;
  std::unique_ptr<terrain::HeightGrid> grid;
  std::vector<terrain::TriangleMesh> meshes_M;  // placed, map coordinates
  std::unique_ptr<terrain::RayScene> scene;
  std::vector<VehicleInstance> vehicles;
  std::vector<Fault> faults;                    // found while building truth trajectories
  double latitude_rad = 0.0;                    // of the scene origin, from the map CRS
  bool latitude_known = false;
  /// Wall time of each start-up phase, in order: "load" (the terrain: read,
  /// cropped, detailed), "build" (meshes and the raycaster) and "physics" (the
  /// vehicles' truth). summary.json reports them first in wall_time_by_phase_s.
  std::vector<std::pair<std::string, double>> startup_phases_s;
};

/// The terrain a scene asks for: a DEM (optionally cropped, resampled and
/// detailed) or a generated one.
/// `progress` (optional) hears the fraction of a DEM's posts read.
terrain::HeightGrid BuildTerrain(const TerrainConfig& config, const std::function<void(double fraction)>& progress = nullptr);

/// The scene origin used for the N frame: the grid's centre post at its datum.
core::MapFrame FrameForGrid(const terrain::HeightGrid& grid);

/// Builds the world; input problems (a waypoint or mesh outside the DEM, a bad
/// mesh file) are InputErrors naming the vehicle or mesh.
/// `progress` (optional) hears each start-up phase: ("load", fraction of the
/// DEM read, 1) while the terrain loads, ("physics", simulated s, duration s)
/// while vehicle physics runs.
using StartupProgress = std::function<void(const char* phase, double done, double total)>;
World BuildWorld(const SceneConfig& config, const StartupProgress& progress = nullptr);

}  // namespace marssim::app
