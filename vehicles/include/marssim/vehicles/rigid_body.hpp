#pragma once
#include <Eigen/Geometry>

#include <memory>

class btRigidBody;
class btCollisionShape;
class btDefaultMotionState;

namespace marssim::vehicles {

class PhysicsWorld;

/// A Bullet rigid body in the physics frame W with Eigen accessors; body axes
/// are Bullet's forward-left-up (F). Vehicles convert to the body frame B
/// (forward-right-down) at their edges: R_WB = R_WF · diag(1, −1, −1).
class RigidBody {
 public:
  /// A box of the given full size and mass whose body frame B (forward-right-down) starts at X_WB.
  RigidBody(PhysicsWorld& world, double mass_kg, const Eigen::Vector3d& inertia_kgm2, const Eigen::Vector3d& box_m,
            const Eigen::Isometry3d& X_WB);
  ~RigidBody();
  RigidBody(const RigidBody&) = delete;
  RigidBody& operator=(const RigidBody&) = delete;

  Eigen::Isometry3d X_WF() const;
  Eigen::Isometry3d X_WB() const;  // the same pose with forward-right-down axes
  Eigen::Vector3d v_W() const;   // velocity of the centre of mass
  Eigen::Vector3d w_W() const;   // angular velocity
  /// Velocity of a point given in W.
  Eigen::Vector3d PointVelocity(const Eigen::Vector3d& p_W) const;
  /// The same when the body's pose X_WF is already at hand.
  Eigen::Vector3d PointVelocity(const Eigen::Vector3d& p_W, const Eigen::Isometry3d& X_WF) const;
  void ApplyForce(const Eigen::Vector3d& f_W, const Eigen::Vector3d& at_W);
  void ApplyForce(const Eigen::Vector3d& f_W, const Eigen::Vector3d& at_W, const Eigen::Isometry3d& X_WF);
  void ApplyCentralForce(const Eigen::Vector3d& f_W);
  void ApplyTorque(const Eigen::Vector3d& tau_W);
  /// Pins the body where it is (a stopped, faulted vehicle).
  void Freeze();

 private:
  PhysicsWorld& world_;
  std::unique_ptr<btCollisionShape> shape_;
  std::unique_ptr<btDefaultMotionState> motion_;
  std::unique_ptr<btRigidBody> body_;
};

/// Converts Bullet's forward-left-up body axes to forward-right-down.
Eigen::Matrix3d FluToFrd();

}  // namespace marssim::vehicles
