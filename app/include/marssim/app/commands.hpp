#pragma once
#include <cstdint>
#include <optional>
#include <string>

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
};
/// `marssim scan`: one UTM-30LX scan from a pose in map coordinates.
void ScanProbe(const ScanOptions& options);

/// The benchmarks' terrain: `dem` if given, else a generated size × size Mars DEM at 1 m posts.
terrain::HeightGrid BenchTerrain(const std::string& dem, int size);

struct BenchRaycastOptions {
  std::string dem;
  int size = 4096;
  std::int64_t rays = 1'000'000;
};
/// `marssim bench raycast`: Embree vs Bullet heightfield, and the end-to-end laser rate.
void BenchRaycast(const BenchRaycastOptions& options);

struct BenchPhysicsOptions {
  double seconds = 60.0;
  double rate_hz = 500.0;
};
/// `marssim bench physics`: 4 UGVs and 2 UAVs on Mars terrain, no sensors; prints the real-time factor.
void BenchPhysics(const BenchPhysicsOptions& options);

struct BenchMappingOptions {
  double seconds = 10.0;         // of recorded scans per scanner
  std::string scanner = "both";  // turret, uav or both
};
/// `marssim bench mapping`: plain OcTree::insertPointCloud against the mapper, same scans; rates, ratio, tree check.
void BenchMapping(const BenchMappingOptions& options);

struct RunCommandOptions {
  std::string scene;
  std::string out;
  std::optional<std::uint64_t> seed;
  bool progress = true;
  bool force = false;  // replace an earlier run's outputs in a non-empty --out
};
void RunCommand(const RunCommandOptions& options);
/// `marssim check SCENE`: loads and validates the scene (every key, as `run` does
/// first) and prints what a run would simulate; builds and runs nothing.
void CheckCommand(const std::string& scene);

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
