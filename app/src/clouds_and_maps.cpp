#include "clouds_and_maps.hpp"

#include <algorithm>

#include "marssim/core/parallel.hpp"

namespace marssim::app {

CloudsAndMaps::CloudsAndMaps(const World& w, const std::filesystem::path& out, const std::string& suffix,
                             const CloudsAndMaps* mirror, std::vector<bool> builds)
    : w_(w), out_(out), suffix_(suffix), mirror_(mirror), builds_(std::move(builds)) {
  if (!mirror_) builds_.assign(w.vehicles.size(), true);
  builds_.push_back(!mirror_ || std::find(builds_.begin(), builds_.end(), true) != builds_.end());
  for (std::size_t k = 0; k <= w.vehicles.size(); ++k) {
    maps_.emplace_back(w.config.mapping);
    dems_.emplace_back(w);
    if (out.empty()) continue;
    const std::string name = k < w.vehicles.size() ? w.vehicles[k].name : "merged";
    clouds_.push_back(std::make_unique<PlyStream>((out / "clouds" / (name + suffix + ".ply")).string(), w.frame));
  }
}

std::vector<estimation::ScanUpdate> CloudsAndMaps::Add(const std::vector<Scan>& scans) {
  std::vector<estimation::ScanUpdate> updates(scans.size());
  if (scans.empty()) return updates;
  core::ParallelFor(scans.size(), [&](std::size_t i) {
    if (scans[i].update || !(builds_[scans[i].vehicle] || builds_.back())) return;
    std::vector<Eigen::Vector3d> p;
    p.reserve(scans[i].points_N->size());
    for (const auto& q : *scans[i].points_N) p.push_back(core::MapFrame::NavToWorld(q));
    updates[i] = maps_.back().ComputeUpdate(core::MapFrame::NavToWorld(*scans[i].origin_N), p, false);
  });
  core::ParallelFor(2, [&](std::size_t which) {
    for (std::size_t i = 0; i < scans.size(); ++i) {
      const std::size_t m = which == 0 ? scans[i].vehicle : maps_.size() - 1;
      if (!builds_[m]) continue;
      maps_[m].Apply(scans[i].update ? *scans[i].update : updates[i]);
      if (!out_.empty()) dems_[m].Add(*scans[i].points_N);  // a viewer writes no DEM
    }
  });
  if (clouds_.empty()) return updates;
  for (const Scan& s : scans) {
    const auto rgb = KindColour(w_.vehicles[s.vehicle].kind);
    clouds_[s.vehicle]->Append(*s.points_N, rgb);
    clouds_.back()->Append(*s.points_N, rgb);
  }
  return updates;
}

DemFigures CloudsAndMaps::WriteVehicle(std::size_t v) {
  clouds_[v]->Close();
  const std::string name = w_.vehicles[v].name + suffix_;
  map(v).WriteBinary((out_ / "maps" / (name + ".bt")).string());
  return dem(v).Write((out_ / "maps" / (name + "_dem.tif")).string());
}

DemFigures CloudsAndMaps::WriteMerged() {
  clouds_.back()->Close();
  const std::string name = "merged" + suffix_;
  merged_map().WriteBinary((out_ / "maps" / (name + ".bt")).string());
  return dem(maps_.size() - 1).Write((out_ / "maps" / (name + "_dem.tif")).string());
}

}  // namespace marssim::app
