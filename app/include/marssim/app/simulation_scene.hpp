#pragma once
#include <string>
#include <vector>

#include "marssim/app/runner.hpp"
#include "marssim/app/world.hpp"
#include "marssim/render/camera.hpp"
#include "marssim/render/scene_graph.hpp"

namespace marssim::app {

/// Keeps a render::SceneGraph in step with a running Simulation: vehicle and
/// scanner poses, the latest scan's beams, the cloud points gathered since the
/// last update, the merged map's occupied voxels and the truth paths. The
/// camera frames the meshes and the vehicles' routes.
class SimulationScene {
 public:
  explicit SimulationScene(const World& world);

  render::SceneGraph& graph() { return graph_; }
  /// Brings every layer up to sim.time(). The voxels are refreshed only while the
  /// octomap layer is shown and at most every `voxel_period_s` of sim time.
  void Update(Simulation& sim, double voxel_period_s = 0.0);
  /// The HUD line: scene, sim time and a real-time factor (sim seconds per wall second).
  std::string HudText(const Simulation& sim, double real_time_factor) const;
  /// Camera context as of the last Update (before it: the vehicles at their
  /// routes' first waypoints); an InputError when a followed vehicle does not exist.
  render::CameraContext Context(const render::CameraSpec& spec) const;
  /// Vehicle v as last drawn: body forward-left-up in W.
  const Eigen::Isometry3d& vehicle_pose_W(std::size_t v) const { return X_WF_.at(v); }

 private:
  const World& world_;
  render::SceneGraph graph_;
  std::vector<std::size_t> cloud_sent_;  // points already in the graph, per vehicle
  std::vector<std::vector<Eigen::Vector3f>> paths_W_;
  core::Time path_until_ = -1;
  double voxels_at_s_ = -1e300;
  Eigen::Vector3d focus_min_W_, focus_max_W_;
  std::vector<Eigen::Isometry3d> X_WF_;  // per vehicle, as last drawn
};

}  // namespace marssim::app
