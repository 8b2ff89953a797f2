// `marssim bench navigation`: what the on-board INS and navigation filter cost
// per simulated second of one vehicle, at its IMU rate with a UGV's aids.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>

#include "marssim/app/commands.hpp"
#include "marssim/core/error.hpp"
#include "marssim/core/random.hpp"
#include "marssim/estimation/alignment.hpp"
#include "marssim/estimation/navigation_aids.hpp"
#include "marssim/sensors/imu.hpp"
#include "onboard_navigation.hpp"

namespace marssim::app {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

void BenchNavigation(const BenchNavigationOptions& o) {
  if (!(o.seconds > 0.0)) throw core::InputError("--seconds must be positive");
  if (!(o.imu_rate_hz >= 10.0 && o.imu_rate_hz <= 2460.0)) throw core::InputError("--imu-rate must be in [10, 2460] Hz");
  const core::LocalGravity gravity(core::Mars(), 0.3, 0.0);
  const estimation::ImuNoiseFigures figures = DatasheetFigures(sensors::ImuPreset("adis16488"));
  const double tau = 1.0 / o.imu_rate_hz;
  const Eigen::Vector3d w_U = gravity.w_IN_N(), f_U = -gravity.g_N(Eigen::Vector3d::Zero());
  const estimation::AlignmentPrior prior =
      estimation::CoarseAlignment(w_U, f_U, 1.0, 0.0, Eigen::Vector3d::Zero(), {}, figures, gravity);
  estimation::NavigationFilter filter(gravity, figures, prior.state, prior.covariance, 0.01, prior.gyro_bias,
                                      prior.accel_bias);
  // A still IMU with white noise: the cost does not depend on the motion.
  core::RandomStream rng = core::RandomStream::Derive(1, "bench", "navigation");
  const auto intervals = static_cast<std::int64_t>(o.seconds * o.imu_rate_hz);
  const int aid_every = std::max(1, static_cast<int>(o.imu_rate_hz / 10.0));
  std::int64_t updates = 0;
  const auto t = Clock::now();
  for (std::int64_t k = 1; k <= intervals; ++k) {
    estimation::ImuIncrement in{w_U * tau, f_U * tau, tau};
    for (int i = 0; i < 3; ++i) {
      in.dtheta_rad[i] += figures.gyro_noise_density * std::sqrt(tau) * rng.Normal();
      in.dv_mps[i] += figures.accel_noise_density * std::sqrt(tau) * rng.Normal();
    }
    filter.Propagate(in);
    if (k % aid_every == 0) {
      // At 10 Hz what a driving UGV fuses: the body velocity (NHC and odometry) and the barometer.
      estimation::BodyVelocity(filter, {}, Eigen::Vector3i(1, 1, 1), Eigen::Vector3d::Zero(), Eigen::Vector3d(0.02, 0.05, 0.05));
      estimation::BaroAltitude(filter, {}, 0.0, 0.2, 0.0);
      updates += 2;
    }
  }
  const double wall = Since(t);
  nlohmann::ordered_json j;
  j["simulated_s"] = o.seconds;
  j["imu_rate_hz"] = o.imu_rate_hz;
  j["imu_intervals"] = intervals;
  j["updates"] = updates;
  j["wall_s"] = wall;
  j["cpu_s_per_simulated_s"] = wall / o.seconds;
  j["percent_of_one_core"] = 100.0 * wall / o.seconds;
  j["us_per_imu_interval_with_aids"] = 1e6 * wall / static_cast<double>(intervals);
  std::cout << j.dump() << std::endl;
}

}  // namespace marssim::app
