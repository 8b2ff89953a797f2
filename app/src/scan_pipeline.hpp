#pragma once
// A run's scans from the laser to the products: each simulated once its last
// beam has fired, its messages handed to its vehicle, then mapped a batch at a
// time into the truth-pose reference and, once its vehicle has placed it, into
// the vehicle's own clouds and maps. Private to the runner.
#include <filesystem>
#include <functional>
#include <limits>
#include <vector>

#include "estimated_products.hpp"
#include "marssim/comm/message_sink.hpp"
#include "reference_products.hpp"
#include "scans.hpp"
#include "summary.hpp"
#include "vehicle_motion.hpp"

namespace marssim::app {

class ScanPipeline {
 public:
  using Deliver = std::function<void(std::size_t vehicle, const comm::Delivery&)>;
  /// `navigates[v]`: vehicle v's stack places its scans; `out` empty: nothing is written.
  ScanPipeline(const World& world, const std::filesystem::path& out, std::vector<bool> navigates);

  /// The first beam's time of the next scan to simulate (the largest Time when
  /// none is left): its vehicle's truth is still needed from there, and no
  /// message after it may go on before it.
  core::Time next_scan_start() const {
    return next_job_ < jobs_.size() ? jobs_[next_job_].t_first : std::numeric_limits<core::Time>::max();
  }
  /// Simulates, in parallel, every scan whose last beam has fired by t, on the
  /// vehicles' truth and stamped by their clocks, and delivers its messages.
  void SimulateUntil(core::Time t, const VehicleMotion& motion, const std::vector<sensors::ReadoutClock>& clocks,
                     const Deliver& deliver, PhaseTimer& timer);
  /// Vehicle v's stack placed (or could not place) one of its scans.
  void Resolve(std::size_t vehicle, estimation::PlacedScan&& placed) { own_.Resolve(vehicle, std::move(placed)); }
  /// Maps the scans kept once they span a batch.
  void MapIfBatchIsFull(PhaseTimer& timer);
  /// Maps every scan kept; `all`: the vehicles' own products also take the
  /// scans still waiting for their placement, as unplaced (the run's end).
  void Map(PhaseTimer& timer, bool all = false);

  ReferenceProducts& reference() { return *reference_; }
  const ReferenceProducts& reference() const { return *reference_; }
  EstimatedProducts& own() { return own_; }
  const EstimatedProducts& own() const { return own_; }

 private:
  const World& w_;
  std::vector<bool> navigates_;
  std::vector<ScanJob> jobs_;
  std::size_t next_job_ = 0;
  // Simulated and delivered, not yet mapped.
  std::vector<ScanJob> unmapped_jobs_;
  std::vector<std::size_t> unmapped_indices_;  // in the plan
  std::vector<SimulatedScan> unmapped_scans_;
  std::vector<std::vector<float>> unmapped_distances_;
  std::unique_ptr<ReferenceProducts> reference_;
  EstimatedProducts own_;
};

}  // namespace marssim::app
