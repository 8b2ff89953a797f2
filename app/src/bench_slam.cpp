// `marssim bench slam`: the on-board laser odometry's cost and accuracy on
// simulated sweeps, each placed on a pose with a drift error of its own, for a
// UGV's turret and for a UAV's vertical scanner.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <iostream>
#include <map>

#include "bench_scans.hpp"
#include "marssim/app/commands.hpp"
#include "marssim/app/world.hpp"
#include "marssim/core/error.hpp"
#include "marssim/core/random.hpp"
#include "marssim/estimation/laser_odometry.hpp"
#include "marssim/sensors/utm30lx.hpp"

namespace marssim::app {
namespace {

using Clock = std::chrono::steady_clock;

/// One sweep's growth of an INS's drift: σ 3 cm and 0.06° per axis.
Eigen::Isometry3d DriftStep(core::RandomStream& rng) {
  const Eigen::Vector3d w = 0.001 * Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal());
  Eigen::Isometry3d E = Eigen::Isometry3d::Identity();
  E.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  E.translation() = 0.03 * Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal());
  return E;
}

/// Feeds `scans` to `odometry` in sweeps placed on poses that drift from the
/// truth as a random walk, a step per sweep about its first pose (the map's
/// own first sweep is exact), with the fixes fed back as a filter would take
/// them (the drift restarts from each fix's error); scores the sweeps from
/// `score_from` on.
nlohmann::ordered_json Run(estimation::LaserOdometry& odometry, const std::vector<BenchScan>& scans, double sweep_s,
                           std::size_t score_from, core::RandomStream& rng) {
  double registration_s = 0.0, worst_ms = 0.0, sq_translation = 0.0, sq_rotation = 0.0;
  std::size_t sweeps = 0, points = 0;
  std::map<std::string, int> statuses;
  Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
  core::Time sweep_start = scans.front().stamp;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const BenchScan& s = scans[i];
    if (s.stamp - sweep_start >= core::FromSeconds(sweep_s)) {
      sweep_start = s.stamp;
      // About the sweep's first pose, so the error is a pose error, not a lever.
      error = s.X_NB_mid * DriftStep(rng) * s.X_NB_mid.inverse() * error;
    }
    estimation::PlacedScan placed;
    placed.stamp = s.stamp;
    placed.mid_stamp = s.stamp + sensors::kUtmScanPeriod / 2;
    placed.X_NB_mid = error * s.X_NB_mid;
    placed.placed = estimation::PlacedPoints{};
    for (const auto& p : s.points_N) placed.placed->points_A.push_back(error * p);
    const auto t0 = Clock::now();
    const std::optional<estimation::SweepFix> fix = odometry.AddScan(std::move(placed), Eigen::Isometry3d::Identity());
    const double took = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!fix || fix->first || i < score_from) continue;
    ++sweeps;
    registration_s += took;
    worst_ms = std::max(worst_ms, 1e3 * took);
    points += fix->registered;
    statuses[fix->registration.Status()]++;
    // The truth of the sweep's middle pose: the scan whose middle it is.
    const BenchScan* truth = nullptr;
    for (const BenchScan& t : scans) {
      if (t.stamp + sensors::kUtmScanPeriod / 2 == fix->stamp) truth = &t;
    }
    const Eigen::Isometry3d left = fix->X_KB() * truth->X_NB_mid.inverse();
    error = left;  // what a filter that took the fix whole would carry on with
    sq_translation += (left.translation()).squaredNorm();
    sq_rotation += std::pow(Eigen::AngleAxisd(left.linear()).angle(), 2);
  }
  nlohmann::ordered_json j;
  j["sweeps"] = sweeps;
  j["registered_points_per_sweep"] = sweeps ? points / sweeps : 0;
  j["registration_ms_per_sweep"] = sweeps ? 1e3 * registration_s / sweeps : 0.0;
  j["registration_ms_worst"] = worst_ms;
  j["points_per_s"] = registration_s > 0 ? points / registration_s : 0.0;
  j["residual_translation_rms_m"] = sweeps ? std::sqrt(sq_translation / sweeps) : 0.0;
  j["residual_rotation_rms_deg"] = sweeps ? std::sqrt(sq_rotation / sweeps) * 180.0 / M_PI : 0.0;
  j["statuses"] = statuses;
  return j;
}

}  // namespace

void BenchSlam(const BenchSlamOptions& o) {
  if (!(o.seconds >= 4.0 && o.seconds <= 600.0)) throw core::InputError("--seconds must be in [4, 600]");
  const terrain::HeightGrid grid = BenchTerrain();
  const core::MapFrame frame = FrameForGrid(grid);
  const terrain::RayScene scene(grid, frame, {});
  estimation::LaserOdometryConfig config;  // the scene defaults (docs/scene-format.md)
  config.registration.min_normal_rms = o.min_normal_rms;
  nlohmann::ordered_json j;
  j["sweep_s"] = config.sweep_s;
  j["seconds"] = o.seconds;
  j["min_normal_rms"] = o.min_normal_rms;
  core::RandomStream rng = core::RandomStream::Derive(1, "bench", "slam", 0);
  {
    // The turret sees all round each half turn: every sweep overlaps the map.
    estimation::LaserOdometry odometry(config);
    const auto scans = SimulateBenchScans(scene, grid, frame, {true, o.seconds, false, 0.0});
    j["ugv_turret"] = Run(odometry, scans, config.sweep_s, 0, rng);
  }
  {
    // A vertical scanner sees only the strip under it: the map is the first
    // pass east, and the pass back west 3 m beside it is what is scored.
    estimation::LaserOdometryConfig uav = config;
    uav.map.max_distance_m = 1000.0;  // keep the whole first pass
    estimation::LaserOdometry odometry(uav);
    std::vector<BenchScan> scans = SimulateBenchScans(scene, grid, frame, {false, o.seconds, false, 0.0});
    const std::size_t first_pass = scans.size();
    std::vector<BenchScan> back = SimulateBenchScans(scene, grid, frame, {false, o.seconds, true, 3.0});
    const core::Time shift = scans.back().stamp + sensors::kUtmScanPeriod;
    for (BenchScan& s : back) {
      s.stamp += shift;
      scans.push_back(std::move(s));
    }
    j["uav_vertical"] = Run(odometry, scans, config.sweep_s, first_pass, rng);
  }
  for (const char* k : {"ugv_turret", "uav_vertical"}) {
    std::cerr << k << ": " << j[k]["registration_ms_per_sweep"].get<double>() << " ms per sweep, "
              << j[k]["points_per_s"].get<double>() / 1e6 << " Mpoints/s, residual "
              << j[k]["residual_translation_rms_m"].get<double>() << " m RMS\n";
  }
  std::cout << j.dump() << std::endl;
}

}  // namespace marssim::app
