#include "onboard_navigation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "marssim/core/atmosphere.hpp"
#include "marssim/core/error.hpp"
#include "marssim/core/rotation.hpp"
#include "marssim/vehicles/ground_contact.hpp"
#include "marssim/vehicles/mission.hpp"

namespace marssim::app {
namespace {

/// The start pose X_NB the fleet gives the vehicle: settled on the DEM under its
/// first mission waypoint, from the scene alone.
Eigen::Isometry3d StartPose(const World& w, const vehicles::VehicleSpec& spec) {
  const vehicles::TerrainSurface ground(*w.grid, w.frame);
  const Eigen::Isometry3d X_WB = spec.is_ugv()
                                     ? vehicles::UgvStartPose(ground, spec, std::get<vehicles::UgvParams>(spec.params))
                                     : vehicles::QuadrotorStartPose(ground, spec, std::get<vehicles::QuadrotorParams>(spec.params));
  Eigen::Isometry3d X_NB = Eigen::Isometry3d::Identity();
  X_NB.linear() = core::MapFrame::R_NM() * X_WB.linear();
  X_NB.translation() = core::MapFrame::R_NM() * X_WB.translation();
  return X_NB;
}

}  // namespace

estimation::ImuNoiseFigures DatasheetFigures(const sensors::ImuModel& m) {
  estimation::ImuNoiseFigures f;
  f.gyro_noise_density = m.gyro.noise_density;
  f.accel_noise_density = m.accel.noise_density;
  f.gyro_bias_instability = m.gyro.bias_instability;
  f.accel_bias_instability = m.accel.bias_instability;
  f.gyro_turn_on_bias = m.gyro.turn_on_bias_sigma;
  f.accel_turn_on_bias = m.accel.turn_on_bias_sigma;
  f.gyro_scale_factor = m.gyro.scale_factor_sigma;
  return f;
}

estimation::StackConfig StackConfigFor(const World& w, std::size_t v) {
  const VehicleModel& m = w.vehicles.at(v);
  const VehicleConfig& c = w.config.vehicles.at(v);
  if (!c.navigation || !m.imu || !m.mission) throw std::logic_error("StackConfigFor: a vehicle without navigation");
  estimation::StackConfig s;
  s.planet = w.planet;
  s.latitude_rad = w.latitude_rad;
  s.origin_elevation_m = w.frame.origin_M().z();
  s.imu = DatasheetFigures(m.imu->model);
  if (!c.navigation->estimate_gyro_scale) s.imu.gyro_scale_factor = 0.0;  // the states stay at zero
  s.mounting.X_BU = m.imu->X_BU;
  // The output is the internal rate decimated by D = round(internal / output) (sensors/imu.hpp).
  const double internal = m.imu->model.internal_rate_hz;
  s.imu_period_s = std::round(internal / m.imu->output_rate_hz) / internal;
  const Eigen::Isometry3d X_NB = StartPose(w, *m.mission);
  s.start_p_OB_N = X_NB.translation();
  s.start_heading_rad = core::YawPitchRollFromRotation(X_NB.linear())[0];
  s.uncertainty.position_m = Eigen::Vector3d::Constant(c.navigation->position_sigma_m);
  s.uncertainty.heading_rad = core::DegToRad(c.navigation->heading_sigma_deg);
  s.alignment_s = c.navigation->alignment_s;
  s.ground_vehicle = m.mission->is_ugv();
  for (const LaserInstance& l : m.lasers) s.lasers.push_back({l.mount.geometry(), l.cloud_echoes});
  s.laser_odometry = c.navigation->laser_odometry;
  s.prior_matching = c.navigation->prior_matching;
  if (s.prior_matching) s.prior = w.prior_N;
  if (m.wheel_encoders) {
    s.wheels = comm::WheelOdometryGeometry{std::get<vehicles::UgvParams>(m.mission->params).wheel_radius_m,
                                           m.wheel_encoders->counts_per_revolution};
  }
  if (m.barometer) {
    // The datasheet's pressure noise and drift as altitude: dh = dp / (ρ·g), at the origin.
    const double rho_g = core::Atmosphere(*w.planet, s.origin_elevation_m).density_kgpm3 * GravityOf(w).g_N(Eigen::Vector3d::Zero()).norm();
    s.baro_sigma_m = m.barometer->noise_sigma_pa / rho_g;
    s.baro_bias_walk = m.barometer->drift_pa_per_sqrt_s / rho_g;
  }
  try {
    s.Validate();
  } catch (const core::InputError& e) {
    throw core::InputError("vehicle '" + m.name + "': navigation: " + e.what());
  }
  return s;
}

OnboardNavigation::OnboardNavigation(const World& w, std::size_t v, const std::string& out, Placement placement) : w_(w) {
  const std::string& name = w.vehicles[v].name;
  if (!out.empty()) {
    tum_.emplace(out + "/trajectories/" + name + "_estimate.tum", w.frame);
    csv_path_ = out + "/estimates/" + name + ".csv";
    csv_ = CreateOutputFile(csv_path_);
    std::fprintf(csv_.get(),
                 "t_true_s,stamp_s,x_m,y_m,z_m,v_north_mps,v_east_mps,v_down_mps,roll_deg,pitch_deg,yaw_deg,"
                 "sigma_north_m,sigma_east_m,sigma_down_m,sigma_v_north_mps,sigma_v_east_mps,sigma_v_down_mps,"
                 "sigma_tilt_x_deg,sigma_tilt_y_deg,sigma_tilt_z_deg,aligned\n");
    // The evaluator's, per epoch, when there is truth to score against: what
    // a sweep averages across its seeds (docs/outputs.md).
    nees_path_ = out + "/estimates/" + name + "_nees.csv";
    evaluator_.SetEpochSink([this](core::Time t, const Eigen::Vector3d& n) {
      if (!nees_) {
        nees_ = CreateOutputFile(nees_path_);
        std::fprintf(nees_.get(), "t_true_s,position_nees,velocity_nees,attitude_nees\n");
      }
      std::fprintf(nees_.get(), "%.9f,%.6g,%.6g,%.6g\n", core::ToSeconds(t), n.x(), n.y(), n.z());
    });
  }
  const estimation::StackConfig config = StackConfigFor(w, v);
  start_X_NB_ = Eigen::Isometry3d::Identity();
  start_X_NB_.linear() = core::RotationFromYawPitchRoll(config.start_heading_rad, 0.0, 0.0);
  start_X_NB_.translation() = config.start_p_OB_N;
  C_BU_ = config.mounting.X_BU.linear();
  estimation::ScanPlacer::Sink on_scan;  // none when the vehicle's maps are placed on truth
  if (placement == Placement::kAlways || w.config.vehicles[v].navigation->map_on_estimate) {
    on_scan = [this](estimation::PlacedScan&& p) { placed_.push_back(std::move(p)); };
  }
  stack_ = std::make_unique<estimation::OnboardStack>(
      config, [this](const estimation::NavigationSolution& s) { OnSolution(s); }, std::move(on_scan));
  if (!out.empty() && config.laser_odometry) {
    sweeps_path_ = out + "/estimates/" + name + "_sweeps.csv";
    sweeps_ = CreateOutputFile(sweeps_path_);
    std::fprintf(sweeps_.get(),
                 "stamp_s,points,registered,partners,iterations,converged,rms_m,constrained,"
                 "dx_m,dy_m,dz_m,droll_deg,dpitch_deg,dyaw_deg,normal_rms_1,normal_rms_2,normal_rms_3,normal_rms_4,"
                 "normal_rms_5,normal_rms_6,travelled_m,nis,fused,status\n");
    stack_->SetSweepSink([this](const estimation::SweepFix& fix) { WriteSweep(fix); });
  }
  if (!out.empty() && config.prior_matching) {
    prior_path_ = out + "/estimates/" + name + "_prior.csv";
    prior_ = CreateOutputFile(prior_path_);
    std::fprintf(prior_.get(),
                 "stamp_s,cells,coarse_north_m,coarse_east_m,partners,iterations,converged,rms_m,constrained,"
                 "d_north_m,d_east_m,d_down_m,d_tilt_north_deg,d_tilt_east_deg,d_yaw_deg,sigma_north_m,sigma_east_m,"
                 "sigma_down_m,sigma_tilt_north_deg,sigma_tilt_east_deg,sigma_yaw_deg,nis,fused,status\n");
    stack_->SetPriorSink([this](const estimation::PriorFix& fix) { WritePriorFix(fix); });
  }
}

void OnboardNavigation::WritePriorFix(const estimation::PriorFix& f) {
  const estimation::Registration& r = f.registration;
  std::fprintf(prior_.get(), "%.9f,%d,%.3f,%.3f,%d,%d,%d,%.6f,%d", core::ToSeconds(f.stamp), f.cells, f.coarse_m.x(), f.coarse_m.y(),
               r.partners, r.iterations, r.converged ? 1 : 0, r.rms_m, static_cast<int>(f.basis.cols()));
  // The fix's change to the placed pose: north, east and down, the rotation
  // about N's north and east axes (the tilt) and the yaw; then the σ along each.
  const Eigen::Vector3d d = f.X_NB_measured.translation() - f.X_NB_placed.translation();
  const Eigen::Matrix3d R = f.X_NB_measured.linear() * f.X_NB_placed.linear().transpose();
  const Eigen::AngleAxisd turn(R);
  const Eigen::Vector3d w = turn.angle() * turn.axis();
  const double yaw = core::YawPitchRollFromRotation(R)[0];
  const bool fix = f.basis.cols() > 0;
  for (const double x : {d.x(), d.y(), d.z(), core::RadToDeg(w.x()), core::RadToDeg(w.y()), core::RadToDeg(yaw)}) {
    std::fprintf(prior_.get(), ",%.6f", fix ? x : 0.0);
  }
  // δ's covariance in the fused directions: z = Bᵀ·δ, so δ = B·(BᵀB)⁻¹·z (B's
  // columns are orthonormal only in the registration's scaled space).
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(6, 6);
  if (fix) {
    const Eigen::MatrixXd Z = f.basis * (f.basis.transpose() * f.basis).inverse();
    P = Z * f.covariance * Z.transpose();
  }
  for (int k = 0; k < 6; ++k) std::fprintf(prior_.get(), ",%.6f", k < 3 ? std::sqrt(P(k, k)) : core::RadToDeg(std::sqrt(P(k, k))));
  std::fprintf(prior_.get(), ",%.6g,%d,\"%s\"\n", f.nis, f.fused ? 1 : 0, f.status.c_str());
}

void OnboardNavigation::WriteSweep(const estimation::SweepFix& f) {
  const estimation::Registration& r = f.registration;
  std::fprintf(sweeps_.get(), "%.9f,%zu,%zu,%d,%d,%d,%.6f,%d", core::ToSeconds(f.stamp), f.points, f.registered, r.partners,
               r.iterations, r.converged ? 1 : 0, r.rms_m, r.constrained());
  // The correction δ = [t; ω] about the sweep's centre, in N (north, east, down; about those axes).
  for (int i = 0; i < 6; ++i) std::fprintf(sweeps_.get(), ",%.6f", i < 3 ? r.delta(i) : core::RadToDeg(r.delta(i)));
  for (int i = 0; i < 6; ++i) std::fprintf(sweeps_.get(), ",%.4f", r.normal_rms(i));
  std::fprintf(sweeps_.get(), ",%.6f,%.6g,%d,\"%s\"\n", f.travelled_m, f.nis, f.fused ? 1 : 0,
               f.first ? "first" : r.Status().c_str());
}

OnboardNavigation::~OnboardNavigation() = default;

comm::MessageSink& OnboardNavigation::stack() { return *stack_; }

vehicles::FollowedState OnboardNavigation::Followed(core::Time now) const {
  Eigen::Isometry3d X_NB = start_X_NB_;
  Eigen::Vector3d v_NB_N = Eigen::Vector3d::Zero(), w_NB_B = Eigen::Vector3d::Zero();
  if (latest_) {
    X_NB = latest_->X_NB;
    v_NB_N = latest_->v_NB_N;
    w_NB_B = latest_->w_NB_B;
    X_NB.translation() += v_NB_N * core::ToSeconds(now - latest_->stamp);
  }
  // N and W are the same local frame at O, NED and ENU (core/frames.hpp).
  const Eigen::Matrix3d R_WN = core::MapFrame::R_NM().transpose();
  vehicles::FollowedState f;
  f.X_WB.linear() = R_WN * X_NB.linear();
  f.X_WB.translation() = R_WN * X_NB.translation();
  f.v_WB_W = R_WN * v_NB_N;
  f.w_WB_W = f.X_WB.linear() * w_NB_B;
  return f;
}

void OnboardNavigation::OnSolution(const estimation::NavigationSolution& s) {
  latest_ = s;
  // The filter's attitude error is about the IMU's axes; the evaluator's about B's.
  if (t_true_) {
    ScoredEstimate scored{*t_true_, s.X_NB, s.v_NB_N, s.covariance};
    scored.P.bottomRightCorner<3, 3>() = C_BU_ * s.covariance.bottomRightCorner<3, 3>() * C_BU_.transpose();
    evaluator_.AddEstimate(scored);
  }
  if (!csv_) return;
  tum_->Write({t_true_.value_or(s.stamp), s.X_NB});
  if (t_true_) std::fprintf(csv_.get(), "%.9f", core::ToSeconds(*t_true_));
  const Eigen::Vector3d p_M = w_.frame.ToMap(s.X_NB.translation());
  const Eigen::Vector3d ypr = core::YawPitchRollFromRotation(s.X_NB.linear());
  std::fprintf(csv_.get(), ",%.9f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f",
               core::ToSeconds(s.stamp), p_M.x(), p_M.y(), p_M.z(), s.v_NB_N.x(), s.v_NB_N.y(), s.v_NB_N.z(),
               core::RadToDeg(ypr[2]), core::RadToDeg(ypr[1]), core::RadToDeg(ypr[0]));
  for (int i = 0; i < 9; ++i) {
    const double sigma = std::sqrt(std::max(0.0, s.covariance(i, i)));
    std::fprintf(csv_.get(), ",%.6g", i < 6 ? sigma : core::RadToDeg(sigma));
  }
  std::fprintf(csv_.get(), ",%d\n", s.aligned ? 1 : 0);
}

void OnboardNavigation::Close() {
  if (tum_) tum_->Close();
  CloseOutputFile(csv_, csv_path_);
  CloseOutputFile(nees_, nees_path_);
  CloseOutputFile(sweeps_, sweeps_path_);
  CloseOutputFile(prior_, prior_path_);
}

}  // namespace marssim::app
