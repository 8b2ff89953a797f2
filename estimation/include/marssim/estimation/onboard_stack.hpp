#pragma once
// One vehicle's on-board navigation: fed only comm messages through the
// message-sink seam, it aligns on the ground, then runs the INS and its filter
// with the aids the vehicle has. It never sees the simulator's truth.
#include <Eigen/Geometry>

#include <functional>
#include <memory>
#include <optional>

#include "marssim/comm/message_sink.hpp"
#include "marssim/comm/wheel_odometry_geometry.hpp"
#include "marssim/core/planet.hpp"
#include "marssim/estimation/alignment.hpp"
#include "marssim/estimation/delayed_fusion.hpp"
#include "marssim/estimation/laser_odometry.hpp"
#include "marssim/estimation/navigation_aids.hpp"
#include "marssim/estimation/prior_matching.hpp"
#include "marssim/estimation/scan_placer.hpp"

namespace marssim::estimation {

/// What a vehicle's navigation knows of itself and of where it starts: its
/// hardware description and datasheet figures, and the landing site's pose.
struct StackConfig {
  const core::Planet* planet = nullptr;    // its gravity and rotation, its pressure–altitude law
  double latitude_rad = 0.0;               // of the scene origin O
  double origin_elevation_m = 0.0;         // of O above the datum
  ImuNoiseFigures imu;
  ImuMounting mounting;
  double imu_period_s = 0.0;               // the IMU's nominal output interval
  Eigen::Vector3d start_p_OB_N = Eigen::Vector3d::Zero();  // the body origin's known start
  double start_heading_rad = 0.0;          // from north toward east
  InitialUncertainty uncertainty;
  double alignment_s = 10.0;               // standing still at the start; its first still second levels
  bool ground_vehicle = true;              // non-holonomic constraints once aligned
  double nhc_sigma_mps = 0.05;             // what skid and bounce leave of "no sideways, no vertical"
  /// What a skid-steer turn adds to the forward and sideways noise, per rad/s of
  /// yaw rate: the turn's instantaneous centre of rotation wanders off the body
  /// origin along x (Mandow et al. 2007, the ICR kinematics of skid steering), so
  /// v_y = −ω_z·x_ICR, and the wheels slip unevenly.
  double skid_sigma_m = 0.15;
  /// A UGV's wheel encoders: its forward speed from the wheels' mean rotation,
  /// and its stops (no wheel turns) for zero-velocity and zero-rate updates.
  std::optional<comm::WheelOdometryGeometry> wheels;
  double odometry_sigma_mps = 0.01;        // the forward speed's noise floor
  double odometry_slip = 0.05;             // and its part that grows with the wheels' mean surface speed
  double baro_sigma_m = 0.0;               // one reading's altitude noise; 0: no barometer
  double baro_bias_walk = 0.0;             // [m/√s]
  core::Time max_delay = core::FromSeconds(10.0);  // how late an aid may arrive
  std::vector<PlacedLaser> lasers;                 // laser k, for placing its scans
  /// Laser odometry against the vehicle's own map (none: the lasers do not aid).
  std::optional<LaserOdometryConfig> laser_odometry;
  /// An orbital prior map of the area, and how the vehicle matches its scans
  /// against it for absolute fixes (none: no prior matching).
  std::shared_ptr<const ElevationPrior> prior;
  std::optional<PriorMatchingConfig> prior_matching;
  void Validate() const;                   // core::InputError naming the field
};

/// The navigation solution at one IMU stamp: the body pose and velocity the
/// vehicle believes, in N, with the covariance of [δp, δv, ψ] (ψ in the IMU's axes).
struct NavigationSolution {
  core::Time stamp = 0;
  Eigen::Isometry3d X_NB = Eigen::Isometry3d::Identity();
  Eigen::Vector3d v_NB_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_NB_B = Eigen::Vector3d::Zero();  // the body's bias-corrected turn rate, for a controller
  Eigen::Matrix<double, 9, 9> covariance = Eigen::Matrix<double, 9, 9>::Zero();
  bool aligned = false;  // false while it stands still aligning
};

class OnboardStack : public comm::MessageSink {
 public:
  using SolutionSink = std::function<void(const NavigationSolution&)>;
  using SweepSink = std::function<void(const SweepFix&)>;
  using PriorSink = std::function<void(const PriorFix&)>;
  /// `on_solution` hears the solution after every IMU sample from the levelling
  /// on; `on_scan` (optional) every laser scan once the solutions cover it,
  /// placed on them (ScanPlacer).
  OnboardStack(const StackConfig& config, SolutionSink on_solution, ScanPlacer::Sink on_scan = nullptr);
  ~OnboardStack() override;
  void Consume(const comm::Delivery& delivery) override;
  /// The filter once a still second has levelled it (null before).
  const NavigationFilter* filter() const;
  /// The end of the messages: hands on the scans still waiting for solutions, unplaced.
  void Finish();
  /// Hears every laser-odometry sweep once it is registered (its status, its fix).
  void SetSweepSink(SweepSink sink) { on_sweep_ = std::move(sink); }
  /// Hears every prior-map match once it is offered to the filter.
  void SetPriorSink(PriorSink sink) { on_prior_ = std::move(sink); }

 private:
  void OnImu(const comm::ImuSample& m);
  void OnBaro(const comm::BaroSample& m);
  void OnWheels(const comm::WheelEncoderSample& m);
  /// Empties the IMU window, which begins anew at `start`.
  void ResetWindow(core::Time start);
  /// Whether the alignment is over at `stamp` (its time counts from the first IMU sample's interval).
  bool AlignedAt(core::Time stamp) const;
  void Emit(core::Time stamp);
  /// A scan the placer placed: to the laser odometry, then to the caller.
  void OnPlaced(PlacedScan&& scan);
  /// Offers a sweep's fix to the filter and records what it made of it.
  void Fuse(SweepFix& fix);
  /// Offers a prior-map fix to the filter and records what it made of it.
  void FusePrior(PriorFix& fix);

  StackConfig config_;
  core::LocalGravity gravity_;
  SolutionSink on_solution_;
  std::unique_ptr<DelayedFusion> fusion_;
  std::optional<ScanPlacer> placer_;
  ScanPlacer::Sink on_scan_;
  std::optional<LaserOdometry> odometry_;
  SweepSink on_sweep_;
  std::optional<PriorMatcher> prior_matcher_;
  PriorSink on_prior_;
  core::Time first_stamp_ = 0;
  int samples_ = 0;
  Eigen::Vector3d gyro_sum_ = Eigen::Vector3d::Zero(), force_sum_ = Eigen::Vector3d::Zero();
  double gyro_sum2_ = 0.0, force_sum2_ = 0.0;  // of the levelling window, for its stillness
  int window_samples_ = 0;
  core::Time window_start_ = 0;               // the IMU aid window's first interval begins here
  /// An IMU aid window after alignment, waiting for the encoders to say
  /// whether the vehicle stood still through it.
  struct StillCandidate {
    core::Time start, end;
    Eigen::Vector3d mean_gyro_U;
    double zaru_sigma;
  };
  std::optional<StillCandidate> still_candidate_;
  std::optional<comm::WheelEncoderSample> wheels_last_, odometry_from_;
  core::Time wheels_moved_ = 0;               // stamp of the newest encoder sample whose counts had changed
};

}  // namespace marssim::estimation
