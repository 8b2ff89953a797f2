#include "marssim/estimation/scan_registration.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>

#include "marssim/core/error.hpp"

namespace marssim::estimation {
namespace {

using Vector6 = Registration::Vector6;
using Matrix6 = Registration::Matrix6;

/// The normal equations of one linearisation, in the scaled pose space
/// δ̃ = [t; lever·ω].
struct NormalEquations {
  Matrix6 H = Matrix6::Zero();       // Σ w·J̃ᵀJ̃, w = kernel/σ²
  Vector6 g = Vector6::Zero();       // Σ w·J̃ᵀr
  Matrix6 A = Matrix6::Zero();       // Σ J̃ᵀJ̃ / partners: the mean squared normal component
  /// What the target's random tilts of its normals add to A.
  Matrix6 A_noise = Matrix6::Zero();
  double chi2 = 0.0;                 // Σ w·r²
  double inlier_r2 = 0.0;            // Σ r² of the inliers, |r| ≤ 3·kernel
  int inliers = 0;
  int partners = 0;
};

NormalEquations Linearise(const SurfaceModel& map, const std::vector<Eigen::Vector3d>& sweep, const Eigen::Vector3d& c,
                          const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const RegistrationConfig& cfg) {
  NormalEquations e;
  const double k2 = cfg.kernel_m * cfg.kernel_m;
  for (const Eigen::Vector3d& p : sweep) {
    const Eigen::Vector3d lever = R * (p - c) + t;  // p' − c
    const Eigen::Vector3d moved = c + lever;
    const std::optional<SurfacePatch> patch = map.PatchNear(moved);
    if (!patch) continue;
    const double r = patch->normal.dot(moved - patch->point);
    if (std::abs(r) > cfg.max_residual_m) continue;
    // ∂r/∂t = nᵀ, ∂r/∂ω = ((p' − c) × n)ᵀ for p'' = c + exp([dω×])·(p' − c) + dt.
    Vector6 J;
    J << patch->normal, lever.cross(patch->normal) / cfg.lever_m;
    const double kernel = (k2 / (k2 + r * r)) * (k2 / (k2 + r * r));  // Geman–McClure's IRLS weight
    const double w = kernel / (cfg.range_sigma_m * cfg.range_sigma_m + patch->thickness_m * patch->thickness_m);
    e.H.noalias() += w * J * J.transpose();
    e.g.noalias() += w * r * J;
    // Unweighted: what the scene's shape constrains, not how well it is
    // aligned yet (the kernel would hide a wall the sweep is still 30 cm off).
    e.A.noalias() += J * J.transpose();
    Eigen::Matrix<double, 6, 2> tilt;  // J's change for a tilt of n along N's x and along its y
    tilt << Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), lever.cross(Eigen::Vector3d::UnitX()) / cfg.lever_m,
        lever.cross(Eigen::Vector3d::UnitY()) / cfg.lever_m;
    e.A_noise.noalias() += tilt * cfg.target_tilt_covariance * tilt.transpose();
    e.chi2 += w * r * r;
    if (std::abs(r) <= 3.0 * cfg.kernel_m) {
      e.inlier_r2 += r * r;
      ++e.inliers;
    }
    ++e.partners;
  }
  if (e.partners > 0) {
    e.A /= e.partners;
    e.A_noise /= e.partners;
  }
  return e;
}

Eigen::Matrix3d ExpSo3(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

}  // namespace

void RegistrationConfig::Validate() const {
  core::RequireInside("registration", "max_iterations", max_iterations, kIterations);
  core::RequireInside("registration", "convergence_m", convergence_m, kPositive);
  core::RequireInside("registration", "max_residual_m", max_residual_m, kPositive);
  core::RequireInside("registration", "kernel_m", kernel_m, kPositive);
  core::RequireInside("registration", "range_sigma_m", range_sigma_m, kPositive);
  core::RequireInside("registration", "lever_m", lever_m, kPositive);
  core::RequireInside("registration", "min_normal_rms", min_normal_rms, kNormalRms);
  core::RequireInside("registration", "min_partners", min_partners, kPartners);
  core::RequireInside("registration", "covariance_inflation", covariance_inflation, kInflation);
  core::RequireInside("registration", "plane_bias_m", plane_bias_m, kBias);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> tilt(target_tilt_covariance);
  if (!target_tilt_covariance.allFinite() || !target_tilt_covariance.isApprox(target_tilt_covariance.transpose()) ||
      tilt.eigenvalues().minCoeff() < 0.0) {
    throw core::InputError("registration: target_tilt_covariance must be a symmetric, positive semi-definite 2 x 2");
  }
}

std::string Registration::Status() const {
  if (constrained() == 0) return "none (" + std::to_string(partners) + " partners)";
  if (constrained() == kDims) return "full";
  // An axis is free when most of it lies in the free directions (the first
  // eigenvectors, ascending): |F_freeᵀ·e_i|² > 1/2.
  static const char* const kAxes[kDims] = {"x", "y", "z", "roll", "pitch", "yaw"};
  const auto free = directions.leftCols(kDims - constrained());
  std::string names;
  for (int i = 0; i < kDims; ++i) {
    if (free.row(i).squaredNorm() > 0.5) names += (names.empty() ? "" : ", ") + std::string(kAxes[i]);
  }
  return "degenerate: free " + (names.empty() ? std::string("combinations of axes") : names);
}

Registration RegisterSweep(const SurfaceModel& map, const std::vector<Eigen::Vector3d>& sweep, const Eigen::Vector3d& c,
                           const RegistrationConfig& cfg) {
  cfg.Validate();
  Registration out;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, Eigen::Dynamic> V;  // the constrained eigenvectors, scaled space
  NormalEquations e;
  Vector6 noise_ms = Vector6::Zero();  // the target noise's mean square along each direction
  for (out.iterations = 0; out.iterations < cfg.max_iterations; ++out.iterations) {
    e = Linearise(map, sweep, c, R, t, cfg);
    if (e.partners < cfg.min_partners) break;
    // The constraint is what the scene's shape gives, less what the target's noise adds.
    const Eigen::SelfAdjointEigenSolver<Matrix6> eig(e.A - e.A_noise);
    out.normal_rms = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
    out.directions = eig.eigenvectors();
    noise_ms = (out.directions.transpose() * e.A_noise * out.directions).diagonal();
    int free = 0;
    while (free < Registration::kDims && out.normal_rms(free) < cfg.min_normal_rms) ++free;
    V = out.directions.rightCols(Registration::kDims - free);
    if (V.cols() == 0 || out.converged) break;
    // Gauss–Newton in the constrained directions only: δ̃ = −V·(VᵀHV)⁻¹·Vᵀg.
    const Vector6 step = -V * (V.transpose() * e.H * V).ldlt().solve(V.transpose() * e.g);
    const Eigen::Matrix3d dR = ExpSo3(step.tail<3>() / cfg.lever_m);
    R = dR * R;
    t = dR * t + step.head<3>();
    // One more linearisation at the converged pose gives the covariance.
    out.converged = step.norm() < cfg.convergence_m;
  }
  out.partners = e.partners;
  out.rms_m = e.inliers > 0 ? std::sqrt(e.inlier_r2 / e.inliers) : 0.0;
  if (e.partners < cfg.min_partners || V.cols() == 0) {
    out.basis.resize(6, 0);
    out.covariance.resize(0, 0);
    return out;
  }
  out.correction.linear() = R;
  out.correction.translation() = c - R * c + t;
  out.delta << t, Eigen::AngleAxisd(R).angle() * Eigen::AngleAxisd(R).axis();
  // z = Vᵀ·δ̃ = Vᵀ·S·δ with S = diag(1, 1, 1, lever, lever, lever).
  Vector6 S;
  S << 1, 1, 1, cfg.lever_m, cfg.lever_m, cfg.lever_m;
  out.basis = S.asDiagonal() * V;
  const double dof = std::max(1, e.partners - static_cast<int>(V.cols()));
  const double reduced_chi2 = std::max(1.0, e.chi2 / dof);
  out.covariance = (V.transpose() * e.H * V).inverse() * reduced_chi2 * cfg.covariance_inflation;
  const Eigen::VectorXd nu = out.normal_rms.tail(V.cols());
  // What the target's noise added to the Hessian was no information: (ν² + noise²)/ν² along each direction.
  const Eigen::VectorXd noise2 = noise_ms.tail(V.cols());
  const Eigen::VectorXd grow = ((nu.array().square() + noise2.array()) / nu.array().square()).sqrt();
  out.covariance = grow.asDiagonal() * out.covariance * grow.asDiagonal();
  out.covariance.diagonal() += (cfg.plane_bias_m * nu.cwiseInverse()).cwiseAbs2();
  return out;
}

}  // namespace marssim::estimation
