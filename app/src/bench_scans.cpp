#include "bench_scans.hpp"

#include "marssim/core/random.hpp"
#include "marssim/core/rotation.hpp"
#include "marssim/estimation/scan_projection.hpp"
#include "marssim/sensors/laser_mount.hpp"
#include "marssim/sensors/utm30lx.hpp"
#include "marssim/terrain/procedural.hpp"

namespace marssim::app {

terrain::HeightGrid BenchTerrain() {
  terrain::TerrainGeneration g;
  g.size_x_m = g.size_y_m = 200.0;
  g.resolution_m = 0.2;
  g.detail.seed = 5;
  g.detail.crater_density_per_km2 = 2000;
  g.detail.crater_max_diameter_m = 20;
  g.detail.rock_area_fraction = 0.05;
  g.detail.roughness_rms_m = 0.04;
  return terrain::GenerateTerrain(g);
}

std::vector<BenchScan> SimulateBenchScans(const terrain::RayScene& scene, const terrain::HeightGrid& grid,
                                          const core::MapFrame& frame, const BenchPass& pass) {
  const sensors::LaserMount mount = pass.turret
                                        ? sensors::LaserMount::Turret(comm::UgvTurret({0, 0, -0.2}, 0.25), sensors::TurretMotion{4.0})
                                        : sensors::LaserMount::Fixed(comm::UavVerticalMount({0, 0, 0.1}));
  const sensors::Utm30lx laser(sensors::Utm30lxConfig{});
  const double speed = (pass.turret ? 0.5 : 2.0) * (pass.westward ? -1.0 : 1.0), height = pass.turret ? 0.5 : 10.0;
  const Eigen::Vector3d start = frame.origin_M() + Eigen::Vector3d(-0.5 * speed * pass.seconds, pass.north_offset_m, 0);
  auto X_NB = [&](core::Time t) {
    const Eigen::Vector3d p = start + Eigen::Vector3d(speed * core::ToSeconds(t), 0, 0);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = core::RotationFromYawPitchRoll(pass.westward ? -core::kPi / 2 : core::kPi / 2, 0, 0);
    X.translation() = frame.ToNav(Eigen::Vector3d(p.x(), p.y(), grid.ElevationAt(p.x(), p.y()).value_or(0) + height));
    return X;
  };
  std::vector<BenchScan> scans;
  terrain::RayBatch rays;
  for (core::Time t = 0; t + sensors::kUtmScanPeriod <= core::FromSeconds(pass.seconds); t += sensors::kUtmScanPeriod) {
    const core::PoseTrack track =
        core::PoseTrack::Sample(t, sensors::kUtmScanPeriod / 16, 16, [&](core::Time ti) { return X_NB(ti) * mount.X_BL(ti); });
    core::RandomStream rng = core::RandomStream::Derive(1, pass.turret ? "ugv" : "uav", "bench", scans.size());
    comm::LaserScan scan;
    laser.Simulate(scene, track, t, rng, rays, &scan, nullptr);
    BenchScan s;
    s.stamp = t;
    s.X_NB_mid = X_NB(t + sensors::kUtmScanPeriod / 2);
    s.origin_N = track.At(t).translation();
    estimation::ProjectScan(scan, track, estimation::CloudEchoes::kReported, &s.points_N);
    scans.push_back(std::move(s));
  }
  return scans;
}

}  // namespace marssim::app
