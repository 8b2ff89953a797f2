#include "truth_streams.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace marssim::app {

TruthStreams::TruthStreams(const core::MapFrame& frame, const std::string& tum_path, const std::string& states_path,
                           const std::vector<std::string>& state_header)
    : frame_(frame),
      extent_M_{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                std::numeric_limits<double>::lowest(), std::numeric_limits<double>::lowest()} {
  if (!tum_path.empty()) tum_.emplace(tum_path, frame);
  if (states_path.empty()) return;
  states_path_ = states_path;
  states_ = CreateOutputFile(states_path);
  std::fprintf(states_.get(), "t_true_s");
  for (const std::string& c : state_header) std::fprintf(states_.get(), ",%s", c.c_str());
  std::fprintf(states_.get(), "\n");
}

void TruthStreams::TakePoses(const vehicles::Trajectory& truth) {
  const std::size_t first = truth.first_index(), count = first + truth.waypoints().size();
  if (poses_taken_ < first) throw std::logic_error("TruthStreams: the truth dropped poses before they were written");
  for (std::size_t k = poses_taken_; k < count; ++k) {
    const vehicles::Waypoint& w = truth.waypoints()[k - first];
    const Eigen::Vector3d p_NB = w.X_NB.translation();
    if (k > 0) path_length_m_ += (p_NB - last_p_NB_).norm();
    last_p_NB_ = p_NB;
    const Eigen::Vector3d p_M = frame_.ToMap(p_NB);
    extent_M_.west_m = std::min(extent_M_.west_m, p_M.x());
    extent_M_.east_m = std::max(extent_M_.east_m, p_M.x());
    extent_M_.south_m = std::min(extent_M_.south_m, p_M.y());
    extent_M_.north_m = std::max(extent_M_.north_m, p_M.y());
    if (tum_) tum_->Write(w);
    if (listener_) listener_(w);
  }
  poses_taken_ = count;
}

void TruthStreams::TakeStateRows(const std::vector<std::vector<double>>& rows) {
  if (!states_) return;
  for (const std::vector<double>& row : rows) {
    std::fprintf(states_.get(), "%.6f", row[0]);
    for (std::size_t k = 1; k < row.size(); ++k) std::fprintf(states_.get(), ",%.6g", row[k]);
    std::fprintf(states_.get(), "\n");
  }
}

void TruthStreams::Close() {
  if (tum_) tum_->Close();
  CloseOutputFile(states_, states_path_);
}

terrain::MapRect TouchedRegion(const World& w, const std::vector<TruthStreams>& truths) {
  constexpr double kMarginM = 10.0;
  terrain::MapRect r{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                     std::numeric_limits<double>::lowest(), std::numeric_limits<double>::lowest()};
  for (std::size_t v = 0; v < w.vehicles.size(); ++v) {
    double reach = kMarginM;
    for (const LaserInstance& l : w.vehicles[v].lasers) reach = std::max(reach, kMarginM + l.model.config().max_range_m);
    const terrain::MapRect& crossed = truths[v].extent_M();
    r.west_m = std::min(r.west_m, crossed.west_m - reach);
    r.east_m = std::max(r.east_m, crossed.east_m + reach);
    r.south_m = std::min(r.south_m, crossed.south_m - reach);
    r.north_m = std::max(r.north_m, crossed.north_m + reach);
  }
  return r;
}

}  // namespace marssim::app
