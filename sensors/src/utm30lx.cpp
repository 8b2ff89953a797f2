#include "marssim/sensors/utm30lx.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "marssim/core/error.hpp"

namespace marssim::sensors {

void Utm30lxConfig::Validate() const {
  auto fail = [](const std::string& what) { throw core::InputError("laser: " + what); };
  if (!(min_range_m > 0.0)) fail("min_range_m must be > 0, got " + std::to_string(min_range_m));
  if (!(max_range_m > min_range_m)) fail("max_range_m must exceed min_range_m");
  if (first_step < 0 || last_step > kUtmLastStep || first_step > last_step) {
    fail("steps must satisfy 0 <= first_step <= last_step <= 1080");
  }
  if (sigma_near_m < 0.0 || sigma_far_m < 0.0) fail("range noise sigma must be >= 0");
  if (!(range_resolution_m > 0.0)) fail("range_resolution_m must be > 0");
}

Utm30lx::Utm30lx(const Utm30lxConfig& config) : config_(config) {
  config_.Validate();
  const comm::LaserScan layout = EmptyScan(0);
  for (int k = 0; k < config_.beam_count(); ++k) {
    cos_alpha_.push_back(static_cast<float>(std::cos(layout.BeamAngle(k))));
    sin_alpha_.push_back(static_cast<float>(std::sin(layout.BeamAngle(k))));
  }
}

comm::LaserScan Utm30lx::EmptyScan(core::Time stamp) const {
  comm::LaserScan scan;
  scan.stamp = stamp;
  scan.scan_period = kUtmScanPeriod;
  scan.steps_per_revolution = kUtmStepsPerRevolution;
  scan.front_step = kUtmFrontStep;
  scan.first_step = config_.first_step;
  return scan;
}

void Utm30lx::Simulate(const terrain::RayScene& scene, const core::PoseTrack& X_NL, core::Time t_first,
                       core::RandomStream& rng, terrain::RayBatch& rays, comm::LaserScan* scan,
                       ScanTruth* truth) const {
  const std::size_t n = static_cast<std::size_t>(config_.beam_count());
  *scan = EmptyScan(t_first);
  rays.Resize(n);
  Eigen::Matrix3d R_NL;
  Eigen::Vector3d p_NL;
  for (std::size_t k = 0; k < n; ++k) {
    X_NL.At(scan->BeamTime(k), &R_NL, &p_NL);
    // Beam along (cos α, sin α, 0) in L: the first two columns of R_NL suffice.
    const Eigen::Vector3d d = R_NL.col(0) * cos_alpha_[k] + R_NL.col(1) * sin_alpha_[k];
    rays.ox[k] = static_cast<float>(p_NL.x());
    rays.oy[k] = static_cast<float>(p_NL.y());
    rays.oz[k] = static_cast<float>(p_NL.z());
    rays.dx[k] = static_cast<float>(d.x());
    rays.dy[k] = static_cast<float>(d.y());
    rays.dz[k] = static_cast<float>(d.z());
    rays.t_max[k] = static_cast<float>(config_.max_range_m);
  }
  scene.Cast(rays);

  scan->range_m.assign(n, 0.0f);
  scan->status.assign(n, comm::BeamStatus::kNoReturn);
  const double q = config_.range_resolution_m;
  for (std::size_t k = 0; k < n; ++k) {
    // One draw per beam, whether it returns or not: a beam that now returns
    // where it did not (a changed scene, a finer ray test) leaves every other
    // beam's noise as it was.
    const double z = config_.noise ? std::clamp(rng.Normal(), -3.0, 3.0) : 0.0;
    const double r = rays.t_hit[k];
    if (!std::isfinite(r)) continue;
    if (r < config_.min_range_m) {
      scan->status[k] = comm::BeamStatus::kTooNear;
      continue;
    }
    const double sigma = r <= config_.near_far_boundary_m ? config_.sigma_near_m : config_.sigma_far_m;
    const double measured = r + sigma * z;
    scan->range_m[k] = static_cast<float>(std::round(measured / q) * q);
    scan->status[k] = comm::BeamStatus::kOk;
  }
  if (truth) {
    truth->surface.assign(rays.surface.begin(), rays.surface.end());
    truth->normal_N.resize(n);
    for (std::size_t k = 0; k < n; ++k) truth->normal_N[k] = Eigen::Vector3f(rays.nx[k], rays.ny[k], rays.nz[k]);
  }
}

}  // namespace marssim::sensors
