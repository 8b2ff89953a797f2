#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "marssim/app/scene_config.hpp"
#include "marssim/core/frames.hpp"
#include "marssim/core/gravity.hpp"
#include "marssim/core/planet.hpp"
#include "marssim/estimation/prior_map.hpp"
#include "marssim/sensors/barometer.hpp"
#include "marssim/sensors/imu.hpp"
#include "marssim/sensors/laser_mount.hpp"
#include "marssim/sensors/readout_clock.hpp"
#include "marssim/sensors/utm30lx.hpp"
#include "marssim/terrain/height_grid.hpp"
#include "marssim/terrain/mesh.hpp"
#include "marssim/terrain/ray_scene.hpp"
#include "marssim/vehicles/mission.hpp"
#include "marssim/vehicles/trajectory.hpp"

namespace marssim::app {

struct LaserInstance {
  std::string name;
  sensors::LaserMount mount;
  sensors::Utm30lx model;
  estimation::CloudEchoes cloud_echoes;  // which echoes of its scans the clouds and maps hold
};

/// A runtime fault (ARCHITECTURE.md, third error tier): reported, not thrown.
struct Fault {
  std::string vehicle;
  double t_s;
  std::string what;
};

/// What is fixed about one vehicle: its sensors, their mounts and parameters,
/// its clock's parameters, and its mission (or, through its scene config, its
/// scripted route).
struct VehicleModel {
  std::string name;
  std::string kind;
  std::vector<LaserInstance> lasers;
  std::optional<sensors::ImuConfig> imu;
  std::optional<sensors::BarometerConfig> barometer;
  sensors::ReadoutClockConfig clock;
  std::optional<vehicles::VehicleSpec> mission;  // driven or flown by the fleet, or else:
  /// the scripted route (scene key `trajectory`) in map coordinates, each
  /// waypoint on the DEM; z is the agl of a terrain follower, else the height.
  std::optional<vehicles::Trajectory> route_M;
  std::optional<sensors::WheelEncoderConfig> wheel_encoders;  // a UGV with a mission

  /// Whether a laser of it casts a footprint (forms echoes) rather than an ideal ray.
  bool has_footprint() const {
    for (const LaserInstance& l : lasers) {
      if (l.model.config().footprint.sub_rays > 1) return true;
    }
    return false;
  }
  /// Whether its lasers see airborne dust (then they all cast footprints).
  bool has_dust() const { return !lasers.empty() && lasers.front().model.config().dust.enabled(); }
};

/// The fixed model of a run (MuJoCo's mjModel): terrain, meshes, the ray scene
/// and each vehicle's parameters. Everything that changes with time lives in
/// the Simulation that steps it.
struct World {
  SceneConfig config;
  const core::Planet* planet = nullptr;
  core::MapFrame frame;
  std::unique_ptr<terrain::HeightGrid> grid;
  /// The scene's orbital prior map (scene key `prior`), in map coordinates,
  /// and as the vehicles hold it, in N; null without one.
  std::unique_ptr<terrain::HeightGrid> prior_M;
  std::shared_ptr<const estimation::ElevationPrior> prior_N;
  std::vector<terrain::TriangleMesh> meshes_M;  // placed, map coordinates
  std::unique_ptr<terrain::RayScene> scene;
  std::vector<VehicleModel> vehicles;
  double latitude_rad = 0.0;                    // of the scene origin, from the map CRS
  bool latitude_known = false;
  /// Wall time of each start-up phase, in order: "load" (the terrain: read,
  /// cropped, detailed) and "build" (meshes and the raycaster). summary.json
  /// reports them first in wall_time_by_phase_s.
  std::vector<std::pair<std::string, double>> startup_phases_s;
};

/// The planet's gravity and rotation in the scene's N frame, at the scene's
/// latitude and the origin's elevation (DEM heights are above the areoid, not
/// the ellipsoid: on Mars that moves g by under 0.1 %).
core::LocalGravity GravityOf(const World& world);

/// The terrain a scene asks for: a DEM (optionally cropped, resampled and
/// detailed) or a generated one.
/// `progress` (optional) hears the fraction of a DEM's posts read.
terrain::HeightGrid BuildTerrain(const TerrainConfig& config, const std::function<void(double fraction)>& progress = nullptr);

/// The scene origin used for the N frame: the grid's centre post at its datum.
core::MapFrame FrameForGrid(const terrain::HeightGrid& grid);

/// Builds the world; input problems (a waypoint or mesh outside the DEM, a bad
/// mesh file, a UGV that cannot rest where it starts) are InputErrors naming
/// the vehicle or mesh. `progress` (optional) hears each start-up phase:
/// ("load", fraction of the DEM read, 1) while the terrain loads.
using StartupProgress = std::function<void(const char* phase, double done, double total)>;
World BuildWorld(const SceneConfig& config, const StartupProgress& progress = nullptr);
/// BuildWorld as a run does it: the scene's warnings and the start-up on
/// stderr (the progress line only with `progress` and a terminal).
std::unique_ptr<World> BuildWorldForRun(const SceneConfig& config, bool progress);

/// A scripted vehicle's truth along its route, sampled at the scene's truth
/// rate: terrain followers rest on the ground under their wheels. A vehicle
/// whose route leaves the DEM stops there; that is added to `faults`. An
/// InputError when it starts off the DEM.
vehicles::Trajectory ScriptedTruth(const World& world, std::size_t vehicle, std::vector<Fault>* faults);

}  // namespace marssim::app
