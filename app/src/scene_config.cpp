#include "marssim/app/scene_config.hpp"

#include <cstdio>
#include <filesystem>
#include <functional>

#include "marssim/core/error.hpp"
#include "marssim/core/random.hpp"
#include "marssim/core/rotation.hpp"
#include "marssim/core/yaml_reader.hpp"
#include "marssim/terrain/dem_io.hpp"
#include "vehicle_scene_config.hpp"

namespace marssim::app {
namespace {

using core::DegToRad;
using core::YamlReader;

std::string Resolve(const YamlReader& r, const std::string& key) {
  const std::string value = r.Text(key);
  const std::filesystem::path p(value);
  if (p.is_absolute()) return value;
  return (std::filesystem::path(r.file()).parent_path() / p).lexically_normal().string();
}

terrain::ProceduralDetail LoadDetail(const YamlReader& r) {
  terrain::ProceduralDetail d;
  d.seed = static_cast<std::uint64_t>(r.Integer("seed", 1, 0, INT64_MAX));
  d.crater_density_per_km2 = r.Real("crater_density_per_km2", d.crater_density_per_km2, 0, 1e6);
  d.crater_min_diameter_m = r.Real("crater_min_diameter_m", d.crater_min_diameter_m, 0.1, 1e4);
  d.crater_max_diameter_m = r.Real("crater_max_diameter_m", d.crater_max_diameter_m, d.crater_min_diameter_m, 1e5);
  d.crater_sfd_slope = r.Real("crater_sfd_slope", d.crater_sfd_slope, 0.5, 5);
  d.rock_area_fraction = r.Real("rock_area_fraction", d.rock_area_fraction, 0, 0.5);
  d.rock_max_diameter_m = r.Real("rock_max_diameter_m", d.rock_max_diameter_m, 0.1, 10);
  d.roughness_rms_m = r.Real("roughness_rms_m", d.roughness_rms_m, 0, 100);
  d.roughness_max_wavelength_m = r.Real("roughness_max_wavelength_m", d.roughness_max_wavelength_m, 0.1, 1e5);
  d.roughness_hurst = r.Real("roughness_hurst", d.roughness_hurst, 0, 1);
  r.Finish();
  return d;
}

PriorConfig LoadPrior(const YamlReader& r) {
  PriorConfig p;
  if (r.Has("dem")) {
    p.dem_path = Resolve(r, "dem");
    p.band = static_cast<int>(r.Integer("band", 1, 1, 1000));
    if (r.Has("post_m")) r.Fail("post_m", "a DEM prior has its own posts (post_m is for a prior derived from the terrain)");
  } else {
    p.post_m = r.Real("post_m", p.post_m, 0.05, 1000.0);
  }
  p.vertical_sigma_m = r.Real("vertical_sigma_m", p.vertical_sigma_m, 0.0, 100.0);
  const auto m = r.Reals("misregistration_m", {0.0, 0.0}, -1e4, 1e4);
  p.misregistration_m = Eigen::Vector2d(m[0], m[1]);
  r.Finish();
  return p;
}

/// `material` (a named reflectance) and `reflectance` (a value that overrides it).
double LoadReflectance(const YamlReader& r, const std::string& default_material) {
  const std::string material = r.Choice("material", default_material, terrain::MaterialNames());
  return r.Real("reflectance", terrain::MaterialReflectance(material), 0.0, 1.0);
}

TerrainConfig LoadTerrain(const YamlReader& r) {
  TerrainConfig t;
  t.reflectance = LoadReflectance(r, "regolith");
  if (r.Has("dem") == r.Has("generate")) r.Fail("", "needs exactly one of 'dem' or 'generate'");
  if (r.Has("dem")) {
    t.dem_path = Resolve(r, "dem");
    t.band = static_cast<int>(r.Integer("band", 1, 1, 1000));
    if (r.Has("crop_m")) {
      const auto c = r.Reals("crop_m", 4, -kMapCoordinateLimit, kMapCoordinateLimit);
      t.crop = true;
      t.crop_m = {c[0], c[1], c[2], c[3]};
      if (!(c[2] > c[0] && c[3] > c[1])) r.Fail("crop_m", "expected [west, south, east, north] with east > west, north > south");
      t.crop_resolution_m = r.Real("crop_resolution_m", 1.0, 0.01, 1e4);
    }
    if (r.Has("detail")) t.detail = LoadDetail(r.Map("detail"));
  } else {
    const YamlReader g = r.Map("generate");
    auto& c = t.generate;
    const auto size = g.Reals("size_m", {c.size_x_m, c.size_y_m}, 1, 1e6);
    c.size_x_m = size[0];
    c.size_y_m = size[1];
    c.resolution_m = g.Real("resolution_m", c.resolution_m, 0.01, 1e4);
    try {
      c.Validate();
    } catch (const core::InputError& e) {
      g.Fail("resolution_m", e.what());
    }
    const auto sw = g.Reals("south_west_m", {c.west_m, c.south_m}, -kMapCoordinateLimit, kMapCoordinateLimit);
    c.west_m = sw[0];
    c.south_m = sw[1];
    c.crs = g.Text("crs", c.crs);
    try {
      terrain::CrsToWkt(c.crs);  // known, and projected (metres), or refused here with its line
    } catch (const core::InputError& e) {
      g.Fail("crs", e.what());
    }
    c.base_elevation_m = g.Real("base_elevation_m", c.base_elevation_m, -1e4, 2.5e4);
    c.slope_east_deg = g.Real("slope_east_deg", 0.0, -60, 60);
    c.slope_north_deg = g.Real("slope_north_deg", 0.0, -60, 60);
    if (g.Has("detail")) {
      c.detail = LoadDetail(g.Map("detail"));
    } else {
      c.detail.crater_density_per_km2 = 0;
      c.detail.rock_area_fraction = 0;
      c.detail.roughness_rms_m = 0;
    }
    g.Finish();
  }
  r.Finish();
  return t;
}

MeshConfig LoadMesh(const YamlReader& r) {
  MeshConfig m;
  m.name = EntryName(r);
  m.file = Resolve(r, "file");
  const auto en = r.Reals("east_north_m", 2, -kMapCoordinateLimit, kMapCoordinateLimit);
  m.east_m = en[0];
  m.north_m = en[1];
  m.height_m = r.Real("height_m", 0.0, -1e4, 1e4);
  m.yaw_rad = DegToRad(r.Real("yaw_deg", 0.0, -360, 360));
  m.reflectance = LoadReflectance(r, "painted_metal");
  r.Finish();
  return m;
}

/// The scene's airborne dust, on every laser: each must cast a footprint.
void ApplyDust(const YamlReader& r, SceneConfig* s) {
  sensors::DustConfig d;
  const sensors::DustConfig defaults;
  d.density_per_m = r.Real("density_per_m", defaults.density_per_m, 0.0, sensors::DustConfig::kMaxDensity);
  d.clump_fraction = r.Real("clump_fraction", defaults.clump_fraction, 0.001, 0.999);
  d.reflectance = r.Real("reflectance", defaults.reflectance, 0.0, 1.0);
  r.Finish();
  if (!d.enabled()) return;
  for (VehicleConfig& v : s->vehicles) {
    for (LaserConfig& l : v.lasers) {
      if (l.utm.footprint.sub_rays == 1) {
        r.Fail("density_per_m", "no dust, or a beam footprint on every laser (laser '" + l.name + "' of vehicle '" +
                                    v.name + "' has footprint.sub_rays 1, an ideal ray, which forms no echoes)");
      }
      l.utm.dust = d;
    }
  }
}

render::FrameSpec LoadFrames(const YamlReader& r, double duration_s) {
  render::FrameSpec f;
  f.at_s = r.RealList("at_s", 0.0, duration_s);
  if (r.Has("every_s")) f.every_s = r.Real("every_s", 0.001, duration_s);  // > 0: 0 would be no interval at all
  if (!f.at_s.empty() && f.every_s > 0.0) r.Fail("", "give at_s or every_s, not both");
  // The camera, size and layers have the syntax of the render command's options.
  auto parse = [&](const std::string& key, const std::function<void(const std::string&)>& apply) {
    if (!r.Has(key)) return;
    const std::string text = r.Text(key);
    try {
      apply(text);
    } catch (const core::InputError& e) {
      r.Fail(key, e.what());
    }
  };
  parse("camera", [&](const std::string& t) { f.camera = render::CameraSpec::Parse(t); });
  parse("size", [&](const std::string& t) { render::ParseFrameSize(t, &f.width, &f.height); });
  parse("layers", [&](const std::string& t) { f.layers = render::LayerSet::Parse(t); });
  r.Finish();
  return f;
}

SceneConfig ReadScene(const YamlReader& r, const std::string& path) {
  SceneConfig s;
  s.file = path;
  s.name = r.Text("name");
  s.planet = r.Choice("planet", "mars", {"mars", "earth"});
  s.seed = static_cast<std::uint64_t>(r.Integer("seed", 1, 0, INT64_MAX));
  s.duration_s = r.Real("duration_s", 0.025, 86400);
  s.truth_rate_hz = r.Real("truth_rate_hz", s.truth_rate_hz, 1, 10000);
  s.physics_rate_hz = r.Real("physics_rate_hz", s.physics_rate_hz, 100, 10000);
  s.terrain = LoadTerrain(r.Map("terrain"));
  if (r.Has("prior")) s.prior = LoadPrior(r.Map("prior"));
  for (const auto& m : r.Sequence("meshes", true)) s.meshes.push_back(LoadMesh(m));
  for (const auto& v : r.Sequence("vehicles")) s.vehicles.push_back(LoadVehicle(v, s.duration_s));
  if (r.Has("dust")) ApplyDust(r.Map("dust"), &s);
  if (r.Has("mapping")) {
    const YamlReader m = r.Map("mapping");
    using estimation::OccupancyMapConfig;
    s.mapping.resolution_m = m.Real("resolution_m", s.mapping.resolution_m, OccupancyMapConfig::kResolution);
    s.mapping.max_range_m = m.Real("max_range_m", s.mapping.max_range_m, OccupancyMapConfig::kMaxRange);
    s.mapping.prob_hit = m.Real("prob_hit", s.mapping.prob_hit, OccupancyMapConfig::kProbHit);
    s.mapping.prob_miss = m.Real("prob_miss", s.mapping.prob_miss, OccupancyMapConfig::kProbMiss);
    s.dem.post_m = m.Real("dem_post_m", s.dem.post_m, RefinedDemConfig::kPost);
    s.dem.min_points = static_cast<int>(m.Integer("dem_min_points", s.dem.min_points, 1, 1000000));
    try {
      s.mapping.Validate();  // what the ranges above cannot say: max_range_m within one map tile's reach
    } catch (const core::InputError& e) {
      m.Fail("max_range_m", e.what());
    }
    m.Finish();
  }
  if (r.Has("evaluation")) {
    const YamlReader e = r.Map("evaluation");
    EvaluationConfig& c = s.evaluation;
    c.cloud_overlap = e.Flag("cloud_overlap", c.cloud_overlap);
    c.overlap_radius_m = e.Real("overlap_radius_m", c.overlap_radius_m, 0.01, 10);
    c.overlap_min_neighbours = static_cast<int>(e.Integer("overlap_min_neighbours", c.overlap_min_neighbours, 3, 100));
    c.overlap_without_mixed_pixels = e.Flag("overlap_without_mixed_pixels", c.overlap_without_mixed_pixels);
    c.sample_cell_m = e.Real("sample_cell_m", c.sample_cell_m, 0.005, 10);
    c.sample_points_per_cell = static_cast<int>(e.Integer("sample_points_per_cell", c.sample_points_per_cell, 1, 65535));
    c.sample_max_points = static_cast<std::size_t>(e.Integer("sample_max_points", static_cast<std::int64_t>(c.sample_max_points), 1000, 1'000'000'000));
    e.Finish();
  }
  if (r.Has("frames")) s.frames = LoadFrames(r.Map("frames"), s.duration_s);
  r.Finish();
  std::vector<std::string> names;
  for (const auto& v : s.vehicles) {
    for (const auto& n : names) {
      if (n == v.name) throw core::InputError(path + ": two vehicles are named '" + v.name + "'");
    }
    names.push_back(v.name);
    if (v.navigation && v.navigation->prior_matching && !s.prior) {
      throw core::InputError(path + ": vehicle '" + v.name + "': key 'navigation.prior_matching' needs the scene's 'prior' map");
    }
  }
  return s;
}

}  // namespace

std::vector<std::string> SceneWarnings(const SceneConfig& scene) {
  std::vector<std::string> warnings;
  for (const VehicleConfig& v : scene.vehicles) {
    // A UGV's wheel encoders give it a forward speed; nothing yet aids a UAV's
    // horizontal position (laser odometry comes with the SLAM issue).
    if (!v.navigation || (v.kind == "ugv" && v.wheel_encoders) || v.navigation->prior_matching) continue;
    const std::string unaided = scene.file + ": vehicle '" + v.name + "' is navigated by an estimate that nothing aids " +
                                "horizontally (" + (v.kind == "uav" ? "a UAV" : "a UGV without wheel_encoders") +
                                "), which drifts as free inertial navigation does: ";
    if (v.navigation->guidance == Guidance::kEstimate) {
      warnings.push_back(unaided + "it is guided by it; set navigation.guidance: truth for a sensor study");
    }
    if (v.navigation->map_on_estimate && !v.lasers.empty()) {
      warnings.push_back(unaided + "its own clouds and maps are placed on it and smear with the drift; set " +
                         "navigation.map_poses: truth to keep them on truth");
    }
  }
  return warnings;
}

SceneConfig LoadScene(const std::string& path, const std::vector<core::YamlOverride>& overrides) {
  return ParseScene(YamlReader::FileText(path), path, overrides);
}

SceneConfig ParseScene(const std::string& yaml_text, const std::string& path,
                       const std::vector<core::YamlOverride>& overrides) {
  SceneConfig s = ReadScene(YamlReader::Parse(yaml_text, path, overrides), path);
  s.overrides = overrides;
  s.hash = SceneHash(yaml_text, overrides);
  return s;
}

std::string SceneHash(const std::string& yaml_text, const std::vector<core::YamlOverride>& overrides) {
  std::string identity = yaml_text;
  for (const core::YamlOverride& o : overrides) identity += "\n" + o.Text();
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(core::StableHash(identity)));
  return hex;
}

}  // namespace marssim::app
