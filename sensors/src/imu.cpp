#include "marssim/sensors/imu.hpp"

#include <algorithm>
#include <cmath>

#include "marssim/core/error.hpp"
#include "marssim/core/rotation.hpp"

namespace marssim::sensors {
namespace {

constexpr double kDegPerHour = core::kPi / 180.0 / 3600.0;      // rad/s
constexpr double kDegPerSqrtHour = core::kPi / 180.0 / 60.0;    // rad/√s
constexpr double kMPerSPerSqrtHour = 1.0 / 60.0;                // (m/s)/√s
constexpr double kG = 9.80665;

ImuModel Adis16488() {
  ImuModel m;
  m.name = "adis16488";
  m.gyro.noise_density = 0.26 * kDegPerSqrtHour;
  m.gyro.bias_instability = 5.1 * kDegPerHour;
  m.gyro.turn_on_bias_sigma = core::DegToRad(0.2);
  m.gyro.scale_factor_sigma = 0.005;
  m.gyro.misalignment_sigma = core::DegToRad(0.05);
  m.gyro.range = core::DegToRad(450.0);
  m.gyro.resolution = core::DegToRad(0.02) / 65536.0;  // 32-bit output
  m.accel.noise_density = 0.029 * kMPerSPerSqrtHour;
  m.accel.bias_instability = 0.1e-3 * kG;
  m.accel.turn_on_bias_sigma = 16e-3 * kG;
  m.accel.scale_factor_sigma = 0.005;
  m.accel.misalignment_sigma = core::DegToRad(0.035);
  m.accel.range = 18.0 * kG;
  m.accel.resolution = 0.8e-3 * kG / 65536.0;
  return m;
}

ImuModel Adis16375() {
  ImuModel m = Adis16488();
  m.name = "adis16375";
  m.gyro.noise_density = 0.6 * kDegPerSqrtHour;
  m.gyro.bias_instability = 12.0 * kDegPerHour;
  m.gyro.range = core::DegToRad(300.0);
  m.gyro.resolution = core::DegToRad(0.013108) / 65536.0;
  m.accel.noise_density = 0.11 * kMPerSPerSqrtHour;
  m.accel.bias_instability = 0.13e-3 * kG;
  return m;
}

/// A rate random walk too slow to touch the Allan minimum: it reaches the bias
/// instability only at τ = 2·10⁴ s (the datasheets do not give one).
void AddDefaultRateRandomWalk(TriadErrors& e) { e.rate_random_walk = e.bias_instability * std::sqrt(3.0 / 2e4); }

/// Allan variance of a first-order Gauss–Markov process of variance σ² and
/// correlation time T: (σ²T²/τ²)(2τ/T − 3 + 4e^(−τ/T) − e^(−2τ/T)).
double MarkovAllanVariance(double sigma, double T, double tau) {
  const double x = tau / T;
  return sigma * sigma / (x * x) * (2.0 * x - 3.0 + 4.0 * std::exp(-x) - std::exp(-2.0 * x));
}

}  // namespace

// Bisection on a log τ grid.
double CalibratedMarkovSigma(const TriadErrors& e) {
  if (e.bias_instability <= 0.0) return 0.0;
  auto min_adev = [&](double sigma) {
    double best = INFINITY;
    for (double lt = -1.0; lt <= std::log10(kCalibrationMaxTau_s); lt += 0.01) best = std::min(best, ModelAllanVariance(e, sigma, std::pow(10.0, lt)));
    return std::sqrt(best);
  };
  double lo = 0.0, hi = 10.0 * e.bias_instability;
  if (min_adev(lo) >= e.bias_instability) return 0.0;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (min_adev(mid) < e.bias_instability ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double ModelAllanVariance(const TriadErrors& e, double markov_sigma, double tau) {
  double v = e.noise_density * e.noise_density / tau + e.rate_random_walk * e.rate_random_walk * tau / 3.0;
  for (double T : kBiasMarkovTimes) v += MarkovAllanVariance(markov_sigma, T, tau);
  return v;
}

const std::vector<std::string>& ImuPresetNames() {
  static const std::vector<std::string> names = {"adis16488", "adis16375"};
  return names;
}

const ImuModel& ImuPreset(const std::string& name) {
  static const ImuModel a = [] {
    ImuModel m = Adis16488();
    AddDefaultRateRandomWalk(m.gyro);
    AddDefaultRateRandomWalk(m.accel);
    return m;
  }();
  static const ImuModel b = [] {
    ImuModel m = Adis16375();
    AddDefaultRateRandomWalk(m.gyro);
    AddDefaultRateRandomWalk(m.accel);
    return m;
  }();
  if (name == a.name) return a;
  if (name == b.name) return b;
  throw core::InputError("unknown IMU model '" + name + "': expected adis16488 or adis16375");
}

Imu::Imu(const ImuConfig& config, core::RandomStream rng) : config_(config), rng_(rng) {
  if (!(config_.output_rate_hz > 0.0 && config_.output_rate_hz <= config_.model.internal_rate_hz)) {
    throw core::InputError("IMU output rate must be in (0, " + std::to_string(config_.model.internal_rate_hz) +
                           "] Hz, got " + std::to_string(config_.output_rate_hz));
  }
  decimation_ = std::max(1, static_cast<int>(std::lround(config_.model.internal_rate_hz / config_.output_rate_hz)));
  period_ = core::FromSeconds(decimation_ / config_.model.internal_rate_hz);
  if (config_.errors) {
    InitTriad(config_.model.gyro, gyro_);
    InitTriad(config_.model.accel, accel_);
  }
}

double Imu::output_rate_hz() const { return config_.model.internal_rate_hz / decimation_; }

void Imu::InitTriad(const TriadErrors& e, TriadState& s) {
  for (int i = 0; i < 3; ++i) {
    s.turn_on[i] = e.turn_on_bias_sigma * rng_.Normal();
    s.M(i, i) += e.scale_factor_sigma * rng_.Normal();
    for (int j = 0; j < 3; ++j) {
      if (i != j) s.M(i, j) = e.misalignment_sigma * rng_.Normal();
    }
  }
  s.markov_sigma = CalibratedMarkovSigma(e);
  for (auto& m : s.markov) {
    for (int i = 0; i < 3; ++i) m[i] = s.markov_sigma * rng_.Normal();  // start stationary
  }
}

Eigen::Vector3d Imu::Corrupt(const Eigen::Vector3d& x, const TriadErrors& e, TriadState& s, bool* saturated) {
  const double dt = core::ToSeconds(period_);
  Eigen::Vector3d bias = s.turn_on;
  for (std::size_t k = 0; k < s.markov.size(); ++k) {
    // Exact discretisation: x' = φx + σ√(1−φ²)·n, φ = exp(−dt/T).
    const double phi = std::exp(-dt / kBiasMarkovTimes[k]);
    for (int i = 0; i < 3; ++i) s.markov[k][i] = phi * s.markov[k][i] + s.markov_sigma * std::sqrt(1 - phi * phi) * rng_.Normal();
    bias += s.markov[k];
  }
  for (int i = 0; i < 3; ++i) s.random_walk[i] += e.rate_random_walk * std::sqrt(dt) * rng_.Normal();
  bias += s.random_walk;
  Eigen::Vector3d y = s.M * x + bias;
  // White noise of density N averaged over one output period: σ = N/√dt.
  for (int i = 0; i < 3; ++i) {
    y[i] += e.noise_density / std::sqrt(dt) * rng_.Normal();
    *saturated = *saturated || std::abs(y[i]) >= e.range;
    y[i] = std::clamp(y[i], -e.range, e.range);
    if (e.resolution > 0.0) y[i] = std::round(y[i] / e.resolution) * e.resolution;
  }
  return y;
}

ImuReading Imu::Sample(core::Time t_end, const std::function<ImuKinematics(core::Time)>& truth) {
  const Eigen::Matrix3d R_UB = config_.X_BU.linear().transpose();
  Eigen::Vector3d w_sum = Eigen::Vector3d::Zero(), f_sum = Eigen::Vector3d::Zero();
  for (int k = 0; k < decimation_; ++k) {
    const core::Time t = t_end - core::FromSeconds(k / config_.model.internal_rate_hz);
    const ImuKinematics q = truth(t);
    w_sum += q.w_IB_B;
    f_sum += q.f_U_B;
  }
  ImuReading out;
  out.t_true = t_end;
  out.gyro_radps = R_UB * w_sum / decimation_;
  out.accel_mps2 = R_UB * f_sum / decimation_;
  if (config_.errors) {
    out.gyro_radps = Corrupt(out.gyro_radps, config_.model.gyro, gyro_, &out.gyro_saturated);
    out.accel_mps2 = Corrupt(out.accel_mps2, config_.model.accel, accel_, &out.accel_saturated);
  }
  return out;
}

}  // namespace marssim::sensors
