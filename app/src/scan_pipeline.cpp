#include "scan_pipeline.hpp"

#include "marssim/core/parallel.hpp"

namespace marssim::app {
namespace {

constexpr core::Time kBatch = core::kNanosecondsPerSecond;  // scan time mapped per parallel batch

}  // namespace

ScanPipeline::ScanPipeline(const World& w, const std::filesystem::path& out, std::vector<bool> navigates)
    : w_(w),
      navigates_(std::move(navigates)),
      jobs_(PlanScans(w)),
      reference_(std::make_unique<ReferenceProducts>(w, out)),
      own_(w, out, navigates_, reference_->clouds_and_maps()) {}

void ScanPipeline::SimulateUntil(core::Time t, const VehicleMotion& motion, const std::vector<sensors::ReadoutClock>& clocks,
                                 const Deliver& deliver, PhaseTimer& timer) {
  std::size_t end = next_job_;
  while (end < jobs_.size() && jobs_[end].t_last <= t) ++end;
  if (end == next_job_) return;
  const std::size_t begin = next_job_, first = unmapped_scans_.size();
  next_job_ = end;
  unmapped_scans_.resize(first + end - begin);
  unmapped_distances_.resize(first + end - begin);
  core::ParallelFor(end - begin, [&](std::size_t i) {
    const ScanJob& job = jobs_[begin + i];
    unmapped_scans_[first + i] = SimulateScan(w_, motion.truth(job.vehicle), clocks[job.vehicle], job);
    unmapped_distances_[first + i] = reference_->SurfaceDistancesOf(unmapped_scans_[first + i]);
  });
  timer.Lap("lasers");
  for (std::size_t i = begin; i < end; ++i) {
    const ScanJob& job = jobs_[i];
    const SimulatedScan& r = unmapped_scans_[first + i - begin];
    own_.Expect(i, job, r);
    deliver(job.vehicle, {comm::LaserSource(job.laser), job.t_first, r.scan});
    if (r.sync) deliver(job.vehicle, {comm::LaserSource(job.laser), job.t_first, *r.sync});
    unmapped_jobs_.push_back(job);
    unmapped_indices_.push_back(i);
  }
  timer.Lap("writing");
}

void ScanPipeline::MapIfBatchIsFull(PhaseTimer& timer) {
  if (!unmapped_jobs_.empty() && unmapped_jobs_.back().t_first - unmapped_jobs_.front().t_first >= kBatch) Map(timer);
}

void ScanPipeline::Map(PhaseTimer& timer, bool all) {
  std::vector<estimation::ScanUpdate> updates = reference_->Map(unmapped_jobs_, unmapped_scans_);
  for (std::size_t i = 0; i < updates.size(); ++i) {
    if (!navigates_[unmapped_jobs_[i].vehicle]) own_.ShareUpdate(unmapped_indices_[i], std::move(updates[i]));
  }
  own_.MapPlaced(all);
  timer.Lap("mapping");
  for (std::size_t i = 0; i < unmapped_jobs_.size(); ++i) {
    reference_->Add(unmapped_jobs_[i], unmapped_scans_[i], unmapped_distances_[i]);
  }
  unmapped_jobs_.clear();
  unmapped_indices_.clear();
  unmapped_scans_.clear();
  unmapped_distances_.clear();
  timer.Lap("writing");
}

}  // namespace marssim::app
