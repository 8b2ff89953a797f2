#pragma once
#include <Eigen/Geometry>

#include <string>

namespace marssim::render {

/// How a frame is looked at. Render coordinates W are the scene's local ENU
/// frame: map axes (x east, y north, z up) with the origin at the scene origin,
/// so that float vertices keep millimetres at map coordinates of 10⁶ m.
struct CameraSpec {
  enum class Mode { kOrbit, kTop, kSide, kFollow, kFixed };
  Mode mode = Mode::kOrbit;
  std::string vehicle;                           // kFollow
  Eigen::Vector3d eye_M = Eigen::Vector3d::Zero();     // kFixed, map coordinates
  Eigen::Vector3d target_M = Eigen::Vector3d::Zero();
  double orbit_period_s = 120.0;                 // kOrbit: one turn per this much sim time

  /// "orbit", "top", "side" (from the south, nearly level), "follow:NAME" or "E,N,U:E,N,U" (eye:target, map metres);
  /// an InputError naming the text and the expected forms.
  static CameraSpec Parse(const std::string& text);
};

/// A look-at view in W.
struct View {
  Eigen::Vector3d eye_W, target_W, up_W;
  double vertical_fov_deg = 40.0;
  /// Clip planes, fixed by the view alone so that toggling a layer cannot move
  /// them (and change the depth test where the layer is not).
  double near_m = 0.05, far_m = 1000.0;
};

/// What the camera is about: the box it frames, and for kFollow the vehicle's pose.
struct CameraContext {
  Eigen::Vector3d focus_min_W, focus_max_W;
  Eigen::Vector3d vehicle_W = Eigen::Vector3d::Zero();  // kFollow
  double vehicle_yaw_rad = 0.0;                         // heading of the body x axis, from east toward north
  Eigen::Vector3d origin_M = Eigen::Vector3d::Zero();   // the scene origin, for kFixed
};

/// The view of `spec` at sim time t_s. Orbit and top frame the whole focus box
/// (a frame of height `aspect`⁻¹ of its width sees all of it).
View ViewAt(const CameraSpec& spec, const CameraContext& context, double t_s, double aspect);

}  // namespace marssim::render
