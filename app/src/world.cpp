#include "marssim/app/world.hpp"

#include "orbital_prior.hpp"

#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>

#include <ogr_spatialref.h>

#include "marssim/app/outputs.hpp"
#include "marssim/core/error.hpp"
#include "marssim/core/rotation.hpp"
#include "marssim/terrain/dem_io.hpp"
#include "marssim/terrain/procedural.hpp"

namespace marssim::app {
namespace {

using core::InputError;
using core::Time;

std::string Position(double e, double n) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << "(" << e << ", " << n << ")";
  return s.str();
}

double GroundOrThrow(const terrain::HeightGrid& grid, double e, double n, const std::string& who) {
  const auto z = grid.ElevationAt(e, n);
  if (!z) throw InputError(who + " at map " + Position(e, n) + " is outside the DEM or over a no-data hole");
  return *z;
}

LaserInstance MakeLaser(const LaserConfig& c) {
  sensors::LaserMount mount = sensors::LaserMount::Fixed(Eigen::Isometry3d::Identity());
  if (c.mount == "uav_vertical") {
    mount = sensors::LaserMount::Fixed(comm::UavVerticalMount(c.p_B_m));
  } else if (c.mount == "turret") {
    comm::LaserMountGeometry g = comm::UgvTurret(c.p_B_m, c.turret_height_m);
    g.encoder_resolution_rad = c.encoder_resolution_rad;
    mount = sensors::LaserMount::Turret(g, sensors::TurretMotion{c.turret_period_s, c.turret_initial_angle_rad});
  } else {
    Eigen::Isometry3d X_BL = Eigen::Isometry3d::Identity();
    X_BL.linear() = core::RotationFromYawPitchRoll(c.ypr_rad[0], c.ypr_rad[1], c.ypr_rad[2]);
    X_BL.translation() = c.p_B_m;
    mount = sensors::LaserMount::Fixed(X_BL);
  }
  return LaserInstance{c.name, mount, sensors::Utm30lx(c.utm), c.cloud_echoes};
}

/// Pose of a ground vehicle resting on the terrain: the plane through its four
/// wheel contacts gives pitch and roll (nose up and right side down positive).
std::optional<Eigen::Isometry3d> RestingPose(const World& w, const VehicleConfig& v, double e, double n,
                                             double agl, double yaw) {
  // Body x (forward) in map axes at heading yaw (from north toward east).
  const Eigen::Vector2d fwd(std::sin(yaw), std::cos(yaw)), right(std::cos(yaw), -std::sin(yaw));
  double z[2][2];
  for (int f = 0; f < 2; ++f) {
    for (int r = 0; r < 2; ++r) {
      const Eigen::Vector2d c = Eigen::Vector2d(e, n) + (f ? 0.5 : -0.5) * v.wheelbase_m * fwd +
                                (r ? 0.5 : -0.5) * v.track_m * right;
      const auto h = w.grid->ElevationAt(c.x(), c.y());
      if (!h) return std::nullopt;
      z[f][r] = *h;
    }
  }
  const double pitch = std::atan2(0.5 * (z[1][0] + z[1][1] - z[0][0] - z[0][1]), v.wheelbase_m);
  const double roll = std::atan2(0.5 * (z[0][0] + z[1][0] - z[0][1] - z[1][1]), v.track_m);
  const double up = 0.25 * (z[0][0] + z[0][1] + z[1][0] + z[1][1]) + agl;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = core::RotationFromYawPitchRoll(yaw, pitch, roll);
  X.translation() = w.frame.ToNav(Eigen::Vector3d(e, n, up));
  return X;
}

/// Latitude of a map point from its CRS (nullopt when the CRS is missing or not convertible).
std::optional<double> LatitudeOf(const std::string& crs_wkt, const Eigen::Vector3d& p_M) {
  if (crs_wkt.empty()) return std::nullopt;
  OGRSpatialReference map;
  if (map.importFromWkt(crs_wkt.c_str()) != OGRERR_NONE) return std::nullopt;
  map.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRSpatialReference> geographic(map.CloneGeogCS());
  if (!geographic) return std::nullopt;
  geographic->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> to_geo(OGRCreateCoordinateTransformation(&map, geographic.get()));
  double x = p_M.x(), y = p_M.y();
  if (!to_geo || !to_geo->Transform(1, &x, &y)) return std::nullopt;
  return core::DegToRad(y);
}

sensors::ImuConfig MakeImu(const ImuSceneConfig& c) {
  sensors::ImuConfig imu;
  imu.model = sensors::ImuPreset(c.model);
  imu.output_rate_hz = c.rate_hz;
  imu.errors = c.errors;
  imu.X_BU.linear() = core::RotationFromYawPitchRoll(c.ypr_rad[0], c.ypr_rad[1], c.ypr_rad[2]);
  imu.X_BU.translation() = c.p_B_m;
  return imu;
}

sensors::BarometerConfig MakeBarometer(const BarometerSceneConfig& c, const std::string& planet) {
  sensors::BarometerConfig b = sensors::BarometerPreset(c.preset.empty() ? planet : c.preset);
  b.rate_hz = c.rate_hz;
  b.errors = c.errors;
  return b;
}

sensors::ReadoutClockConfig MakeClock(const ClockSceneConfig& c) {
  return sensors::ReadoutClockConfig{c.offset_s, c.drift_ppm, c.resolution_s, c.pps};
}

vehicles::UgvParams UgvFor(const VehicleConfig& v) {
  vehicles::UgvParams p;  // jaguar4x4
  const PhysicsSceneConfig& c = v.physics;
  if (c.payload_kg) p.payload_kg = *c.payload_kg;
  if (c.chassis_mass_kg) p.chassis_mass_kg = *c.chassis_mass_kg;
  if (c.max_wheel_torque_nm) p.max_wheel_torque_nm = *c.max_wheel_torque_nm;
  if (c.max_wheel_speed_radps) p.max_wheel_speed_radps = *c.max_wheel_speed_radps;
  p.Validate(v.name);
  return p;
}

vehicles::QuadrotorParams QuadrotorFor(const VehicleConfig& v) {
  vehicles::QuadrotorParams p = vehicles::QuadrotorPreset(v.physics.preset);
  const PhysicsSceneConfig& c = v.physics;
  if (c.mass_kg) p.mass_kg = *c.mass_kg;
  if (c.max_rotor_speed_radps) p.max_rotor_speed_radps = *c.max_rotor_speed_radps;
  if (c.inertia_kgm2) p.inertia_kgm2 = *c.inertia_kgm2;
  return p;
}

/// A scripted route as the scene gives it, in map coordinates, every waypoint
/// checked to be on the DEM; z is the agl of a terrain follower, else the height.
vehicles::Trajectory ScriptedRoute(const World& w, const VehicleConfig& v) {
  std::vector<vehicles::Waypoint> sparse;
  for (std::size_t k = 0; k < v.trajectory.size(); ++k) {
    const WaypointConfig& p = v.trajectory[k];
    const std::string who = "vehicle '" + v.name + "': waypoint " + std::to_string(k);
    const double ground = GroundOrThrow(*w.grid, p.east_m, p.north_m, who);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = core::RotationFromYawPitchRoll(p.yaw_rad, p.pitch_rad, p.roll_rad);
    // Terrain followers carry agl in z; others fly straight lines between absolute heights.
    const double up = v.follow_terrain ? p.agl_m : ground + p.agl_m;
    X.translation() = Eigen::Vector3d(p.east_m, p.north_m, up);
    sparse.push_back({core::FromSeconds(p.t_s), X});
  }
  return vehicles::Trajectory(sparse);
}

/// The fleet's description of a vehicle with a mission, checked against the
/// terrain: every waypoint on the DEM, and a UGV's start not too steep to rest on.
vehicles::VehicleSpec MissionSpec(const World& w, const VehicleConfig& v) {
  const Eigen::Vector3d& o = w.frame.origin_M();
  vehicles::VehicleSpec spec;
  spec.name = v.name;
  if (v.kind == "ugv") {
    spec.params = UgvFor(v);
  } else {
    spec.params = QuadrotorFor(v);
  }
  for (std::size_t i = 0; i < v.mission.size(); ++i) {
    const MissionWaypointConfig& m = v.mission[i];
    GroundOrThrow(*w.grid, m.east_m, m.north_m, "vehicle '" + v.name + "': mission waypoint " + std::to_string(i));
    spec.mission.push_back({Eigen::Vector2d(m.east_m - o.x(), m.north_m - o.y()), m.speed_mps, m.agl_m, m.hold_s});
  }
  // Start facing the first leg that goes somewhere on the ground: a quadrotor's
  // first leg is often its climb, and turning after it would waste the heading
  // its alignment holds (pilots.cpp, YawRateCommand).
  for (std::size_t i = 1; i < v.mission.size(); ++i) {
    const double de = v.mission[i].east_m - v.mission[i - 1].east_m;
    const double dn = v.mission[i].north_m - v.mission[i - 1].north_m;
    if (std::hypot(de, dn) < 0.01) continue;  // a climb, a descent or a second hold
    spec.start_yaw_rad = std::atan2(de, dn);
    break;
  }
  if (v.kind == "ugv") {
    const double slope = vehicles::UgvStartSlopeDeg(vehicles::TerrainSurface(*w.grid, w.frame), spec);
    if (slope > vehicles::kMaxUgvStartSlopeDeg) {
      std::ostringstream m;
      m.precision(1);
      m << std::fixed << "vehicle '" << v.name << "': it cannot rest at its first mission waypoint: the ground under its"
        << " wheels slopes " << slope << "° (at most " << vehicles::kMaxUgvStartSlopeDeg << "°); move the waypoint";
      throw InputError(m.str());
    }
  }
  return spec;
}

}  // namespace

vehicles::Trajectory ScriptedTruth(const World& w, std::size_t vehicle, std::vector<Fault>* faults) {
  const VehicleConfig& v = w.config.vehicles[vehicle];
  // The route interpolates map positions (and attitudes); the samples below move it to N.
  const vehicles::Trajectory& route = *w.vehicles[vehicle].route_M;
  const Time step = core::FromSeconds(1.0 / w.config.truth_rate_hz);
  const Time end = core::FromSeconds(w.config.duration_s);
  std::vector<vehicles::Waypoint> dense;
  for (Time t = 0; t <= end + step - 1; t += step) {
    const Time ts = std::min(t, end);
    const Eigen::Isometry3d R = route.X_NB(ts);
    const Eigen::Vector3d p = R.translation();
    std::optional<Eigen::Isometry3d> X;
    if (v.follow_terrain) {
      X = RestingPose(w, v, p.x(), p.y(), p.z(), core::YawPitchRollFromRotation(R.linear())[0]);
    } else if (w.grid->Contains(p.x(), p.y())) {
      X = Eigen::Isometry3d::Identity();
      X->linear() = R.linear();
      X->translation() = w.frame.ToNav(p);
    }
    if (!X) {
      faults->push_back({v.name, core::ToSeconds(ts), "left the DEM (or met a no-data hole) at map " +
                                                           Position(p.x(), p.y()) + "; stopped there"});
      break;
    }
    dense.push_back({ts, *X});
    if (ts == end) break;
  }
  if (dense.empty()) throw InputError("vehicle '" + v.name + "': starts off the DEM");
  return vehicles::Trajectory(dense);
}

terrain::HeightGrid BuildTerrain(const TerrainConfig& c, const std::function<void(double)>& progress) {
  if (c.dem_path.empty()) return terrain::GenerateTerrain(c.generate);
  auto load = [&] {
    if (!c.crop) return terrain::LoadDem(c.dem_path, c.band, terrain::DemLimits{}, progress);
    // A crop reads only the posts under its window.
    const terrain::MapRect window{c.crop_m[0], c.crop_m[1], c.crop_m[2], c.crop_m[3]};
    try {
      const terrain::HeightGrid under = terrain::LoadDem(c.dem_path, c.band, terrain::DemLimits{}, progress, window);
      return terrain::Resample(under, c.crop_m[0], c.crop_m[1], c.crop_m[2], c.crop_m[3], c.crop_resolution_m);
    } catch (const core::InputError& e) {
      // Only the DEM's header tells whether the window is inside it.
      const std::string what = e.what();
      if (what.rfind("terrain crop", 0) != 0) throw;
      throw core::InputError(c.dem_path + ": key 'terrain.crop_m': " + what);
    }
  };
  terrain::HeightGrid grid = load();
  if (c.detail) terrain::AddProceduralDetail(grid, *c.detail);
  return grid;
}

core::MapFrame FrameForGrid(const terrain::HeightGrid& grid) {
  const int ci = grid.width() / 2, cj = grid.height() / 2;
  return core::MapFrame(Eigen::Vector3d(grid.east_m(ci), grid.north_m(cj), grid.datum_m()));
}

core::LocalGravity GravityOf(const World& w) { return core::LocalGravity(*w.planet, w.latitude_rad, w.frame.origin_M().z()); }

World BuildWorld(const SceneConfig& config, const StartupProgress& progress) {
  World w;
  auto lap = [&w, last = std::chrono::steady_clock::now()](const char* phase) mutable {
    const auto now = std::chrono::steady_clock::now();
    w.startup_phases_s.emplace_back(phase, std::chrono::duration<double>(now - last).count());
    last = now;
  };
  w.config = config;
  w.planet = &core::PlanetByName(config.planet);
  std::function<void(double)> load_progress;
  if (progress) load_progress = [&](double f) { progress("load", f, 1.0); };
  w.grid = std::make_unique<terrain::HeightGrid>(BuildTerrain(config.terrain, load_progress));
  lap("load");
  w.frame = FrameForGrid(*w.grid);
  if (const auto lat = LatitudeOf(w.grid->georef().crs_wkt, w.frame.origin_M())) {
    w.latitude_rad = *lat;
    w.latitude_known = true;
  }
  if (config.prior) {
    w.prior_M = std::make_unique<terrain::HeightGrid>(BuildPrior(config, *w.grid));
    w.prior_N = std::make_shared<const estimation::ElevationPrior>(PriorInNav(*w.prior_M, w.frame, config.prior->vertical_sigma_m));
  }
  for (const MeshConfig& m : config.meshes) {
    const double ground = GroundOrThrow(*w.grid, m.east_m, m.north_m, "mesh '" + m.name + "'");
    Eigen::Isometry3d X_MO = Eigen::Isometry3d::Identity();
    X_MO.linear() = core::RotZ(m.yaw_rad);
    X_MO.translation() = Eigen::Vector3d(m.east_m, m.north_m, ground + m.height_m);
    w.meshes_M.push_back(terrain::Transformed(terrain::LoadMesh(m.file), X_MO));
  }
  terrain::SurfaceReflectance reflectance;
  reflectance.terrain = config.terrain.reflectance;
  for (const MeshConfig& m : config.meshes) reflectance.meshes.push_back(m.reflectance);
  w.scene = std::make_unique<terrain::RayScene>(*w.grid, w.frame, w.meshes_M, reflectance);
  lap("build");
  for (const VehicleConfig& v : config.vehicles) {
    VehicleModel m{v.name, v.kind, {}, std::nullopt, std::nullopt, MakeClock(v.clock), std::nullopt, std::nullopt, v.wheel_encoders};
    for (const LaserConfig& l : v.lasers) m.lasers.push_back(MakeLaser(l));
    if (v.imu) m.imu = MakeImu(*v.imu);
    if (v.barometer) m.barometer = MakeBarometer(*v.barometer, config.planet);
    if (v.mission.empty()) {
      m.route_M = ScriptedRoute(w, v);
    } else {
      m.mission = MissionSpec(w, v);
    }
    w.vehicles.push_back(std::move(m));
  }
  return w;
}

std::unique_ptr<World> BuildWorldForRun(const SceneConfig& config, bool progress) {
  for (const std::string& w : SceneWarnings(config)) std::cerr << "marssim: warning: " << w << "\n";
  const ProgressLine line(progress);
  const auto start = std::chrono::steady_clock::now();
  auto world = std::make_unique<World>(BuildWorld(config, [&](const char* phase, double done, double total) {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    line.Update(phase, 100.0 * done / total, 100.0, wall, "%");
  }));
  line.Done();
  if (!world->latitude_known) {
    std::cerr << "marssim: warning: the terrain has no usable CRS: latitude 0 is assumed for the planet's rotation"
                 " (summary.json: latitude_from_crs false)\n";
  }
  return world;
}

}  // namespace marssim::app
