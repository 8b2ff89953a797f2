// Reading a scene's `vehicles[]` entries: names, scripted waypoints, lasers,
// inertial sensors, encoders, clocks, navigation, physics and missions.
#include "vehicle_scene_config.hpp"

#include <cctype>
#include <cstdio>
#include <string>

#include "marssim/core/rotation.hpp"
#include "marssim/sensors/barometer.hpp"
#include "marssim/sensors/imu.hpp"
#include "marssim/vehicles/quadrotor.hpp"

namespace marssim::app {
namespace {

using core::DegToRad;
using core::YamlReader;

WaypointConfig LoadWaypoint(const YamlReader& r) {
  WaypointConfig w;
  w.t_s = r.Real("t_s", 0, 1e7);
  const auto en = r.Reals("east_north_m", 2, -kMapCoordinateLimit, kMapCoordinateLimit);
  w.east_m = en[0];
  w.north_m = en[1];
  w.agl_m = r.Real("agl_m", 0.0, -100, 1e5);
  w.yaw_rad = DegToRad(r.Real("yaw_deg", 0.0, -360, 360));
  w.pitch_rad = DegToRad(r.Real("pitch_deg", 0.0, -90, 90));
  w.roll_rad = DegToRad(r.Real("roll_deg", 0.0, -180, 180));
  r.Finish();
  return w;
}

void LoadFootprint(const YamlReader& r, sensors::BeamFootprintConfig* f) {
  f->sub_rays = static_cast<int>(r.Integer("sub_rays", f->sub_rays, 1, sensors::BeamFootprintConfig::kMaxSubRays));
  f->divergence_rad = 1e-3 * r.Real("divergence_mrad", 1e3 * f->divergence_rad, 0.0, 100.0);
  f->exit_diameter_m = 1e-3 * r.Real("exit_diameter_mm", 1e3 * f->exit_diameter_m, 0.0, 200.0);
  r.Finish();
}

void LoadEchoes(const YamlReader& r, sensors::Utm30lxConfig* u) {
  u->echoes.min_separation_m = r.Real("min_separation_m", u->echoes.min_separation_m, 0.01, 30.0);
  u->echoes.min_fraction = r.Real("min_fraction", u->echoes.min_fraction, 0.001, 1.0);
  const std::string reported = r.Choice("reported", "first", {"first", "strongest", "last"});
  u->reported_echo = reported == "first"   ? sensors::ReportedEcho::kFirst
                     : reported == "last" ? sensors::ReportedEcho::kLast
                                          : sensors::ReportedEcho::kStrongest;
  r.Finish();
}

LaserConfig LoadLaser(const YamlReader& r) {
  LaserConfig l;
  l.name = EntryName(r);
  l.mount = r.Choice("mount", "fixed", {"fixed", "uav_vertical", "turret"});
  const auto p = r.Reals("position_m", {0, 0, 0}, -100, 100);
  l.p_B_m = Eigen::Vector3d(p[0], p[1], p[2]);
  if (l.mount == "fixed") {
    const auto ypr = r.Reals("ypr_deg", {0, 0, 0}, -360, 360);
    l.ypr_rad = Eigen::Vector3d(DegToRad(ypr[0]), DegToRad(ypr[1]), DegToRad(ypr[2]));
  }
  if (l.mount == "turret") {
    l.turret_period_s = r.Real("turret_period_s", l.turret_period_s, sensors::TurretMotion::kPeriod);
    l.turret_height_m = r.Real("turret_height_m", 0.2, 0.0, 10.0);
    l.turret_initial_angle_rad = DegToRad(r.Real("turret_initial_angle_deg", 0.0, -360, 360));
    l.encoder_resolution_rad = DegToRad(r.Real("encoder_resolution_deg", core::RadToDeg(l.encoder_resolution_rad), 1e-6, 10));
  }
  auto& u = l.utm;
  u.min_range_m = r.Real("min_range_m", u.min_range_m, 0.023, 1000);
  u.max_range_m = r.Real("max_range_m", u.max_range_m, u.min_range_m, 1000);
  u.first_step = static_cast<int>(r.Integer("first_step", 0, 0, sensors::kUtmLastStep));
  u.last_step = static_cast<int>(r.Integer("last_step", sensors::kUtmLastStep, u.first_step, sensors::kUtmLastStep));
  u.noise = r.Flag("noise", true);
  if (r.Has("footprint")) LoadFootprint(r.Map("footprint"), &u.footprint);
  if (r.Has("echoes")) LoadEchoes(r.Map("echoes"), &u);
  const std::string cloud = r.Choice("cloud_echoes", "reported", {"reported", "first", "last", "all"});
  using estimation::CloudEchoes;
  l.cloud_echoes = cloud == "first" ? CloudEchoes::kFirst
                   : cloud == "last" ? CloudEchoes::kLast
                   : cloud == "all"  ? CloudEchoes::kAll
                                     : CloudEchoes::kReported;
  r.Finish();
  return l;
}

ImuSceneConfig LoadImu(const YamlReader& r) {
  ImuSceneConfig c;
  c.model = r.Choice("model", c.model, sensors::ImuPresetNames());
  c.rate_hz = r.Real("rate_hz", c.rate_hz, 1.0, 2460.0);
  const auto p = r.Reals("position_m", {0, 0, 0}, -100, 100);
  c.p_B_m = Eigen::Vector3d(p[0], p[1], p[2]);
  const auto ypr = r.Reals("ypr_deg", {0, 0, 0}, -360, 360);
  c.ypr_rad = Eigen::Vector3d(DegToRad(ypr[0]), DegToRad(ypr[1]), DegToRad(ypr[2]));
  c.errors = r.Flag("errors", true);
  r.Finish();
  return c;
}

BarometerSceneConfig LoadBarometer(const YamlReader& r) {
  BarometerSceneConfig c;
  std::vector<std::string> presets = {""};  // "": the scene's planet
  for (const auto& n : sensors::BarometerPresetNames()) presets.push_back(n);
  c.preset = r.Choice("preset", "", presets);
  c.rate_hz = r.Real("rate_hz", c.rate_hz, 0.1, 1000.0);
  c.errors = r.Flag("errors", true);
  r.Finish();
  return c;
}

sensors::WheelEncoderConfig LoadWheelEncoders(const YamlReader& r) {
  using sensors::WheelEncoderConfig;
  WheelEncoderConfig c;
  const core::Interval counts = WheelEncoderConfig::kCountsPerRevolution;
  c.counts_per_revolution = static_cast<std::int32_t>(r.Integer("counts_per_revolution", c.counts_per_revolution,
                                                                static_cast<std::int64_t>(counts.min),
                                                                static_cast<std::int64_t>(counts.max)));
  c.rate_hz = r.Real("rate_hz", c.rate_hz, WheelEncoderConfig::kRateHz);
  r.Finish();
  return c;
}

/// The registration keys laser odometry and prior matching share (docs/scene-format.md).
void LoadRegistrationKeys(const YamlReader& r, estimation::RegistrationConfig* c) {
  using R = estimation::RegistrationConfig;
  c->kernel_m = r.Real("kernel_m", c->kernel_m, R::kPositive);
  c->range_sigma_m = r.Real("range_sigma_m", c->range_sigma_m, R::kPositive);
  c->min_normal_rms = r.Real("min_normal_rms", c->min_normal_rms, R::kNormalRms);
  c->plane_bias_m = r.Real("plane_bias_m", c->plane_bias_m, R::kBias);
}

estimation::LaserOdometryConfig LoadLaserOdometry(const YamlReader& r) {
  estimation::LaserOdometryConfig c;
  using L = estimation::LaserOdometryConfig;
  using M = estimation::SurfaceMapConfig;
  using R = estimation::RegistrationConfig;
  c.sweep_s = r.Real("sweep_s", c.sweep_s, L::kSweep);
  c.downsample_m = r.Real("downsample_m", c.downsample_m, L::kDownsample);
  c.map_drift_m = r.Real("map_drift_m", c.map_drift_m, L::kDrift);
  c.map_drift_rad = r.Real("map_drift_rad", c.map_drift_rad, L::kDrift);
  c.map_cell_m = r.Real("map_cell_m", c.map_cell_m, L::kMapCell);
  c.gate_probability = r.Real("gate_probability", c.gate_probability, L::kGate);
  c.map.voxel_m = r.Real("voxel_m", c.map.voxel_m, M::kVoxel);
  c.map.max_points_per_voxel = static_cast<int>(r.Integer("max_points_per_voxel", c.map.max_points_per_voxel, static_cast<std::int64_t>(M::kMaxPoints.min), static_cast<std::int64_t>(M::kMaxPoints.max)));
  c.map.max_distance_m = r.Real("max_distance_m", c.map.max_distance_m, M::kMaxDistance);
  c.registration.max_iterations = static_cast<int>(r.Integer("max_iterations", c.registration.max_iterations, static_cast<std::int64_t>(R::kIterations.min), static_cast<std::int64_t>(R::kIterations.max)));
  LoadRegistrationKeys(r, &c.registration);
  c.registration.covariance_inflation = r.Real("covariance_inflation", c.registration.covariance_inflation, R::kInflation);
  r.Finish();
  return c;
}

estimation::PriorMatchingConfig LoadPriorMatching(const YamlReader& r) {
  estimation::PriorMatchingConfig c;
  using P = estimation::PriorMatchingConfig;
  auto count = [&](const char* key, int fallback, core::Interval range) {
    return static_cast<int>(r.Integer(key, fallback, static_cast<std::int64_t>(range.min), static_cast<std::int64_t>(range.max)));
  };
  c.window_s = r.Real("window_s", c.window_s, P::kWindow);
  c.min_points_per_cell = count("min_points_per_cell", c.min_points_per_cell, P::kPoints);
  c.min_cells = count("min_cells", c.min_cells, P::kCells);
  c.search_sigmas = r.Real("search_sigmas", c.search_sigmas, P::kSigmas);
  c.max_search_m = r.Real("max_search_m", c.max_search_m, P::kSearch);
  c.horizontal_sigma_m = r.Real("horizontal_sigma_m", c.horizontal_sigma_m, P::kHorizontal);
  c.datum_sigma_m = r.Real("datum_sigma_m", c.datum_sigma_m, P::kDatum);
  c.gate_probability = r.Real("gate_probability", c.gate_probability, P::kGate);
  LoadRegistrationKeys(r, &c.registration);
  r.Finish();
  return c;
}

NavigationSceneConfig LoadNavigation(const YamlReader& r, double duration_s) {
  NavigationSceneConfig c;
  c.guidance = r.Choice("guidance", "estimate", {"estimate", "truth"}) == "truth" ? Guidance::kTruth : Guidance::kEstimate;
  c.map_on_estimate = r.Choice("map_poses", "estimate", {"estimate", "truth"}) == "estimate";
  c.alignment_s = r.Real("alignment_s", c.alignment_s, 1.0, 86400.0);  // its first still second levels
  if (c.alignment_s >= duration_s) {
    char scene[64];
    std::snprintf(scene, sizeof scene, "duration_s %g s", duration_s);
    r.Fail("alignment_s", std::string("an alignment that ends before the scene does (") + scene + ")");
  }
  c.position_sigma_m = r.Real("position_sigma_m", c.position_sigma_m, 0.0, 1e4);
  c.heading_sigma_deg = r.Real("heading_sigma_deg", c.heading_sigma_deg, 0.0, 180.0);
  c.estimate_gyro_scale = r.Flag("estimate_gyro_scale", c.estimate_gyro_scale);
  if (r.Has("laser_odometry")) c.laser_odometry = LoadLaserOdometry(r.Map("laser_odometry"));
  if (r.Has("prior_matching")) c.prior_matching = LoadPriorMatching(r.Map("prior_matching"));
  r.Finish();
  return c;
}

ClockSceneConfig LoadClock(const YamlReader& r) {
  ClockSceneConfig c;
  c.offset_s = r.Real("offset_s", 0.0, -1e6, 1e6);
  c.drift_ppm = r.Real("drift_ppm", 0.0, -1e4, 1e4);
  c.resolution_s = r.Real("resolution_s", c.resolution_s, 1e-9, 1.0);
  c.pps = r.Flag("pps", false);
  r.Finish();
  return c;
}

PhysicsSceneConfig LoadPhysics(const YamlReader& r, const std::string& kind) {
  PhysicsSceneConfig c;
  c.preset = kind == "ugv" ? r.Choice("preset", "jaguar4x4", {"jaguar4x4"})
                           : r.Choice("preset", "mars_quad", vehicles::QuadrotorPresetNames());
  auto opt = [&](const char* key, double lo, double hi) -> std::optional<double> {
    if (!r.Has(key)) return std::nullopt;
    return r.Real(key, lo, hi);
  };
  if (kind == "ugv") {
    c.payload_kg = opt("payload_kg", -1e9, 1e9);
    c.chassis_mass_kg = opt("chassis_mass_kg", -1e9, 1e9);
    c.max_wheel_torque_nm = opt("max_wheel_torque_nm", -1e9, 1e9);
    c.max_wheel_speed_radps = opt("max_wheel_speed_radps", -1e9, 1e9);
  } else {
    c.mass_kg = opt("mass_kg", -1e9, 1e9);
    c.max_rotor_speed_radps = opt("max_rotor_speed_radps", -1e9, 1e9);
    if (r.Has("inertia_kgm2")) {
      const auto v = r.Reals("inertia_kgm2", 3, -1e9, 1e9);
      c.inertia_kgm2 = Eigen::Vector3d(v[0], v[1], v[2]);
    }
  }
  r.Finish();
  return c;
}

MissionWaypointConfig LoadMissionWaypoint(const YamlReader& r, const std::string& kind) {
  MissionWaypointConfig w;
  const auto en = r.Reals("east_north_m", 2, -kMapCoordinateLimit, kMapCoordinateLimit);
  w.east_m = en[0];
  w.north_m = en[1];
  w.speed_mps = r.Real("speed_mps", kind == "ugv" ? 0.5 : 2.0, 0.01, 20.0);
  if (kind == "uav") w.agl_m = r.Real("agl_m", 0.0, 0.0, 1e4);
  w.hold_s = r.Real("hold_s", 0.0, 0.0, 1e6);
  r.Finish();
  return w;
}

}  // namespace

std::string EntryName(const YamlReader& r) {
  const std::string name = r.Text("name");
  bool ok = !name.empty() && name.size() <= 64 && std::isalnum(static_cast<unsigned char>(name[0]));
  for (const char c : name) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-');
  std::string shown;  // the message stays one line whatever the name holds
  for (const char c : name.substr(0, 80)) {
    char escaped[8];
    std::snprintf(escaped, sizeof escaped, "\\x%02x", static_cast<unsigned char>(c));
    shown += std::isprint(static_cast<unsigned char>(c)) ? std::string(1, c) : std::string(escaped);
  }
  if (!ok) {
    r.Fail("name", "'" + shown + "' is not a usable name: expected 1 to 64 letters, digits, '_' or '-', starting with a "
                   "letter or digit (names become output file names)");
  }
  if (name == "merged") r.Fail("name", "'merged' is reserved for the merged cloud and map: choose another name");
  return name;
}

VehicleConfig LoadVehicle(const YamlReader& r, double duration_s) {
  VehicleConfig v;
  v.name = EntryName(r);
  v.kind = r.Choice("kind", "", {"ugv", "uav"});
  v.follow_terrain = r.Flag("follow_terrain", v.kind == "ugv");
  v.wheelbase_m = r.Real("wheelbase_m", v.wheelbase_m, 0.05, 20);
  v.track_m = r.Real("track_m", v.track_m, 0.05, 20);
  if (r.Has("trajectory") == r.Has("mission")) r.Fail("", "needs exactly one of 'trajectory' (scripted) or 'mission' (physics)");
  for (const auto& w : r.Sequence("trajectory", true)) v.trajectory.push_back(LoadWaypoint(w));
  for (const auto& w : r.Sequence("mission", true)) v.mission.push_back(LoadMissionWaypoint(w, v.kind));
  if (r.Has("physics")) {
    v.physics = LoadPhysics(r.Map("physics"), v.kind);
  } else {
    v.physics.preset = v.kind == "ugv" ? "jaguar4x4" : "mars_quad";
  }
  for (std::size_t k = 1; k < v.trajectory.size(); ++k) {
    if (v.trajectory[k].t_s <= v.trajectory[k - 1].t_s) {
      r.Fail("trajectory", "waypoint times must increase (entry " + std::to_string(k) + ")");
    }
  }
  for (const auto& l : r.Sequence("lasers", true)) {
    v.lasers.push_back(LoadLaser(l));
    for (std::size_t k = 0; k + 1 < v.lasers.size(); ++k) {
      // Each laser writes sensors/<vehicle>/laser_<name>.csv: one file each.
      if (v.lasers[k].name == v.lasers.back().name) {
        l.Fail("name", "laser '" + v.lasers[k].name + "' is already a laser of this vehicle: each needs its own name");
      }
    }
  }
  if (r.Has("imu")) v.imu = LoadImu(r.Map("imu"));
  if (r.Has("barometer")) v.barometer = LoadBarometer(r.Map("barometer"));
  if (r.Has("clock")) v.clock = LoadClock(r.Map("clock"));
  if (r.Has("wheel_encoders")) {
    v.wheel_encoders = LoadWheelEncoders(r.Map("wheel_encoders"));
    if (v.kind != "ugv") r.Fail("wheel_encoders", "a UGV: a " + v.kind + " has no wheels");
    if (v.mission.empty()) r.Fail("wheel_encoders", "a 'mission': only physics turns the wheels, a scripted trajectory does not");
  }
  if (r.Has("navigation")) {
    v.navigation = LoadNavigation(r.Map("navigation"), duration_s);
    if (!v.imu) r.Fail("navigation", "a vehicle with an 'imu': the on-board navigation integrates it");
    if (v.mission.empty()) r.Fail("navigation", "a vehicle with a 'mission': a scripted trajectory has no body to navigate");
    // The alignment assumes the vehicle stands still on the ground (estimation/alignment.hpp).
    const MissionWaypointConfig& start = v.mission.front();
    if (start.agl_m > 0.0) r.Fail("navigation", "a vehicle that starts on the ground (mission[0].agl_m 0): it aligns standing still");
    if (v.mission.size() > 1 && start.hold_s < v.navigation->alignment_s) {
      r.Fail("navigation", "a mission[0].hold_s of at least alignment_s: the vehicle stands still while it aligns");
    }
  }
  r.Finish();
  return v;
}

}  // namespace marssim::app
