#include "marssim/terrain/ray_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "marssim/core/random.hpp"
#include "marssim/core/rotation.hpp"

namespace marssim::terrain {
namespace {

/// Rough grid at Mars map coordinates, a cell-sized hole, origin at its centre.
HeightGrid Rough(int n) {
  HeightGrid g(n, n, GridGeoref{4598800.0, 1089500.0, 0.5, 0.5, ""}, -2600.0);
  core::RandomStream r(9);
  for (float& h : g.heights()) h = static_cast<float>(r.Uniform(-0.3, 0.3));
  return g;
}

float CastDown(const RayScene& s, double e, double n) {
  RayBatch rays;
  rays.Resize(1);
  const Eigen::Vector3d o = s.frame().ToNav(Eigen::Vector3d(e, n, -2590.0));
  rays.ox[0] = static_cast<float>(o.x());
  rays.oy[0] = static_cast<float>(o.y());
  rays.oz[0] = static_cast<float>(o.z());
  rays.dx[0] = rays.dy[0] = 0.0f;
  rays.dz[0] = 1.0f;  // down in NED
  rays.t_max[0] = 100.0f;
  s.Cast(rays);
  return rays.t_hit[0];
}

}  // namespace

TEST(RayScene, GridTrianglesMatchTheHeightGridEverywhere) {
  const HeightGrid g = Rough(600);  // > 2 tiles per side
  const core::MapFrame frame(Eigen::Vector3d(g.east_m(300), g.north_m(300), g.datum_m()));
  const RayScene scene(g, frame, {});
  core::RandomStream r(1);
  for (int k = 0; k < 2000; ++k) {
    const double e = r.Uniform(g.georef().west_m + 0.01, g.east_edge_m() - 0.01);
    const double n = r.Uniform(g.georef().south_m + 0.01, g.north_edge_m() - 0.01);
    const double expected = -2590.0 - *g.ElevationAt(e, n);
    EXPECT_NEAR(CastDown(scene, e, n), expected, 2e-4) << e << " " << n;
  }
}

TEST(RayScene, HolesGiveNoReturnAndTheirNeighboursStillHit) {
  HeightGrid g = Rough(40);
  g.at(20, 20) = std::numeric_limits<float>::quiet_NaN();
  const core::MapFrame frame(Eigen::Vector3d(g.east_m(20), g.north_m(20), g.datum_m()));
  const RayScene scene(g, frame, {});
  // The four cells around the hole post are gone.
  EXPECT_TRUE(std::isinf(CastDown(scene, g.east_m(20) + 0.2, g.north_m(20) + 0.1)));
  EXPECT_TRUE(std::isinf(CastDown(scene, g.east_m(20) - 0.2, g.north_m(20) - 0.1)));
  EXPECT_TRUE(std::isfinite(CastDown(scene, g.east_m(22) + 0.2, g.north_m(20))));
  EXPECT_NEAR(CastDown(scene, g.east_m(23) + 0.2, g.north_m(23) + 0.1),
              -2590.0 - *g.ElevationAt(g.east_m(23) + 0.2, g.north_m(23) + 0.1), 2e-4);
}

TEST(RayScene, MeshesOccludeTheTerrainAndAreLabelled) {
  HeightGrid g(11, 11, GridGeoref{0, 0, 1, 1, ""}, 0.0);
  const core::MapFrame frame(Eigen::Vector3d(5, 5, 0));
  TriangleMesh roof;
  roof.vertices = {{4, 4, 2}, {6, 4, 2}, {6, 6, 2}, {4, 6, 2}};
  roof.triangles = {{0, 1, 2}, {0, 2, 3}};
  const RayScene scene(g, frame, {roof});
  RayBatch rays;
  rays.Resize(2);
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d o = frame.ToNav(Eigen::Vector3d(k == 0 ? 5.0 : 8.0, 5.0, 10.0));
    rays.ox[k] = static_cast<float>(o.x());
    rays.oy[k] = static_cast<float>(o.y());
    rays.oz[k] = static_cast<float>(o.z());
    rays.dx[k] = rays.dy[k] = 0;
    rays.dz[k] = 1;
    rays.t_max[k] = 30;
  }
  scene.Cast(rays);
  EXPECT_NEAR(rays.t_hit[0], 8.0, 1e-5);
  EXPECT_EQ(rays.surface[0], RayScene::kFirstMeshSurface);
  EXPECT_NEAR(std::abs(rays.nz[0]), 1.0, 1e-6);
  EXPECT_NEAR(rays.t_hit[1], 10.0, 1e-5);
  EXPECT_TRUE(RayScene::IsTerrain(rays.surface[1]));
}

// A tile is built when a ray first reaches it, and what a ray hits does not
// depend on which tiles were built before: a lazily and an eagerly built scene
// give the same bits.
TEST(RayScene, TilesAreBuiltOnFirstUseAndBuildOrderChangesNoHit) {
  const HeightGrid g = Rough(600);  // 3 × 3 tiles
  const core::MapFrame frame(Eigen::Vector3d(g.east_m(300), g.north_m(300), g.datum_m()));
  RayScene lazy(g, frame, {});
  EXPECT_EQ(lazy.TerrainTileCount(), 9u);
  EXPECT_EQ(lazy.TerrainTilesBuilt(), 0u);
  CastDown(lazy, g.east_m(10), g.north_m(10));  // the south-west tile only
  EXPECT_EQ(lazy.TerrainTilesBuilt(), 1u);
  RayScene eager(g, frame, {});
  eager.BuildAllTiles();
  EXPECT_EQ(eager.TerrainTilesBuilt(), 9u);
  core::RandomStream r(5);
  RayBatch a;
  a.Resize(3000);
  for (std::size_t k = 0; k < a.size(); ++k) {
    const Eigen::Vector3d o = frame.ToNav(Eigen::Vector3d(r.Uniform(g.georef().west_m, g.east_edge_m()),
                                                          r.Uniform(g.georef().south_m, g.north_edge_m()), -2598.0));
    const Eigen::Vector3d d = Eigen::Vector3d(r.Uniform(-1, 1), r.Uniform(-1, 1), r.Uniform(0.05, 1)).normalized();
    a.ox[k] = static_cast<float>(o.x());
    a.oy[k] = static_cast<float>(o.y());
    a.oz[k] = static_cast<float>(o.z());
    a.dx[k] = static_cast<float>(d.x());
    a.dy[k] = static_cast<float>(d.y());
    a.dz[k] = static_cast<float>(d.z());
    a.t_max[k] = 200.0f;
  }
  RayBatch b = a;
  lazy.Cast(a);
  eager.Cast(b);
  EXPECT_GT(lazy.TerrainTilesBuilt(), 1u);
  EXPECT_EQ(a.t_hit, b.t_hit);
  EXPECT_EQ(a.surface, b.surface);
  EXPECT_EQ(a.nx, b.nx);
  EXPECT_EQ(a.nz, b.nz);
}

// A beam running exactly along a row of posts meets the edge two triangles
// share: it must hit one of them, not slip through the crack between.
TEST(RayScene, BeamsAlongAPostRowDoNotSlipBetweenTriangles) {
  HeightGrid g(201, 201, GridGeoref{0, 0, 1, 1, ""}, 0.0);  // flat, at z = 0
  const core::MapFrame frame(Eigen::Vector3d(100, 100, 0));
  const RayScene scene(g, frame, {});
  // A scan plane standing across north, as a laser looking straight down and
  // turned by a rotation matrix leaves it (the direction's north part ~1e-17).
  const Eigen::Matrix3d R_NL = core::RotationFromYawPitchRoll(0, -core::kPi / 2, 0);
  RayBatch rays;
  rays.Resize(1081);
  for (std::size_t k = 0; k < rays.size(); ++k) {
    const double a = core::DegToRad(-135.0 + 0.25 * static_cast<double>(k));
    const Eigen::Vector3d d = R_NL * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
    rays.ox[k] = 0.0f;  // above the post row through the origin
    rays.oy[k] = 0.0f;
    rays.oz[k] = static_cast<float>(-(3.0 + 1.7e-4 * static_cast<double>(k)));  // climbing during the scan
    rays.dx[k] = static_cast<float>(d.x());
    rays.dy[k] = static_cast<float>(d.y());
    rays.dz[k] = static_cast<float>(d.z());
    rays.t_max[k] = 30.0f;
  }
  scene.Cast(rays);
  for (std::size_t k = 0; k < rays.size(); ++k) {
    const double expected = -rays.oz[k] / rays.dz[k];
    if (expected > 30.0 || rays.dz[k] <= 0) {
      EXPECT_TRUE(std::isinf(rays.t_hit[k])) << k;
    } else {
      EXPECT_NEAR(rays.t_hit[k], expected, 1e-4) << k;
    }
  }
}

}  // namespace marssim::terrain
