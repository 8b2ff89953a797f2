#pragma once
#include <Eigen/Core>

#include <optional>

#include "marssim/core/frames.hpp"
#include "marssim/terrain/height_grid.hpp"

namespace marssim::vehicles {

/// The terrain under a point, in the physics frame W (local ENU at the scene
/// origin), on the same triangles as the ray scene and Bullet's heightfield.
class TerrainSurface {
 public:
  TerrainSurface(const terrain::HeightGrid& grid, const core::MapFrame& frame) : grid_(grid), frame_(frame) {}
  /// Distance from p along the unit direction u to the ground (a ray that
  /// converges in a few Newton steps on the triangle planes), with the ground
  /// normal there; nullopt off the DEM or beyond max_t.
  std::optional<double> Ray(const Eigen::Vector3d& p_W, const Eigen::Vector3d& u_W, double max_t,
                            Eigen::Vector3d* normal_W) const;
  /// Ground height z_W under (x, y); nullopt off the DEM.
  std::optional<double> Height(double x_W, double y_W, Eigen::Vector3d* normal_W = nullptr) const;

 private:
  const terrain::HeightGrid& grid_;
  core::MapFrame frame_;
};

/// Spring-damper normal force and bristle (stick-slip) friction for one wheel
/// or foot. The bristle model — a tangential spring stretched by the slip,
/// capped at the Coulomb limit μN — holds a rover still on a slope without the
/// creep of velocity-regularised friction, and makes skid steering scrub:
/// turning drags the wheels sideways against μN.
struct ContactParams {
  double stiffness_npm = 30000.0;          // normal spring (per contact)
  double damping_nspm = 900.0;
  double friction = 0.7;                   // Coulomb μ (Mars regolith 0.6–0.8)
  double bristle_stiffness_npm = 5000.0;   // tangential
  double bristle_damping_nspm = 250.0;
};

struct ContactForce {
  bool touching = false;
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();  // where the force acts
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();  // total (normal + friction)
  double normal_n = 0.0;
  double traction_n = 0.0;                            // along the rolling direction (drive force)
  bool sliding = false;
};

class GroundContact {
 public:
  explicit GroundContact(const ContactParams& p = ContactParams{}) : params_(p) {}
  /// One step: the contact hangs from `mount_W` along `down_W` (unit) with
  /// free length `reach_m` (suspension + wheel radius); `v_mount_W` is the
  /// mount's velocity; the wheel surface moves at `belt_mps` along `forward_W`
  /// relative to the mount (ω·r; 0 for a foot); traction is capped at
  /// `max_traction_n` (motor torque / radius).
  ContactForce Update(const TerrainSurface& ground, const Eigen::Vector3d& mount_W, const Eigen::Vector3d& down_W,
                      double reach_m, const Eigen::Vector3d& v_mount_W, const Eigen::Vector3d& forward_W,
                      double belt_mps, double max_traction_n, double dt);
  /// The same with the ground already found: distance along down_W and its normal.
  ContactForce Update(std::optional<double> distance_m, const Eigen::Vector3d& normal_W, const Eigen::Vector3d& mount_W,
                      const Eigen::Vector3d& down_W, double reach_m, const Eigen::Vector3d& v_mount_W,
                      const Eigen::Vector3d& forward_W, double belt_mps, double max_traction_n, double dt);
  void Reset();

 private:
  ContactParams params_;
  Eigen::Vector3d bristle_ = Eigen::Vector3d::Zero();
  double last_compression_ = 0.0;
  bool was_touching_ = false;
};

}  // namespace marssim::vehicles
