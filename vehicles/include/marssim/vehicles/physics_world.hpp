#pragma once
#include <Eigen/Geometry>

#include <memory>
#include <vector>

#include "marssim/core/frames.hpp"
#include "marssim/core/planet.hpp"
#include "marssim/terrain/height_grid.hpp"
#include "marssim/terrain/mesh.hpp"

class btHeightfieldTerrainShape;
class btCollisionObject;
class btCollisionShape;
class btDiscreteDynamicsWorld;
class btDefaultCollisionConfiguration;
class btCollisionDispatcher;
class btBroadphaseInterface;
class btSequentialImpulseConstraintSolver;
class btRigidBody;
class btTriangleMesh;

namespace marssim::vehicles {

/// Collision groups: vehicles' bodies meet meshes (the bus) through Bullet's
/// contacts; their ground contact is the wheel/foot model (ground_contact.hpp).
enum CollisionGroup : int { kTerrainGroup = 1, kMeshGroup = 2, kVehicleGroup = 4 };

/// The Bullet dynamics world of a run, in local ENU at the scene origin (frame
/// W; Bullet's heightfield needs z up) under the planet's gravity. The DEM is
/// btHeightfieldTerrainShapes of 256 × 256 cells, each reading its window of the
/// HeightGrid's own float buffer (no copy; the grid must outlive this), with the
/// same triangles as the ray scene (flipQuadEdges = false splits each cell along
/// (i+1, j)–(i, j+1)). Tiles, because Bullet computes in float32 relative to a
/// heightfield's centre: one shape over a 20 km DEM rounds its ray hits to
/// 1.5 mm at the edges, a tile's stay within 0.05 mm. Holes are
/// not supported: the grid must have no no-data post. Meshes are static
/// triangle meshes. Deterministic: one thread, fixed steps.
class PhysicsWorld {
 public:
  PhysicsWorld(const terrain::HeightGrid& grid, const core::MapFrame& frame, const core::Planet& planet,
               const std::vector<terrain::TriangleMesh>& meshes_M = {});
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  /// Distance along the unit direction d_N from o_N to the terrain (both in N),
  /// +inf when nothing is hit within t_max: Bullet's ray test against the
  /// terrain tiles along the segment (the baseline the ray scene is held against).
  double RayTest(const Eigen::Vector3d& o_N, const Eigen::Vector3d& d_N, double t_max) const;

  /// Adds a body owned by the caller (removed again by RemoveBody or at destruction).
  void AddBody(btRigidBody* body, int group, int mask);
  void RemoveBody(btRigidBody* body);
  /// Advances by exactly dt (one fixed substep).
  void Step(double dt);

  const terrain::HeightGrid& grid() const { return grid_; }
  const core::MapFrame& frame() const { return frame_; }
  const core::Planet& planet() const { return planet_; }
  btDiscreteDynamicsWorld& world() { return *world_; }

 private:
  const terrain::HeightGrid& grid_;
  core::MapFrame frame_;
  const core::Planet& planet_;
  void AddTerrainTiles();

  std::vector<std::unique_ptr<btHeightfieldTerrainShape>> terrain_shapes_;
  std::vector<std::unique_ptr<btCollisionObject>> terrain_objects_;
  std::vector<Eigen::Vector3d> tile_centres_W_;  // each terrain tile's box centre, in W
  int tiles_across_ = 0, tiles_down_ = 0;
  std::vector<std::unique_ptr<btTriangleMesh>> mesh_data_;
  std::vector<std::unique_ptr<btCollisionShape>> mesh_shapes_;
  std::vector<std::unique_ptr<btCollisionObject>> mesh_objects_;
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  std::vector<btRigidBody*> bodies_;
};

}  // namespace marssim::vehicles
