#include "marssim/estimation/strapdown_ins.hpp"

#include <cmath>

namespace marssim::estimation {

Eigen::Quaterniond RotationVectorToQuaternion(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  // Below 1e-9 rad the series sin(a/2)/a ≈ 1/2 − a²/48 is exact in double.
  const double half_sinc = angle < 1e-9 ? 0.5 - angle * angle / 48.0 : std::sin(0.5 * angle) / angle;
  return Eigen::Quaterniond(std::cos(0.5 * angle), half_sinc * phi.x(), half_sinc * phi.y(), half_sinc * phi.z());
}

StrapdownIns::StrapdownIns(const core::LocalGravity& gravity, const InertialState& initial)
    : gravity_(gravity), state_(initial) {}

void StrapdownIns::Propagate(const ImuIncrement& in) {
  const double tau = in.dt_s;
  const Eigen::Vector3d& dtheta = in.dtheta_rad;
  const Eigen::Vector3d& dv = in.dv_mps;
  Eigen::Vector3d alpha = dtheta;
  Eigen::Vector3d dv_U = dv + 0.5 * dtheta.cross(dv);  // rotation of the body during the interval
  if (has_previous_) {
    alpha += previous_.dtheta_rad.cross(dtheta) / 12.0;                                           // coning
    dv_U += (previous_.dtheta_rad.cross(dv) + previous_.dv_mps.cross(dtheta)) / 12.0;            // sculling
  }
  const Eigen::Vector3d& w_IN_N = gravity_.w_IN_N();
  InertialState& s = state_;
  const Eigen::Vector3d v0 = s.v_NU_N;
  // The specific force's velocity change, resolved at the interval's middle in N
  // (N turns by −ω_IN·τ relative to inertial space over the interval).
  const Eigen::Vector3d dv_N = RotationVectorToQuaternion(-0.5 * tau * w_IN_N) * (s.q_NU * dv_U);
  const Eigen::Vector3d p_mid = s.p_OU_N + 0.5 * tau * v0;
  s.v_NU_N = v0 + dv_N + (gravity_.g_N(p_mid) - 2.0 * w_IN_N.cross(v0)) * tau;
  s.p_OU_N += 0.5 * tau * (v0 + s.v_NU_N);
  s.q_NU = (RotationVectorToQuaternion(-tau * w_IN_N) * s.q_NU * RotationVectorToQuaternion(alpha)).normalized();
  previous_ = in;
  has_previous_ = true;
}

}  // namespace marssim::estimation
