#pragma once
// Point-to-plane ICP of one sweep against the vehicle's surface map, with the
// pose's covariance from the registration's Hessian and the directions the
// scene does not constrain found from its eigenvalues and left alone.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "marssim/core/interval.hpp"
#include "marssim/estimation/surface_map.hpp"

namespace marssim::estimation {

struct RegistrationConfig {
  int max_iterations = 30;
  double convergence_m = 1e-4;         // a step that moves a point at lever_m less than this ends the iterations
  double max_residual_m = 1.0;         // a point farther than this from its plane has no partner
  double kernel_m = 0.1;               // the Geman–McClure kernel's scale
  double range_sigma_m = 0.02;         // one point's noise along its plane's normal (UTM-30LX ±30 mm ≈ 1.5σ)
  /// Rotations are weighed as the displacement they cause at this distance, so
  /// that the Hessian's eigenvalues compare metres with metres (the sweep's extent).
  double lever_m = 10.0;
  /// A direction is constrained when the planes' normals have at least this RMS
  /// component along it (in the scaled pose space); a bare plain gives ~0 along
  /// x, y and yaw. Zhang, Kaess & Singh 2016 threshold the Hessian's eigenvalues;
  /// this is their test made independent of the number of points.
  double min_normal_rms = 0.1;
  int min_partners = 50;               // fewer partnered points give no fix at all
  /// The covariance of the tilt the target's own noise gives its planes'
  /// normals (their north and east components): a noisy elevation grid tilts
  /// its triangles at random, σ_h²/post²·[[2, 1], [1, 2]] (a triangle's two
  /// slopes share a post). It is no constraint: what such tilts add to the
  /// normals' mean square along each direction (through the lever arms, for
  /// the rotations) is taken out before the test above, and the covariance
  /// along a direction grows by (ν² + noise²)/ν², since the Hessian counted it
  /// as information. What is taken out is the noise's expectation: its spread
  /// over N points, about noise·(2/N)^¼ in RMS, must stay below
  /// min_normal_rms. Zero for the vehicle's own map.
  Eigen::Matrix2d target_tilt_covariance = Eigen::Matrix2d::Zero();
  /// The planes' own error along their normals (a voxel's plane is fitted to
  /// the part of it first seen, over the roughness within it), which does not
  /// average down with the number of points: along a direction whose normal
  /// RMS is ν it is worth plane_bias_m/ν, added to the Hessian's covariance.
  double plane_bias_m = 0.02;
  /// The Hessian's covariance treats every point's error as independent, but a
  /// sweep's errors are not (the map's own error, a whole scan's pose error): the
  /// covariance is multiplied by this. tests/estimation/scan_registration_test
  /// shows the bare Hessian's overconfidence with a noisy map.
  double covariance_inflation = 1.0;
  static constexpr core::Interval kIterations{1, 1000}, kPositive{1e-9, 1e6}, kNormalRms{0.0, 1.0};
  static constexpr core::Interval kPartners{6, 1e9}, kInflation{1.0, 1e12}, kBias{0.0, 10.0};
  void Validate() const;  // core::InputError naming the key
};

/// The pose change of a sweep about a reference point c (the body's position
/// at the sweep's instant): p' = c + exp([ω×])·(p − c) + t, with δ = [t; ω] in
/// N. `correction` is that map applied to points in N.
struct Registration {
  static constexpr int kDims = 6;
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;

  Eigen::Isometry3d correction = Eigen::Isometry3d::Identity();
  Vector6 delta = Vector6::Zero();           // [t; ω] of the correction (ω its rotation vector)
  /// Orthonormal directions of δ the scene constrains (columns, 6 × k, in
  /// [m; rad]), and the covariance of basisᵀ·δ (k × k). k = 6 is a full fix,
  /// k = 0 none.
  Eigen::Matrix<double, 6, Eigen::Dynamic> basis;
  Eigen::MatrixXd covariance;
  /// Each direction's normal RMS (the eigenvalues the test above compares),
  /// ascending, with their eigenvectors in the scaled space [t; lever·ω].
  Vector6 normal_rms = Vector6::Zero();
  Matrix6 directions = Matrix6::Identity();
  int partners = 0;       // points that found a plane at the last iteration
  int iterations = 0;
  double rms_m = 0.0;     // the inliers' (|r| ≤ 3·kernel_m) RMS distance to their planes at the end
  bool converged = false;
  int constrained() const { return static_cast<int>(basis.cols()); }
  /// "full", "none (N partners)" or "degenerate: free <axes>", naming the
  /// axes (x, y, z, roll, pitch, yaw: along and about N's axes) that lie
  /// mostly in the free directions.
  std::string Status() const;
};

/// Registers `sweep` (points in N, placed on the poses the vehicle believed)
/// to `map` about `center`: Gauss–Newton on the point-to-plane distances
/// n·(p' − q) (Chen & Medioni 1992), each weighed by its plane's thickness and
/// noise, 1/(σ_r² + thickness²), and by the Geman–McClure kernel (Black &
/// Rangarajan 1996) as iteratively reweighted least squares; each step is
/// solved only in the constrained directions (the solution remapping of
/// Zhang, Kaess & Singh 2016), so the estimate does not slide where the scene
/// says nothing. The covariance is the inverse of the weighted Hessian in those
/// directions, scaled by the reduced χ² when it exceeds 1 and by the inflation,
/// plus the planes' bias in each direction.
Registration RegisterSweep(const SurfaceModel& map, const std::vector<Eigen::Vector3d>& sweep, const Eigen::Vector3d& center,
                           const RegistrationConfig& config);

}  // namespace marssim::estimation
