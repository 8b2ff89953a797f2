#include "marssim/estimation/navigation_aids.hpp"

namespace marssim::estimation {
namespace {

using F = NavigationFilter;
using Matrix = Eigen::MatrixXd;

Matrix Jacobian(int rows) { return Matrix::Zero(rows, F::kStates); }

Eigen::Matrix3d C_NU(const NavigationFilter& f) { return f.state().q_NU.toRotationMatrix(); }

/// log of a rotation matrix, as a rotation vector.
Eigen::Vector3d RotationVector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd a(R);
  return a.angle() * a.axis();
}

/// ∂p_B/∂ψ: p_B = p_U − C_NU·r_U with r_U = C_UB·p_BU_B, and
/// C_NU,true·r_U = C_NU·r_U + C_NU·(ψ × r_U), so p_B,true = p̂_B + δp + C_NU·[r_U×]·ψ.
Eigen::Matrix3d LeverArmJacobian(const NavigationFilter& f, const ImuMounting& m) {
  const Eigen::Vector3d r_U = m.X_BU.linear().transpose() * m.X_BU.translation();
  return C_NU(f) * Skew(r_U);
}

}  // namespace

Eigen::Isometry3d BodyPose(const NavigationFilter& f, const ImuMounting& m) {
  Eigen::Isometry3d X_NU = Eigen::Isometry3d::Identity();
  X_NU.linear() = C_NU(f);
  X_NU.translation() = f.state().p_OU_N;
  return X_NU * m.X_BU.inverse();
}

Eigen::Vector3d BodyAngularRate(const NavigationFilter& f, const ImuMounting& m) {
  const Eigen::Matrix3d C_BN = m.X_BU.linear() * C_NU(f).transpose();
  return m.X_BU.linear() * f.angular_rate_U() - C_BN * f.gravity().w_IN_N();
}

double ZeroVelocity(NavigationFilter& f, double sigma) {
  Matrix H = Jacobian(3);
  H.block<3, 3>(0, F::kVelocity).setIdentity();
  return f.Update(-f.state().v_NU_N, H, sigma * sigma * Matrix::Identity(3, 3));
}

double ZeroAngularRate(NavigationFilter& f, const Eigen::Vector3d& mean_gyro_U, double sigma) {
  const Eigen::Vector3d w_IN_U = C_NU(f).transpose() * f.gravity().w_IN_N();
  // C_UN,true·ω_IN = (I − [ψ×])·C_UN·ω_IN = C_UN·ω_IN + [(C_UN·ω_IN)×]·ψ.
  Matrix H = Jacobian(3);
  H.block<3, 3>(0, F::kGyroBias).setIdentity();
  H.block<3, 3>(0, F::kAttitude) = Skew(w_IN_U);
  return f.Update(mean_gyro_U - f.gyro_bias() - w_IN_U, H, sigma * sigma * Matrix::Identity(3, 3));
}

double BodyVelocity(NavigationFilter& f, const ImuMounting& m, const Eigen::Vector3i& axes, const Eigen::Vector3d& value,
                    const Eigen::Vector3d& sigma) {
  const Eigen::Matrix3d C_NB = C_NU(f) * m.X_BU.linear().transpose();
  const Eigen::Matrix3d C_BN = C_NB.transpose();
  const Eigen::Vector3d w_NB_B = BodyAngularRate(f, m);
  const Eigen::Vector3d v_B_N = f.state().v_NU_N - C_NB * w_NB_B.cross(m.X_BU.translation());
  const Eigen::Vector3d v_B = C_BN * v_B_N;
  const Eigen::Matrix3d& C_BU = m.X_BU.linear();
  const Eigen::Vector3d v_U = C_NU(f).transpose() * v_B_N;
  const int rows = axes.sum();
  Matrix H = Jacobian(rows);
  Eigen::VectorXd y(rows);
  Matrix R = Matrix::Zero(rows, rows);
  for (int i = 0, r = 0; i < 3; ++i) {
    if (!axes[i]) continue;
    // C_BN,true·v = C_BU·(I − [ψ×])·C_UN·v = C_BN·v + C_BU·[(C_UN·v)×]·ψ.
    H.block<1, 3>(r, F::kVelocity) = C_BN.row(i);
    H.block<1, 3>(r, F::kAttitude) = (C_BU * Skew(v_U)).row(i);
    y(r) = value(i) - v_B(i);
    R(r, r) = sigma(i) * sigma(i);
    ++r;
  }
  return f.Update(y, H, R);
}

double BaroAltitude(NavigationFilter& f, const ImuMounting& m, double altitude, double sigma, double origin_elevation) {
  const double z_B = BodyPose(f, m).translation().z();
  Matrix H = Jacobian(1);
  H(0, F::kPosition + 2) = -1.0;
  H(0, F::kBaroBias) = 1.0;
  Eigen::VectorXd y(1);
  y(0) = altitude - (origin_elevation - z_B + f.baro_bias());
  return f.Update(y, H, Matrix::Constant(1, 1, sigma * sigma));
}

double BodyPosition(NavigationFilter& f, const ImuMounting& m, const Eigen::Vector3d& p_OB_N, const Eigen::Matrix3d& cov) {
  const Eigen::Isometry3d X_NB = BodyPose(f, m);
  Matrix H = Jacobian(3);
  H.block<3, 3>(0, F::kPosition).setIdentity();
  H.block<3, 3>(0, F::kAttitude) = LeverArmJacobian(f, m);
  return f.Update(p_OB_N - X_NB.translation(), H, cov);
}

namespace {

/// A registration's measured body pose in a frame F (K, or N itself), X_FB,
/// in the combinations z = basisᵀ·δ about c; `anchored`: F is the map's frame
/// K, whose own error ζ the measurement sees with the opposite sign;
/// `velocity_sensitivity`, ∂δ/∂δv, as PriorRegistration's.
double PoseRegistration(NavigationFilter& f, const ImuMounting& m, const Eigen::Isometry3d& X_FB_measured,
                        const Eigen::Isometry3d& X_FN, const Eigen::Vector3d& c,
                        const Eigen::Matrix<double, 6, Eigen::Dynamic>& basis, const Eigen::MatrixXd& covariance,
                        double gate, bool anchored, const Eigen::Matrix<double, 6, 3>& velocity_sensitivity) {
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  const Eigen::Isometry3d X_FB = X_FN * BodyPose(f, m);
  // The measured pose's left difference from the predicted one, in F about
  // its origin, Δ = X_FB,measured·X̂_FB⁻¹ ≈ (I + [φ×], ρ), taken to the
  // registration's δ about c: Δ(p) = p + φ×(p − c) + (ρ + φ×c).
  const Eigen::Isometry3d D = X_FB_measured * X_FB.inverse();
  const Eigen::Vector3d phi = RotationVector(D.linear());
  Eigen::Matrix<double, 6, 1> delta;
  delta << D.translation() + phi.cross(c), phi;
  Matrix6 M_c = Matrix6::Identity();  // [ρ; φ] → δ about c
  M_c.block<3, 3>(0, 3) = -Skew(c);
  // [ρ; φ] in F from [ξ_p; ψ_N] in N: the adjoint of X̂_FN, [[R, [p×]·R], [0, R]].
  Matrix6 Ad = Matrix6::Zero();
  Ad.block<3, 3>(0, 0) = Ad.block<3, 3>(3, 3) = X_FN.linear();
  Ad.block<3, 3>(0, 3) = Skew(X_FN.translation()) * X_FN.linear();
  const Eigen::MatrixXd H_pose = basis.transpose() * M_c * Ad;
  Matrix H = Jacobian(static_cast<int>(basis.cols()));
  H.middleCols<3>(F::kPosition) = H_pose.leftCols<3>();
  H.middleCols<3>(F::kAttitude) = H_pose.rightCols<3>();
  H.middleCols<3>(F::kVelocity) = basis.transpose() * velocity_sensitivity;
  const Eigen::MatrixXd H_anchor = anchored ? Eigen::MatrixXd(-H_pose) : Eigen::MatrixXd::Zero(basis.cols(), 6);
  return f.UpdateInvariant(basis.transpose() * delta, H, H_anchor, covariance, gate);
}

}  // namespace

double MapRegistration(NavigationFilter& f, const ImuMounting& m, const Eigen::Isometry3d& X_KB_measured,
                       const Eigen::Vector3d& c, const Eigen::Matrix<double, 6, Eigen::Dynamic>& basis,
                       const Eigen::MatrixXd& covariance, double gate) {
  return PoseRegistration(f, m, X_KB_measured, f.X_NK().inverse(), c, basis, covariance, gate, true, Eigen::Matrix<double, 6, 3>::Zero());
}

double PriorRegistration(NavigationFilter& f, const ImuMounting& m, const Eigen::Isometry3d& X_NB_measured,
                         const Eigen::Vector3d& c, const Eigen::Matrix<double, 6, Eigen::Dynamic>& basis,
                         const Eigen::MatrixXd& covariance, double gate, const Eigen::Matrix<double, 6, 3>& velocity_sensitivity) {
  return PoseRegistration(f, m, X_NB_measured, Eigen::Isometry3d::Identity(), c, basis, covariance, gate, false, velocity_sensitivity);
}

}  // namespace marssim::estimation
