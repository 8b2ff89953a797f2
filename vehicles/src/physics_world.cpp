#include "marssim/vehicles/physics_world.hpp"

#include <btBulletDynamicsCommon.h>
#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>

#include <algorithm>
#include <limits>

#include "marssim/core/error.hpp"

namespace marssim::vehicles {

PhysicsWorld::PhysicsWorld(const terrain::HeightGrid& grid, const core::MapFrame& frame, const core::Planet& planet,
                           const std::vector<terrain::TriangleMesh>& meshes_M)
    : grid_(grid), frame_(frame), planet_(planet) {
  const terrain::ElevationStats stats = grid.Stats();
  if (stats.nodata_count > 0) {
    throw core::InputError("vehicle physics needs a DEM without no-data posts, this one has " +
                           std::to_string(stats.nodata_count) + " (crop it to its valid part with terrain.crop_m)");
  }
  const float min_h = static_cast<float>(stats.min_m - grid.datum_m());
  const float max_h = static_cast<float>(stats.max_m - grid.datum_m());
  shape_ = std::make_unique<btHeightfieldTerrainShape>(grid.width(), grid.height(), grid.heights().data(), min_h,
                                                       max_h, /*upAxis=*/2, /*flipQuadEdges=*/false);
  const terrain::GridGeoref& g = grid.georef();
  shape_->setLocalScaling(btVector3(static_cast<btScalar>(g.spacing_x_m), static_cast<btScalar>(g.spacing_y_m), 1));
  shape_->buildAccelerator();
  // Bullet centres the heightfield on its AABB; place that centre in local ENU.
  const Eigen::Vector3d& o = frame.origin_M();
  const btVector3 centre(static_cast<btScalar>(g.west_m - o.x() + 0.5 * (grid.width() - 1) * g.spacing_x_m),
                         static_cast<btScalar>(g.south_m - o.y() + 0.5 * (grid.height() - 1) * g.spacing_y_m),
                         static_cast<btScalar>(grid.datum_m() - o.z() + 0.5 * (min_h + max_h)));
  object_ = std::make_unique<btCollisionObject>();
  object_->setCollisionShape(shape_.get());
  object_->setWorldTransform(btTransform(btQuaternion::getIdentity(), centre));
  config_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
  world_ = std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(), config_.get());
  world_->setForceUpdateAllAabbs(false);  // static terrain and meshes never move
  world_->getSolverInfo().m_numIterations = 4;  // contacts only with meshes: few to solve
  world_->setGravity(btVector3(0, 0, static_cast<btScalar>(-planet.surface_gravity_mps2)));
  world_->addCollisionObject(object_.get(), kTerrainGroup, kVehicleGroup);
  for (const terrain::TriangleMesh& m : meshes_M) {
    auto data = std::make_unique<btTriangleMesh>();
    auto enu = [&](const Eigen::Vector3d& p) {
      const Eigen::Vector3d q = p - o;
      return btVector3(static_cast<btScalar>(q.x()), static_cast<btScalar>(q.y()), static_cast<btScalar>(q.z()));
    };
    for (const auto& t : m.triangles) data->addTriangle(enu(m.vertices[t[0]]), enu(m.vertices[t[1]]), enu(m.vertices[t[2]]));
    auto shape = std::make_unique<btBvhTriangleMeshShape>(data.get(), true);
    auto object = std::make_unique<btCollisionObject>();
    object->setCollisionShape(shape.get());
    world_->addCollisionObject(object.get(), kMeshGroup, kVehicleGroup);
    mesh_data_.push_back(std::move(data));
    mesh_shapes_.push_back(std::move(shape));
    mesh_objects_.push_back(std::move(object));
  }
  world_->updateAabbs();
}

PhysicsWorld::~PhysicsWorld() {
  for (btRigidBody* b : bodies_) world_->removeRigidBody(b);
  for (auto& o : mesh_objects_) world_->removeCollisionObject(o.get());
  world_->removeCollisionObject(object_.get());
}

void PhysicsWorld::AddBody(btRigidBody* body, int group, int mask) {
  world_->addRigidBody(body, group, mask);
  bodies_.push_back(body);
}

void PhysicsWorld::RemoveBody(btRigidBody* body) {
  world_->removeRigidBody(body);
  bodies_.erase(std::remove(bodies_.begin(), bodies_.end(), body), bodies_.end());
}

void PhysicsWorld::Step(double dt) { world_->stepSimulation(static_cast<btScalar>(dt), 0); }

double PhysicsWorld::RayTest(const Eigen::Vector3d& o_N, const Eigen::Vector3d& d_N, double t_max) const {
  const Eigen::Vector3d o = core::MapFrame::NavToWorld(o_N);
  const Eigen::Vector3d e = core::MapFrame::NavToWorld(o_N + t_max * d_N);
  const btVector3 from(static_cast<btScalar>(o.x()), static_cast<btScalar>(o.y()), static_cast<btScalar>(o.z()));
  const btVector3 to(static_cast<btScalar>(e.x()), static_cast<btScalar>(e.y()), static_cast<btScalar>(e.z()));
  btCollisionWorld::ClosestRayResultCallback callback(from, to);
  callback.m_collisionFilterGroup = kVehicleGroup;
  callback.m_collisionFilterMask = kTerrainGroup;
  world_->rayTest(from, to, callback);
  if (!callback.hasHit()) return std::numeric_limits<double>::infinity();
  return static_cast<double>(callback.m_closestHitFraction) * t_max;
}

}  // namespace marssim::vehicles
