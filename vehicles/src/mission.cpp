#include "marssim/vehicles/mission.hpp"

#include <algorithm>
#include <cmath>

#include "marssim/core/rotation.hpp"

namespace marssim::vehicles {
namespace {

constexpr double kAirborneAglM = 0.3;  // a first waypoint higher than this starts flying

/// Start pose at heading ψ (from north): resting on the ground plane under the
/// first waypoint (`z_offset` above it along its normal), or level at its agl
/// when the vehicle starts airborne.
Eigen::Isometry3d StartPose(const TerrainSurface& ground, const VehicleSpec& v, double z_offset,
                            const Eigen::Vector3d& n_ground = Eigen::Vector3d::Zero()) {
  const MissionWaypoint& w = v.mission.front();
  Eigen::Vector3d n = n_ground.isZero() ? Eigen::Vector3d::UnitZ() : n_ground;
  const double h = ground.Height(w.xy_W.x(), w.xy_W.y(), n_ground.isZero() ? &n : nullptr).value_or(0.0);
  if (StartsAirborne(v)) n = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d heading(std::sin(v.start_yaw_rad), std::cos(v.start_yaw_rad), 0.0);  // east, north
  const Eigen::Vector3d x = (heading - heading.dot(n) * n).normalized(), z = -n;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << x, z.cross(x), z;  // forward-right-down
  X.translation() = Eigen::Vector3d(w.xy_W.x(), w.xy_W.y(), h) + (StartsAirborne(v) ? w.agl_m : 0.0) * n + z_offset * n;
  return X;
}

/// The least-squares plane z = a + b·dx + c·dy through the ground under a
/// UGV's four wheels at its start (dx, dy from the first waypoint); a wheel off
/// the DEM takes the height under the centre.
Eigen::Vector3d StartPlane(const TerrainSurface& ground, const VehicleSpec& v, const UgvParams& p) {
  const Eigen::Vector2d c = v.mission.front().xy_W;
  const Eigen::Vector2d fwd(std::sin(v.start_yaw_rad), std::cos(v.start_yaw_rad)), right(fwd.y(), -fwd.x());
  const double centre = ground.Height(c.x(), c.y()).value_or(0.0);
  Eigen::Matrix<double, 4, 3> A;
  Eigen::Vector4d z;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d d = ((k & 1) ? 0.5 : -0.5) * p.wheelbase_m * fwd + ((k & 2) ? 0.5 : -0.5) * p.track_m * right;
    A.row(k) << 1.0, d.x(), d.y();
    z[k] = ground.Height(c.x() + d.x(), c.y() + d.y()).value_or(centre);
  }
  return A.colPivHouseholderQr().solve(z);
}

Eigen::Vector3d PlaneNormal(const Eigen::Vector3d& plane) { return Eigen::Vector3d(-plane[1], -plane[2], 1.0).normalized(); }

}  // namespace

bool StartsAirborne(const VehicleSpec& spec) { return spec.mission.front().agl_m > kAirborneAglM; }

Eigen::Isometry3d UgvStartPose(const TerrainSurface& ground, const VehicleSpec& v, const UgvParams& p) {
  const Eigen::Vector3d plane = StartPlane(ground, v, p), n = PlaneNormal(plane);
  Eigen::Isometry3d X = StartPose(ground, v, 0.0, n);
  X.translation().z() = plane[0];
  X.translation() += (0.5 * p.chassis_size_m.z() + p.suspension_travel_m + p.wheel_radius_m) * n;
  return X;
}

Eigen::Isometry3d QuadrotorStartPose(const TerrainSurface& ground, const VehicleSpec& v, const QuadrotorParams& p) {
  return StartPose(ground, v, 0.5 * p.body_size_m.z() + 0.02);
}

double UgvStartSlopeDeg(const TerrainSurface& ground, const VehicleSpec& spec) {
  const Eigen::Vector3d n = PlaneNormal(StartPlane(ground, spec, std::get<UgvParams>(spec.params)));
  return core::RadToDeg(std::acos(std::clamp(n.z(), -1.0, 1.0)));
}

Path MissionPath(const TerrainSurface& ground, const VehicleSpec& v) {
  std::vector<Eigen::Vector3d> p;
  for (const MissionWaypoint& w : v.mission) {
    const double h = ground.Height(w.xy_W.x(), w.xy_W.y()).value_or(0.0);
    p.emplace_back(w.xy_W.x(), w.xy_W.y(), v.is_ugv() ? h : h + w.agl_m);
  }
  if (p.size() == 1) p.push_back(p.front());
  return Path(p);
}

MissionProgress::MissionProgress(const TerrainSurface& ground, const VehicleSpec& spec)
    : mission_(spec.mission), path_(MissionPath(ground, spec)), flying_(!spec.is_ugv()) {
  // The first waypoint's hold is a wait at the start (an INS aligning, say).
  if (!mission_.empty() && mission_.front().hold_s > 0.0) {
    hold_left_s_ = mission_.front().hold_s;
    holding_at_start_ = true;
  }
}

double MissionProgress::Advance(const Eigen::Vector3d& q, double dt, double arrive_m, double* s) {
  if (path_.segments() == 0 || mission_.size() < 2) {
    done_ = true;
    *s = 1.0;
    return 0.0;
  }
  if (hold_left_s_ >= 0.0) {
    hold_left_s_ -= dt;
    if (hold_left_s_ < 0.0 && !holding_at_start_) ++leg_;
    if (hold_left_s_ < 0.0) holding_at_start_ = false;
    *s = 1.0;
    return 0.0;
  }
  path_.Closest(current_segment(), q, s);
  const Eigen::Vector3d end = path_.point(std::min(leg_ + 1, path_.segments()));
  if (!done_ && ((q - end).head<2>().norm() < arrive_m || *s >= 1.0)) {
    if (on_last_leg()) {
      done_ = true;
    } else if (mission_[leg_ + 1].hold_s > 0.0) {
      hold_left_s_ = mission_[leg_ + 1].hold_s;
    } else {
      ++leg_;
    }
  }
  if (done_) return 0.0;
  const double xte = path_.CrossTrack(q, flying_);
  xte_sum2_ += xte * xte;
  xte_max_ = std::max(xte_max_, xte);
  ++xte_n_;
  return mission_[leg_ + 1].speed_mps;
}

double MissionProgress::cross_track_rms_m() const { return xte_n_ ? std::sqrt(xte_sum2_ / xte_n_) : 0.0; }

}  // namespace marssim::vehicles
