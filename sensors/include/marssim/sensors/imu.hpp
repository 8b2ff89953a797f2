#pragma once
#include <Eigen/Geometry>

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "marssim/core/random.hpp"
#include "marssim/core/time.hpp"

namespace marssim::sensors {

/// Error parameters of one sensor triad (gyroscopes or accelerometers), SI units:
/// gyro values in rad/s, accel values in m/s².
struct TriadErrors {
  double noise_density = 0.0;       // white noise: ARW [rad/√s] or VRW [(m/s)/√s]
  double bias_instability = 0.0;    // in-run bias stability: the Allan-deviation minimum (ADI's definition)
  double rate_random_walk = 0.0;    // bias random walk [unit/√s]
  double turn_on_bias_sigma = 0.0;  // bias repeatability, drawn once per run
  double scale_factor_sigma = 0.0;  // sensitivity error (fraction), per axis, once per run
  double misalignment_sigma = 0.0;  // axis misalignment [rad], per axis pair, once per run
  double range = 0.0;               // saturation at ±range
  double resolution = 0.0;          // output LSB
};

/// A datasheet preset. ADIS16488 (datasheet Rev. G, typical): gyro ±450 °/s,
/// in-run bias stability 5.1 °/h, ARW 0.26 °/√h; accel ±18 g, 0.1 mg, VRW
/// 0.029 m/s/√h; 2460 Hz internal sample rate, 32-bit outputs.
struct ImuModel {
  std::string name;
  TriadErrors gyro, accel;
  double internal_rate_hz = 2460.0;
};

/// "adis16488" or "adis16375"; anything else is an InputError naming the value.
const ImuModel& ImuPreset(const std::string& name);
/// The names ImuPreset knows, in the order `marssim presets` lists them.
const std::vector<std::string>& ImuPresetNames();

struct ImuConfig {
  ImuModel model;
  double output_rate_hz = 200.0;  // the output is 2460/D Hz with D = round(2460 / output_rate_hz)
  bool errors = true;             // false: the ideal sensor (truth only)
  Eigen::Isometry3d X_BU = Eigen::Isometry3d::Identity();  // the IMU case frame U on the body: lever arm and axes
};

/// What the IMU case feels at one instant: the inertial angular rate of the body
/// and the specific force at the case's origin U (lever arm included by whoever
/// computes the truth), both in body axes B.
struct ImuKinematics {
  Eigen::Vector3d w_IB_B = Eigen::Vector3d::Zero();    // inertial angular rate of B (planet rotation included)
  Eigen::Vector3d f_U_B = Eigen::Vector3d::Zero();     // specific force at U: a_U − γ(p_U), in B
};

struct ImuReading {
  core::Time t_true = 0;                               // end of the averaging window
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();  // in U
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();  // in U
  bool gyro_saturated = false;                         // an axis held at ±range (datasheet: ±450 °/s)
  bool accel_saturated = false;                        // an axis held at ±range (±18 g)
};

/// A running IMU (mutable: its biases evolve). Each output sample averages the
/// truth over the D internal samples of its window (the ADIS decimation filter)
/// and adds the error model, with noise of the statistics the datasheet gives:
///  y = sat(quant(M·x + b_turn_on + b_instability(t) + b_rrw(t) + w)),
///  M = I + scale factors + misalignments; b_instability is a sum of three
///  first-order Gauss–Markov processes (τ = 10, 100, 1000 s) whose weight is set
///  so that the analytic Allan minimum equals the datasheet's in-run bias
///  stability (over τ ≤ kCalibrationMaxTau_s); w is white with the datasheet's ARW/VRW density.
/// The truth is that of the case's origin (X_BU's translation is for whoever
/// computes it); X_BU's rotation turns it into the case's axes.
class Imu {
 public:
  Imu(const ImuConfig& config, core::RandomStream rng);

  int decimation() const { return decimation_; }
  core::Time output_period() const { return period_; }
  double output_rate_hz() const;

  /// The sample whose window ends at t_end, reading the truth at the internal rate.
  ImuReading Sample(core::Time t_end, const std::function<ImuKinematics(core::Time)>& truth);

 private:
  struct TriadState {
    Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
    Eigen::Vector3d turn_on = Eigen::Vector3d::Zero();
    std::array<Eigen::Vector3d, 3> markov{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    Eigen::Vector3d random_walk = Eigen::Vector3d::Zero();
    double markov_sigma = 0.0;  // stationary σ of each Gauss–Markov component
  };
  void InitTriad(const TriadErrors& e, TriadState& s);
  Eigen::Vector3d Corrupt(const Eigen::Vector3d& x, const TriadErrors& e, TriadState& s, bool* saturated);

  ImuConfig config_;
  core::RandomStream rng_;
  int decimation_;
  core::Time period_;
  TriadState gyro_, accel_;
};

/// Correlation times of the bias-instability Gauss–Markov components [s].
constexpr std::array<double, 3> kBiasMarkovTimes{10.0, 100.0, 1000.0};
/// The datasheet minimum is matched over τ ≤ this: what a characterisation of a
/// few hours sees (IEEE Std 952 trusts τ up to a tenth of the record). Beyond
/// it the sum of Gauss–Markov processes falls off before the rate random walk
/// rises, so a global minimum would sit below anything a datasheet measures.
constexpr double kCalibrationMaxTau_s = 1000.0;

/// Analytic Allan variance of the error model at averaging time τ (white noise,
/// the Gauss–Markov sum with component σ, rate random walk); used to calibrate
/// the model and by its tests.
double ModelAllanVariance(const TriadErrors& e, double markov_sigma, double tau_s);

/// The Gauss–Markov σ that puts the model's Allan-deviation minimum over
/// τ ≤ kCalibrationMaxTau_s at e.bias_instability.
double CalibratedMarkovSigma(const TriadErrors& e);

}  // namespace marssim::sensors
