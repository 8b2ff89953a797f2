// `marssim bench slam`: the on-board laser odometry's cost and accuracy on
// simulated sweeps, each placed on a pose with a drift error of its own, for a
// UGV's turret and for a UAV's vertical scanner; and prior-map matching's on
// the turret's scans against a 1 m prior derived from the terrain.
#include <nlohmann/json.hpp>

#include <chrono>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>

#include "bench_scans.hpp"
#include "marssim/app/commands.hpp"
#include "marssim/app/world.hpp"
#include "marssim/core/error.hpp"
#include "marssim/core/random.hpp"
#include "marssim/estimation/laser_odometry.hpp"
#include "marssim/estimation/prior_matching.hpp"
#include "marssim/sensors/utm30lx.hpp"
#include "marssim/terrain/orbital_prior.hpp"
#include "orbital_prior.hpp"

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

/// The scan whose middle beam fired at `mid` (scans in time order).
const BenchScan& ScanWithMiddle(const std::vector<BenchScan>& scans, core::Time mid) {
  return *std::lower_bound(scans.begin(), scans.end(), mid, [](const BenchScan& s, core::Time t) {
    return s.stamp + sensors::kUtmScanPeriod / 2 < t;
  });
}

/// `s` placed on its pose off the truth by `error` (X_placed = error·X_true).
estimation::PlacedScan Placed(const BenchScan& s, const Eigen::Isometry3d& error) {
  estimation::PlacedScan placed;
  placed.stamp = s.stamp;
  placed.mid_stamp = s.stamp + sensors::kUtmScanPeriod / 2;
  placed.X_NB_mid = error * s.X_NB_mid;
  placed.placed = estimation::PlacedPoints{};
  for (const auto& p : s.points_N) placed.placed->points_A.push_back(error * p);
  return placed;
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
    const auto t0 = Clock::now();
    const std::optional<estimation::SweepFix> fix = odometry.AddScan(Placed(s, error), Eigen::Isometry3d::Identity());
    const double took = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!fix || fix->first || i < score_from) continue;
    ++sweeps;
    registration_s += took;
    worst_ms = std::max(worst_ms, 1e3 * took);
    points += fix->registered;
    statuses[fix->registration.Status()]++;
    // The truth of the sweep's middle pose: the scan whose middle it is.
    const Eigen::Isometry3d left = fix->X_KB() * ScanWithMiddle(scans, fix->stamp).X_NB_mid.inverse();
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

/// Feeds `scans` in 2 s windows, placed on the truth off by 0.5 m north,
/// −0.3 m east, 0.1 m down and 0.3° of yaw, to a prior matcher on a 1 m-post
/// prior of the terrain (0.1 m of vertical noise); times each match (the scan
/// that closes a window) and scores the poses it measured against the truth,
/// in the directions each fix constrains.
nlohmann::ordered_json RunPrior(const std::vector<BenchScan>& scans, const terrain::HeightGrid& grid,
                                const core::MapFrame& frame) {
  core::RandomStream rng = core::RandomStream::Derive(1, "bench", "slam", 1);  // the prior's noise
  const terrain::HeightGrid prior_M = terrain::DeriveOrbitalPrior(grid, terrain::PostExtent(grid), 1.0, 0.1, Eigen::Vector2d::Zero(), rng);
  estimation::PriorMatchingConfig config;
  config.window_s = 2.0;
  estimation::PriorMatcher matcher(config, std::make_shared<estimation::ElevationPrior>(PriorInNav(prior_M, frame, 0.1)));
  Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
  error.linear() = Eigen::AngleAxisd(0.3 * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  error.translation() = Eigen::Vector3d(0.5, -0.3, 0.1);
  double match_s = 0.0, worst_ms = 0.0, sq_horizontal = 0.0, sq_yaw = 0.0, nees_per_direction = 0.0;
  std::size_t matches = 0, fixes = 0, heights = 0;
  for (const BenchScan& s : scans) {
    const auto t0 = Clock::now();
    const std::optional<estimation::PriorFix> fix = matcher.AddScan(Placed(s, error), [] { return 1.0; });
    const double took = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!fix) continue;
    ++matches;
    match_s += took;
    worst_ms = std::max(worst_ms, 1e3 * took);
    heights += static_cast<std::size_t>(fix->cells);
    if (fix->basis.cols() == 0) continue;
    ++fixes;
    // What is left of the error in the directions the fix claims: its
    // projection onto the basis in the registration's scaled space [t; lever·ω],
    // where the basis is orthonormal. A free direction keeps whatever the coarse search put there.
    const Eigen::Isometry3d left = fix->X_NB_measured * ScanWithMiddle(scans, fix->stamp).X_NB_mid.inverse();
    const Eigen::AngleAxisd turn(left.linear());
    Eigen::Matrix<double, 6, 1> delta;
    delta << left.translation(), turn.angle() * turn.axis();
    Eigen::Matrix<double, 6, 1> S;
    S << 1, 1, 1, Eigen::Vector3d::Constant(config.registration.lever_m);
    const Eigen::MatrixXd V = S.cwiseInverse().asDiagonal() * fix->basis;
    const Eigen::VectorXd claimed = S.cwiseInverse().asDiagonal() * (V * (V.transpose() * (S.asDiagonal() * delta)));
    sq_horizontal += claimed.head<2>().squaredNorm();
    sq_yaw += claimed(5) * claimed(5);
    // Against what the fix claims: the NEES of z = basisᵀ·δ under its covariance, per direction.
    const Eigen::VectorXd z = fix->basis.transpose() * delta;
    nees_per_direction += z.dot(fix->covariance.ldlt().solve(z)) / static_cast<double>(z.size());
  }
  nlohmann::ordered_json j;
  j["matches"] = matches;
  j["fixes"] = fixes;
  j["heights_per_match"] = matches ? heights / matches : 0;
  j["match_ms"] = matches ? 1e3 * match_s / matches : 0.0;
  j["match_ms_worst"] = worst_ms;
  j["residual_horizontal_rms_m"] = fixes ? std::sqrt(sq_horizontal / fixes) : 0.0;
  j["residual_yaw_rms_deg"] = fixes ? std::sqrt(sq_yaw / fixes) * 180.0 / M_PI : 0.0;
  j["nees_per_direction_mean"] = fixes ? nees_per_direction / fixes : 0.0;  // 1 for an honest covariance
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
    j["ugv_prior_matching"] = RunPrior(scans, grid, frame);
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
  const nlohmann::ordered_json& p = j["ugv_prior_matching"];
  std::cerr << "ugv_prior_matching: " << p["match_ms"].get<double>() << " ms per match, residual "
            << p["residual_horizontal_rms_m"].get<double>() << " m and " << p["residual_yaw_rms_deg"].get<double>()
            << " deg RMS\n";
  std::cout << j.dump() << std::endl;
}

}  // namespace marssim::app
