#include "reference_products.hpp"

#include "marssim/core/parallel.hpp"

namespace marssim::app {

ReferenceProducts::ReferenceProducts(const World& w, const std::filesystem::path& out) : w_(w), out_(out) {
  for (const VehicleModel& v : w.vehicles) {
    vehicles_.emplace_back(w.config.evaluation);
    latest_.emplace_back(v.lasers.size());
    if (!out.empty()) vehicles_.back().cloud = std::make_unique<PlyStream>((out / "clouds" / (v.name + ".ply")).string(), w.frame);
  }
  for (std::size_t k = 0; k <= w.vehicles.size(); ++k) maps_.emplace_back(w.config.mapping);
  if (!out.empty()) merged_cloud_ = std::make_unique<PlyStream>((out / "clouds" / "merged.ply").string(), w.frame);
}

std::vector<float> ReferenceProducts::SurfaceDistancesOf(const SimulatedScan& scan) const {
  if (out_.empty()) return {};
  return SurfaceDistances(*w_.scene, scan.points_N, scan.normals_N);
}

void ReferenceProducts::Map(const std::vector<ScanJob>& jobs, const std::vector<SimulatedScan>& scans) {
  std::vector<estimation::ScanUpdate> updates(scans.size());
  core::ParallelFor(scans.size(), [&](std::size_t i) {
    std::vector<Eigen::Vector3d> p;
    p.reserve(scans[i].points_N.size());
    for (const auto& q : scans[i].points_N) p.push_back(core::MapFrame::NavToWorld(q));
    updates[i] = maps_.back().ComputeUpdate(core::MapFrame::NavToWorld(scans[i].origin_N), p, false);
  });
  core::ParallelFor(2, [&](std::size_t which) {
    for (std::size_t i = 0; i < scans.size(); ++i) maps_[which == 0 ? jobs[i].vehicle : maps_.size() - 1].Apply(updates[i]);
  });
}

void ReferenceProducts::Add(const ScanJob& job, SimulatedScan& r, const std::vector<float>& distances) {
  VehicleProducts& v = vehicles_[job.vehicle];
  if (v.cloud) {
    const auto rgb = KindColour(w_.vehicles[job.vehicle].kind);
    v.cloud->Append(r.points_N, rgb);
    merged_cloud_->Append(r.points_N, rgb);
    v.surface.Add(distances);
    std::vector<float> terrain_part, mesh_part;
    for (std::size_t k = 0; k < distances.size(); ++k) {
      (terrain::RayScene::IsTerrain(r.surfaces[k]) ? terrain_part : mesh_part).push_back(distances[k]);
    }
    v.on_terrain.Add(terrain_part);
    v.on_meshes.Add(mesh_part);
  }
  v.sample.Add(r.points_N);
  v.points += r.points_N.size();
  ++v.scans;
  LatestScan& latest = latest_[job.vehicle][job.laser];
  latest.t_first = job.t_first;
  latest.origin_N = r.origin_N;
  latest.points_N = std::move(r.points_N);
}

void ReferenceProducts::WriteVehicle(std::size_t v) {
  vehicles_[v].cloud->Close();
  maps_[v].WriteBinary((out_ / "maps" / (w_.vehicles[v].name + ".bt")).string());
}

void ReferenceProducts::WriteMerged() {
  merged_cloud_->Close();
  maps_.back().WriteBinary((out_ / "maps" / "merged.bt").string());
}

}  // namespace marssim::app
