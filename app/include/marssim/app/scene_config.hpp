#pragma once
#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "marssim/core/interval.hpp"
#include "marssim/core/yaml_override.hpp"
#include "marssim/estimation/laser_odometry.hpp"
#include "marssim/estimation/prior_matching.hpp"
#include "marssim/estimation/occupancy_mapper.hpp"
#include "marssim/estimation/scan_projection.hpp"
#include "marssim/render/frame_spec.hpp"
#include "marssim/sensors/laser_mount.hpp"
#include "marssim/terrain/reflectance.hpp"
#include "marssim/sensors/utm30lx.hpp"
#include "marssim/sensors/wheel_encoders.hpp"
#include "marssim/terrain/procedural.hpp"

namespace marssim::app {

/// Every key is documented in docs/scene-format.md, with its unit and default.
struct TerrainConfig {
  std::string dem_path;  // empty: generate
  int band = 1;
  bool crop = false;                              // resample a window of the DEM
  std::array<double, 4> crop_m{0, 0, 0, 0};       // west, south, east, north (map)
  double crop_resolution_m = 1.0;
  std::optional<terrain::ProceduralDetail> detail;  // added on top of a DEM
  terrain::TerrainGeneration generate;
  double reflectance = terrain::kRegolithReflectance;  // what the laser sees of it
};

/// The orbital prior map the scene hands its vehicles (scene key `prior`): a
/// DEM product, or one derived from the truth terrain as an orbiter would see it.
struct PriorConfig {
  std::string dem_path;             // a product; empty: derived from the terrain
  int band = 1;
  double post_m = 1.0;              // derived: the post spacing (HiRISE about 1 m, CTX about 6 m)
  /// The product's vertical noise per post, 1σ: added to a derived prior's
  /// posts; the stated accuracy of a DEM product. The vehicles are told it.
  double vertical_sigma_m = 0.0;
  /// Where the product puts the terrain less where it is (east, north): its
  /// georeferencing error, which the vehicles are not told.
  Eigen::Vector2d misregistration_m = Eigen::Vector2d::Zero();
};

struct MeshConfig {
  std::string name;
  std::string file;
  double east_m = 0, north_m = 0;   // where the model origin goes (map)
  double height_m = 0;              // model origin above the terrain there
  double yaw_rad = 0;               // about the map's up axis, from east toward north
  double reflectance = terrain::kPaintedMetalReflectance;
};

struct WaypointConfig {
  double t_s = 0;
  double east_m = 0, north_m = 0;
  double agl_m = 0;                 // body origin above the terrain at this waypoint
  double yaw_rad = 0, pitch_rad = 0, roll_rad = 0;  // ZYX Euler of R_NB (yaw from north)
};

struct LaserConfig {
  std::string name;
  std::string mount = "fixed";      // fixed | uav_vertical | turret
  Eigen::Vector3d p_B_m = Eigen::Vector3d::Zero();     // mount position in B
  Eigen::Vector3d ypr_rad = Eigen::Vector3d::Zero();   // fixed mount: R_BL = Rz·Ry·Rx
  double turret_period_s = sensors::TurretMotion{}.period_s;
  double turret_height_m = 0.2;
  double turret_initial_angle_rad = 0.0;
  double encoder_resolution_rad = comm::LaserMountGeometry{}.encoder_resolution_rad;
  sensors::Utm30lxConfig utm;
  estimation::CloudEchoes cloud_echoes = estimation::CloudEchoes::kReported;
};

/// Inertial and environment sensors and the readout unit (docs/scene-format.md).
struct ImuSceneConfig {
  std::string model = "adis16488";
  double rate_hz = 200.0;
  Eigen::Vector3d p_B_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d ypr_rad = Eigen::Vector3d::Zero();
  bool errors = true;
};

struct BarometerSceneConfig {
  std::string preset;   // empty: the scene's planet
  double rate_hz = 10.0;
  bool errors = true;
};

struct ClockSceneConfig {
  double offset_s = 0.0;
  double drift_ppm = 0.0;
  double resolution_s = 1e-6;
  bool pps = false;
};

/// Vehicle physics: a preset and its overrides (docs/scene-format.md).
struct PhysicsSceneConfig {
  std::string preset;  // jaguar4x4 (UGV), pelican or mars_quad (UAV)
  std::optional<double> payload_kg, chassis_mass_kg, max_wheel_torque_nm, max_wheel_speed_radps;
  std::optional<double> mass_kg, max_rotor_speed_radps;
  std::optional<Eigen::Vector3d> inertia_kgm2;
};

struct MissionWaypointConfig {
  double east_m = 0, north_m = 0;
  double speed_mps = 0.5;
  double agl_m = 0.0;
  double hold_s = 0.0;
};

/// A vehicle's own navigation in the run (scene key `navigation`): its on-board
/// stack aligns standing still at the start, then navigates on its IMU and its
/// aids, from the messages alone. The run writes the estimate and scores it
/// against truth.
/// What a vehicle's pilot follows: its on-board estimate (a mission's default,
/// closed loop) or its truth (a sensor study, the estimate only scored).
enum class Guidance { kEstimate, kTruth };

struct NavigationSceneConfig {
  Guidance guidance = Guidance::kEstimate;
  /// Whose poses the vehicle's own clouds and maps are placed on: its estimate,
  /// or truth (for a vehicle nothing aids horizontally, whose map an unaided
  /// drift of kilometres would smear into gigabytes of OctoMap).
  bool map_on_estimate = true;
  double alignment_s = 10.0;       // standing still at the start: hold the first mission waypoint this long
  double position_sigma_m = 0.1;   // 1σ of the known start position, per axis
  double heading_sigma_deg = 1.0;  // 1σ of the known start heading
  /// The filter estimates the gyros' scale factors (from the IMU's datasheet
  /// σ). They show only through an absolute heading aid: without one (wheels
  /// and non-holonomic constraints alone) estimating them from weak evidence
  /// costs accuracy (README), so they stay at zero unless asked for.
  bool estimate_gyro_scale = false;
  /// Laser odometry against the vehicle's own map aids the filter (the key
  /// `laser_odometry`; absent: the lasers only map).
  std::optional<estimation::LaserOdometryConfig> laser_odometry;
  /// Absolute fixes from matching its scans against the scene's `prior` (the
  /// key `prior_matching`; absent: the prior is not used).
  std::optional<estimation::PriorMatchingConfig> prior_matching;
};

struct VehicleConfig {
  std::string name;
  std::string kind;                 // ugv | uav
  bool follow_terrain = false;      // UGV: attitude and height from the terrain under its wheels
  double wheelbase_m = 0.56, track_m = 0.52;  // contact rectangle for follow_terrain
  std::vector<WaypointConfig> trajectory;        // scripted; or
  std::vector<MissionWaypointConfig> mission;    // driven or flown by physics
  PhysicsSceneConfig physics;
  std::vector<LaserConfig> lasers;
  std::optional<ImuSceneConfig> imu;
  std::optional<BarometerSceneConfig> barometer;
  std::optional<sensors::WheelEncoderConfig> wheel_encoders;  // UGV with a mission
  ClockSceneConfig clock;
  std::optional<NavigationSceneConfig> navigation;  // a vehicle with a mission and an IMU
};

struct EvaluationConfig {
  bool cloud_overlap = true;        // compare every pair of clouds that meet in space
  double overlap_radius_m = 0.10;   // neighbours within this radius define "overlap"
  int overlap_min_neighbours = 6;
  // Also the overlap of the clouds without their mixed pixels (truth flags them):
  // what the footprint's edges cost the agreement.
  bool overlap_without_mixed_pixels = false;
  // The bounded sample of each cloud the overlap evaluator (and a viewer) keeps.
  double sample_cell_m = 0.05;
  int sample_points_per_cell = 16;
  std::size_t sample_max_points = 20'000'000;
};

/// The refined DEM mapped from each vehicle's placed scans (scene keys
/// mapping.dem_post_m and mapping.dem_min_points; maps/<vehicle>_dem.tif).
struct RefinedDemConfig {
  double post_m = 0.25;  // post spacing [m]; posts sit at multiples of it in map coordinates
  int min_points = 3;    // a post whose cell took fewer points is no-data
  static constexpr core::Interval kPost{0.01, 100.0};
};

struct SceneConfig {
  std::string file;                 // path of the scene file
  std::vector<core::YamlOverride> overrides;  // `--set KEY=VALUE`, applied in order over the file
  std::string hash;                 // SceneHash of the file and the overrides
  std::string name;
  std::string planet = "mars";
  std::uint64_t seed = 1;
  double duration_s = 10.0;
  double truth_rate_hz = 200.0;     // rate of the truth trajectory samples (scripted vehicles)
  double physics_rate_hz = 500.0;   // Bullet's fixed step (vehicles with a mission)
  TerrainConfig terrain;
  std::optional<PriorConfig> prior;
  std::vector<MeshConfig> meshes;
  std::vector<VehicleConfig> vehicles;
  estimation::OccupancyMapConfig mapping;
  RefinedDemConfig dem;
  EvaluationConfig evaluation;
  std::optional<render::FrameSpec> frames;  // PNG frames written to OUT/frames/ during `marssim run`
};

/// Loads and validates a scene file; any problem is an InputError naming the
/// file, line, column and key. Relative paths are resolved against the scene's folder.
/// `overrides` change the file's values first and are checked as strictly.
/// What a valid scene may still get wrong, one line each: a vehicle guided by
/// an estimate that nothing aids horizontally drifts as free inertial navigation.
std::vector<std::string> SceneWarnings(const SceneConfig& scene);

SceneConfig LoadScene(const std::string& path, const std::vector<core::YamlOverride>& overrides = {});
/// The same, for scene text already in memory; relative paths resolve against
/// `path`'s folder, and messages name `path`.
SceneConfig ParseScene(const std::string& yaml_text, const std::string& path,
                       const std::vector<core::YamlOverride>& overrides = {});

/// What identifies a scene's input for a sweep's resume: 16 hex digits of the
/// 64-bit FNV-1a hash of the scene text followed by each override's "\nKEY=VALUE".
/// Files the scene names (DEM, meshes) are not part of it.
std::string SceneHash(const std::string& yaml_text, const std::vector<core::YamlOverride>& overrides);

}  // namespace marssim::app
