// The bad-input catalogue: every command and every file type marssim reads,
// given input a user gets wrong. Each case must exit 2 with exactly one stderr
// line that names the file, key or value, must not crash (the sanitizer build
// runs this too), and must leave its folder exactly as it was: no output folder
// created, nothing written or changed.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "test_support.hpp"

namespace marssim::app {
namespace {

using marssim::testing::ExpectOneLineError;
using marssim::testing::ReadFile;
using marssim::testing::RunMarssim;
using marssim::testing::SourceDir;
using marssim::testing::TempDir;
using marssim::testing::WriteFile;

struct BadInput {
  std::string name;
  std::vector<std::string> args;                            // "{D}" is the case's folder
  std::vector<std::pair<std::string, std::string>> files;  // written into {D} first
  std::string needle;                                       // the one line names this
};

// GoogleTest names a failing case by this, not by a dump of its bytes.
void PrintTo(const BadInput& b, std::ostream* os) { *os << b.name; }

// A valid scene: each scene case changes one thing in it.
const char* kGoodScene = R"(name: catalogue
planet: mars
duration_s: 0.1
terrain:
  generate: {size_m: [20, 20], resolution_m: 0.5}
vehicles:
  - name: ugv
    kind: ugv
    trajectory: [{t_s: 0, east_north_m: [10, 10]}]
    lasers: [{name: l, mount: turret, max_range_m: 30}]
)";

std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("catalogue: '" + from + "' not in the scene");
  return text.replace(at, from.size(), to);
}

/// The good scene with one substitution, run into {D}/out.
BadInput SceneCase(std::string name, const std::string& from, const std::string& to, std::string needle) {
  return {std::move(name), {"run", "{D}/s.yaml", "--out", "{D}/out"}, {{"s.yaml", Replaced(kGoodScene, from, to)}},
          std::move(needle)};
}

/// The good scene with `extra` appended at the top level.
BadInput SceneWith(std::string name, const std::string& extra, std::string needle,
                   std::vector<std::pair<std::string, std::string>> files = {}) {
  files.emplace_back("s.yaml", std::string(kGoodScene) + extra);
  return {std::move(name), {"run", "{D}/s.yaml", "--out", "{D}/out"}, std::move(files), std::move(needle)};
}

/// The good scene on the DEM file {D}/NAME with `bytes`; `needle` in the one line.
BadInput DemCase(std::string name, const std::string& file, const std::string& bytes, std::string needle) {
  auto c = SceneCase(std::move(name), "generate: {size_m: [20, 20], resolution_m: 0.5}", "dem: " + file, std::move(needle));
  c.files.emplace_back(file, bytes);
  return c;
}

/// The good scene with one mesh from {D}/NAME holding `text`.
BadInput MeshCase(std::string name, const std::string& file, const std::string& text, std::string needle) {
  return SceneWith(std::move(name), "meshes: [{name: m, file: " + file + ", east_north_m: [5, 5]}]\n",
                   std::move(needle), {{file, text}});
}

std::string CorpusFile(const std::string& name) { return ReadFile(SourceDir() + "/tests/fuzz/corpus/" + name); }

std::vector<BadInput> Catalogue() {
  const std::string tiff = CorpusFile("dem/plane.tif");
  const std::string ply_head = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                               "property float y\nproperty float z\nelement face 1\n"
                               "property list uchar int vertex_indices\nend_header\n";
  std::vector<BadInput> c = {
      // The command line.
      {"NoCommand", {}, {}, "subcommand is required"},
      {"UnknownCommand", {"fly"}, {}, "unknown command 'fly'"},
      {"UnknownOption", {"run", "{D}/s.yaml", "--out", "{D}/out", "--bogus"}, {{"s.yaml", kGoodScene}}, "--bogus"},
      {"RunWithoutScene", {"run", "--out", "{D}/out"}, {}, "scene is required"},
      {"RunWithoutOut", {"run", "{D}/s.yaml"}, {{"s.yaml", kGoodScene}}, "--out"},
      {"RunEmptyOut", {"run", "{D}/s.yaml", "--out", ""}, {{"s.yaml", kGoodScene}}, "--out"},
      {"RunNegativeSeed", {"run", "{D}/s.yaml", "--out", "{D}/out", "--seed", "-1"}, {{"s.yaml", kGoodScene}}, "--seed '-1'"},
      {"RunFractionalSeed", {"run", "{D}/s.yaml", "--out", "{D}/out", "--seed", "1.5"}, {{"s.yaml", kGoodScene}}, "1.5"},
      {"RunMissingScene", {"run", "{D}/none.yaml", "--out", "{D}/out"}, {}, "none.yaml"},
      {"RunFolderAsScene", {"run", "{D}/sub", "--out", "{D}/out"}, {{"sub/keep", ""}}, "is a folder"},
      {"RunIntoUsedFolder", {"run", "{D}/s.yaml", "--out", "{D}/used"}, {{"s.yaml", kGoodScene}, {"used/mine.txt", "x"}},
       "--force"},
      {"RunSetWithoutEquals", {"run", "{D}/s.yaml", "--out", "{D}/out", "--set", "duration_s"}, {{"s.yaml", kGoodScene}},
       "--set 'duration_s': expected KEY=VALUE"},
      {"RunSetUnknownKey", {"run", "{D}/s.yaml", "--out", "{D}/out", "--set", "duraton_s=2"}, {{"s.yaml", kGoodScene}},
       "(command-line override): unknown key 'duraton_s'"},
      {"RunSetBadValue", {"run", "{D}/s.yaml", "--out", "{D}/out", "--set", "duration_s=-1"}, {{"s.yaml", kGoodScene}},
       "key 'duration_s': expected a number"},
      {"RunSetMissingListEntry", {"run", "{D}/s.yaml", "--out", "{D}/out", "--set", "vehicles[5].name=x"},
       {{"s.yaml", kGoodScene}}, "no index 5"},
      {"CheckSetMalformedPath", {"check", "{D}/s.yaml", "--set", "a..b=1"}, {{"s.yaml", kGoodScene}}, "expected a key path"},
      {"SweepBadSeedRange", {"sweep", "{D}/s.yaml", "--out", "{D}/out", "--seeds", "5-2"}, {{"s.yaml", kGoodScene}}, "A <= B"},
      {"SweepVaryUnknownKey", {"sweep", "{D}/s.yaml", "--out", "{D}/out", "--vary", "nope=1,2"}, {{"s.yaml", kGoodScene}},
       "unknown key 'nope'"},
      {"SweepVaryRepeatedValue", {"sweep", "{D}/s.yaml", "--out", "{D}/out", "--vary", "duration_s=1,1"},
       {{"s.yaml", kGoodScene}}, "given twice"},
      {"SweepJobsAndSlurm", {"sweep", "{D}/s.yaml", "--out", "{D}/out", "--jobs", "2", "--slurm"}, {{"s.yaml", kGoodScene}},
       "excludes"},
      {"SweepIntoAFolderThatIsNotASweep", {"sweep", "{D}/s.yaml", "--out", "{D}/used"},
       {{"s.yaml", kGoodScene}, {"used/mine.txt", "x"}}, "holds no sweep"},
      {"AggregateNotASweep", {"aggregate", "{D}/sub"}, {{"sub/keep", ""}}, "not a sweep folder"},
      {"AggregateBrokenPlan", {"aggregate", "{D}/sub"}, {{"sub/sweep.json", "{\"runs\": 3"}}, "not a sweep plan"},
      {"ReportNotARun", {"report", "{D}/sub", "--out", "{D}/r.html"}, {{"sub/keep", ""}}, "neither a run"},
      {"ReportBrokenSummary", {"report", "{D}/sub", "--out", "{D}/r.html"}, {{"sub/summary.json", "[1, 2]"}},
       "not a marssim run summary"},
      {"ExportMcapNotARun", {"export", "mcap", "{D}/sub", "--out", "{D}/r.mcap"}, {{"sub/keep", ""}}, "not a complete run"},
      {"ExportMcapUnknownFormat", {"export", "rosbag", "{D}/sub"}, {{"sub/keep", ""}}, "rosbag"},
      {"CheckMissingScene", {"check", "{D}/none.yaml"}, {}, "none.yaml"},
      {"CheckMissingDem", {"check", "{D}/s.yaml"},
       {{"s.yaml", Replaced(kGoodScene, "generate: {size_m: [20, 20], resolution_m: 0.5}", "dem: none.tif")}}, "none.tif"},
      {"CheckGeographicDem", {"check", "{D}/s.yaml"},
       {{"s.yaml", Replaced(kGoodScene, "generate: {size_m: [20, 20], resolution_m: 0.5}", "dem: lonlat.asc")},
        {"lonlat.asc", "ncols 2\nnrows 2\nxllcorner 77\nyllcorner 18\ncellsize 0.1\n1 2\n3 4\n"},
        {"lonlat.prj", "GEOGCS[\"WGS 84\",DATUM[\"WGS_1984\",SPHEROID[\"WGS 84\",6378137,298.257223563]],"
                       "PRIMEM[\"Greenwich\",0],UNIT[\"degree\",0.0174532925199433]]"}},
       "geographic"},
      {"CheckBadMesh", {"check", "{D}/s.yaml"},
       {{"s.yaml", std::string(kGoodScene) + "meshes: [{name: m, file: m.obj, east_north_m: [5, 5]}]\n"},
        {"m.obj", "v 0 0 0\nf 1 2 3\n"}},
       "m.obj:2"},
      {"ScanPoseTooShort", {"scan", "--dem", "{D}/p.tif", "--pose", "1,2,3,4,5"}, {{"p.tif", tiff}}, "--pose"},
      {"ScanPoseNotANumber", {"scan", "--dem", "{D}/p.tif", "--pose", "1,2,nan,0,0,0"}, {{"p.tif", tiff}}, "nan"},
      {"ScanPoseOutsideTheDem", {"scan", "--dem", "{D}/p.tif", "--pose", "100,200,0,0,0,0"}, {{"p.tif", tiff}},
       "outside the DEM"},
      {"ScanNoiseWord", {"scan", "--dem", "{D}/p.tif", "--pose", "10417002,749002,-2990,0,0,0", "--noise", "maybe"},
       {{"p.tif", tiff}}, "maybe"},
      {"ScanMissingDem", {"scan", "--dem", "{D}/none.tif", "--pose", "1,2,3,0,0,0"}, {}, "none.tif"},
      {"ScanOutIntoMissingFolder", {"scan", "--dem", "{D}/p.tif", "--pose", "10417002,749002,-2990,0,0,0", "--out",
                                    "{D}/no/such/scan.csv"}, {{"p.tif", tiff}}, "scan.csv"},
      SceneWith("PriorNotCoveringTheVehicles", "prior: {dem: small.asc}\n", "waypoint 0 at east 10, north 10 m falls outside",
                {{"small.asc", "ncols 3\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n4 5 6\n7 8 9\n"}}),
      SceneWith("PriorInAnotherCrs", "prior: {dem: utm.asc}\n", "is in CRS 'WGS 84 / UTM zone 32N', the terrain in",
                {{"utm.asc", "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 20\n1 2\n3 4\n"},
                 {"utm.prj", "PROJCS[\"WGS 84 / UTM zone 32N\",GEOGCS[\"WGS 84\",DATUM[\"WGS_1984\",SPHEROID[\"WGS 84\",6378137,"
                             "298.257223563]],PRIMEM[\"Greenwich\",0],UNIT[\"degree\",0.0174532925199433]],"
                             "PROJECTION[\"Transverse_Mercator\"],PARAMETER[\"latitude_of_origin\",0],PARAMETER[\"central_meridian\",9],"
                             "PARAMETER[\"scale_factor\",0.9996],PARAMETER[\"false_easting\",500000],"
                             "PARAMETER[\"false_northing\",0],UNIT[\"metre\",1]]"}}),
      SceneWith("PriorWithNoValidPost", "prior: {dem: holes.asc}\n", "no valid post",
                {{"holes.asc", "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 20\nNODATA_value -9999\n-9999 -9999\n-9999 -9999\n"}}),
      SceneWith("PriorDemWithPostSpacing", "prior: {dem: holes.asc, post_m: 1}\n", "prior.post_m"),
      SceneWith("PriorMisregisteredOffTheTerrain", "prior: {misregistration_m: [100, 0]}\n", "leaves the terrain"),
      SceneWith("PriorUnknownKey", "prior: {post: 1}\n", "prior.post"),
      {"TerrainInfoMissingFile", {"terrain", "info", "{D}/none.tif"}, {}, "none.tif"},
      {"TerrainInfoTextFile", {"terrain", "info", "{D}/notes.tif"}, {{"notes.tif", "just some notes\n"}}, "notes.tif"},
      {"TerrainInfoEmptyFile", {"terrain", "info", "{D}/empty.cub"}, {{"empty.cub", ""}}, "empty.cub"},
      {"TerrainInfoFolder", {"terrain", "info", "{D}/sub"}, {{"sub/keep", ""}}, "sub"},
      {"GenerateSizeNotANumber", {"terrain", "generate", "--out", "{D}/g.tif", "--size-m", "nan"}, {}, "--size-m: 'nan'"},
      {"GenerateZeroResolution", {"terrain", "generate", "--out", "{D}/g.tif", "--resolution-m", "0"}, {}, "--resolution-m"},
      {"GenerateTooLarge", {"terrain", "generate", "--out", "{D}/g.tif", "--size-m", "1e7"}, {}, "--size-m"},
      {"GenerateIntoMissingFolder", {"terrain", "generate", "--out", "{D}/no/such/g.tif", "--size-m", "10"}, {}, "g.tif"},
      {"BenchRaycastNegativeRays", {"bench", "raycast", "--rays", "-5"}, {}, "--rays"},
      {"BenchRaycastTinyDem", {"bench", "raycast", "--size", "10"}, {}, "--size"},
      {"BenchRaycastDemAndSize", {"bench", "raycast", "--dem", "{D}/p.tif", "--size", "100"}, {{"p.tif", tiff}}, "--size"},
      {"BenchPhysicsInfiniteSeconds", {"bench", "physics", "--seconds", "inf"}, {}, "--seconds: 'inf'"},
      {"BenchPhysicsSlowRate", {"bench", "physics", "--rate", "50"}, {}, "--rate"},
      {"BenchMappingUnknownScanner", {"bench", "mapping", "--scanner", "sideways"}, {}, "sideways"},
      {"BenchMappingZeroSeconds", {"bench", "mapping", "--seconds", "0"}, {}, "--seconds"},
      {"BenchSlamTooShort", {"bench", "slam", "--seconds", "1"}, {}, "--seconds"},
      {"BenchSlamNormalRmsAboveOne", {"bench", "slam", "--min-normal-rms", "2"}, {}, "--min-normal-rms"},
      {"BenchNavigationZeroSeconds", {"bench", "navigation", "--seconds", "0"}, {}, "--seconds"},
      {"BenchNavigationImuRateTooHigh", {"bench", "navigation", "--imu-rate", "5000"}, {}, "--imu-rate"},
      {"BenchNavigationFleetTooShort", {"bench", "navigation", "--fleet-seconds", "5"}, {}, "--fleet-seconds"},
      {"BenchRenderBadFrame", {"bench", "render", "--frame", "0x0"}, {}, "0x0"},
      {"RenderZeroEvery", {"render", "{D}/s.yaml", "--out", "{D}/out", "--every", "0"}, {{"s.yaml", kGoodScene}}, "--every: '0'"},
      {"RenderBadSize", {"render", "{D}/s.yaml", "--out", "{D}/out", "--size", "10x"}, {{"s.yaml", kGoodScene}}, "10x"},
      {"RenderUnknownCamera", {"render", "{D}/s.yaml", "--out", "{D}/out", "--camera", "drone"}, {{"s.yaml", kGoodScene}}, "drone"},
      {"RenderUnknownLayer", {"render", "{D}/s.yaml", "--out", "{D}/out", "--layers", "terrain,fog"}, {{"s.yaml", kGoodScene}},
       "fog"},
      {"RenderNegativeTime", {"render", "{D}/s.yaml", "--out", "{D}/out", "--at", "-1"}, {{"s.yaml", kGoodScene}}, "-1"},
      {"RenderMissingRun", {"render", "--run", "{D}/norun", "--out", "{D}/out"}, {}, "norun"},
      {"ImuInfiniteSeconds", {"imu", "static", "--seconds", "inf", "--rate", "100", "--out", "{D}/i.csv"}, {}, "'inf'"},
      {"ImuZeroRate", {"imu", "static", "--seconds", "1", "--rate", "0", "--out", "{D}/i.csv"}, {}, "--rate"},
      {"ImuUnknownModel", {"imu", "static", "--seconds", "1", "--rate", "100", "--model", "mpu6050", "--out", "{D}/i.csv"}, {},
       "mpu6050"},
      {"AllanMissingFile", {"imu", "allan", "{D}/none.csv"}, {}, "none.csv"},
      {"AllanNotARecording", {"imu", "allan", "{D}/r.csv"}, {{"r.csv", "t_s,gx\n0,zero\n"}}, "r.csv"},
      {"BaroAltitudeNotANumber", {"baro", "--altitude-m", "nan"}, {}, "--altitude-m: 'nan'"},
      {"BaroUnknownPlanet", {"baro", "--planet", "venus", "--altitude-m", "10"}, {}, "venus"},
      // Scene files.
      {"SceneYamlSyntax", {"run", "{D}/s.yaml", "--out", "{D}/out"}, {{"s.yaml", "name: [unclosed\n"}}, "s.yaml:"},
      {"SceneNotAMapping", {"run", "{D}/s.yaml", "--out", "{D}/out"}, {{"s.yaml", "- a\n- b\n"}}, "mapping"},
      {"SceneEmptyFile", {"run", "{D}/s.yaml", "--out", "{D}/out"}, {{"s.yaml", ""}}, "s.yaml"},
      SceneWith("SceneUnknownKey", "colour: red\n", "'colour'"),
      SceneWith("SceneDuplicateKey", "duration_s: 2\n", "appears twice"),
      SceneCase("SceneMissingName", "name: catalogue\n", "", "'name'"),
      SceneCase("SceneZeroDuration", "duration_s: 0.1", "duration_s: 0", "duration_s"),
      SceneCase("SceneDurationNotANumber", "duration_s: 0.1", "duration_s: ten", "'ten'"),
      SceneCase("SceneUnknownPlanet", "planet: mars", "planet: venus", "venus"),
      SceneWith("SceneNegativeSeed", "seed: -3\n", "seed"),
      SceneWith("SceneDemPostZero", "mapping: {dem_post_m: 0}\n", "dem_post_m"),
      SceneWith("SceneDemMinPointsZero", "mapping: {dem_min_points: 0}\n", "dem_min_points"),
      SceneCase("SceneNoTerrain", "terrain:\n  generate: {size_m: [20, 20], resolution_m: 0.5}\n", "", "terrain"),
      SceneCase("SceneTerrainTwice", "generate: {size_m: [20, 20], resolution_m: 0.5}",
                "generate: {size_m: [20, 20], resolution_m: 0.5}\n  dem: x.tif", "dem"),
      SceneCase("SceneGenerateGeographicCrs", "resolution_m: 0.5}", "resolution_m: 0.5, crs: \"EPSG:4326\"}", "geographic"),
      SceneCase("SceneGenerateBaseTooHigh", "resolution_m: 0.5}", "resolution_m: 0.5, base_elevation_m: 90000}",
                "base_elevation_m"),
      SceneCase("SceneGenerateTooFewPosts", "resolution_m: 0.5", "resolution_m: 50", "resolution_m"),
      SceneCase("SceneNoVehicles", "vehicles:", "vehicles: []\nx_unused:", "vehicles"),
      SceneCase("SceneWheelEncodersZeroCounts", "    lasers: [", "    wheel_encoders: {counts_per_revolution: 0}\n    lasers: [",
                "counts_per_revolution"),
      SceneCase("SceneWheelEncodersOnAUav", "    kind: ugv\n    trajectory: [{t_s: 0, east_north_m: [10, 10]}]\n    lasers: [{name: l, mount: turret, max_range_m: 30}]",
                "    kind: uav\n    mission: [{east_north_m: [10, 10], agl_m: 3}]\n    wheel_encoders: {}", "a uav has no wheels"),
      SceneCase("SceneWheelEncodersWithoutAMission", "    lasers: [", "    wheel_encoders: {}\n    lasers: [",
                "only physics turns the wheels"),
      SceneCase("SceneVehicleNameEscapes", "name: ugv", "name: ../../evil", "../../evil"),
      SceneCase("SceneVehicleNameReserved", "name: ugv", "name: merged", "merged"),
      SceneCase("SceneVehicleNameWithNewline", "name: ugv", "name: \"a\\nb\"", "vehicles[0].name"),
      SceneWith("SceneTwoVehiclesOneName",
                "  - {name: ugv, kind: ugv, trajectory: [{t_s: 0, east_north_m: [12, 12]}]}\n", "two vehicles"),
      SceneCase("SceneTwoLasersOneName", "lasers: [{name: l, mount: turret, max_range_m: 30}]",
                "lasers: [{name: l, mount: turret}, {name: l, mount: fixed}]", "'l'"),
      SceneCase("SceneNegativeLaserRange", "max_range_m: 30", "max_range_m: -30", "max_range_m"),
      SceneCase("SceneFootprintNoSubRays", "max_range_m: 30", "footprint: {sub_rays: 0}", "footprint.sub_rays"),
      SceneCase("SceneFootprintTooManySubRays", "max_range_m: 30", "footprint: {sub_rays: 65}", "footprint.sub_rays"),
      SceneCase("SceneFootprintNegativeDivergence", "max_range_m: 30", "footprint: {divergence_mrad: -1}",
                "footprint.divergence_mrad"),
      SceneCase("SceneEchoesZeroSeparation", "max_range_m: 30", "echoes: {min_separation_m: 0}", "echoes.min_separation_m"),
      SceneCase("SceneEchoesUnknownRule", "max_range_m: 30", "echoes: {reported: loudest}", "loudest"),
      SceneCase("SceneTerrainReflectanceAboveOne", "generate: {size_m: [20, 20], resolution_m: 0.5}",
                "generate: {size_m: [20, 20], resolution_m: 0.5}\n  reflectance: 1.5", "terrain.reflectance"),
      SceneCase("SceneTerrainUnknownMaterial", "generate: {size_m: [20, 20], resolution_m: 0.5}",
                "generate: {size_m: [20, 20], resolution_m: 0.5}\n  material: chocolate", "chocolate"),
      SceneCase("SceneUnknownMount", "mount: turret", "mount: gimbal", "gimbal"),
      SceneCase("SceneUnknownKind", "kind: ugv", "kind: boat", "boat"),
      SceneCase("SceneEmptyTrajectory", "trajectory: [{t_s: 0, east_north_m: [10, 10]}]", "trajectory: []", "trajectory"),
      SceneCase("SceneTrajectoryOffTheTerrain", "east_north_m: [10, 10]", "east_north_m: [500, 10]", "500"),
      SceneCase("SceneUnknownImu", "lasers:", "imu: {model: mpu6050}\n    lasers:", "mpu6050"),
      SceneCase("SceneClockDriftTooLarge", "lasers:", "clock: {drift_ppm: 1e9}\n    lasers:", "drift_ppm"),
      SceneWith("SceneNegativeDustDensity", "dust: {density_per_m: -0.1}\n", "dust.density_per_m"),
      SceneWith("SceneDustReflectanceAboveOne", "dust: {density_per_m: 0.1, reflectance: 2}\n", "dust.reflectance"),
      {"SceneDustOnAnIdealBeam", {"run", "{D}/s.yaml", "--out", "{D}/out"},
       {{"s.yaml", Replaced(kGoodScene, "max_range_m: 30", "footprint: {sub_rays: 1}") + "dust: {density_per_m: 0.1}\n"}},
       "footprint.sub_rays 1"},
      SceneWith("SceneZeroMapResolution", "mapping: {resolution_m: 0}\n", "resolution_m"),
      SceneWith("SceneMapRangeBeyondATile", "mapping: {resolution_m: 0.01, max_range_m: 900}\n", "max_range_m"),
      SceneWith("SceneZeroFrameInterval", "frames: {every_s: 0}\n", "every_s"),
      SceneWith("SceneUnknownFrameCamera", "frames: {at_s: [0.1], camera: drone}\n", "drone"),
      SceneWith("SceneBadFrameSize", "frames: {at_s: [0.1], size: 12xy}\n", "12xy"),
      SceneWith("SceneNegativeOverlapRadius", "evaluation: {overlap_radius_m: -1}\n", "overlap_radius_m"),
      // DEM files, through a scene.
      SceneCase("DemMissing", "generate: {size_m: [20, 20], resolution_m: 0.5}", "dem: none.tif", "none.tif"),
      DemCase("DemTextFile", "fake.tif", "this is not a GeoTIFF\n", "fake.tif"),
      DemCase("DemEmptyFile", "empty.tif", "", "empty.tif"),
      DemCase("DemTruncatedTiff", "cut.tif", tiff.substr(0, tiff.size() / 2), "cut.tif"),
      DemCase("DemHeaderOnlyAsciiGrid", "h.asc", "ncols 4\nnrows 4\nxllcorner 0\nyllcorner 0\ncellsize 1\n", "h.asc"),
      DemCase("DemOnePostAsciiGrid", "one.asc", "ncols 1\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n5\n", "2 x 2"),
      DemCase("DemAllNoData", "nd.asc",
              "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9\n-9 -9\n-9 -9\n", "no valid post"),
      DemCase("DemHugeClaim", "huge.asc", "ncols 2000000000\nnrows 2000000000\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n",
              "huge.asc"),
      SceneCase("DemBandTwoOfOne", "generate: {size_m: [20, 20], resolution_m: 0.5}", "dem: p.tif\n  band: 2", "band"),
      SceneCase("DemCropOffTheDem", "generate: {size_m: [20, 20], resolution_m: 0.5}",
                "dem: p.tif\n  crop_m: [0, 0, 10, 10]", "crop_m"),
      SceneCase("DemZeroCropResolution", "generate: {size_m: [20, 20], resolution_m: 0.5}",
                "dem: p.tif\n  crop_m: [10417000, 749000, 10417004, 749004]\n  crop_resolution_m: 0", "crop_resolution_m"),
      // Meshes, through a scene.
      SceneWith("MeshMissing", "meshes: [{name: m, file: none.obj, east_north_m: [5, 5]}]\n", "none.obj"),
      MeshCase("MeshUnknownFormat", "m.stl", "solid x\nendsolid x\n", "m.stl"),
      MeshCase("MeshObjBadIndex", "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", "m.obj:4"),
      MeshCase("MeshObjVertexOutOfRange", "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n", "vertex 99"),
      MeshCase("MeshObjNoFaces", "m.obj", "v 0 0 0\nv 1 0 0\n", "no faces"),
      MeshCase("MeshObjShortVertex", "m.obj", "v 0 0\n", "m.obj:1"),
      MeshCase("MeshPlyBigEndian", "m.ply", "ply\nformat binary_big_endian 1.0\nend_header\n", "binary_big_endian"),
      MeshCase("MeshPlyTruncated", "m.ply", ply_head + std::string(10, '\0'), "ends inside the data"),
      MeshCase("MeshPlyInfiniteVertex", "m.ply",
               "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
               "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1e999 0\n3 0 1 2\n",
               "m.ply"),
      MeshCase("MeshPlyRowsWithoutProperties", "m.ply", "ply\nformat binary_little_endian 1.0\nelement junk 99999999999\nend_header\n",
               "no properties"),
      SceneWith("MeshNameEscapes", "meshes: [{name: ../m, file: m.obj, east_north_m: [5, 5]}]\n", "../m",
                {{"m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}}),
      SceneWith("MeshReflectanceNegative",
                "meshes: [{name: m, file: m.obj, east_north_m: [5, 5], reflectance: -0.1}]\n", "meshes[0].reflectance",
                {{"m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}}),
  };
  // Cases on a DEM file name p.tif get the corpus's small GeoTIFF beside the scene.
  for (BadInput& b : c) {
    for (const auto& f : b.files) {
      if (f.first == "s.yaml" && f.second.find("dem: p.tif") != std::string::npos) {
        b.files.emplace_back("p.tif", tiff);
        break;
      }
    }
  }
  return c;
}

std::string Expanded(const std::string& text, const std::string& dir) {
  std::string out = text;
  for (std::size_t at; (at = out.find("{D}")) != std::string::npos;) out.replace(at, 3, dir);
  return out;
}

/// Every path under `dir` with its size and modification time.
std::map<std::string, std::pair<std::uintmax_t, std::filesystem::file_time_type>> Snapshot(const std::string& dir) {
  std::map<std::string, std::pair<std::uintmax_t, std::filesystem::file_time_type>> s;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    s[e.path().string()] = {e.is_regular_file() ? e.file_size() : 0, e.last_write_time()};
  }
  return s;
}

class BadInputCatalogue : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputCatalogue, ExitsTwoWithOneLineAndWritesNothing) {
  const BadInput& b = GetParam();
  TempDir dir;
  for (const auto& [name, text] : b.files) {
    std::filesystem::create_directories(std::filesystem::path(dir / name).parent_path());
    WriteFile(dir / name, text);
  }
  std::vector<std::string> args;
  for (const auto& a : b.args) args.push_back(Expanded(a, dir.path()));
  const auto before = Snapshot(dir.path());
  ExpectOneLineError(RunMarssim(args), Expanded(b.needle, dir.path()));
  EXPECT_TRUE(Snapshot(dir.path()) == before) << "the folder changed";
}

INSTANTIATE_TEST_SUITE_P(Cases, BadInputCatalogue, ::testing::ValuesIn(Catalogue()),
                         [](const ::testing::TestParamInfo<BadInput>& test_param) { return test_param.param.name; });

TEST(BadInputCatalogue, HasAtLeastSixtyCasesWithUniqueNames) {
  const auto cases = Catalogue();
  EXPECT_GE(cases.size(), 60u);
  std::map<std::string, int> names;
  for (const auto& c : cases) EXPECT_EQ(++names[c.name], 1) << c.name;
}

}  // namespace
}  // namespace marssim::app
