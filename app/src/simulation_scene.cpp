#include "marssim/app/simulation_scene.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cstdio>

#include "marssim/app/outputs.hpp"
#include "marssim/core/error.hpp"

namespace marssim::app {
namespace {

constexpr core::Time kPathStep = core::kNanosecondsPerSecond / 10;  // truth paths drawn at 10 Hz
constexpr core::Time kBeamPersistence = core::kNanosecondsPerSecond / 10;  // a scan's beams stay this long

Eigen::Isometry3d ToW(const Eigen::Isometry3d& X_NF) {
  Eigen::Isometry3d X_WF = Eigen::Isometry3d::Identity();
  X_WF.linear() = core::MapFrame::R_NM().transpose() * X_NF.linear();
  X_WF.translation() = core::MapFrame::NavToWorld(X_NF.translation());
  return X_WF;
}

Eigen::Vector3f PointW(const Eigen::Vector3d& p_N) { return core::MapFrame::NavToWorld(p_N).cast<float>(); }

std::vector<std::string> Kinds(const World& w) {
  std::vector<std::string> kinds;
  for (const VehicleModel& v : w.vehicles) kinds.push_back(v.kind);
  return kinds;
}

/// The truth pose of a vehicle at t as drawn: body forward-left-up in W.
Eigen::Isometry3d BodyPoseW(const vehicles::Trajectory& truth_NB, core::Time t) {
  // B is forward-right-down; the models are forward-left-up (a half turn about x).
  Eigen::Isometry3d X_BF = Eigen::Isometry3d::Identity();
  X_BF.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  return ToW(truth_NB.X_NB(t) * X_BF);
}

/// Where a vehicle is meant to be within the scene, in W (the future is not
/// simulated yet): its route's waypoints at their heights above the ground, up
/// to where it gets by the scene's end at the legs' speeds (holds included).
std::vector<Eigen::Vector3d> RoutePointsW(const World& w, std::size_t v) {
  const VehicleConfig& c = w.config.vehicles[v];
  const Eigen::Vector3d& o = w.frame.origin_M();
  std::vector<Eigen::Vector3d> points;
  auto add = [&](const Eigen::Vector2d& en_M, double agl) {
    const double ground = w.grid->ElevationAt(en_M.x(), en_M.y()).value_or(o.z());
    points.emplace_back(en_M.x() - o.x(), en_M.y() - o.y(), ground + agl - o.z());
  };
  double t_s = 0.0;
  for (std::size_t k = 0; k < c.mission.size() && t_s <= w.config.duration_s; ++k) {
    const MissionWaypointConfig& m = c.mission[k];
    Eigen::Vector2d at(m.east_m, m.north_m);
    if (k > 0) {
      const Eigen::Vector2d from(c.mission[k - 1].east_m, c.mission[k - 1].north_m);
      const double leg_s = (at - from).norm() / m.speed_mps;
      if (t_s + leg_s > w.config.duration_s) at = from + (w.config.duration_s - t_s) / leg_s * (at - from);
      t_s += leg_s + m.hold_s;
    } else {
      t_s += m.hold_s;  // a wait at the start
    }
    add(at, m.agl_m);
  }
  for (const WaypointConfig& p : c.trajectory) {
    const double until_s = std::min(p.t_s, w.config.duration_s);
    const Eigen::Vector3d at = w.vehicles[v].route_M->X_NB(core::FromSeconds(until_s)).translation();
    add(at.head<2>(), p.agl_m);
    if (p.t_s >= w.config.duration_s) break;
  }
  return points;
}

}  // namespace

SimulationScene::SimulationScene(const World& w)
    : world_(w), graph_(w.grid.get(), w.frame.origin_M(), w.meshes_M, Kinds(w)), cloud_sent_(w.vehicles.size(), 0),
      paths_W_(w.vehicles.size()), X_WF_(w.vehicles.size(), Eigen::Isometry3d::Identity()) {
  // The camera frames the meshes and everywhere the vehicles are meant to go;
  // a scene of neither frames the whole terrain.
  Eigen::AlignedBox3d box;
  if (!w.meshes_M.empty()) {
    Eigen::Vector3d lo, hi;
    graph_.GetStaticBounds(&lo, &hi);
    box.extend(lo);
    box.extend(hi);
  }
  for (std::size_t v = 0; v < w.vehicles.size(); ++v) {
    const std::vector<Eigen::Vector3d> route = RoutePointsW(w, v);
    for (const Eigen::Vector3d& p : route) box.extend(p);
    if (!route.empty()) X_WF_[v].translation() = route.front();  // until the first Update
  }
  if (box.isEmpty() || box.sizes().maxCoeff() < 1.0) {
    Eigen::Vector3d lo, hi;
    graph_.GetStaticBounds(&lo, &hi);
    box.extend(lo);
    box.extend(hi);
  }
  focus_min_W_ = box.min() - Eigen::Vector3d::Constant(1.0);
  focus_max_W_ = box.max() + Eigen::Vector3d::Constant(1.0);
}

void SimulationScene::Update(Simulation& sim, double voxel_period_s) {
  const core::Time t = sim.time();
  std::vector<render::VehiclePose> poses;
  std::vector<render::BeamFan> fans;
  for (std::size_t v = 0; v < world_.vehicles.size(); ++v) {
    const VehicleModel& vi = world_.vehicles[v];
    const vehicles::Trajectory& truth = sim.truth(v);
    render::VehiclePose pose;
    pose.X_WB = X_WF_[v] = BodyPoseW(truth, t);
    for (const LaserInstance& l : vi.lasers) pose.X_WL.push_back(ToW(truth.X_NB(t) * l.mount.X_BL(t)));
    poses.push_back(pose);
    for (const LatestScan& s : sim.latest_scans()[v]) {
      if (s.t_first < 0 || t - s.t_first > kBeamPersistence) continue;
      render::BeamFan fan{PointW(s.origin_N), {}};
      for (const auto& p : s.points_N) fan.ends_W.push_back(PointW(p));
      fans.push_back(std::move(fan));
    }
    const std::vector<Eigen::Vector3d>& cloud = sim.cloud_N(v);
    if (cloud.size() > cloud_sent_[v]) {
      std::vector<Eigen::Vector3f> fresh;
      fresh.reserve(cloud.size() - cloud_sent_[v]);
      for (std::size_t k = cloud_sent_[v]; k < cloud.size(); ++k) fresh.push_back(PointW(cloud[k]));
      graph_.AppendCloud(v, fresh, {KindColour(vi.kind)});
      cloud_sent_[v] = cloud.size();
    }
  }
  graph_.SetVehiclePoses(poses);
  graph_.SetBeams(fans);

  for (core::Time s = path_until_ + kPathStep; s <= t; s += kPathStep) {
    for (std::size_t v = 0; v < world_.vehicles.size(); ++v) {
      paths_W_[v].push_back(BodyPoseW(sim.truth(v), s).translation().cast<float>());
    }
    path_until_ = s;
  }
  std::vector<std::vector<Eigen::Vector3f>> paths = paths_W_;
  for (std::size_t v = 0; v < world_.vehicles.size(); ++v) {
    paths[v].push_back(poses[v].X_WB.translation().cast<float>());
  }
  graph_.SetTrajectories(paths);

  const double t_s = core::ToSeconds(t);
  if (graph_.layers().has(render::Layer::kOctomap) && t_s - voxels_at_s_ >= voxel_period_s) {
    const estimation::OccupancyMapper& map = sim.merged_map();
    std::vector<render::Voxel> voxels;
    for (const auto& [index, tree] : map.tiles()) {
      const Eigen::Vector3f o = map.tile_origin(index).cast<float>();
      for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
        if (!tree->isNodeOccupied(*it)) continue;
        const octomap::point3d c = it.getCoordinate();
        voxels.push_back({o + Eigen::Vector3f(c.x(), c.y(), c.z()), static_cast<float>(it.getSize())});
      }
    }
    graph_.SetVoxels(voxels);
    voxels_at_s_ = t_s;
  }
}

std::string SimulationScene::HudText(const Simulation& sim, double real_time_factor) const {
  char text[256];
  const double t = core::ToSeconds(sim.time());
  std::snprintf(text, sizeof text, "%s   t = %.2f / %.0f s   real-time factor %.2f", world_.config.name.c_str(), t,
                world_.config.duration_s, real_time_factor);
  return text;
}

render::CameraContext SimulationScene::Context(const render::CameraSpec& spec) const {
  render::CameraContext c;
  c.focus_min_W = focus_min_W_;
  c.focus_max_W = focus_max_W_;
  c.origin_M = world_.frame.origin_M();
  if (spec.mode == render::CameraSpec::Mode::kFollow) {
    std::string names;
    for (std::size_t v = 0; v < world_.vehicles.size(); ++v) {
      const std::string& name = world_.vehicles[v].name;
      names += (names.empty() ? "" : ", ") + name;
      if (name != spec.vehicle) continue;
      c.vehicle_W = X_WF_[v].translation();
      const Eigen::Vector3d forward = X_WF_[v].linear().col(0);
      c.vehicle_yaw_rad = std::atan2(forward.y(), forward.x());
      return c;
    }
    throw core::InputError("camera follow:" + spec.vehicle + ": the scene has no vehicle of that name (it has " +
                           names + ")");
  }
  return c;
}

}  // namespace marssim::app
