#pragma once
#include <Eigen/Core>

#include "marssim/estimation/strapdown_ins.hpp"

namespace marssim::estimation {

/// What the stack's designers know of their IMU: datasheet figures, never the
/// simulator's error draws. Gyro values in rad/s, accelerometer values in m/s².
struct ImuNoiseFigures {
  double gyro_noise_density = 0.0;       // angle random walk [rad/√s]
  double accel_noise_density = 0.0;      // velocity random walk [(m/s)/√s]
  double gyro_bias_instability = 0.0;    // in-run bias stability (Allan minimum) [rad/s]
  double accel_bias_instability = 0.0;   // [m/s²]
  double gyro_turn_on_bias = 0.0;        // bias repeatability, 1σ [rad/s]
  double accel_turn_on_bias = 0.0;       // [m/s²]
  /// The in-run bias is carried as a random walk that spreads by the bias
  /// instability over this time: power spectral density 2·B²/T (a designer's
  /// choice that covers a Gauss–Markov bias of correlation time T, Groves §14.2.6).
  double bias_wander_time_s = 100.0;
};

/// The error state of a loosely coupled INS/aiding filter (Groves 2013, §14.2
/// in a local tangent plane): δx = x_true − x_estimate for
///   δp (0–2) and δv (3–5) in N, ψ (6–8) the attitude error in the IMU's own
///   axes, C_NU,true = C_NU,estimate·exp([ψ×]), δb_g (9–11) and δb_a (12–14) the
///   IMU biases in U, and δb_h (15) the barometric altitude's bias [m].
/// The attitude error is taken in U, not N, so that it and the accelerometer
/// bias meet through the measured specific force alone: at rest only the
/// combination [f_U×]·ψ + δb_a is observable, whatever the attitude estimate.
/// With ψ in N that combination turns with every correction of the estimate,
/// and a filter sure of it by zero-velocity updates comes to believe it sees the
/// tilt apart from the bias (the inconsistency of Huang, Mourikis & Roumeliotis
/// 2010; right-invariant errors avoid it the same way, Barrau & Bonnabel 2017).
class NavigationFilter {
 public:
  static constexpr int kStates = 16;
  static constexpr int kPosition = 0, kVelocity = 3, kAttitude = 6, kGyroBias = 9, kAccelBias = 12, kBaroBias = 15;
  using StateVector = Eigen::Matrix<double, kStates, 1>;
  using Covariance = Eigen::Matrix<double, kStates, kStates>;

  /// `baro_bias_walk`: how fast the barometric altitude's bias may wander [m/√s]
  /// (weather, temperature; Mars' pressure swings about 1 % a day).
  NavigationFilter(const core::LocalGravity& gravity, const ImuNoiseFigures& imu, const InertialState& initial,
                   const Covariance& initial_covariance, double baro_bias_walk = 0.0,
                   const Eigen::Vector3d& initial_gyro_bias = Eigen::Vector3d::Zero(),
                   const Eigen::Vector3d& initial_accel_bias = Eigen::Vector3d::Zero());

  /// One IMU interval, the raw increments in U: corrected by the estimated biases,
  /// integrated by the INS; the covariance follows the error dynamics
  ///  δṗ = δv, δv̇ = G·δp − 2[ω_IN×]·δv − C_NU·[f_U×]·ψ − C_NU·δb_a, ψ̇ = −[ω_IU×]·ψ − δb_g
  /// (Groves eq. 14.63 to 14.71 with N fixed to the planet and the attitude error
  /// in U; G = ∂g/∂p; f_U the bias-corrected reading, or while still the force
  /// the stop began with — see Still), discretised to second
  /// order in the interval.
  void Propagate(const ImuIncrement& raw);

  /// A measurement z = h(x) + noise given as its residual y = z − h(x̂), its
  /// Jacobian H = ∂h/∂δx (m × 16) and its noise covariance R. Applies the
  /// correction (Joseph form) and resets the error state. Returns the
  /// normalised innovation squared yᵀS⁻¹y, which a gate may compare with χ²(m).
  double Update(const Eigen::VectorXd& residual, const Eigen::MatrixXd& H, const Eigen::MatrixXd& R);

  const InertialState& state() const { return ins_.state(); }
  const Covariance& covariance() const { return P_; }
  const Eigen::Vector3d& gyro_bias() const { return b_g_; }
  const Eigen::Vector3d& accel_bias() const { return b_a_; }
  double baro_bias() const { return b_h_; }
  /// The last interval's bias-corrected angular rate ω_IU_U and specific force f_U.
  const Eigen::Vector3d& angular_rate_U() const { return w_U_; }
  const Eigen::Vector3d& specific_force_U() const { return f_U_; }
  const core::LocalGravity& gravity() const { return ins_.gravity(); }

  /// The vehicle stands still; `mean_f_U` is the raw mean specific force of the
  /// window that showed it. From the first call of a still spell until Moving(),
  /// the error dynamics keep that force less the bias estimate of that moment
  /// (see Propagate); a new filter is moving.
  void Still(const Eigen::Vector3d& mean_f_U);
  void Moving() { still_ = false; }

 private:
  StrapdownIns ins_;
  ImuNoiseFigures imu_;
  double baro_bias_walk_;
  Covariance P_;
  Eigen::Vector3d b_g_ = Eigen::Vector3d::Zero(), b_a_ = Eigen::Vector3d::Zero();
  double b_h_ = 0.0;
  Eigen::Vector3d w_U_ = Eigen::Vector3d::Zero(), f_U_ = Eigen::Vector3d::Zero();
  bool still_ = false;
  Eigen::Vector3d still_force_U_ = Eigen::Vector3d::Zero();
};

/// [v×], the matrix of the cross product v × ·.
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

}  // namespace marssim::estimation
