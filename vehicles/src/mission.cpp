#include "marssim/vehicles/mission.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "marssim/core/atmosphere.hpp"
#include "marssim/core/rotation.hpp"
#include "path.hpp"

namespace marssim::vehicles {
namespace {

using core::Time;

constexpr double kStateRateHz = 100.0;

std::string Fixed(double v, int digits) {
  std::ostringstream s;
  s.precision(digits);
  s << std::fixed << v;
  return s.str();
}

/// ENU heading (from east, counter-clockwise) of a forward vector.
double HeadingEnu(const Eigen::Vector3d& forward_T) { return std::atan2(forward_T.y(), forward_T.x()); }

/// Start pose at heading ψ (from north): resting on the ground plane under the
/// first waypoint (`z_offset` above it along its normal), or level at its agl
/// when that is above 0.3 m (a UAV already flying).
Eigen::Isometry3d StartPose(const TerrainSurface& ground, const VehicleSpec& v, double z_offset,
                            const Eigen::Vector3d& n_ground = Eigen::Vector3d::Zero()) {
  const MissionWaypoint& w = v.mission.front();
  Eigen::Vector3d n = n_ground.isZero() ? Eigen::Vector3d::UnitZ() : n_ground;
  const double h = ground.Height(w.xy_T.x(), w.xy_T.y(), n_ground.isZero() ? &n : nullptr).value_or(0.0);
  if (w.agl_m > 0.3) n = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d heading(std::sin(v.start_yaw_rad), std::cos(v.start_yaw_rad), 0.0);  // east, north
  const Eigen::Vector3d x = (heading - heading.dot(n) * n).normalized(), z = -n;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << x, z.cross(x), z;  // forward-right-down
  X.translation() = Eigen::Vector3d(w.xy_T.x(), w.xy_T.y(), h) + (w.agl_m > 0.3 ? w.agl_m : 0.0) * n + z_offset * n;
  return X;
}

/// The least-squares plane z = a + b·dx + c·dy through the ground under a
/// UGV's four wheels at its start (dx, dy from the first waypoint); a wheel off
/// the DEM takes the height under the centre.
Eigen::Vector3d StartPlane(const TerrainSurface& ground, const VehicleSpec& v, const UgvParams& p) {
  const Eigen::Vector2d c = v.mission.front().xy_T;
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

/// A UGV starts settled: its attitude is the plane through the ground under its
/// four wheels (what the rocker-differential takes), not the normal of the one
/// cell under its centre, which on a rock can lean 50°; its body sits on that
/// plane at the wheels' free reach.
Eigen::Isometry3d UgvStartPose(const TerrainSurface& ground, const VehicleSpec& v, const UgvParams& p) {
  const Eigen::Vector3d plane = StartPlane(ground, v, p), n = PlaneNormal(plane);
  Eigen::Isometry3d X = StartPose(ground, v, 0.0, n);
  X.translation().z() = plane[0];
  X.translation() += (0.5 * p.chassis_size_m.z() + p.suspension_travel_m + p.wheel_radius_m) * n;
  return X;
}

/// The mission as a 3-D path: UAV heights above the terrain under each waypoint.
Path MissionPath(const TerrainSurface& ground, const VehicleSpec& v, bool flying) {
  std::vector<Eigen::Vector3d> p;
  for (const MissionWaypoint& w : v.mission) {
    const double h = ground.Height(w.xy_T.x(), w.xy_T.y()).value_or(0.0);
    p.emplace_back(w.xy_T.x(), w.xy_T.y(), flying ? h + w.agl_m : h);
  }
  if (p.size() == 1) p.push_back(p.front());
  return Path(p);
}

/// Shared mission bookkeeping: progress along legs, holds, cross-track statistics.
struct Progress {
  std::size_t leg = 0;
  double hold_left_s = -1.0;  // < 0: not holding
  double xte_sum2 = 0.0, xte_max = 0.0;
  std::size_t xte_n = 0;
  bool done = false;

  /// Advances along the path; returns the commanded speed (0 while holding or done).
  double Advance(const Path& path, const std::vector<MissionWaypoint>& m, const Eigen::Vector3d& q, double dt,
                 double arrive_m, bool flying, double* s) {
    if (path.segments() == 0 || m.size() < 2) {
      done = true;
      *s = 1.0;
      return 0.0;
    }
    if (hold_left_s >= 0.0) {
      hold_left_s -= dt;
      if (hold_left_s < 0.0) ++leg;
      *s = 1.0;
      return 0.0;
    }
    path.Closest(std::min(leg, path.segments() - 1), q, s);
    const Eigen::Vector3d end = path.point(std::min(leg + 1, path.segments()));
    if (!done && ((q - end).head<2>().norm() < arrive_m || *s >= 1.0)) {
      if (leg + 1 >= path.segments()) {
        done = true;
      } else if (m[leg + 1].hold_s > 0.0) {
        hold_left_s = m[leg + 1].hold_s;
      } else {
        ++leg;
      }
    }
    if (done) return 0.0;
    const double xte = path.CrossTrack(q, flying);
    xte_sum2 += xte * xte;
    xte_max = std::max(xte_max, xte);
    ++xte_n;
    return m[leg + 1].speed_mps;
  }
};

class UgvDriver {
 public:
  UgvDriver(PhysicsWorld& world, const TerrainSurface& ground, const VehicleSpec& spec)
      : spec_(spec), params_(std::get<UgvParams>(spec.params)),
        ugv_(world, params_, UgvStartPose(ground, spec, params_)),
        path_(MissionPath(ground, spec, false)) {}

  void Control(double dt) {
    const Eigen::Isometry3d X = ugv_.X_TB();
    const Eigen::Vector3d q = X.translation(), fwd = X.linear().col(0);
    double s;
    double v = progress_.Advance(path_, spec_.mission, q, dt, 0.15, false, &s);
    const std::size_t leg = std::min(progress_.leg, path_.segments() - 1);
    const double dist_end = (path_.point(path_.segments()) - q).head<2>().norm();
    if (progress_.leg + 1 >= path_.segments()) v = std::min(v, 0.6 * dist_end + 0.05);
    const Eigen::Vector3d target = path_.Ahead(leg, s, std::max(0.6, 1.5 * v));
    // Pure pursuit: curvature 2·y/L² of the target in body axes (y left).
    const Eigen::Vector2d d = (target - q).head<2>();
    const double yaw = HeadingEnu(fwd);
    const double dx = std::cos(yaw) * d.x() + std::sin(yaw) * d.y();
    const double dy = -std::sin(yaw) * d.x() + std::cos(yaw) * d.y();
    const double kappa = 2.0 * dy / std::max(1e-6, dx * dx + dy * dy);
    const double w_des = std::clamp(v * kappa, -1.0, 1.0);
    const double w_meas = ugv_.w_T().z();
    // Yaw-rate feedback makes up for the scrubbing that slows skid-steer turns.
    const double w_cmd = w_des + 2.0 * (w_des - w_meas);
    ugv_.SetWheelSpeeds(SkidSteerWheelSpeeds(params_, v, w_cmd));
    CheckStall(v, ugv_.v_T().dot(fwd), dt);
  }

  void CheckStall(double commanded, double forward_speed, double dt) {
    stall_s_ = (commanded > 0.05 && forward_speed < 0.2 * commanded) ? stall_s_ + dt : 0.0;
  }
  bool Stalled() const { return stall_s_ > 3.0; }

  Ugv& ugv() { return ugv_; }
  Progress& progress() { return progress_; }

 private:
  const VehicleSpec& spec_;
  UgvParams params_;
  Ugv ugv_;
  Path path_;
  Progress progress_;
  double stall_s_ = 0.0;
};

class QuadrotorPilot {
 public:
  QuadrotorPilot(PhysicsWorld& world, const TerrainSurface& ground, const VehicleSpec& spec, double rho)
      : spec_(spec), quad_(world, std::get<QuadrotorParams>(spec.params), rho,
                           StartPose(ground, spec, 0.5 * std::get<QuadrotorParams>(spec.params).body_size_m.z() + 0.02)),
        path_(MissionPath(ground, spec, true)), heading_(HeadingEnu(quad_.X_TF().linear().col(0))) {
    if (spec.mission.front().agl_m > 0.3) {
      const double hover = quad_.SpeedForThrust(quad_.params().mass_kg * world.planet().surface_gravity_mps2 / 4.0);
      quad_.SpinUp({hover, hover, hover, hover});
    }
    gravity_ = world.planet().surface_gravity_mps2;
  }

  void Control(double dt) {
    const QuadrotorParams& p = quad_.params();
    const Eigen::Isometry3d X = quad_.X_TF();
    const Eigen::Vector3d q = X.translation(), v = quad_.v_T();
    double s;
    double speed = progress_.Advance(path_, spec_.mission, q, dt, 0.3, true, &s);
    const std::size_t leg = std::min(progress_.leg, path_.segments() - 1);
    const Eigen::Vector3d a = path_.point(leg), b = path_.point(leg + 1);
    const Eigen::Vector3d dir = (b - a).norm() > 1e-6 ? Eigen::Vector3d((b - a).normalized()) : Eigen::Vector3d::Zero();
    if (progress_.done || progress_.hold_left_s >= 0.0) {
      target_ = progress_.done ? path_.point(path_.segments()) : b;
      speed = 0.0;
    } else {
      target_ = a + s * (b - a);
      speed = std::min(speed, 0.8 * (b - target_).norm() + 0.1);
    }
    if (dir.head<2>().norm() > 0.5 && speed > 0.0) heading_ = std::atan2(dir.y(), dir.x());
    // Position → velocity → acceleration, with an integral on the velocity error.
    Eigen::Vector3d v_des = speed * dir + 1.5 * (target_ - q);
    if (v_des.norm() > speed + 1.5) v_des *= (speed + 1.5) / v_des.norm();
    const Eigen::Vector3d ev = v_des - v;
    integral_ += ev * dt;
    Eigen::Vector3d a_des = 4.0 * ev + 1.0 * integral_;
    // Tilt at most ~17° for manoeuvres and keep a vertical margin under full thrust.
    a_des.head<2>() *= std::min(1.0, 0.3 * gravity_ / std::max(1e-9, a_des.head<2>().norm()));
    a_des.z() = std::clamp(a_des.z(), -0.5 * gravity_, 0.3 * gravity_);
    const Eigen::Vector3d F = p.mass_kg * (a_des + Eigen::Vector3d(0, 0, gravity_)) +
                              0.5 * quad_.air_density() * p.drag_area_m2 * v.norm() * v;
    // Attitude from the thrust direction and heading (geometric control).
    const Eigen::Vector3d z_des = F.normalized();
    const Eigen::Vector3d y_des = z_des.cross(Eigen::Vector3d(std::cos(heading_), std::sin(heading_), 0)).normalized();
    Eigen::Matrix3d R_des;
    R_des << y_des.cross(z_des), y_des, z_des;
    const Eigen::Matrix3d& R = X.linear();
    const double thrust = std::max(0.0, F.dot(R.col(2)));
    const Eigen::Matrix3d E = 0.5 * (R_des.transpose() * R - R.transpose() * R_des);
    const Eigen::Vector3d e_R(E(2, 1), E(0, 2), E(1, 0));
    const Eigen::Vector3d w_F = R.transpose() * quad_.w_T();
    const Eigen::Vector3d J = p.inertia_kgm2;
    Eigen::Vector3d tau = J.cwiseProduct(-50.0 * e_R - 12.0 * w_F) + w_F.cross(J.cwiseProduct(w_F));
    // Yaw has the least authority (rotor drag torque): cap it so it never starves roll and pitch.
    const double yaw_cap = 0.1 * thrust * quad_.torque_per_thrust_m();
    tau.z() = std::clamp(tau.z(), -yaw_cap, yaw_cap);
    Mix(thrust, tau);
  }

  Quadrotor& quad() { return quad_; }
  Progress& progress() { return progress_; }

 private:
  /// Rotor thrusts for the collective thrust and body torques: solve
  /// [T; τx; τy; τz] = M·[T0 … T3], rows 1, y_i, −x_i, −s_i·(C_Q R / C_T).
  void Mix(double thrust, const Eigen::Vector3d& tau) {
    Eigen::Matrix4d M;
    const auto r = RotorPositionsF(quad_.params().arm_m);
    for (int i = 0; i < 4; ++i) {
      M.col(i) << 1.0, r[i].y(), -r[i].x(), -kRotorSpin[i] * quad_.torque_per_thrust_m();
    }
    Eigen::Vector4d t = M.inverse() * Eigen::Vector4d(thrust, tau.x(), tau.y(), tau.z());
    // Keep attitude authority when a rotor saturates: give up collective thrust first.
    const double t_max = quad_.Thrust(quad_.params().max_rotor_speed_radps);
    if (t.maxCoeff() > t_max) t.array() -= t.maxCoeff() - t_max;
    if (t.minCoeff() < 0.0) t.array() -= t.minCoeff();
    quad_.SetRotorSpeeds({quad_.SpeedForThrust(t[0]), quad_.SpeedForThrust(t[1]), quad_.SpeedForThrust(t[2]),
                          quad_.SpeedForThrust(t[3])});
  }

  const VehicleSpec& spec_;
  Quadrotor quad_;
  Path path_;
  Progress progress_;
  double heading_;
  double gravity_ = 0.0;
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
};

Waypoint TruthSample(Time t, const Eigen::Isometry3d& X_TB) {
  Waypoint w;
  w.t = t;
  w.X_NB.linear() = core::MapFrame::R_NM() * X_TB.linear();
  w.X_NB.translation() = core::MapFrame::R_NM() * X_TB.translation();
  return w;
}

double SlopeDeg(const TerrainSurface& ground, const Eigen::Vector3d& q) {
  Eigen::Vector3d n;
  if (!ground.Height(q.x(), q.y(), &n)) return 0.0;
  return core::RadToDeg(std::acos(std::clamp(n.z(), -1.0, 1.0)));
}

}  // namespace

std::vector<VehicleRun> SimulateMissions(PhysicsWorld& world, const std::vector<VehicleSpec>& specs, double duration_s,
                                         double rate_hz, const std::function<void(double)>& progress) {
  const TerrainSurface ground(world.grid(), world.frame());
  const double rho = core::Atmosphere(world.planet(), world.frame().origin_M().z()).density_kgpm3;
  std::vector<std::unique_ptr<UgvDriver>> ugvs(specs.size());
  std::vector<std::unique_ptr<QuadrotorPilot>> quads(specs.size());
  std::vector<VehicleRun> runs(specs.size());
  std::vector<bool> stopped(specs.size(), false);
  for (std::size_t k = 0; k < specs.size(); ++k) {
    if (std::holds_alternative<UgvParams>(specs[k].params)) {
      ugvs[k] = std::make_unique<UgvDriver>(world, ground, specs[k]);
      for (const char* c : {"wheel_radps", "normal_n", "traction_n"})
        for (const char* w : {"fl", "fr", "rl", "rr"}) runs[k].state_header.push_back(std::string(c) + "_" + w);
    } else {
      std::get<QuadrotorParams>(specs[k].params).Validate(specs[k].name, world.planet(), rho);
      quads[k] = std::make_unique<QuadrotorPilot>(world, ground, specs[k], rho);
      for (const char* c : {"rotor_radps", "thrust_n"})
        for (int r = 0; r < 4; ++r) runs[k].state_header.push_back(std::string(c) + "_" + std::to_string(r));
    }
  }
  const double dt = 1.0 / rate_hz;
  const Time step = core::FromSeconds(dt);
  const Time end = core::FromSeconds(duration_s);
  const int state_every = std::max(1, static_cast<int>(std::lround(rate_hz / kStateRateHz)));
  auto pose = [&](std::size_t k) { return ugvs[k] ? ugvs[k]->ugv().X_TB() : quads[k]->quad().X_TB(); };
  auto fault = [&](std::size_t k, Time t, const std::string& what) {
    runs[k].faults.push_back({core::ToSeconds(t), what});
    stopped[k] = true;
    if (ugvs[k]) ugvs[k]->ugv().Freeze();
    if (quads[k]) quads[k]->quad().Freeze();
  };
  for (auto& r : runs) r.truth.reserve(static_cast<std::size_t>(end / step) + 2);
  std::int64_t n = 0;
  for (Time t = 0; t <= end; t += step, ++n) {
    for (std::size_t k = 0; k < specs.size(); ++k) {
      runs[k].truth.push_back(TruthSample(t, pose(k)));
      if (n % state_every == 0) {
        std::vector<double> row{core::ToSeconds(t)};
        if (ugvs[k]) {
          for (const auto& w : ugvs[k]->ugv().wheels()) row.push_back(w.speed_radps);
          for (const auto& w : ugvs[k]->ugv().wheels()) row.push_back(w.contact.normal_n);
          for (const auto& w : ugvs[k]->ugv().wheels()) row.push_back(w.contact.traction_n);
        } else {
          for (double w : quads[k]->quad().rotor_speeds()) row.push_back(w);
          for (double f : quads[k]->quad().thrusts_n()) row.push_back(f);
        }
        runs[k].state_rows.push_back(row);
      }
      if (stopped[k] || t == end) continue;
      bool on_dem;
      if (ugvs[k]) {
        ugvs[k]->Control(dt);
        on_dem = ugvs[k]->ugv().ApplyForces(ground, dt);
      } else {
        quads[k]->Control(dt);
        on_dem = quads[k]->quad().ApplyForces(ground, dt);
      }
      const Eigen::Isometry3d X = pose(k);
      if (!on_dem) fault(k, t, "left the DEM at local (" + Fixed(X.translation().x(), 2) + ", " + Fixed(X.translation().y(), 2) + ") m; stopped");
      else if (-X.linear().col(2).z() < std::cos(core::DegToRad(60.0))) fault(k, t, "tipped over; stopped");
      else if (ugvs[k] && ugvs[k]->Stalled()) {
        fault(k, t, "cannot climb: stalled for 3 s on a " + Fixed(SlopeDeg(ground, X.translation()), 1) + "° slope; stopped");
      }
    }
    if (t < end) world.Step(dt);
    if (progress && t % core::kNanosecondsPerSecond < step) progress(core::ToSeconds(t));
  }
  for (std::size_t k = 0; k < specs.size(); ++k) {
    Progress& p = ugvs[k] ? ugvs[k]->progress() : quads[k]->progress();
    runs[k].cross_track_rms_m = p.xte_n ? std::sqrt(p.xte_sum2 / p.xte_n) : 0.0;
    runs[k].cross_track_max_m = p.xte_max;
    runs[k].mission_complete = p.done;
    runs[k].energy_j = ugvs[k] ? ugvs[k]->ugv().energy_j() : quads[k]->quad().energy_j();
  }
  return runs;
}

double UgvStartSlopeDeg(const TerrainSurface& ground, const VehicleSpec& spec) {
  const Eigen::Vector3d n = PlaneNormal(StartPlane(ground, spec, std::get<UgvParams>(spec.params)));
  return core::RadToDeg(std::acos(std::clamp(n.z(), -1.0, 1.0)));
}

}  // namespace marssim::vehicles
