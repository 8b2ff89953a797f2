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
/// last update, the merged map's occupied voxels and the truth paths.
class SimulationScene {
 public:
  explicit SimulationScene(const World& world);

  render::SceneGraph& graph() { return graph_; }
  /// Brings every layer up to sim.time(). The voxels are refreshed only while the
  /// octomap layer is shown and at most every `voxel_period_s` of sim time.
  void Update(Simulation& sim, double voxel_period_s = 0.0);
  /// The HUD line: scene, sim time and a real-time factor (sim seconds per wall second).
  std::string HudText(const Simulation& sim, double real_time_factor) const;
  /// Camera context at t_s; an InputError when a followed vehicle does not exist.
  render::CameraContext Context(const render::CameraSpec& spec, double t_s) const;

 private:
  const World& world_;
  render::SceneGraph graph_;
  std::vector<std::size_t> cloud_sent_;  // points already in the graph, per vehicle
  std::vector<std::vector<Eigen::Vector3f>> paths_W_;
  core::Time path_until_ = -1;
  double voxels_at_s_ = -1e300;
  Eigen::Vector3d focus_min_W_, focus_max_W_;
};

/// The scene's truth pose of a vehicle at t as drawn: body forward-left-up in W.
Eigen::Isometry3d BodyPoseW(const VehicleInstance& v, core::Time t);

}  // namespace marssim::app
