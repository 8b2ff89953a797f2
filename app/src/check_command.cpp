// `marssim check SCENE`: loads and validates a scene and says what a run of it
// would do, without building the terrain or running anything. It reads the
// DEM's header (not its posts) and the meshes, so a missing or bad file is
// refused here as `run` would refuse it.
#include <iostream>

#include "marssim/app/commands.hpp"
#include "marssim/app/scene_config.hpp"
#include "marssim/terrain/dem_io.hpp"
#include "marssim/terrain/mesh.hpp"

namespace marssim::app {

void CheckCommand(const std::string& scene, const std::vector<core::YamlOverride>& overrides) {
  const SceneConfig c = LoadScene(scene, overrides);
  std::cout << c.file << ": scene '" << c.name << "' is valid\n"
            << "  " << c.planet << ", seed " << c.seed << ", " << c.duration_s << " s, physics at " << c.physics_rate_hz
            << " Hz\n";
  if (!c.overrides.empty()) {
    std::cout << "  overrides:";
    for (const core::YamlOverride& o : c.overrides) std::cout << " " << o.Text();
    std::cout << "\n";
  }
  std::cout << "  terrain: ";
  if (c.terrain.dem_path.empty()) {
    std::cout << "generated, " << c.terrain.generate.size_x_m << " x " << c.terrain.generate.size_y_m << " m at "
              << c.terrain.generate.resolution_m << " m posts\n";
  } else {
    // The header is read and checked as a run would, before any post is read.
    const terrain::DemHeader h = terrain::CheckDem(c.terrain.dem_path, c.terrain.band);
    std::cout << c.terrain.dem_path << ", " << h.width << " x " << h.height << " posts of " << h.geotransform[1]
              << " m, " << h.driver << ", CRS " << terrain::CrsName(h.crs_wkt) << (c.terrain.crop ? " (cropped)" : "")
              << "\n";
  }
  for (const MeshConfig& m : c.meshes) {
    const terrain::TriangleMesh mesh = terrain::LoadMesh(m.file);  // small; a bad one is refused here
    std::cout << "  mesh '" << m.name << "': " << m.file << ", " << mesh.triangles.size() << " triangles\n";
  }
  for (const VehicleConfig& v : c.vehicles) {
    std::cout << "  " << v.kind << " '" << v.name << "': "
              << (v.mission.empty() ? std::to_string(v.trajectory.size()) + " scripted waypoints"
                                    : std::to_string(v.mission.size()) + " mission waypoints, " + v.physics.preset);
    for (const LaserConfig& l : v.lasers) std::cout << ", laser '" << l.name << "' (" << l.mount << ")";
    if (v.imu) std::cout << ", IMU " << v.imu->model << " at " << v.imu->rate_hz << " Hz";
    if (v.barometer) std::cout << ", barometer at " << v.barometer->rate_hz << " Hz";
    if (v.navigation) {
      std::cout << ", navigating, guided by its " << (v.navigation->guidance == Guidance::kTruth ? "truth" : "estimate");
    }
    std::cout << "\n";
  }
  std::cout << "  maps at " << c.mapping.resolution_m << " m, rays to " << c.mapping.max_range_m << " m"
            << (c.frames ? "; frames drawn" : "") << "\n";
  for (const std::string& w : SceneWarnings(c)) std::cout << "  warning: " << w << "\n";
}

}  // namespace marssim::app
