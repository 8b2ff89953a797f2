// `marssim check SCENE`: loads and validates a scene and says what a run of it
// would do, without building the terrain or running anything.
#include <iostream>

#include "marssim/app/commands.hpp"
#include "marssim/app/scene_config.hpp"

namespace marssim::app {

void CheckCommand(const std::string& scene) {
  const SceneConfig c = LoadScene(scene);
  std::cout << c.file << ": scene '" << c.name << "' is valid\n"
            << "  " << c.planet << ", seed " << c.seed << ", " << c.duration_s << " s, physics at " << c.physics_rate_hz
            << " Hz\n  terrain: ";
  if (c.terrain.dem_path.empty()) {
    std::cout << "generated, " << c.terrain.generate.size_x_m << " x " << c.terrain.generate.size_y_m << " m at "
              << c.terrain.generate.resolution_m << " m posts\n";
  } else {
    std::cout << c.terrain.dem_path << (c.terrain.crop ? " (cropped)" : "") << "\n";
  }
  for (const MeshConfig& m : c.meshes) std::cout << "  mesh '" << m.name << "': " << m.file << "\n";
  for (const VehicleConfig& v : c.vehicles) {
    std::cout << "  " << v.kind << " '" << v.name << "': "
              << (v.mission.empty() ? std::to_string(v.trajectory.size()) + " scripted waypoints"
                                    : std::to_string(v.mission.size()) + " mission waypoints, " + v.physics.preset);
    for (const LaserConfig& l : v.lasers) std::cout << ", laser '" << l.name << "' (" << l.mount << ")";
    if (v.imu) std::cout << ", IMU " << v.imu->model << " at " << v.imu->rate_hz << " Hz";
    if (v.barometer) std::cout << ", barometer at " << v.barometer->rate_hz << " Hz";
    std::cout << "\n";
  }
  std::cout << "  maps at " << c.mapping.resolution_m << " m, rays to " << c.mapping.max_range_m << " m"
            << (c.frames ? "; frames drawn" : "") << "\n";
}

}  // namespace marssim::app
