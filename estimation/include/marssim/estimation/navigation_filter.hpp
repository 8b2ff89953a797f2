#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <limits>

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
  /// The gyros' scale-factor error, 1σ [−] (ADIS16488: ±0.5 %): a 90° turn
  /// with 0.5 % of error leaves 0.45° in the heading, which only aids can see.
  double gyro_scale_factor = 0.0;
  /// Each in-run bias is carried as a random walk that spreads by the bias
  /// instability B over the time T: power spectral density 2·B²/T, whose Allan
  /// deviation is B·√(2τ/3T) (a designer's choice that covers a Gauss–Markov
  /// bias of correlation time T, Groves §14.2.6). The gyro's 100 s reaches B at
  /// τ = 150 s, where an ADIS16488's gyro Allan curve sits at its minimum. Its
  /// accelerometer curve does not stay at its minimum: `marssim imu static
  /// --seconds 20000 --rate 20` then `marssim imu allan` gives 0.1 mg at
  /// τ = 0.5 s but 0.24 mg at 10 s and 0.25–0.32 mg from 30 to 1000 s, wander
  /// that the zero-velocity and non-holonomic aids must follow. 2.5 s puts the
  /// walk at that curve's 0.28 mg at τ = 30 s.
  double gyro_bias_wander_time_s = 100.0;
  double accel_bias_wander_time_s = 2.5;
};

/// The error state of a loosely coupled INS/aiding filter (Groves 2013, §14.2
/// in a local tangent plane), as aids and users see it: δx = x_true − x_estimate for
///   δp (0–2) and δv (3–5) in N, ψ (6–8) the attitude error in the IMU's own
///   axes, C_NU,true = C_NU,estimate·exp([ψ×]), δb_g (9–11) and δb_a (12–14) the
///   IMU biases in U, δb_h (15) the barometric altitude's bias [m], and δs_g
///   (16–18) the gyros' scale-factor errors, ω̃ = (1 + s_g)∘ω + b_g per axis.
/// Inside, the filter keeps the right-invariant error of the pose and velocity
/// (Barrau & Bonnabel 2017): X_true = exp(ξ)·X̂, to first order
///   ψ_N = C_NU·ψ, ξ_v = δv + [v̂×]·ψ_N, ξ_p = δp + [p̂×]·ψ_N (p̂ from O),
/// and converts the aids' Jacobians and its covariance at the boundary. Its
/// error dynamics do not depend on the vehicle's motion, and a turn of the
/// whole solution about the plumb line through O, which no aid here can see,
/// is the constant direction ψ_N ∥ g: no correction can turn it into one the
/// filter believes it sees (the inconsistency of Huang, Mourikis & Roumeliotis
/// 2010, which with errors in U made the heading falsely certain on straight drives).
class NavigationFilter {
 public:
  static constexpr int kStates = 19;
  static constexpr int kPosition = 0, kVelocity = 3, kAttitude = 6, kGyroBias = 9, kAccelBias = 12, kBaroBias = 15;
  static constexpr int kGyroScale = 16;
  using StateVector = Eigen::Matrix<double, kStates, 1>;
  using Covariance = Eigen::Matrix<double, kStates, kStates>;

  /// `baro_bias_walk`: how fast the barometric altitude's bias may wander [m/√s]
  /// (weather, temperature; Mars' pressure swings about 1 % a day).
  NavigationFilter(const core::LocalGravity& gravity, const ImuNoiseFigures& imu, const InertialState& initial,
                   const Covariance& initial_covariance, double baro_bias_walk = 0.0,
                   const Eigen::Vector3d& initial_gyro_bias = Eigen::Vector3d::Zero(),
                   const Eigen::Vector3d& initial_accel_bias = Eigen::Vector3d::Zero());

  /// One IMU interval, the raw increments in U: corrected by the estimated biases
  /// and scale factors, ω = (ω̃ − b_g)/(1 + s_g), integrated by the INS; the
  /// covariance follows the invariant error dynamics, with δω = δb_g + Ω·δs_g
  /// the rate's error (Ω = diag(ω_U); Groves eq. 14.18):
  ///  ψ̇_N = −[ω_IN×]·ψ_N − C·δω,
  ///  ξ̇_v = ([g×] + 2[ω_IN×][v̂×] − 2[(ω_IN×v̂)×] − [v̂×][ω_IN×] − G·[p̂×])·ψ_N + G·ξ_p − 2[ω_IN×]·ξ_v − [v̂×]·C·δω − C·δb_a,
  ///  ξ̇_p = ξ_v − [p̂×][ω_IN×]·ψ_N − [p̂×]·C·δω
  /// (Groves eq. 14.63 to 14.71 with N fixed to the planet, rewritten for
  /// ξ = J⁻¹·δx; G = ∂g/∂p; C = C_NU, or while still the attitude the stop
  /// began with — see Still), discretised to second order in the interval.
  void Propagate(const ImuIncrement& raw);

  /// A measurement z = h(x) + noise given as its residual y = z − h(x̂), its
  /// Jacobian H = ∂h/∂δx (m × kStates, in the error state above) and its noise
  /// covariance R. Applies the correction (Joseph form) from the left, X̂ ← exp(ξ̂)·X̂. Returns the
  /// normalised innovation squared yᵀS⁻¹y, which a gate may compare with χ²(m).
  double Update(const Eigen::VectorXd& residual, const Eigen::MatrixXd& H, const Eigen::MatrixXd& R);

  /// The local map's frame K, in which laser registration measures the body's
  /// pose. The map is built on the poses the vehicle believed, so it carries
  /// the error the solution had when it was laid down: K = exp(ζ)·K̂ with
  /// ζ = [ζ_p; ζ_ψ] in N, in the same left form as ξ. AnchorMap declares the
  /// solution's N of this moment to be K (K̂ = N, ζ = ξ's pose part, fully
  /// correlated with it: a stochastic clone, Roumeliotis & Burdick 2002), so
  /// that a registration measures ξ − ζ, the drift since the map, and never
  /// makes the filter surer of its position than the map is. ζ is carried
  /// beside the kStates states (its covariance and cross-covariance), corrected by
  /// every update through that correlation; a new anchor replaces the old one.
  void AnchorMap();
  bool anchored() const { return anchored_; }
  const Eigen::Isometry3d& X_NK() const { return X_NK_; }
  /// The covariance of ζ.
  const Eigen::Matrix<double, 6, 6>& anchor_covariance() const { return P_K_; }
  /// Adds `Q` to ζ's covariance: what laying down new map costs (the map's own drift).
  void DiffuseAnchor(const Eigen::Matrix<double, 6, 6>& Q);
  /// A measurement given in the filter's own error coordinates: H_invariant
  /// (m × kStates) on the invariant error ξ (ξ_p, ξ_v, ψ_N, biases, scale factors) and H_anchor
  /// (m × 6) on ζ. Returns the NIS; one above `gate` changes nothing.
  double UpdateInvariant(const Eigen::VectorXd& residual, const Eigen::MatrixXd& H_invariant,
                         const Eigen::MatrixXd& H_anchor, const Eigen::MatrixXd& R,
                         double gate = std::numeric_limits<double>::infinity());

  const InertialState& state() const { return ins_.state(); }
  /// The covariance of the error state above (δp, δv, ψ_U, …), from the
  /// invariant one the filter keeps.
  Covariance covariance() const;
  const Eigen::Vector3d& gyro_bias() const { return b_g_; }
  const Eigen::Vector3d& accel_bias() const { return b_a_; }
  double baro_bias() const { return b_h_; }
  const Eigen::Vector3d& gyro_scale_factor() const { return s_g_; }
  /// The last interval's bias-corrected angular rate ω_IU_U and specific force f_U.
  const Eigen::Vector3d& angular_rate_U() const { return w_U_; }
  const Eigen::Vector3d& specific_force_U() const { return f_U_; }
  const core::LocalGravity& gravity() const { return ins_.gravity(); }

  /// The vehicle stands still. From the first call of a still spell until
  /// Moving(), the error dynamics keep the attitude of that moment in the
  /// biases' coupling (see Propagate); a new filter is moving.
  void Still();
  void Moving() { still_ = false; }

 private:
  StrapdownIns ins_;
  ImuNoiseFigures imu_;
  double baro_bias_walk_;
  Covariance P_;
  Eigen::Vector3d b_g_ = Eigen::Vector3d::Zero(), b_a_ = Eigen::Vector3d::Zero();
  double b_h_ = 0.0;
  Eigen::Vector3d s_g_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_U_ = Eigen::Vector3d::Zero(), f_U_ = Eigen::Vector3d::Zero();
  bool still_ = false;
  Eigen::Matrix3d still_C_NU_ = Eigen::Matrix3d::Identity();  // the attitude a still spell began with
  bool anchored_ = false;
  Eigen::Isometry3d X_NK_ = Eigen::Isometry3d::Identity();
  Eigen::Matrix<double, kStates, 6> C_K_ = Eigen::Matrix<double, kStates, 6>::Zero();  // cov(ξ, ζ)
  Eigen::Matrix<double, 6, 6> P_K_ = Eigen::Matrix<double, 6, 6>::Zero();
  Covariance StandardFromInvariant() const;
  /// Applies the error-state correction (the kStates states, then ζ's six if anchored).
  void Reset(const Eigen::VectorXd& dx);
};

/// [v×], the matrix of the cross product v × ·.
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

}  // namespace marssim::estimation
