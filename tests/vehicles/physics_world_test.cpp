#include "marssim/vehicles/physics_world.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "marssim/core/error.hpp"
#include "marssim/core/random.hpp"
#include "marssim/core/rotation.hpp"
#include "marssim/terrain/procedural.hpp"
#include "marssim/terrain/ray_scene.hpp"

namespace marssim::vehicles {

TEST(PhysicsWorld, SeesTheSameSurfaceAsTheHeightGrid) {
  terrain::HeightGrid g(64, 48, terrain::GridGeoref{4598800.0, 1089500.0, 0.5, 0.25, ""}, -2600.0);
  core::RandomStream r(4);
  for (float& h : g.heights()) h = static_cast<float>(r.Uniform(-0.5, 0.5));
  const core::MapFrame frame(Eigen::Vector3d(4598810.0, 1089505.0, -2600.0));
  const PhysicsWorld bullet(g, frame, core::Mars());
  for (int k = 0; k < 500; ++k) {
    const double e = r.Uniform(g.georef().west_m + 0.01, g.east_edge_m() - 0.01);
    const double n = r.Uniform(g.georef().south_m + 0.01, g.north_edge_m() - 0.01);
    const Eigen::Vector3d o = frame.ToNav(Eigen::Vector3d(e, n, -2590.0));
    const double t = bullet.RayTest(o, Eigen::Vector3d(0, 0, 1), 30.0);
    EXPECT_NEAR(t, -2590.0 - *g.ElevationAt(e, n), 2e-4) << e << " " << n;
  }
}

TEST(PhysicsWorld, RefusesHoles) {
  terrain::HeightGrid g(4, 4, terrain::GridGeoref{}, 0.0);
  g.at(1, 1) = NAN;
  EXPECT_THROW(PhysicsWorld(g, core::MapFrame(), core::Mars()), core::InputError);
}

}  // namespace marssim::vehicles

namespace marssim::vehicles {
namespace {

/// A rough, cratered DEM 20 km across (20 m posts, 3.6 tiles a side): the
/// engines' float32 arithmetic meets coordinates 10 km from the scene origin.
terrain::HeightGrid CrateredPlain() {
  terrain::TerrainGeneration c;
  c.size_x_m = c.size_y_m = 20000.0;
  c.resolution_m = 20.0;
  c.west_m = 4598800.0;
  c.south_m = 1089500.0;
  c.base_elevation_m = -2600.0;
  c.detail.crater_density_per_km2 = 2.0;
  c.detail.crater_min_diameter_m = 100.0;
  c.detail.crater_max_diameter_m = 2000.0;
  c.detail.rock_area_fraction = 0.0;
  c.detail.roughness_rms_m = 3.0;
  c.detail.roughness_max_wavelength_m = 2000.0;
  return terrain::GenerateTerrain(c);
}

/// The angle between a unit direction and the grid's surface at (e, n) [deg].
double IncidenceDeg(const terrain::HeightGrid& g, const Eigen::Vector3d& p_M, const Eigen::Vector3d& d_M) {
  const auto s = g.SurfaceAt(p_M.x(), p_M.y());
  const Eigen::Vector3d n_M = Eigen::Vector3d(-s->slope_east, -s->slope_north, 1.0).normalized();
  return core::RadToDeg(std::asin(std::min(1.0, std::abs(d_M.normalized().dot(n_M)))));
}

}  // namespace

// One triangulation: the lasers (Embree), the wheel contacts (HeightGrid) and
// Bullet's terrain split every cell along the same diagonal, and round little
// enough to agree to 1 mm even 10 km from the origin.
TEST(PhysicsWorld, LasersWheelsAndBulletSeeTheSameGroundToAMillimetre) {
  const terrain::HeightGrid g = CrateredPlain();
  const core::MapFrame frame(Eigen::Vector3d(g.east_m(g.width() / 2), g.north_m(g.height() / 2), g.datum_m()));
  const terrain::RayScene lasers(g, frame, {});
  const PhysicsWorld bullet(g, frame, core::Mars());
  core::RandomStream r(11);
  terrain::RayBatch rays;
  rays.Resize(4000);
  std::vector<Eigen::Vector3d> origins_M(rays.size()), directions_M(rays.size());
  for (std::size_t k = 0; k < rays.size(); ++k) {
    const double e = r.Uniform(g.georef().west_m + 500, g.east_edge_m() - 500);
    const double n = r.Uniform(g.georef().south_m + 500, g.north_edge_m() - 500);
    // Half the rays are contact queries (straight down), half laser beams 5–80° below the horizon.
    const bool contact = k % 2 == 0;
    const double yaw = r.Uniform(0, 2 * core::kPi), dip = core::DegToRad(r.Uniform(5, 80));
    const Eigen::Vector3d d_M = contact ? Eigen::Vector3d(0, 0, -1)
                                        : Eigen::Vector3d(std::cos(dip) * std::cos(yaw), std::cos(dip) * std::sin(yaw),
                                                          -std::sin(dip));
    const Eigen::Vector3d o_N = frame.ToNav(Eigen::Vector3d(e, n, *g.ElevationAt(e, n) + r.Uniform(1.0, 20.0)));
    const Eigen::Vector3d d_N = core::MapFrame::R_NM() * d_M;
    rays.ox[k] = static_cast<float>(o_N.x());
    rays.oy[k] = static_cast<float>(o_N.y());
    rays.oz[k] = static_cast<float>(o_N.z());
    rays.dx[k] = static_cast<float>(d_N.x());
    rays.dy[k] = static_cast<float>(d_N.y());
    rays.dz[k] = static_cast<float>(d_N.z());
    rays.t_max[k] = 2000.0f;
    // Every engine gets the same float ray.
    origins_M[k] = frame.ToMap(Eigen::Vector3d(rays.ox[k], rays.oy[k], rays.oz[k]));
    directions_M[k] = core::MapFrame::R_NM().transpose() * Eigen::Vector3d(rays.dx[k], rays.dy[k], rays.dz[k]);
  }
  lasers.Cast(rays);
  int compared = 0;
  for (std::size_t k = 0; k < rays.size(); ++k) {
    const double t_embree = rays.t_hit[k];
    ASSERT_TRUE(std::isfinite(t_embree)) << k;
    const Eigen::Vector3d& o_M = origins_M[k];
    const Eigen::Vector3d& d_M = directions_M[k];
    const Eigen::Vector3d hit_M = o_M + t_embree * d_M;
    if (IncidenceDeg(g, hit_M, d_M) < 5.0) continue;  // near-grazing: mm of range are µm of height
    const auto t_exact = g.RefineRayHit(o_M, d_M, t_embree);
    ASSERT_TRUE(t_exact.has_value()) << k;
    const double t_bullet = bullet.RayTest(frame.ToNav(o_M), core::MapFrame::R_NM() * d_M, rays.t_max[k]);
    EXPECT_NEAR(t_embree, *t_exact, 1e-3) << k << " at " << hit_M.transpose();
    EXPECT_NEAR(t_bullet, *t_exact, 1e-3) << k << " at " << hit_M.transpose();
    if (k % 2 == 0) {  // the wheel model's ground under a vertical query
      EXPECT_NEAR(o_M.z() - t_embree, *g.ElevationAt(o_M.x(), o_M.y()), 1e-3) << k;
    }
    ++compared;
  }
  EXPECT_GT(compared, 3800);
}

}  // namespace marssim::vehicles
