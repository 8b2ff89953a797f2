#include "marssim/app/scene_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "marssim/app/world.hpp"
#include "marssim/core/error.hpp"
#include "marssim/core/rotation.hpp"
#include "test_support.hpp"

namespace marssim::app {
namespace {

using marssim::testing::TempDir;
using marssim::testing::WriteFile;

const char* kMinimal = R"(name: t
planet: mars
duration_s: 1
terrain:
  generate: {size_m: [20, 20], resolution_m: 0.5}
vehicles:
  - name: ugv
    kind: ugv
    trajectory: [{t_s: 0, east_north_m: [10, 10]}]
    lasers: [{name: l, mount: turret}]
)";

std::string ErrorOf(const std::string& text) {
  TempDir dir;
  WriteFile(dir / "s.yaml", text);
  try {
    BuildWorld(LoadScene(dir / "s.yaml"));
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

}  // namespace

TEST(SceneConfig, EveryShippedSceneLoadsAndBuilds) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(marssim::testing::SourceDir() + "/scenes")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const SceneConfig c = LoadScene(entry.path().string());
    const World w = BuildWorld(c);
    EXPECT_FALSE(w.vehicles.empty());
    ++count;
  }
  EXPECT_GE(count, 2);
}

// A quadrotor's first leg is often its climb, straight up: it starts facing
// the first leg that goes somewhere over the ground, not north (the climb's
// heading is undefined), so that it need not turn once in the air.
TEST(SceneConfig, AQuadrotorWhoseFirstLegIsItsClimbStartsFacingItsFirstLegOverTheGround) {
  const std::string uav = Replace(kMinimal, R"(    kind: ugv
    trajectory: [{t_s: 0, east_north_m: [10, 10]}])", R"(    kind: uav
    mission:
      - {east_north_m: [5, 5], hold_s: 1}
      - {east_north_m: [5, 5], agl_m: 5}
      - {east_north_m: [15, 5], agl_m: 5})");
  const World w = BuildWorld(ParseScene(Replace(uav, "mount: turret", "mount: uav_vertical"), "s.yaml"));
  ASSERT_TRUE(w.vehicles[0].mission);
  EXPECT_NEAR(w.vehicles[0].mission->start_yaw_rad, core::kPi / 2, 1e-12);  // east, from north
}

TEST(SceneConfig, MinimalSceneGetsDefaults) {
  EXPECT_EQ(ErrorOf(kMinimal), "");
  TempDir dir;
  WriteFile(dir / "s.yaml", kMinimal);
  const SceneConfig c = LoadScene(dir / "s.yaml");
  EXPECT_EQ(c.seed, 1u);
  EXPECT_TRUE(c.vehicles[0].follow_terrain);
  EXPECT_DOUBLE_EQ(c.vehicles[0].lasers[0].turret_period_s, 4.0);
  EXPECT_DOUBLE_EQ(c.vehicles[0].lasers[0].utm.max_range_m, 30.0);
}

TEST(SceneConfig, TheLaserKeysOfFootprintEchoesCloudsAndDustReachEveryLaser) {
  std::string text = Replace(kMinimal, "lasers: [{name: l, mount: turret}]",
                             "lasers: [{name: l, mount: turret, footprint: {sub_rays: 32, divergence_mrad: 3}, "
                             "echoes: {min_separation_m: 0.8, reported: last}, cloud_echoes: all},\n"
                             "             {name: m, mount: fixed}]");
  text += "dust: {density_per_m: 0.02, clump_fraction: 0.2, reflectance: 0.3}\n";
  const SceneConfig c = ParseScene(text, "s.yaml");
  const LaserConfig& l = c.vehicles[0].lasers[0];
  EXPECT_EQ(l.utm.footprint.sub_rays, 32);
  EXPECT_DOUBLE_EQ(l.utm.footprint.divergence_rad, 0.003);
  EXPECT_DOUBLE_EQ(l.utm.echoes.min_separation_m, 0.8);
  EXPECT_EQ(l.utm.reported_echo, sensors::ReportedEcho::kLast);
  EXPECT_EQ(l.cloud_echoes, estimation::CloudEchoes::kAll);
  EXPECT_EQ(c.vehicles[0].lasers[1].cloud_echoes, estimation::CloudEchoes::kReported);
  for (const LaserConfig& laser : c.vehicles[0].lasers) {
    EXPECT_DOUBLE_EQ(laser.utm.dust.density_per_m, 0.02);
    EXPECT_DOUBLE_EQ(laser.utm.dust.clump_fraction, 0.2);
    EXPECT_DOUBLE_EQ(laser.utm.dust.reflectance, 0.3);
  }
  const World w = BuildWorld(c);
  EXPECT_TRUE(w.vehicles[0].has_dust());
  EXPECT_FALSE(BuildWorld(ParseScene(kMinimal, "s.yaml")).vehicles[0].has_dust());
  // No dust: an ideal beam is fine.
  EXPECT_EQ(ErrorOf(Replace(kMinimal, "mount: turret}", "mount: turret, footprint: {sub_rays: 1}}")), "");
}

TEST(SceneConfig, ProblemsNameFileLineAndKey) {
  std::string e = ErrorOf(Replace(kMinimal, "duration_s: 1", "duration_s: 1\ncolour: red"));
  EXPECT_NE(e.find("s.yaml:4:1: unknown key 'colour'"), std::string::npos) << e;
  e = ErrorOf(Replace(kMinimal, "mount: turret", "mount: turret, max_range_m: -5"));
  EXPECT_NE(e.find("key 'vehicles[0].lasers[0].max_range_m': expected a number"), std::string::npos) << e;
  e = ErrorOf(Replace(kMinimal, "mount: turret", "mount: turret, turret_period_s: 0.5"));
  EXPECT_NE(e.find("turret_period_s': expected a number in [1, 40]"), std::string::npos) << e;
  e = ErrorOf(Replace(kMinimal, "kind: ugv", "kind: boat"));
  EXPECT_NE(e.find("expected one of ugv, uav, got 'boat'"), std::string::npos) << e;
  e = ErrorOf(Replace(kMinimal, "[10, 10]", "[50, 10]"));
  EXPECT_NE(e.find("vehicle 'ugv': waypoint 0 at map (50.000, 10.000) is outside the DEM"), std::string::npos) << e;
  e = ErrorOf(Replace(kMinimal, "generate: {size_m: [20, 20], resolution_m: 0.5}", "dem: nowhere.tif"));
  EXPECT_NE(e.find("nowhere.tif: DEM file does not exist"), std::string::npos) << e;
}

}  // namespace marssim::app

namespace marssim::app {

// The map's range must fit one OctoMap tile's reach at its resolution: refused
// at load, naming the key, not deep in the run.
TEST(SceneConfig, MapRangeBeyondOneTilesReachIsRefused) {
  const std::string e =
      ErrorOf(Replace(kMinimal, "duration_s: 1", "duration_s: 1\nmapping: {resolution_m: 0.01, max_range_m: 500}"));
  EXPECT_NE(e.find("max_range_m"), std::string::npos) << e;
  EXPECT_NE(e.find("163"), std::string::npos) << e;  // the reach at 1 cm
  EXPECT_EQ(ErrorOf(Replace(kMinimal, "duration_s: 1", "duration_s: 1\nevaluation: {cloud_overlap: false}")), "");
}

}  // namespace marssim::app

namespace marssim::app {

// Names become file names: unsafe or reserved ones are refused at load, with
// one line naming the key and the value (they used to write outside --out, or
// over the merged outputs, or into one shared CSV).
TEST(SceneConfig, UnsafeReservedAndRepeatedNamesAreRefused) {
  std::string e = ErrorOf(Replace(kMinimal, "- name: ugv", "- name: ../../evil"));
  EXPECT_NE(e.find("name"), std::string::npos) << e;
  EXPECT_NE(e.find("'../../evil' is not a usable name"), std::string::npos) << e;
  e = ErrorOf(Replace(kMinimal, "- name: ugv", "- name: merged"));
  EXPECT_NE(e.find("'merged' is reserved"), std::string::npos) << e;
  e = ErrorOf(Replace(kMinimal, "- name: ugv", "- name: \"a\\nb\""));
  EXPECT_NE(e.find("'a\\x0ab' is not a usable name"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  e = ErrorOf(Replace(kMinimal, "lasers: [{name: l, mount: turret}]", "lasers: [{name: l, mount: turret}, {name: l}]"));
  EXPECT_NE(e.find("laser 'l' is already a laser of this vehicle"), std::string::npos) << e;
  e = ErrorOf(Replace(kMinimal, "lasers: [{name: l, mount: turret}]", "lasers: [{name: a/b}]"));
  EXPECT_NE(e.find("'a/b' is not a usable name"), std::string::npos) << e;
  EXPECT_EQ(ErrorOf(Replace(kMinimal, "- name: ugv", "- name: rover-2_B")), "");
}

}  // namespace marssim::app

namespace marssim::app {

// A generated DEM in a geographic CRS used to put "latitude_deg: 2020" in the
// summary: refused where the key is written.
TEST(SceneConfig, GeographicCrsForAGeneratedDemIsRefused) {
  const std::string e = ErrorOf(Replace(kMinimal, "generate: {size_m: [20, 20], resolution_m: 0.5}",
                                        "generate: {size_m: [20, 20], resolution_m: 0.5, crs: \"EPSG:4326\"}"));
  EXPECT_NE(e.find("crs"), std::string::npos) << e;
  EXPECT_NE(e.find("is geographic"), std::string::npos) << e;
}

}  // namespace marssim::app

namespace marssim::app {

// Each allowed range is written once: the loader and the mapper's Validate()
// refuse the same values.
TEST(SceneConfig, TheMappingKeysAndTheMappersValidateAllowTheSameValues) {
  using estimation::OccupancyMapConfig;
  struct Key {
    const char* name;
    core::Interval allowed;
    double OccupancyMapConfig::*field;
  };
  for (const Key& k : {Key{"prob_hit", OccupancyMapConfig::kProbHit, &OccupancyMapConfig::prob_hit},
                       Key{"prob_miss", OccupancyMapConfig::kProbMiss, &OccupancyMapConfig::prob_miss},
                       Key{"resolution_m", OccupancyMapConfig::kResolution, &OccupancyMapConfig::resolution_m}}) {
    for (const double v : {k.allowed.min * 0.999, k.allowed.max * 1.001}) {
      OccupancyMapConfig c;
      c.*k.field = v;
      EXPECT_THROW(c.Validate(), core::InputError) << k.name << " " << v;
      const std::string e = ErrorOf(std::string(kMinimal) + "mapping: {" + k.name + ": " + std::to_string(v) + "}\n");
      EXPECT_NE(e.find(std::string("mapping.") + k.name), std::string::npos) << e;
    }
  }
}

}  // namespace marssim::app

namespace marssim::app {

// A vehicle that navigates needs an IMU to integrate and a mission's body, and
// an alignment that ends before the scene does; uncertainties are not negative.
TEST(SceneConfig, NavigationNeedsAnImuAMissionAndAnAlignmentShorterThanTheScene) {
  const std::string driven = Replace(Replace(kMinimal, "duration_s: 1", "duration_s: 5"),
                                     "trajectory: [{t_s: 0, east_north_m: [10, 10]}]",
                                     "mission: [{east_north_m: [10, 10], hold_s: 3}, {east_north_m: [12, 10]}]");
  const std::string with_imu = Replace(driven, "kind: ugv", "kind: ugv\n    imu: {model: adis16488}");
  EXPECT_EQ(ErrorOf(Replace(with_imu, "kind: ugv", "kind: ugv\n    navigation: {alignment_s: 2}")), "");
  std::string e = ErrorOf(Replace(driven, "kind: ugv", "kind: ugv\n    navigation: {alignment_s: 2}"));
  EXPECT_NE(e.find("'vehicles[0].navigation': a vehicle with an 'imu'"), std::string::npos) << e;
  e = ErrorOf(Replace(with_imu, "kind: ugv", "kind: ugv\n    navigation: {alignment_s: 5}"));
  EXPECT_NE(e.find("alignment_s': an alignment that ends before the scene does (duration_s 5 s)"), std::string::npos) << e;
  e = ErrorOf(Replace(with_imu, "kind: ugv", "kind: ugv\n    navigation: {alignment_s: 2, heading_sigma_deg: -1}"));
  EXPECT_NE(e.find("heading_sigma_deg': expected a number in [0, 180]"), std::string::npos) << e;
  e = ErrorOf(Replace(Replace(kMinimal, "kind: ugv", "kind: ugv\n    imu: {model: adis16488}"), "kind: ugv",
                      "kind: ugv\n    navigation: {alignment_s: 0.5}"));
  EXPECT_NE(e.find("alignment_s': expected a number in [1, 86400]"), std::string::npos) << e;
  e = ErrorOf(Replace(with_imu, "kind: ugv", "kind: ugv\n    navigation: {alignment_s: 3.5}"));  // hold_s 3
  EXPECT_NE(e.find("'vehicles[0].navigation': a mission[0].hold_s of at least alignment_s"), std::string::npos) << e;
  const std::string airborne = Replace(Replace(with_imu, "kind: ugv", "kind: uav"), "[10, 10], hold_s: 3", "[10, 10], agl_m: 5, hold_s: 3");
  e = ErrorOf(Replace(airborne, "kind: uav", "kind: uav\n    navigation: {alignment_s: 2}"));
  EXPECT_NE(e.find("'vehicles[0].navigation': a vehicle that starts on the ground"), std::string::npos) << e;
}

// A mission's pilot follows its estimate unless the scene says truth, and its
// maps are placed on it unless the scene says truth; a vehicle guided by, or
// mapping on, an estimate that nothing aids horizontally is warned about.
TEST(SceneConfig, GuidanceIsTheEstimateByDefaultAndAnUnaidedOneIsWarnedAbout) {
  const std::string driven = Replace(Replace(kMinimal, "duration_s: 1", "duration_s: 5"),
                                     "trajectory: [{t_s: 0, east_north_m: [10, 10]}]",
                                     "mission: [{east_north_m: [10, 10], hold_s: 3}, {east_north_m: [12, 10]}]");
  const std::string with_imu = Replace(driven, "kind: ugv", "kind: ugv\n    imu: {model: adis16488}");
  const auto parse = [](const std::string& text) { return ParseScene(text, "s.yaml"); };
  const SceneConfig by_default = parse(Replace(with_imu, "kind: ugv", "kind: ugv\n    navigation: {alignment_s: 2}"));
  EXPECT_EQ(by_default.vehicles[0].navigation->guidance, Guidance::kEstimate);
  EXPECT_TRUE(by_default.vehicles[0].navigation->map_on_estimate);
  const std::vector<std::string> warnings = SceneWarnings(by_default);
  ASSERT_EQ(warnings.size(), 2u);  // a UGV without wheel encoders, guided by it and mapping on it
  EXPECT_NE(warnings[0].find("vehicle 'ugv' is navigated by an estimate that nothing aids"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("a UGV without wheel_encoders"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("it is guided by it"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("navigation.map_poses: truth"), std::string::npos) << warnings[1];
  const std::string with_wheels = Replace(with_imu, "kind: ugv", "kind: ugv\n    wheel_encoders: {}");
  EXPECT_TRUE(SceneWarnings(parse(Replace(with_wheels, "kind: ugv", "kind: ugv\n    navigation: {alignment_s: 2}"))).empty());
  const SceneConfig by_truth =
      parse(Replace(with_imu, "kind: ugv", "kind: ugv\n    navigation: {alignment_s: 2, guidance: truth}"));
  EXPECT_EQ(by_truth.vehicles[0].navigation->guidance, Guidance::kTruth);
  EXPECT_EQ(SceneWarnings(by_truth).size(), 1u);  // its maps still smear
  const SceneConfig all_truth = parse(
      Replace(with_imu, "kind: ugv", "kind: ugv\n    navigation: {alignment_s: 2, guidance: truth, map_poses: truth}"));
  EXPECT_FALSE(all_truth.vehicles[0].navigation->map_on_estimate);
  EXPECT_TRUE(SceneWarnings(all_truth).empty());
  const std::string e = ErrorOf(Replace(with_imu, "kind: ugv", "kind: ugv\n    navigation: {alignment_s: 2, guidance: gps}"));
  EXPECT_NE(e.find("guidance"), std::string::npos) << e;
  EXPECT_NE(e.find("estimate"), std::string::npos) << e;
  const std::string m = ErrorOf(Replace(with_imu, "kind: ugv", "kind: ugv\n    navigation: {alignment_s: 2, map_poses: gps}"));
  EXPECT_NE(m.find("map_poses"), std::string::npos) << m;
}

}  // namespace marssim::app
