#include "estimated_products.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace marssim::app {

EstimatedProducts::EstimatedProducts(const World& w, const std::filesystem::path& out, const std::vector<bool>& navigates,
                                     const CloudsAndMaps& reference)
    : clouds_and_maps_(w, out, "", &reference, navigates), displacement_(w.vehicles.size()), navigates_(navigates) {}

void EstimatedProducts::Expect(std::size_t index, const ScanJob& job, const SimulatedScan& scan) {
  const bool navigates = navigates_[job.vehicle];
  Entry e{job.vehicle, job.laser, scan.scan.stamp, !navigates, std::nullopt, {}, std::nullopt};
  if (navigates) {
    e.reference_points_N = scan.points_N;
  } else {
    e.placed = estimation::PlacedPoints{scan.points_N, scan.origin_N};
  }
  waiting_.emplace(index, std::move(e));
}

void EstimatedProducts::ShareUpdate(std::size_t index, estimation::ScanUpdate&& update) {
  waiting_.at(index).update = std::move(update);
}

void EstimatedProducts::Resolve(std::size_t vehicle, estimation::PlacedScan&& placed) {
  for (auto& [index, e] : waiting_) {
    if (e.resolved || e.vehicle != vehicle || e.laser != placed.laser || e.stamp != placed.stamp) continue;
    e.resolved = true;
    Displacement& d = displacement_[vehicle];
    if (!placed.placed) {
      ++d.figures.scans_unplaced;
      return;
    }
    e.placed = std::move(placed.placed);
    // The same beams, in the same order, as the reference placed them.
    const std::vector<Eigen::Vector3d>& p = e.placed->points_A;
    if (p.size() != e.reference_points_N.size()) throw std::logic_error("EstimatedProducts: a scan's beams differ");
    for (std::size_t k = 0; k < p.size(); ++k) {
      const double r = (p[k] - e.reference_points_N[k]).norm();
      d.sum_squares += r * r;
      d.figures.displacement_max_m = std::max(d.figures.displacement_max_m, r);
    }
    d.figures.points += p.size();
    ++d.figures.scans_placed;
    e.reference_points_N.clear();
    return;
  }
  throw std::logic_error("EstimatedProducts: a placed scan that was never simulated");
}

void EstimatedProducts::MapPlaced(bool all) {
  auto end = waiting_.begin();
  while (end != waiting_.end() && (all || end->second.resolved)) ++end;
  std::vector<CloudsAndMaps::Scan> scans;
  for (auto it = waiting_.begin(); it != end; ++it) {
    const Entry& e = it->second;
    if (!e.resolved) ++displacement_[e.vehicle].figures.scans_unplaced;  // still waiting at the end
    if (e.placed) scans.push_back({e.vehicle, &e.placed->origin_A, &e.placed->points_A, e.update ? &*e.update : nullptr});
  }
  clouds_and_maps_.Add(scans);
  waiting_.erase(waiting_.begin(), end);
}

std::optional<PlacementFigures> EstimatedProducts::figures(std::size_t v) const {
  PlacementFigures f = displacement_[v].figures;
  if (!navigates_.at(v) || f.scans_placed + f.scans_unplaced == 0) return std::nullopt;
  if (f.points > 0) f.displacement_rms_m = std::sqrt(displacement_[v].sum_squares / static_cast<double>(f.points));
  return f;
}

}  // namespace marssim::app
