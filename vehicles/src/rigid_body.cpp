#include "marssim/vehicles/rigid_body.hpp"

#include <btBulletDynamicsCommon.h>

#include "marssim/vehicles/physics_world.hpp"

namespace marssim::vehicles {
namespace {

btVector3 Bt(const Eigen::Vector3d& v) {
  return btVector3(static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z()));
}
Eigen::Vector3d Eig(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

}  // namespace

Eigen::Matrix3d FluToFrd() { return Eigen::Vector3d(1, -1, -1).asDiagonal(); }

RigidBody::RigidBody(PhysicsWorld& world, double mass, const Eigen::Vector3d& inertia, const Eigen::Vector3d& box,
                     const Eigen::Isometry3d& X_WB) : world_(world) {
  shape_ = std::make_unique<btBoxShape>(Bt(0.5 * box));
  Eigen::Isometry3d X = X_WB;
  X.linear() = X_WB.linear() * FluToFrd();  // R_WF = R_WB·R_BF, and R_BF = diag(1, −1, −1) is its own inverse
  const Eigen::Quaterniond q(X.linear());
  btTransform start(btQuaternion(static_cast<btScalar>(q.x()), static_cast<btScalar>(q.y()),
                                 static_cast<btScalar>(q.z()), static_cast<btScalar>(q.w())),
                    Bt(X.translation()));
  motion_ = std::make_unique<btDefaultMotionState>(start);
  btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(mass), motion_.get(), shape_.get(), Bt(inertia));
  body_ = std::make_unique<btRigidBody>(info);
  body_->setActivationState(DISABLE_DEACTIVATION);
  body_->setDamping(0, 0);
  world_.AddBody(body_.get(), kVehicleGroup, kMeshGroup);
}

RigidBody::~RigidBody() { world_.RemoveBody(body_.get()); }

Eigen::Isometry3d RigidBody::X_WF() const {
  const btTransform& t = body_->getWorldTransform();
  const btQuaternion q = t.getRotation();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  X.translation() = Eig(t.getOrigin());
  return X;
}

Eigen::Isometry3d RigidBody::X_WB() const {
  Eigen::Isometry3d X = X_WF();
  X.linear() = X.linear() * FluToFrd();
  return X;
}

Eigen::Vector3d RigidBody::v_W() const { return Eig(body_->getLinearVelocity()); }
Eigen::Vector3d RigidBody::w_W() const { return Eig(body_->getAngularVelocity()); }

Eigen::Vector3d RigidBody::PointVelocity(const Eigen::Vector3d& p) const { return PointVelocity(p, X_WF()); }

Eigen::Vector3d RigidBody::PointVelocity(const Eigen::Vector3d& p, const Eigen::Isometry3d& X) const {
  return v_W() + w_W().cross(p - X.translation());
}

void RigidBody::ApplyForce(const Eigen::Vector3d& f, const Eigen::Vector3d& at) { ApplyForce(f, at, X_WF()); }

void RigidBody::ApplyForce(const Eigen::Vector3d& f, const Eigen::Vector3d& at, const Eigen::Isometry3d& X) {
  body_->applyForce(Bt(f), Bt(at - X.translation()));
}
void RigidBody::ApplyCentralForce(const Eigen::Vector3d& f) { body_->applyCentralForce(Bt(f)); }
void RigidBody::ApplyTorque(const Eigen::Vector3d& tau) { body_->applyTorque(Bt(tau)); }

void RigidBody::Freeze() {
  body_->setLinearVelocity(btVector3(0, 0, 0));
  body_->setAngularVelocity(btVector3(0, 0, 0));
  body_->setMassProps(0, btVector3(0, 0, 0));
  body_->setLinearFactor(btVector3(0, 0, 0));
  body_->setAngularFactor(btVector3(0, 0, 0));
}

}  // namespace marssim::vehicles
