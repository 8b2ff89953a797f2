// `marssim bench mapping`: OctoMap's plain insertPointCloud against the
// mapper's exact fast path, on the same simulated scans, with the trees compared.
#include <octomap/OcTree.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <iostream>
#include <sstream>

#include "bench_scans.hpp"
#include "marssim/app/commands.hpp"
#include "marssim/app/world.hpp"
#include "marssim/core/error.hpp"
#include "marssim/core/parallel.hpp"
#include "marssim/estimation/occupancy_mapper.hpp"

namespace marssim::app {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct RecordedScan {
  Eigen::Vector3d origin;                // local ENU (the mapper's frame)
  std::vector<Eigen::Vector3d> points;
};

/// The bench's scans in the mapper's frame (local ENU).
std::vector<RecordedScan> Record(const terrain::RayScene& scene, const terrain::HeightGrid& grid,
                                 const core::MapFrame& frame, bool turret, double seconds) {
  std::vector<RecordedScan> scans;
  for (const BenchScan& s : SimulateBenchScans(scene, grid, frame, {turret, seconds, false, 0.0})) {
    RecordedScan r{core::MapFrame::NavToWorld(s.origin_N), {}};
    for (const auto& p : s.points_N) r.points.push_back(core::MapFrame::NavToWorld(p));
    scans.push_back(std::move(r));
  }
  return scans;
}

std::string Serialised(const octomap::OcTree& tree) {
  std::stringstream s;
  tree.writeData(s);
  return s.str();
}

nlohmann::ordered_json Compare(const std::vector<RecordedScan>& scans, const estimation::OccupancyMapConfig& config) {
  std::size_t points = 0;
  octomap::OcTree plain(config.resolution_m);
  plain.setProbHit(config.prob_hit);
  plain.setProbMiss(config.prob_miss);
  plain.setClampingThresMin(config.clamp_min);
  plain.setClampingThresMax(config.clamp_max);
  auto t = Clock::now();
  for (const RecordedScan& s : scans) {
    octomap::Pointcloud cloud;
    for (const auto& p : s.points) cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
    points += s.points.size();
    const Eigen::Vector3f o = s.origin.cast<float>();
    plain.insertPointCloud(cloud, octomap::point3d(o.x(), o.y(), o.z()), config.max_range_m, false, false);
  }
  const double plain_s = Since(t);
  nlohmann::ordered_json j;
  j["scans"] = scans.size();
  j["points"] = points;
  j["plain_insert_s"] = plain_s;
  j["plain_points_per_s"] = points / plain_s;
  // As a run maps: the scans of each simulated second cast in parallel, then applied in order.
  for (const bool parallel : {false, true}) {
    estimation::OccupancyMapper fast(config);
    t = Clock::now();
    constexpr std::size_t kBatch = 40;
    for (std::size_t b = 0; b < scans.size(); b += kBatch) {
      std::vector<estimation::ScanUpdate> updates(std::min(kBatch, scans.size() - b));
      auto cast = [&](std::size_t i) { updates[i] = fast.ComputeUpdate(scans[b + i].origin, scans[b + i].points, false); };
      if (parallel) {
        core::ParallelFor(updates.size(), cast);
      } else {
        for (std::size_t i = 0; i < updates.size(); ++i) cast(i);
      }
      for (const auto& u : updates) fast.Apply(u);
    }
    const double fast_s = Since(t);
    const std::string tag = parallel ? "fast_" + std::to_string(core::WorkerCount()) + "_threads" : "fast_1_thread";
    j[tag + "_s"] = fast_s;
    j[tag + "_points_per_s"] = points / fast_s;
    j[tag + "_speedup"] = plain_s / fast_s;
    j[tag + "_identical_tree"] = fast.tree() == plain && Serialised(fast.tree()) == Serialised(plain);
  }
  j["tree_nodes"] = plain.size();
  return j;
}

}  // namespace

void BenchMapping(const BenchMappingOptions& o) {
  if (!(o.seconds >= 0.1 && o.seconds <= 600.0)) throw core::InputError("--seconds must be in [0.1, 600]");
  if (o.scanner != "both" && o.scanner != "turret" && o.scanner != "uav") {
    throw core::InputError("--scanner must be turret, uav or both, got '" + o.scanner + "'");
  }
  const terrain::HeightGrid grid = BenchTerrain();
  const core::MapFrame frame = FrameForGrid(grid);
  const terrain::RayScene scene(grid, frame, {});
  estimation::OccupancyMapConfig config;
  config.resolution_m = 0.1;
  config.max_range_m = 30.0;
  nlohmann::ordered_json j;
  j["resolution_m"] = config.resolution_m;
  j["max_range_m"] = config.max_range_m;
  j["threads"] = core::WorkerCount();
  for (const bool turret : {true, false}) {
    if (o.scanner != "both" && (o.scanner == "turret") != turret) continue;
    const auto scans = Record(scene, grid, frame, turret, o.seconds);
    const nlohmann::ordered_json r = Compare(scans, config);
    std::cerr << (turret ? "turret sweep" : "vertical UAV scan") << ": plain " << r["plain_points_per_s"].get<double>() / 1e6
              << " Mpoints/s, fast " << r["fast_" + std::to_string(core::WorkerCount()) + "_threads_speedup"].get<double>()
              << "x\n";
    j[turret ? "ugv_turret" : "uav_vertical"] = r;
  }
  std::cout << j.dump() << std::endl;
}

}  // namespace marssim::app
