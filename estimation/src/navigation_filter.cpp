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

}  // namespace

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

NavigationFilter::NavigationFilter(const core::LocalGravity& gravity, const ImuNoiseFigures& imu,
                                   const InertialState& initial, const Covariance& P0, double baro_bias_walk,
                                   const Eigen::Vector3d& initial_gyro_bias, const Eigen::Vector3d& initial_accel_bias)
    : ins_(gravity, initial),
      imu_(imu),
      baro_bias_walk_(baro_bias_walk),
      P_(P0),
      b_g_(initial_gyro_bias),
      b_a_(initial_accel_bias) {}

void NavigationFilter::Still(const Eigen::Vector3d& mean_f_U) {
  if (!still_) still_force_U_ = mean_f_U - b_a_;
  still_ = true;
}

void NavigationFilter::Propagate(const ImuIncrement& raw) {
  const double tau = raw.dt_s;
  ImuIncrement corrected = raw;
  corrected.dtheta_rad -= b_g_ * tau;
  corrected.dv_mps -= b_a_ * tau;
  w_U_ = corrected.dtheta_rad / tau;
  f_U_ = corrected.dv_mps / tau;
  const Block3 C_NU = ins_.state().q_NU.toRotationMatrix();
  const Eigen::Vector3d p = ins_.state().p_OU_N;
  ins_.Propagate(corrected);

  const Eigen::Vector3d& w_IN = ins_.gravity().w_IN_N();
  // The specific force in the attitude-error coupling. At rest only
  // [f_U×]·ψ + δb_a is observable, and the filter must keep that null space
  // still: were f_U to follow the sample noise, the lag of a low-pass behind a
  // braking vehicle, or the bias estimate as zero-velocity updates move it, the
  // null space would turn with every step and the filter would come to believe
  // it sees the tilt (and through it the heading) apart from the bias (Huang,
  // Mourikis & Roumeliotis 2010: hold the linearisation point, a first-estimate
  // Jacobian). So while still the coupling keeps the force the stop began with.
  // In motion the bias-corrected sample is the best linearisation point; a
  // coupling that kept the whole turn-on bias (16 mg, 4 % of Mars' g) would read
  // a wrong tilt out of every lateral-velocity aid, and the roll runs away.
  const Eigen::Vector3d f_coupling = still_ ? still_force_U_ : f_U_;
  Covariance F = Covariance::Zero();
  F.block<3, 3>(kPosition, kVelocity) = Block3::Identity();
  F.block<3, 3>(kVelocity, kPosition) = GravityGradient(ins_.gravity(), p);
  F.block<3, 3>(kVelocity, kVelocity) = -2.0 * Skew(w_IN);
  F.block<3, 3>(kVelocity, kAttitude) = -C_NU * Skew(f_coupling);
  F.block<3, 3>(kVelocity, kAccelBias) = -C_NU;
  F.block<3, 3>(kAttitude, kAttitude) = -Skew(w_U_);
  F.block<3, 3>(kAttitude, kGyroBias) = -Block3::Identity();
  const Covariance Phi = Covariance::Identity() + F * tau + 0.5 * (F * F) * (tau * tau);

  // White-noise spectral densities (isotropic, so C_NU·Q·C_NUᵀ = Q).
  StateVector q = StateVector::Zero();
  const double vrw = imu_.accel_noise_density, arw = imu_.gyro_noise_density;
  const double bg = imu_.gyro_bias_instability, ba = imu_.accel_bias_instability, T = imu_.bias_wander_time_s;
  q.segment<3>(kVelocity).setConstant(vrw * vrw);
  q.segment<3>(kAttitude).setConstant(arw * arw);
  q.segment<3>(kGyroBias).setConstant(2.0 * bg * bg / T);
  q.segment<3>(kAccelBias).setConstant(2.0 * ba * ba / T);
  q(kBaroBias) = baro_bias_walk_ * baro_bias_walk_;
  const Covariance Q = q.asDiagonal();
  // Trapezoidal discretisation of the process noise (Groves eq. 3.46 to first order in Φ).
  P_ = Phi * P_ * Phi.transpose() + 0.5 * (Phi * Q * Phi.transpose() + Q) * tau;
  P_ = 0.5 * (P_ + P_.transpose()).eval();
}

double NavigationFilter::Update(const Eigen::VectorXd& y, const Eigen::MatrixXd& H, const Eigen::MatrixXd& R) {
  const Eigen::MatrixXd PHt = P_ * H.transpose();
  const Eigen::MatrixXd S = H * PHt + R;
  const Eigen::LDLT<Eigen::MatrixXd> S_ldlt(S);
  const Eigen::MatrixXd K = S_ldlt.solve(PHt.transpose()).transpose();
  const StateVector dx = K * y;
  // Joseph form: stays symmetric and positive through rounding (Groves eq. 3.58).
  const Covariance I_KH = Covariance::Identity() - K * H;
  P_ = I_KH * P_ * I_KH.transpose() + K * R * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();

  // In motion the reset turns the axes ψ is taken in: the estimate's own, which
  // the correction turns by δψ̂, so the error's covariance turns with them,
  // exp(−[δψ̂×]). Without it the one direction no aid can see, a turn of the
  // whole solution about the plumb line (ψ = C_UN·ĝ in these axes), would slip
  // out of the covariance's unobservable part a little at each correction, and
  // a straight drive would make the heading falsely certain (Huang et al. 2010's
  // inconsistency again: on the 200 m course with an ideal IMU its σ fell from
  // 1° to 0.55° in 30 s without this, and stays at 0.99° with it). While still
  // the tilt–bias combination is what must stay unseen, and it lives in the
  // case's axes with the held force (see Propagate): the covariance stays put.
  if (!still_) {
    const Block3 turn = RotationVectorToQuaternion(-dx.segment<3>(kAttitude)).toRotationMatrix();
    P_.middleRows<3>(kAttitude) = (turn * P_.middleRows<3>(kAttitude)).eval();
    P_.middleCols<3>(kAttitude) = (P_.middleCols<3>(kAttitude) * turn.transpose()).eval();
  }
  InertialState& s = ins_.mutable_state();
  s.p_OU_N += dx.segment<3>(kPosition);
  s.v_NU_N += dx.segment<3>(kVelocity);
  s.q_NU = (s.q_NU * RotationVectorToQuaternion(dx.segment<3>(kAttitude))).normalized();
  b_g_ += dx.segment<3>(kGyroBias);
  b_a_ += dx.segment<3>(kAccelBias);
  b_h_ += dx(kBaroBias);
  return y.dot(S_ldlt.solve(y));
}

}  // namespace marssim::estimation
