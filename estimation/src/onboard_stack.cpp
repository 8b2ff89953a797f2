#include "marssim/estimation/onboard_stack.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "marssim/core/atmosphere.hpp"
#include "marssim/core/error.hpp"

namespace marssim::estimation {
namespace {

constexpr double kLevellingS = 1.0;   // the coarse levelling's window
// A window is still when its readings spread less than this (1σ per sample):
// far above the datasheet noise (7 mm/s², 0.06 °/s per ADIS16488 sample at
// 200 Hz), far below a vehicle settling on its wheels or feet.
constexpr double kStillForceSpreadMps2 = 0.05;
constexpr double kStillRateSpreadRadps = 0.01;
constexpr double kAidPeriodS = 0.1;   // ZUPT and ZARU while aligning, NHC after
// A vehicle standing on its wheels or feet: what still moves (servo jitter, wind
// on the mast) in velocity.
constexpr double kStillSigmaMps = 0.001;

void Require(bool ok, const std::string& what) {
  if (!ok) throw core::InputError("navigation: " + what);
}

const core::Planet& ValidatedPlanet(const StackConfig& c) {
  c.Validate();
  return *c.planet;
}

}  // namespace

void StackConfig::Validate() const {
  Require(planet != nullptr, "no planet");
  Require(imu_period_s > 0.0 && std::isfinite(imu_period_s), "imu_period_s must be positive");
  Require(alignment_s >= kLevellingS && std::isfinite(alignment_s), "alignment_s must be at least 1 s (the levelling)");
  for (const double s : {uncertainty.position_m.x(), uncertainty.position_m.y(), uncertainty.position_m.z(),
                         uncertainty.velocity_mps, uncertainty.heading_rad, uncertainty.baro_bias_m, nhc_sigma_mps,
                         baro_sigma_m, baro_bias_walk}) {
    Require(s >= 0.0 && std::isfinite(s), "uncertainties and noise figures must be finite and not negative");
  }
  Require(nhc_sigma_mps > 0.0 || !ground_vehicle, "nhc_sigma_mps must be positive on a ground vehicle");
}

OnboardStack::OnboardStack(const StackConfig& config, SolutionSink on_solution)
    : config_(config),
      gravity_(ValidatedPlanet(config), config.latitude_rad, config.origin_elevation_m),
      on_solution_(std::move(on_solution)) {}

OnboardStack::~OnboardStack() = default;

const NavigationFilter* OnboardStack::filter() const { return fusion_ ? &fusion_->filter() : nullptr; }

void OnboardStack::Consume(const comm::Delivery& d) {
  if (const auto* imu = std::get_if<comm::ImuSample>(&d.message)) OnImu(*imu);
  if (const auto* baro = std::get_if<comm::BaroSample>(&d.message)) OnBaro(*baro);
}

void OnboardStack::OnImu(const comm::ImuSample& m) {
  const double tau = config_.imu_period_s;
  if (samples_++ == 0) first_stamp_ = m.stamp;
  gyro_sum_ += m.gyro_radps;
  force_sum_ += m.accel_mps2;
  ++window_samples_;
  const double since_start = core::ToSeconds(m.stamp - first_stamp_) + tau;
  if (!fusion_) {
    gyro_sum2_ += m.gyro_radps.squaredNorm();
    force_sum2_ += m.accel_mps2.squaredNorm();
    if (window_samples_ * tau + 0.5 * tau < kLevellingS) return;
    // Level only on a still window (a vehicle settles first); else try the next.
    const double n = window_samples_;
    const double force_spread = std::sqrt(std::max(0.0, force_sum2_ / n - (force_sum_ / n).squaredNorm()) / 3.0);
    const double rate_spread = std::sqrt(std::max(0.0, gyro_sum2_ / n - (gyro_sum_ / n).squaredNorm()) / 3.0);
    gyro_sum2_ = force_sum2_ = 0.0;
    if (force_spread > kStillForceSpreadMps2 || rate_spread > kStillRateSpreadRadps) {
      gyro_sum_.setZero();
      force_sum_.setZero();
      window_samples_ = 0;
      return;
    }
    // The levelled start: the body origin where the scene says, heading as it
    // says. CoarseAlignment levels U at a heading of its own; turning that about
    // N's vertical gives the body the scene's heading, and the planet's rotation
    // seen at the turned attitude gives the gyro biases.
    const Eigen::Vector3d mean_w = gyro_sum_ / window_samples_, mean_f = force_sum_ / window_samples_;
    const Eigen::Matrix3d& R_BU = config_.mounting.X_BU.linear();
    AlignmentPrior prior = CoarseAlignment(mean_w, mean_f, window_samples_ * tau, 0.0, Eigen::Vector3d::Zero(),
                                           config_.uncertainty, config_.imu, gravity_);
    const Eigen::Matrix3d C_NB0 = prior.state.q_NU.toRotationMatrix() * R_BU.transpose();
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd(config_.start_heading_rad - std::atan2(C_NB0(1, 0), C_NB0(0, 0)), Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
    const Eigen::Matrix3d C_NU = turn * prior.state.q_NU.toRotationMatrix();
    prior.state.q_NU = Eigen::Quaterniond(C_NU);
    prior.state.p_OU_N = config_.start_p_OB_N + C_NU * R_BU.transpose() * config_.mounting.X_BU.translation();
    prior.gyro_bias = mean_w - C_NU.transpose() * gravity_.w_IN_N();
    NavigationFilter filter(gravity_, config_.imu, prior.state, prior.covariance, config_.baro_bias_walk, prior.gyro_bias);
    fusion_ = std::make_unique<DelayedFusion>(filter, config_.max_delay);
    gyro_sum_.setZero();
    force_sum_.setZero();
    window_samples_ = 0;
    Emit(m.stamp);
    return;
  }
  fusion_->Propagate(m.stamp, {m.gyro_radps * tau, m.accel_mps2 * tau, tau});
  if (window_samples_ * tau + 0.5 * tau >= kAidPeriodS) {
    const bool aligning = since_start < config_.alignment_s;
    const Eigen::Vector3d mean_w = gyro_sum_ / window_samples_;
    const double zaru_sigma = config_.imu.gyro_noise_density / std::sqrt(window_samples_ * tau);
    const ImuMounting mounting = config_.mounting;
    const double nhc = config_.nhc_sigma_mps;
    if (aligning) {
      fusion_->Measure(m.stamp, [mean_w, zaru_sigma](NavigationFilter& f) {
        ZeroVelocity(f, kStillSigmaMps);
        ZeroAngularRate(f, mean_w, zaru_sigma);
      });
    } else if (config_.ground_vehicle) {
      fusion_->Measure(m.stamp, [mounting, nhc](NavigationFilter& f) {
        BodyVelocity(f, mounting, Eigen::Vector3i(0, 1, 1), Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(nhc));
      });
    }
    gyro_sum_.setZero();
    force_sum_.setZero();
    window_samples_ = 0;
  }
  Emit(m.stamp);
}

void OnboardStack::OnBaro(const comm::BaroSample& m) {
  if (!fusion_ || config_.baro_sigma_m <= 0.0) return;
  // Pressure to altitude above the datum by the planet's law (paper eq. 1 on Mars).
  const double altitude = core::AltitudeFromPressure(*config_.planet, m.pressure_pa);
  if (!std::isfinite(altitude)) return;
  const ImuMounting mounting = config_.mounting;
  const double sigma = config_.baro_sigma_m, origin = config_.origin_elevation_m;
  fusion_->Measure(m.stamp, [=](NavigationFilter& f) { BaroAltitude(f, mounting, altitude, sigma, origin); });
}

void OnboardStack::Emit(core::Time stamp) {
  if (!on_solution_) return;
  const NavigationFilter& f = fusion_->filter();
  NavigationSolution s;
  s.stamp = stamp;
  s.X_NB = BodyPose(f, config_.mounting);
  const Eigen::Matrix3d C_NB = s.X_NB.linear();
  const Eigen::Vector3d w_NB_B = config_.mounting.X_BU.linear() * f.angular_rate_U() - C_NB.transpose() * gravity_.w_IN_N();
  s.v_NB_N = f.state().v_NU_N - C_NB * w_NB_B.cross(config_.mounting.X_BU.translation());
  s.covariance = f.covariance().topLeftCorner<9, 9>();
  s.aligned = core::ToSeconds(stamp - first_stamp_) + config_.imu_period_s >= config_.alignment_s;
  on_solution_(s);
}

}  // namespace marssim::estimation
