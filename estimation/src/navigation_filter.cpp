#include "marssim/estimation/navigation_filter.hpp"

#include <Eigen/Cholesky>

namespace marssim::estimation {
namespace {

using Block3 = Eigen::Matrix3d;

/// ∂g_N/∂p by central differences over 1 m (the gradient varies by 1e-9 of
/// itself over that span).
Block3 GravityGradient(const core::LocalGravity& g, const Eigen::Vector3d& p) {
  Block3 G;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d d = 0.5 * Eigen::Vector3d::Unit(i);
    G.col(i) = g.g_N(p + d) - g.g_N(p - d);
  }
  return G;
}

/// The Joseph-form update of P (any size) by y = H·δx + noise(R): returns the
/// correction δx and sets `nis` (Groves eq. 3.58; stays symmetric and positive
/// through rounding). An innovation whose NIS exceeds `gate` changes nothing
/// and gives an empty correction.
template <class PMatrix>
Eigen::VectorXd JosephUpdate(PMatrix& P, const Eigen::VectorXd& y, const Eigen::MatrixXd& H, const Eigen::MatrixXd& R,
                             double gate, double* nis) {
  const Eigen::MatrixXd PHt = P * H.transpose();
  const Eigen::MatrixXd S = H * PHt + R;
  const Eigen::LDLT<Eigen::MatrixXd> S_ldlt(S);
  *nis = y.dot(S_ldlt.solve(y));
  if (!(*nis <= gate)) return Eigen::VectorXd();
  const Eigen::MatrixXd K = S_ldlt.solve(PHt.transpose()).transpose();
  const PMatrix I_KH = PMatrix::Identity(P.rows(), P.cols()) - K * H;
  P = I_KH * P * I_KH.transpose() + K * R * K.transpose();
  P = 0.5 * (P + P.transpose()).eval();
  return K * y;
}

/// The pose part of the invariant error, [ξ_p; ψ_N], as indices into the states.
constexpr int kPoseIndex[6] = {NavigationFilter::kPosition,     NavigationFilter::kPosition + 1,
                               NavigationFilter::kPosition + 2, NavigationFilter::kAttitude,
                               NavigationFilter::kAttitude + 1, NavigationFilter::kAttitude + 2};

}  // namespace

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

/// ∂(δp, δv, ψ_U)/∂(ξ_p, ξ_v, ψ_N) at the estimate: δp = ξ_p − [p̂×]·ψ_N,
/// δv = ξ_v − [v̂×]·ψ_N, ψ_U = C_UN·ψ_N; the biases are the same in both.
NavigationFilter::Covariance NavigationFilter::StandardFromInvariant() const {
  const InertialState& s = ins_.state();
  Covariance J = Covariance::Identity();
  J.block<3, 3>(kPosition, kAttitude) = -Skew(s.p_OU_N);
  J.block<3, 3>(kVelocity, kAttitude) = -Skew(s.v_NU_N);
  J.block<3, 3>(kAttitude, kAttitude) = s.q_NU.toRotationMatrix().transpose();
  return J;
}

NavigationFilter::NavigationFilter(const core::LocalGravity& gravity, const ImuNoiseFigures& imu,
                                   const InertialState& initial, const Covariance& P0, double baro_bias_walk,
                                   const Eigen::Vector3d& initial_gyro_bias, const Eigen::Vector3d& initial_accel_bias)
    : ins_(gravity, initial),
      imu_(imu),
      baro_bias_walk_(baro_bias_walk),
      b_g_(initial_gyro_bias),
      b_a_(initial_accel_bias) {
  const Covariance J_inverse = StandardFromInvariant().inverse();
  P_ = J_inverse * P0 * J_inverse.transpose();
}

NavigationFilter::Covariance NavigationFilter::covariance() const {
  const Covariance J = StandardFromInvariant();
  return J * P_ * J.transpose();
}

void NavigationFilter::Still() {
  if (!still_) still_C_NU_ = ins_.state().q_NU.toRotationMatrix();
  still_ = true;
}

void NavigationFilter::Propagate(const ImuIncrement& raw) {
  const double tau = raw.dt_s;
  ImuIncrement corrected = raw;
  corrected.dtheta_rad = (corrected.dtheta_rad - b_g_ * tau).cwiseQuotient(Eigen::Vector3d::Ones() + s_g_);
  corrected.dv_mps -= b_a_ * tau;
  w_U_ = corrected.dtheta_rad / tau;
  f_U_ = corrected.dv_mps / tau;
  const Block3 C_NU = ins_.state().q_NU.toRotationMatrix();
  const Eigen::Vector3d p = ins_.state().p_OU_N, v = ins_.state().v_NU_N;
  ins_.Propagate(corrected);

  const Eigen::Vector3d& w = ins_.gravity().w_IN_N();
  const Eigen::Vector3d g = ins_.gravity().g_N(p);
  const Block3 G = GravityGradient(ins_.gravity(), p), W = Skew(w), V = Skew(v), Pp = Skew(p);
  // The biases enter through the attitude. While still the coupling keeps the
  // attitude the stop began with, so that the one combination of tilt and
  // accelerometer bias a stop cannot see, ψ_N = t with δb_a = C_UN·[g×]·t, stays
  // unseen as zero-velocity updates nudge the estimate (Huang, Mourikis &
  // Roumeliotis 2010: hold the linearisation point, a first-estimate Jacobian).
  const Block3 C_b = still_ ? still_C_NU_ : C_NU;
  Covariance F = Covariance::Zero();
  F.block<3, 3>(kPosition, kVelocity) = Block3::Identity();
  F.block<3, 3>(kPosition, kAttitude) = -Pp * W;
  F.block<3, 3>(kPosition, kGyroBias) = -Pp * C_b;
  // The scale factors enter as the biases do, through the rate: δω = δb_g + Ω·δs_g.
  const Block3 C_Omega = C_b * w_U_.asDiagonal();
  F.block<3, 3>(kPosition, kGyroScale) = -Pp * C_Omega;
  F.block<3, 3>(kVelocity, kGyroScale) = -V * C_Omega;
  F.block<3, 3>(kAttitude, kGyroScale) = -C_Omega;
  F.block<3, 3>(kVelocity, kPosition) = G;
  F.block<3, 3>(kVelocity, kVelocity) = -2.0 * W;
  // No specific force here: a right-invariant error's dynamics do not depend on
  // what the vehicle does, only on gravity and the planet's turn (Barrau &
  // Bonnabel 2017, eq. 21, with the planet-fixed terms of Groves eq. 14.63).
  F.block<3, 3>(kVelocity, kAttitude) = Skew(g) + 2.0 * W * V - 2.0 * Skew(w.cross(v)) - V * W - G * Pp;
  F.block<3, 3>(kVelocity, kGyroBias) = -V * C_b;
  F.block<3, 3>(kVelocity, kAccelBias) = -C_b;
  F.block<3, 3>(kAttitude, kAttitude) = -W;
  F.block<3, 3>(kAttitude, kGyroBias) = -C_b;
  const Covariance Phi = Covariance::Identity() + F * tau + 0.5 * (F * F) * (tau * tau);

  // White-noise spectral densities; the IMU's noise reaches the invariant
  // errors through L = ∂ξ̇/∂(n_g, n_a): ψ̇ = −C·n_g, ξ̇_v = −[v̂×]·C·n_g − C·n_a,
  // ξ̇_p = −[p̂×]·C·n_g (isotropic noise, so C·Q·Cᵀ = Q).
  const double vrw = imu_.accel_noise_density, arw = imu_.gyro_noise_density;
  const double bg = imu_.gyro_bias_instability, ba = imu_.accel_bias_instability;
  Eigen::Matrix<double, kStates, 3> L_g = Eigen::Matrix<double, kStates, 3>::Zero();
  L_g.block<3, 3>(kPosition, 0) = -Pp;
  L_g.block<3, 3>(kVelocity, 0) = -V;
  L_g.block<3, 3>(kAttitude, 0) = -Block3::Identity();
  StateVector q = StateVector::Zero();
  q.segment<3>(kVelocity).setConstant(vrw * vrw);
  q.segment<3>(kGyroBias).setConstant(2.0 * bg * bg / imu_.gyro_bias_wander_time_s);
  q.segment<3>(kAccelBias).setConstant(2.0 * ba * ba / imu_.accel_bias_wander_time_s);
  q(kBaroBias) = baro_bias_walk_ * baro_bias_walk_;
  // A scale factor is all but constant: allow it to wander by its σ over 10 h,
  // so the filter never becomes certain of it.
  q.segment<3>(kGyroScale).setConstant(imu_.gyro_scale_factor * imu_.gyro_scale_factor / 36000.0);
  const Covariance Q = Covariance(q.asDiagonal()) + (arw * arw) * L_g * L_g.transpose();
  // Trapezoidal discretisation of the process noise (Groves eq. 3.46 to first order in Φ).
  P_ = Phi * P_ * Phi.transpose() + 0.5 * (Phi * Q * Phi.transpose() + Q) * tau;
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  if (anchored_) C_K_ = (Phi * C_K_).eval();  // ζ stands still: cov(ξ, ζ) follows ξ alone
}

void NavigationFilter::AnchorMap() {
  anchored_ = true;
  X_NK_ = Eigen::Isometry3d::Identity();
  for (int j = 0; j < 6; ++j) {
    C_K_.col(j) = P_.col(kPoseIndex[j]);
    for (int i = 0; i < 6; ++i) P_K_(i, j) = P_(kPoseIndex[i], kPoseIndex[j]);
  }
}

void NavigationFilter::DiffuseAnchor(const Eigen::Matrix<double, 6, 6>& Q) { P_K_ += Q; }

double NavigationFilter::Update(const Eigen::VectorXd& y, const Eigen::MatrixXd& H_standard, const Eigen::MatrixXd& R) {
  return UpdateInvariant(y, H_standard * StandardFromInvariant(), Eigen::MatrixXd::Zero(y.size(), 6), R);
}

double NavigationFilter::UpdateInvariant(const Eigen::VectorXd& y, const Eigen::MatrixXd& H, const Eigen::MatrixXd& H_K,
                                         const Eigen::MatrixXd& R, double gate) {
  double nis = 0.0;
  if (!anchored_) {
    Reset(JosephUpdate(P_, y, H, R, gate, &nis));
    return nis;
  }
  // With the anchor: the same update on the joint covariance of [ξ; ζ].
  constexpr int n = kStates + 6;
  Eigen::Matrix<double, n, n> P;
  P << P_, C_K_, C_K_.transpose(), P_K_;
  Eigen::MatrixXd H_joint(y.size(), n);
  H_joint << H, H_K;
  Reset(JosephUpdate(P, y, H_joint, R, gate, &nis));
  P_ = P.topLeftCorner<kStates, kStates>();
  C_K_ = P.topRightCorner<kStates, 6>();
  P_K_ = P.bottomRightCorner<6, 6>();
  return nis;
}

void NavigationFilter::Reset(const Eigen::VectorXd& dx) {
  if (dx.size() == 0) return;  // gated out
  // The correction multiplies the estimate from the left, X̂ ← exp(ξ̂)·X̂: the
  // whole pose and velocity turn about O by ψ̂_N, then shift. The invariant
  // error's reset is the identity to first order, so no aid turns the one
  // direction none can see, a turn of the whole solution about the plumb line.
  InertialState& s = ins_.mutable_state();
  const Eigen::Quaterniond turn = RotationVectorToQuaternion(dx.segment<3>(kAttitude));
  s.p_OU_N = turn * s.p_OU_N + dx.segment<3>(kPosition);
  s.v_NU_N = turn * s.v_NU_N + dx.segment<3>(kVelocity);
  s.q_NU = (turn * s.q_NU).normalized();
  b_g_ += dx.segment<3>(kGyroBias);
  b_a_ += dx.segment<3>(kAccelBias);
  b_h_ += dx(kBaroBias);
  s_g_ += dx.segment<3>(kGyroScale);
  if (dx.size() == kStates) return;
  // K̂ ← exp(ζ̂)·K̂, in the same left form.
  const Eigen::Quaterniond turn_K = RotationVectorToQuaternion(dx.segment<3>(kStates + 3));
  Eigen::Isometry3d exp_zeta = Eigen::Isometry3d::Identity();
  exp_zeta.linear() = turn_K.toRotationMatrix();
  exp_zeta.translation() = dx.segment<3>(kStates);
  X_NK_ = exp_zeta * X_NK_;
}

}  // namespace marssim::estimation
