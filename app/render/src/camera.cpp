#include "marssim/render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "marssim/core/error.hpp"
#include "marssim/core/text_fields.hpp"

namespace marssim::render {
namespace {

constexpr double kPi = 3.14159265358979323846;
const char* const kExpected = "expected orbit, top, side, follow:VEHICLE or E,N,U:E,N,U (eye:target in map metres)";

bool ParseTriple(const std::string& text, Eigen::Vector3d* v) {
  try {
    const std::vector<double> values = core::ParseNumberList(text, "--camera", kExpected);
    if (values.size() != 3) return false;
    *v = Eigen::Vector3d(values[0], values[1], values[2]);
    return true;
  } catch (const core::InputError&) {
    return false;  // the caller names the whole camera text
  }
}

}  // namespace

CameraSpec CameraSpec::Parse(const std::string& text) {
  CameraSpec spec;
  if (text == "orbit") return spec;
  if (text == "top") {
    spec.mode = Mode::kTop;
    return spec;
  }
  if (text == "side") {
    spec.mode = Mode::kSide;
    return spec;
  }
  if (text.rfind("follow:", 0) == 0 && text.size() > 7) {
    spec.mode = Mode::kFollow;
    spec.vehicle = text.substr(7);
    return spec;
  }
  const std::size_t colon = text.find(':');
  if (colon != std::string::npos && ParseTriple(text.substr(0, colon), &spec.eye_M) &&
      ParseTriple(text.substr(colon + 1), &spec.target_M)) {
    if ((spec.eye_M - spec.target_M).norm() < 1e-6) {
      throw core::InputError("camera '" + text + "': eye and target are the same point");
    }
    spec.mode = Mode::kFixed;
    return spec;
  }
  throw core::InputError("unknown camera '" + text + "' (" + kExpected + ")");
}

View ViewAt(const CameraSpec& spec, const CameraContext& c, double t_s, double aspect) {
  View v;
  const Eigen::Vector3d centre = 0.5 * (c.focus_min_W + c.focus_max_W);
  const Eigen::Vector3d extent = c.focus_max_W - c.focus_min_W;
  const double half_fov = 0.5 * v.vertical_fov_deg * kPi / 180.0;
  // Distance at which a sphere around the box fits the narrower of the two fields of view.
  const double radius = std::max(1.0, 0.5 * extent.norm());
  const double fit = radius / std::sin(std::min(half_fov, std::atan(std::tan(half_fov) * aspect)));
  switch (spec.mode) {
    case CameraSpec::Mode::kOrbit: {
      // Starts south-west of the focus, 30° above the horizon, and turns counter-clockwise.
      const double azimuth = -0.75 * kPi + 2.0 * kPi * t_s / spec.orbit_period_s;
      const double elevation = 30.0 * kPi / 180.0;
      v.target_W = centre;
      v.eye_W = centre + fit * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                               std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
      v.up_W = Eigen::Vector3d::UnitZ();
      break;
    }
    case CameraSpec::Mode::kTop: {
      // The box's footprint fills the frame; north is up.
      const double half = std::max(0.5 * extent.y(), 0.5 * extent.x() / aspect);
      v.target_W = centre;
      v.eye_W = Eigen::Vector3d(centre.x(), centre.y(), c.focus_max_W.z() + std::max(1.0, half) / std::tan(half_fov));
      v.up_W = Eigen::Vector3d::UnitY();
      break;
    }
    case CameraSpec::Mode::kSide: {
      // From the south, 5° above the horizon: the focus box's long side for a vehicle parked east-west.
      const double elevation = 5.0 * kPi / 180.0;
      v.target_W = centre;
      v.eye_W = centre + fit * Eigen::Vector3d(0.0, -std::cos(elevation), std::sin(elevation));
      v.up_W = Eigen::Vector3d::UnitZ();
      break;
    }
    case CameraSpec::Mode::kFollow: {
      // Behind and above the vehicle, looking along its heading.
      const Eigen::Vector3d heading(std::cos(c.vehicle_yaw_rad), std::sin(c.vehicle_yaw_rad), 0.0);
      v.target_W = c.vehicle_W + 0.5 * heading;
      v.eye_W = c.vehicle_W - 5.0 * heading + Eigen::Vector3d(0, 0, 2.5);
      v.up_W = Eigen::Vector3d::UnitZ();
      break;
    }
    case CameraSpec::Mode::kFixed: {
      v.eye_W = spec.eye_M - c.origin_M;
      v.target_W = spec.target_M - c.origin_M;
      const Eigen::Vector3d look = (v.target_W - v.eye_W).normalized();
      v.up_W = std::abs(look.z()) > 0.99 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
      break;
    }
  }
  // A depth range of 5·10⁴ keeps 24-bit depth at millimetres on the focus (resolution ≈ d²/(near·2²⁴)).
  const double d = (v.target_W - v.eye_W).norm();
  v.near_m = std::max(0.02, d / 1000.0);
  v.far_m = std::max(1000.0, 50.0 * (d + radius));
  return v;
}

}  // namespace marssim::render
