#include "scans.hpp"

#include <algorithm>
#include <cstdio>

#include "marssim/core/random.hpp"
#include "marssim/estimation/scan_projection.hpp"

namespace marssim::app {
namespace {

using core::Time;
namespace fs = std::filesystem;

constexpr int kKnotsPerScan = 16;  // pose knots per scan; the pose between them is interpolated

}  // namespace

std::vector<ScanJob> PlanScans(const World& w) {
  std::vector<ScanJob> jobs;
  const Time end = core::FromSeconds(w.config.duration_s);
  for (std::size_t v = 0; v < w.vehicles.size(); ++v) {
    for (std::size_t l = 0; l < w.vehicles[v].lasers.size(); ++l) {
      const comm::LaserScan layout = w.vehicles[v].lasers[l].model.EmptyScan(0);
      const Time last_beam = layout.BeamTime(static_cast<std::size_t>(w.vehicles[v].lasers[l].model.config().beam_count() - 1));
      for (std::uint64_t k = 0;; ++k) {
        const Time start = static_cast<Time>(k) * sensors::kUtmScanPeriod;
        const Time t_first = start + (layout.first_step * sensors::kUtmScanPeriod + 720) / 1440;
        if (t_first + last_beam > end) break;
        jobs.push_back({v, l, k, t_first});
      }
    }
  }
  std::stable_sort(jobs.begin(), jobs.end(), [](const ScanJob& a, const ScanJob& b) { return a.t_first < b.t_first; });
  return jobs;
}

ScanOutput SimulateScan(const World& w, const vehicles::Trajectory& truth_NB, const sensors::ReadoutClock& clock,
                        const ScanJob& job) {
  const VehicleModel& vehicle = w.vehicles[job.vehicle];
  const LaserInstance& laser = vehicle.lasers[job.laser];
  const Time span = sensors::kUtmScanPeriod * laser.model.config().beam_count() / sensors::kUtmStepsPerRevolution;
  const Time dt = std::max<Time>(1, span / kKnotsPerScan);
  const core::PoseTrack truth = core::PoseTrack::Sample(job.t_first, dt, kKnotsPerScan, [&](Time t) {
    return truth_NB.X_NB(t) * laser.mount.X_BL(t);
  });
  core::RandomStream rng = core::RandomStream::Derive(w.config.seed, vehicle.name, laser.name, job.index);
  terrain::RayBatch rays;
  comm::LaserScan scan;
  sensors::ScanTruth scan_truth;
  laser.model.Simulate(*w.scene, truth, job.t_first, rng, rays, &scan, &scan_truth);

  // The vehicle's view: the encoder angle latched at the scan's sync pulse,
  // advanced at the nominal turret rate.
  const double encoder = laser.mount.EncoderAngle(job.t_first);
  const double rate = laser.mount.turret_rate_radps();
  // (A fixed mount has no encoder: its view is the truth track itself.)
  const core::PoseTrack belief =
      !laser.mount.is_turret() ? truth : core::PoseTrack::Sample(job.t_first, dt, kKnotsPerScan, [&](Time t) {
        return truth_NB.X_NB(t) * laser.mount.X_BL_AtAngle(encoder + rate * core::ToSeconds(t - job.t_first));
      });
  ScanOutput out;
  estimation::ProjectScan(scan, belief, &out.points_N);
  for (std::size_t k = 0; k < scan.size(); ++k) {
    if (scan.status[k] != comm::BeamStatus::kOk) continue;
    out.normals_N.push_back(scan_truth.normal_N[k]);
    out.surfaces.push_back(scan_truth.surface[k]);
  }
  out.origin_N = belief.At(job.t_first + span / 2).translation();
  // The vehicle sees readout-unit stamps only; the projection above used truth time.
  out.scan = std::move(scan);
  out.scan.stamp = clock.Stamp(job.t_first);
  out.sync = comm::TurretSync{out.scan.stamp, encoder, rate};
  return out;
}

ScanStreams::ScanStreams(const World& w, const fs::path& out) {
  for (const VehicleModel& v : w.vehicles) {
    const fs::path dir = out / "sensors" / v.name;
    fs::create_directories(dir);
    std::vector<OutputFile> lasers;
    bool has_turret = false;
    for (const LaserInstance& l : v.lasers) {
      lasers.push_back(CreateOutputFile((dir / ("laser_" + l.name + ".csv")).string()));
      std::fprintf(lasers.back().get(), "t_true_s,stamp_s,first_step");
      for (int k = l.model.config().first_step; k <= l.model.config().last_step; ++k) {
        std::fprintf(lasers.back().get(), ",r%d", k);
      }
      std::fprintf(lasers.back().get(), "\n");
      has_turret |= l.mount.is_turret();
    }
    laser_files_.push_back(std::move(lasers));
    turret_files_.emplace_back(nullptr, &std::fclose);
    if (has_turret) {
      turret_files_.back() = CreateOutputFile((dir / "turret.csv").string());
      std::fprintf(turret_files_.back().get(), "t_true_s,stamp_s,laser,angle_rad,rate_radps\n");
    }
  }
}

void ScanStreams::Write(const World& w, const ScanJob& job, const ScanOutput& r) {
  std::FILE* f = laser_files_[job.vehicle][job.laser].get();
  // Ranges in metres; an empty field is no return, -1 is "too near" (an error code).
  std::fprintf(f, "%.9f,%.9f,%d", core::ToSeconds(job.t_first), core::ToSeconds(r.scan.stamp), r.scan.first_step);
  for (std::size_t k = 0; k < r.scan.size(); ++k) {
    switch (r.scan.status[k]) {
      case comm::BeamStatus::kOk: std::fprintf(f, ",%.3f", r.scan.range_m[k]); break;
      case comm::BeamStatus::kNoReturn: std::fputs(",", f); break;
      case comm::BeamStatus::kTooNear: std::fputs(",-1", f); break;
    }
  }
  std::fputs("\n", f);
  const LaserInstance& laser = w.vehicles[job.vehicle].lasers[job.laser];
  if (laser.mount.is_turret()) {
    std::fprintf(turret_files_[job.vehicle].get(), "%.9f,%.9f,%s,%.9f,%.9f\n", core::ToSeconds(job.t_first),
                 core::ToSeconds(r.sync.stamp), laser.name.c_str(), r.sync.angle_rad, r.sync.rate_radps);
  }
}

}  // namespace marssim::app
