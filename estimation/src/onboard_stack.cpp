#include "marssim/estimation/onboard_stack.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "marssim/core/atmosphere.hpp"
#include "marssim/core/chi_square.hpp"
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

/// The noise of a ground vehicle's body velocity (x, y, z) at the filter's
/// current yaw rate: `forward_mps` along x (odometry), the NHC's across, both
/// widened by the skid of a turn.
Eigen::Vector3d GroundVelocitySigmas(const NavigationFilter& f, const StackConfig& c, double forward_mps) {
  const double skid = c.skid_sigma_m * std::abs(BodyAngularRate(f, c.mounting).z());
  return {std::hypot(forward_mps, skid), std::hypot(c.nhc_sigma_mps, skid), c.nhc_sigma_mps};
}

}  // namespace

void StackConfig::Validate() const {
  Require(planet != nullptr, "no planet");
  Require(imu_period_s > 0.0 && std::isfinite(imu_period_s), "imu_period_s must be positive");
  Require(alignment_s >= kLevellingS && std::isfinite(alignment_s), "alignment_s must be at least 1 s (the levelling)");
  for (const double s : {uncertainty.position_m.x(), uncertainty.position_m.y(), uncertainty.position_m.z(),
                         uncertainty.velocity_mps, uncertainty.heading_rad, uncertainty.baro_bias_m, nhc_sigma_mps,
                         baro_sigma_m, baro_bias_walk, skid_sigma_m}) {
    Require(s >= 0.0 && std::isfinite(s), "uncertainties and noise figures must be finite and not negative");
  }
  Require(nhc_sigma_mps > 0.0 || !ground_vehicle, "nhc_sigma_mps must be positive on a ground vehicle");
  if (wheels) {
    Require(ground_vehicle, "wheel encoders on a vehicle that is not a ground vehicle");
    Require(wheels->counts_per_revolution > 0, "wheel counts_per_revolution must be positive");
    Require(wheels->wheel_radius_m > 0.0 && std::isfinite(wheels->wheel_radius_m), "wheel_radius_m must be positive");
    Require(odometry_sigma_mps > 0.0 && std::isfinite(odometry_sigma_mps), "odometry_sigma_mps must be positive");
    Require(odometry_slip >= 0.0 && std::isfinite(odometry_slip), "odometry_slip must be finite and not negative");
  }
  if (laser_odometry) {
    Require(!lasers.empty(), "laser odometry on a vehicle without a laser");
    laser_odometry->Validate();
  }
  if (prior_matching) {
    Require(!lasers.empty(), "prior matching on a vehicle without a laser");
    Require(prior != nullptr, "prior matching without a prior map");
    prior_matching->Validate();
    prior->Validate();
  }
}

OnboardStack::OnboardStack(const StackConfig& config, SolutionSink on_solution, ScanPlacer::Sink on_scan)
    : config_(config),
      gravity_(ValidatedPlanet(config), config.latitude_rad, config.origin_elevation_m),
      on_solution_(std::move(on_solution)) {
  on_scan_ = std::move(on_scan);
  if (config_.laser_odometry) odometry_.emplace(*config_.laser_odometry);
  if (config_.prior_matching) prior_matcher_.emplace(*config_.prior_matching, config_.prior);
  if (on_scan_ || odometry_ || prior_matcher_) placer_.emplace(config.lasers, [this](PlacedScan&& p) { OnPlaced(std::move(p)); });
}

void OnboardStack::OnPlaced(PlacedScan&& scan) {
  if (odometry_) {
    const Eigen::Isometry3d X_KN = fusion_ ? fusion_->filter().X_NK().inverse() : Eigen::Isometry3d::Identity();
    if (std::optional<SweepFix> fix = odometry_->AddScan(scan, X_KN)) {
      Fuse(*fix);
      if (!fix->first && fix->registration.constrained() > 0 && !fix->fused) odometry_->Refuse();
      if (on_sweep_) on_sweep_(*fix);
    }
  }
  if (prior_matcher_) {
    // The search spans the filter's horizontal uncertainty.
    const auto sigma = [this] {
      return fusion_ ? std::sqrt(fusion_->filter().covariance().block<2, 2>(0, 0).diagonal().maxCoeff())
                     : config_.uncertainty.position_m.head<2>().maxCoeff();
    };
    if (std::optional<PriorFix> fix = prior_matcher_->AddScan(scan, sigma)) {
      FusePrior(*fix);
      if (on_prior_) on_prior_(*fix);
    }
  }
  if (on_scan_) on_scan_(std::move(scan));
}

void OnboardStack::FusePrior(PriorFix& fix) {
  if (!fusion_ || fix.basis.cols() == 0) return;
  const ImuMounting mounting = config_.mounting;
  const double gate = core::ChiSquareQuantile(config_.prior_matching->gate_probability, static_cast<int>(fix.basis.cols()));
  const auto nis = std::make_shared<double>(std::numeric_limits<double>::quiet_NaN());
  const bool on_time = fusion_->Measure(fix.stamp, [=, X = fix.X_NB_measured, c = fix.center, B = fix.basis, C = fix.covariance,
                                                     S = fix.velocity_sensitivity](NavigationFilter& f) {
    *nis = PriorRegistration(f, mounting, X, c, B, C, gate, S);
  });
  fix.nis = *nis;
  fix.fused = on_time && *nis <= gate;
}

void OnboardStack::Fuse(SweepFix& fix) {
  if (!fusion_) return;
  if (fix.first) {
    fusion_->Measure(fix.stamp, [](NavigationFilter& f) { f.AnchorMap(); });
    return;
  }
  const Registration& r = fix.registration;
  if (r.constrained() == 0) return;
  // What laying down this sweep's new terrain cost the map, then the fix. The
  // map bends where it grows, about the sweep's centre c: a change [t; ω]
  // there is ζ = [t + c×ω; ω] in ζ's form about O.
  const LaserOdometryConfig& lo = *config_.laser_odometry;
  const Eigen::Vector3d center = fix.X_KB_placed.translation();  // where the registration linearised
  Eigen::Matrix<double, 6, 1> q;
  q << Eigen::Vector3d::Constant(lo.map_drift_m * lo.map_drift_m), Eigen::Vector3d::Constant(lo.map_drift_rad * lo.map_drift_rad);
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Identity();
  M.block<3, 3>(0, 3) = Skew(center);
  const Eigen::Matrix<double, 6, 6> Q = M * (q * fix.travelled_m).asDiagonal() * M.transpose();
  const ImuMounting mounting = config_.mounting;
  const Eigen::Isometry3d X_KB = fix.X_KB();
  const double gate = core::ChiSquareQuantile(lo.gate_probability, r.constrained());
  // Measure applies the fix at once (and again on any later replay): what it
  // made of it then is the sweep's record.
  const auto nis = std::make_shared<double>(std::numeric_limits<double>::quiet_NaN());
  const bool on_time = fusion_->Measure(fix.stamp, [=](NavigationFilter& f) {
    if (!f.anchored()) return;
    f.DiffuseAnchor(Q);
    *nis = MapRegistration(f, mounting, X_KB, center, r.basis, r.covariance, gate);
  });
  fix.nis = *nis;
  fix.fused = on_time && *nis <= gate;
}

OnboardStack::~OnboardStack() = default;

const NavigationFilter* OnboardStack::filter() const { return fusion_ ? &fusion_->filter() : nullptr; }

void OnboardStack::Consume(const comm::Delivery& d) {
  if (const auto* imu = std::get_if<comm::ImuSample>(&d.message)) OnImu(*imu);
  if (const auto* baro = std::get_if<comm::BaroSample>(&d.message)) OnBaro(*baro);
  if (const auto* wheels = std::get_if<comm::WheelEncoderSample>(&d.message)) OnWheels(*wheels);
  if (!placer_ || d.source < comm::kFirstLaserSource) return;
  const std::size_t laser = d.source - comm::kFirstLaserSource;
  if (laser >= config_.lasers.size()) return;  // a laser the stack was not told of
  if (const auto* scan = std::get_if<comm::LaserScan>(&d.message)) placer_->AddScan(laser, *scan);
  if (const auto* sync = std::get_if<comm::TurretSync>(&d.message)) placer_->AddSync(laser, *sync);
}

void OnboardStack::Finish() {
  if (placer_) placer_->Finish();
}

bool OnboardStack::AlignedAt(core::Time stamp) const {
  return samples_ > 0 && core::ToSeconds(stamp - first_stamp_) + config_.imu_period_s >= config_.alignment_s;
}

void OnboardStack::ResetWindow(core::Time start) {
  window_start_ = start;
  gyro_sum_.setZero();
  force_sum_.setZero();
  gyro_sum2_ = force_sum2_ = 0.0;
  window_samples_ = 0;
}

void OnboardStack::OnImu(const comm::ImuSample& m) {
  const double tau = config_.imu_period_s;
  if (samples_++ == 0) {
    first_stamp_ = m.stamp;
    window_start_ = m.stamp - core::FromSeconds(tau);
  }
  gyro_sum_ += m.gyro_radps;
  force_sum_ += m.accel_mps2;
  ++window_samples_;
  if (!fusion_) {
    gyro_sum2_ += m.gyro_radps.squaredNorm();
    force_sum2_ += m.accel_mps2.squaredNorm();
    if (window_samples_ * tau + 0.5 * tau < kLevellingS) return;
    // Level only on a still window (a vehicle settles first); else try the next.
    const double n = window_samples_;
    const double force_spread = std::sqrt(std::max(0.0, force_sum2_ / n - (force_sum_ / n).squaredNorm()) / 3.0);
    const double rate_spread = std::sqrt(std::max(0.0, gyro_sum2_ / n - (gyro_sum_ / n).squaredNorm()) / 3.0);
    if (force_spread > kStillForceSpreadMps2 || rate_spread > kStillRateSpreadRadps) {
      ResetWindow(m.stamp);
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
    NavigationFilter filter(gravity_, config_.imu, prior.state, prior.covariance, config_.baro_bias_walk, prior.gyro_bias,
                            prior.accel_bias);
    fusion_ = std::make_unique<DelayedFusion>(filter, config_.max_delay);
    ResetWindow(m.stamp);
    Emit(m.stamp);
    return;
  }
  fusion_->Propagate(m.stamp, {m.gyro_radps * tau, m.accel_mps2 * tau, tau});
  if (window_samples_ * tau + 0.5 * tau >= kAidPeriodS) {
    const bool aligning = !AlignedAt(m.stamp);
    const Eigen::Vector3d mean_w = gyro_sum_ / window_samples_;
    const double zaru_sigma = config_.imu.gyro_noise_density / std::sqrt(window_samples_ * tau);
    if (aligning) {
      fusion_->Measure(m.stamp, [mean_w, zaru_sigma](NavigationFilter& f) {
        f.Still();
        ZeroVelocity(f, kStillSigmaMps);
        ZeroAngularRate(f, mean_w, zaru_sigma);
      });
    } else if (config_.wheels) {
      // The encoders decide (OnWheels) whether this was a stop; they also carry the NHC.
      still_candidate_ = StillCandidate{window_start_, m.stamp, mean_w, zaru_sigma};
    } else {
      // Without encoders nothing tells a stop: the vehicle is taken to move.
      const StackConfig& c = config_;  // the stack owns the fusion that keeps this update
      fusion_->Measure(m.stamp, [&c](NavigationFilter& f) {
        f.Moving();
        if (!c.ground_vehicle) return;
        BodyVelocity(f, c.mounting, Eigen::Vector3i(0, 1, 1), Eigen::Vector3d::Zero(), GroundVelocitySigmas(f, c, 0.0));
      });
    }
    ResetWindow(m.stamp);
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

void OnboardStack::OnWheels(const comm::WheelEncoderSample& m) {
  if (!config_.wheels) return;
  if (!wheels_last_ || m.counts != wheels_last_->counts) wheels_moved_ = m.stamp;
  wheels_last_ = m;
  if (!fusion_ || !AlignedAt(m.stamp) || !odometry_from_) {
    odometry_from_ = m;
    return;
  }
  // A stop: no wheel turned by a count through a whole IMU window, which the
  // skid-steer's locked wheels hold still (they cannot roll, and it cannot turn).
  if (still_candidate_ && m.stamp >= still_candidate_->end) {
    if (wheels_moved_ <= still_candidate_->start) {
      const StillCandidate c = *still_candidate_;
      fusion_->Measure(c.end, [c](NavigationFilter& f) {
        f.Still();
        ZeroVelocity(f, kStillSigmaMps);
        ZeroAngularRate(f, c.mean_gyro_U, c.zaru_sigma);
      });
    }
    still_candidate_.reset();
  }
  const comm::WheelEncoderSample from = *odometry_from_;
  const double dt = core::ToSeconds(m.stamp - from.stamp);
  if (dt + 1e-9 < kAidPeriodS) return;
  odometry_from_ = m;
  if (m.counts == from.counts) return;  // standing: the stop's updates cover it
  // The wheels' mean travel is the body's forward travel (skid steering turns
  // by the left–right difference); slip makes it a measurement of rotation, not
  // ground speed, so its noise grows with the wheels' mean surface speed.
  double travel = 0.0, surface = 0.0;
  for (int w = 0; w < 4; ++w) {
    const double d = static_cast<double>(m.counts[w] - from.counts[w]) * config_.wheels->metres_per_count();
    travel += 0.25 * d;
    surface += 0.25 * std::abs(d);
  }
  const double speed = travel / dt;
  const double sigma = std::hypot(config_.odometry_sigma_mps, config_.odometry_slip * surface / dt);
  const StackConfig& c = config_;  // the stack owns the fusion that keeps this update
  // The mean speed over the interval is the speed at its middle (to second order).
  fusion_->Measure(from.stamp + (m.stamp - from.stamp) / 2, [speed, sigma, &c](NavigationFilter& f) {
    f.Moving();
    BodyVelocity(f, c.mounting, Eigen::Vector3i(1, 1, 1), Eigen::Vector3d(speed, 0.0, 0.0), GroundVelocitySigmas(f, c, sigma));
  });
}

void OnboardStack::Emit(core::Time stamp) {
  if (!on_solution_ && !placer_) return;
  const NavigationFilter& f = fusion_->filter();
  NavigationSolution s;
  s.stamp = stamp;
  s.X_NB = BodyPose(f, config_.mounting);
  const Eigen::Matrix3d C_NB = s.X_NB.linear();
  s.w_NB_B = BodyAngularRate(f, config_.mounting);
  s.v_NB_N = f.state().v_NU_N - C_NB * s.w_NB_B.cross(config_.mounting.X_BU.translation());
  s.covariance = f.covariance().topLeftCorner<9, 9>();
  s.aligned = AlignedAt(stamp);
  if (placer_) placer_->AddPose(stamp, s.X_NB);
  if (on_solution_) on_solution_(s);
}

}  // namespace marssim::estimation
