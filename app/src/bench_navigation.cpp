// `marssim bench navigation`: what the on-board INS and navigation filter cost
// per simulated second of one vehicle, at its IMU rate with a UGV's aids; and
// the real-time factor of a six-vehicle fleet's physics and navigation, closed loop.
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
#include "marssim/app/runner.hpp"
#include "marssim/app/scene_config.hpp"
#include "marssim/app/world.hpp"
#include "onboard_navigation.hpp"

namespace marssim::app {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// `bench physics`'s fleet with its sensors and stacks: four UGVs with IMU,
/// barometer and wheel encoders, steered by their own estimates, and two UAVs
/// with IMU and barometer, navigating but guided by truth (nothing aids their
/// horizontal position). All align 5 s on the ground first; no lasers.
std::string ClosedLoopFleetScene(double seconds) {
  std::string yaml = "name: bench_navigation_fleet\nplanet: mars\nseed: 1\nduration_s: " + std::to_string(seconds) +
                     "\nterrain:\n  generate: {size_m: [200, 200], resolution_m: 0.25, detail: {seed: 3, "
                     "crater_density_per_km2: 300, roughness_rms_m: 0.03}}\nvehicles:\n";
  for (int k = 0; k < 6; ++k) {
    const bool ugv = k < 4;
    const std::string y0 = std::to_string(40 + 20 * k), name = (ugv ? "ugv" : "uav") + std::to_string(k);
    yaml += "  - name: " + name + "\n    kind: " + (ugv ? "ugv" : "uav") +
            "\n    imu: {model: adis16488, rate_hz: 200}\n    barometer: {rate_hz: 10}\n";
    if (ugv) {
      yaml += "    wheel_encoders: {}\n    navigation: {alignment_s: 5}\n    mission:\n      - {east_north_m: [40, " + y0 +
              "], hold_s: 6}\n      - {east_north_m: [160, " + y0 + "], speed_mps: 0.5}\n";
    } else {
      yaml += "    navigation: {alignment_s: 5, guidance: truth}\n    mission:\n      - {east_north_m: [40, " + y0 +
              "], hold_s: 6}\n      - {east_north_m: [40, " + y0 + "], agl_m: 10}\n      - {east_north_m: [160, " + y0 +
              "], agl_m: 10}\n";
    }
  }
  return yaml;
}

/// The fleet's real-time factor, closed loop: physics, sensors and six stacks
/// advanced together, a simulated second at a time, as a run does.
nlohmann::ordered_json ClosedLoopFleet(double seconds) {
  const World w = BuildWorld(ParseScene(ClosedLoopFleetScene(seconds), "bench navigation (its fleet scene)"));
  Simulation sim(w, "", false);
  const auto t = Clock::now();
  while (sim.time() < sim.end()) sim.AdvanceTo(std::min(sim.end(), sim.time() + core::kNanosecondsPerSecond));
  const double wall = Since(t);
  nlohmann::ordered_json j;
  j["vehicles"] = 6;
  j["guided_by_estimate"] = 4;
  j["sim_s"] = seconds;
  j["wall_s"] = wall;
  j["real_time_factor"] = seconds / wall;
  j["faults"] = sim.faults().size();
  return j;
}

}  // namespace

void BenchNavigation(const BenchNavigationOptions& o) {
  if (!(o.seconds > 0.0)) throw core::InputError("--seconds must be positive");
  if (!(o.imu_rate_hz >= 10.0 && o.imu_rate_hz <= 2460.0)) throw core::InputError("--imu-rate must be in [10, 2460] Hz");
  if (!(o.fleet_seconds >= 10.0)) throw core::InputError("--fleet-seconds must be at least 10 (the fleet aligns 5 s)");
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
  j["closed_loop_fleet"] = ClosedLoopFleet(o.fleet_seconds);
  std::cout << j.dump() << std::endl;
}

}  // namespace marssim::app
