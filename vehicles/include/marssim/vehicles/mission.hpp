#pragma once
// What a mission is (waypoints, the vehicle that flies or drives it, where it
// starts) and how far along it a vehicle has come.
#include <Eigen/Geometry>

#include <string>
#include <variant>
#include <vector>

#include "marssim/vehicles/ground_contact.hpp"
#include "marssim/vehicles/path.hpp"
#include "marssim/vehicles/quadrotor.hpp"
#include "marssim/vehicles/ugv.hpp"

namespace marssim::vehicles {

/// A mission leg's end: where to go (W: x east, y north, relative to the
/// scene origin), how fast, how high (UAV: above the terrain below the
/// waypoint) and how long to hold there.
struct MissionWaypoint {
  Eigen::Vector2d xy_W = Eigen::Vector2d::Zero();
  double speed_mps = 0.5;
  double agl_m = 0.0;
  double hold_s = 0.0;
};

struct VehicleSpec {
  std::string name;
  std::variant<UgvParams, QuadrotorParams> params;
  std::vector<MissionWaypoint> mission;  // the first is the start
  double start_yaw_rad = 0.0;            // heading, from north toward east

  bool is_ugv() const { return std::holds_alternative<UgvParams>(params); }
};

/// The steepest ground a UGV may start on: it rests on regolith (μ ≈ 0.7,
/// 35°) with margin. Scenes refuse steeper starts when they load.
constexpr double kMaxUgvStartSlopeDeg = 30.0;

/// Slope of the plane through the ground under a UGV's four wheels at its
/// mission start [deg], the plane it starts settled on.
double UgvStartSlopeDeg(const TerrainSurface& ground, const VehicleSpec& spec);

/// A UGV's start pose X_WB (forward-right-down): settled on the plane through
/// the ground under its four wheels (what the rocker-differential takes), not
/// the normal of the one cell under its centre, which on a rock can lean 50°;
/// its body sits on that plane at the wheels' free reach.
Eigen::Isometry3d UgvStartPose(const TerrainSurface& ground, const VehicleSpec& spec, const UgvParams& params);

/// A quadrotor's start pose X_WB: on its feet on the ground under the first
/// waypoint, or level at that waypoint's agl when it is above 0.3 m (a UAV that
/// starts flying; see StartsAirborne).
Eigen::Isometry3d QuadrotorStartPose(const TerrainSurface& ground, const VehicleSpec& spec, const QuadrotorParams& params);
bool StartsAirborne(const VehicleSpec& spec);

/// The mission as a 3-D path in W: UAV heights above the terrain under each waypoint.
Path MissionPath(const TerrainSurface& ground, const VehicleSpec& spec);

/// How far along its mission a vehicle is: the current leg, holds at
/// waypoints, and cross-track statistics of the positions it was given.
class MissionProgress {
 public:
  MissionProgress(const TerrainSurface& ground, const VehicleSpec& spec);

  /// Advances with the vehicle at q_W (within `arrive_m` of a leg's end, or
  /// past it, starts the next leg) and returns the commanded speed (0 while
  /// holding or done); *s is the fraction along the current leg.
  double Advance(const Eigen::Vector3d& q_W, double dt, double arrive_m, double* s);

  const Path& path() const { return path_; }
  std::size_t leg() const { return leg_; }
  /// The current leg, clamped to the last one.
  std::size_t current_segment() const { return std::min(leg_, path_.segments() - 1); }
  bool holding() const { return hold_left_s_ >= 0.0; }
  /// Holding at the first waypoint, before any leg (where it holds is where it starts).
  bool holding_at_start() const { return holding() && holding_at_start_; }
  bool done() const { return done_; }
  bool on_last_leg() const { return leg_ + 1 >= path_.segments(); }
  double cross_track_rms_m() const;
  double cross_track_max_m() const { return xte_max_; }

 private:
  std::vector<MissionWaypoint> mission_;
  Path path_;
  bool flying_;
  std::size_t leg_ = 0;
  double hold_left_s_ = -1.0;  // < 0: not holding
  bool holding_at_start_ = false;  // the hold is the first waypoint's: no leg is done when it ends
  double xte_sum2_ = 0.0, xte_max_ = 0.0;
  std::size_t xte_n_ = 0;
  bool done_ = false;
};

}  // namespace marssim::vehicles
