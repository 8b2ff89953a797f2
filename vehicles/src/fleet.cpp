#include "marssim/vehicles/fleet.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "marssim/core/atmosphere.hpp"
#include "marssim/core/error.hpp"
#include "marssim/core/rotation.hpp"

namespace marssim::vehicles {
namespace {

using core::Time;

constexpr double kStateRateHz = 100.0;
constexpr double kStallS = 3.0;          // moving at under a fifth of the commanded speed this long is a stall
constexpr double kTipOverDeg = 60.0;     // body z this far from the vertical: tipped over

std::string Fixed(double v, int digits) {
  std::ostringstream s;
  s.precision(digits);
  s << std::fixed << v;
  return s.str();
}

double SlopeDeg(const TerrainSurface& ground, const Eigen::Vector3d& q) {
  Eigen::Vector3d n;
  if (!ground.Height(q.x(), q.y(), &n)) return 0.0;
  return core::RadToDeg(std::acos(std::clamp(n.z(), -1.0, 1.0)));
}

}  // namespace

struct Fleet::Member {
  VehicleSpec spec;
  std::unique_ptr<Ugv> ugv;
  std::unique_ptr<Quadrotor> quad;
  std::optional<UgvPilot> ugv_pilot;
  std::optional<QuadrotorPilot> quad_pilot;
  std::vector<std::string> header;
  std::vector<VehicleFault> faults;
  double stall_s = 0.0;
  bool stopped = false;
  std::optional<ExternalCommand> external;  // replaces the pilot while set
  std::optional<MissionWaypoint> redirect;  // the pilot's new goal, from the next step on
  double redirect_wait_s = 0.0;             // how long it stays where it is first

  FollowedState Truth() const {
    if (ugv) return {ugv->X_WB(), ugv->v_W(), ugv->w_W()};
    return {quad->X_WB(), quad->v_W(), quad->w_W()};
  }
  const MissionProgress& progress() const { return ugv_pilot ? ugv_pilot->progress() : quad_pilot->progress(); }
};

namespace {

/// An external command's wheel speeds, with the forward speed they ask for (for the stall check).
UgvCommand Wheels(const std::optional<ExternalCommand>& external, double wheel_radius_m) {
  UgvCommand c;
  c.wheel_radps = external->radps;
  c.forward_speed_mps = 0.25 * (c.wheel_radps[0] + c.wheel_radps[1] + c.wheel_radps[2] + c.wheel_radps[3]) * wheel_radius_m;
  return c;
}

}  // namespace

Fleet::Fleet(PhysicsWorld& physics, std::vector<VehicleSpec> specs, double rate_hz)
    : physics_(physics), ground_(physics.grid(), physics.frame()), step_(core::FromSeconds(1.0 / rate_hz)),
      rate_hz_(rate_hz), dt_(1.0 / rate_hz) {
  const core::Planet& planet = physics.planet();
  const double rho = core::Atmosphere(planet, physics.frame().origin_M().z()).density_kgpm3;
  for (VehicleSpec& spec : specs) {
    auto m = std::make_unique<Member>();
    m->spec = std::move(spec);
    const VehicleSpec& s = m->spec;
    if (s.is_ugv()) {
      const UgvParams& p = std::get<UgvParams>(s.params);
      m->ugv = std::make_unique<Ugv>(physics, p, UgvStartPose(ground_, s, p));
      m->ugv_pilot.emplace(ground_, s);
      for (const char* c : {"wheel_radps", "normal_n", "traction_n"})
        for (const char* w : {"fl", "fr", "rl", "rr"}) m->header.push_back(std::string(c) + "_" + w);
    } else {
      const QuadrotorParams& p = std::get<QuadrotorParams>(s.params);
      p.Validate(s.name, planet, rho);
      m->quad = std::make_unique<Quadrotor>(physics, p, rho, QuadrotorStartPose(ground_, s, p));
      if (StartsAirborne(s)) {
        const double hover = m->quad->rotors().SpeedForThrust(p.mass_kg * planet.surface_gravity_mps2 / 4.0);
        m->quad->SpinUp({hover, hover, hover, hover});
      }
      m->quad_pilot.emplace(ground_, s, planet.surface_gravity_mps2, rho);
      for (const char* c : {"rotor_radps", "thrust_n"})
        for (int r = 0; r < 4; ++r) m->header.push_back(std::string(c) + "_" + std::to_string(r));
    }
    members_.push_back(std::move(m));
  }
}

Fleet::~Fleet() = default;

const VehicleSpec& Fleet::spec(std::size_t k) const { return members_.at(k)->spec; }
FollowedState Fleet::Truth(std::size_t k) const { return members_.at(k)->Truth(); }

Eigen::Isometry3d Fleet::X_NB(std::size_t k) const {
  const Eigen::Isometry3d X_WB = Truth(k).X_WB;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = core::MapFrame::R_NM() * X_WB.linear();
  X.translation() = core::MapFrame::R_NM() * X_WB.translation();
  return X;
}

void Fleet::Step() {
  std::vector<FollowedState> truth;
  for (const auto& m : members_) truth.push_back(m->Truth());
  Step(truth);
}

void Fleet::Step(const std::vector<FollowedState>& followed) {
  for (std::size_t k = 0; k < members_.size(); ++k) {
    if (!members_[k]->stopped) Control(*members_[k], followed.at(k));
  }
  physics_.Step(dt_);
  t_ += step_;
}

void Fleet::Control(Member& m, const FollowedState& followed) {
  if (m.redirect) {  // from where the pilot is told the vehicle is, at its height above the ground there
    const Eigen::Vector3d q = followed.X_WB.translation();
    VehicleSpec s = m.spec;
    const double agl = m.ugv ? 0.0 : std::max(0.0, q.z() - ground_.Height(q.x(), q.y()).value_or(q.z()));
    s.mission = {MissionWaypoint{q.head<2>(), m.redirect->speed_mps, agl, m.redirect_wait_s}, *m.redirect};
    if (m.ugv_pilot) m.ugv_pilot->Follow(MissionProgress(ground_, s));
    if (m.quad_pilot) m.quad_pilot->Follow(MissionProgress(ground_, s));
    m.redirect.reset();
  }
  const FollowedState truth = m.Truth();
  bool on_dem;
  if (m.ugv) {
    const UgvCommand c = m.external ? Wheels(m.external, std::get<UgvParams>(m.spec.params).wheel_radius_m) : m.ugv_pilot->Control(followed, dt_);
    m.ugv->SetWheelSpeeds(c.wheel_radps);
    const double forward = truth.v_WB_W.dot(truth.X_WB.linear().col(0));
    m.stall_s = (c.forward_speed_mps > 0.05 && forward < 0.2 * c.forward_speed_mps) ? m.stall_s + dt_ : 0.0;
    on_dem = m.ugv->ApplyForces(ground_, dt_);
  } else {
    m.quad->SetRotorSpeeds(m.external ? m.external->radps : m.quad_pilot->Control(followed, dt_));
    on_dem = m.quad->ApplyForces(ground_, dt_);
  }
  const Eigen::Isometry3d& X = truth.X_WB;
  std::string fault;
  if (!on_dem) {
    fault = "left the DEM at local (" + Fixed(X.translation().x(), 2) + ", " + Fixed(X.translation().y(), 2) + ") m; stopped";
  } else if (-X.linear().col(2).z() < std::cos(core::DegToRad(kTipOverDeg))) {
    fault = "tipped over; stopped";
  } else if (m.stall_s > kStallS) {
    fault = "cannot climb: stalled for 3 s on a " + Fixed(SlopeDeg(ground_, X.translation()), 1) + "° slope; stopped";
  }
  if (fault.empty()) return;
  m.faults.push_back({core::ToSeconds(t_), fault});
  m.stopped = true;
  if (m.ugv) m.ugv->Freeze();
  if (m.quad) m.quad->Freeze();
}

void Fleet::Command(std::size_t k, std::optional<ExternalCommand> command) {
  Member& m = *members_.at(k);
  if (command && command->kind == ExternalCommand::Kind::kBodyVelocity && m.ugv) {
    command->radps = SkidSteerWheelSpeeds(std::get<UgvParams>(m.spec.params), command->forward_mps, command->yaw_rate_radps);
    command->kind = ExternalCommand::Kind::kWheelSpeeds;
  }
  if (command) {
    const bool wheels = command->kind != ExternalCommand::Kind::kRotorSpeeds;
    if (wheels != static_cast<bool>(m.ugv)) {
      throw core::InputError("vehicle '" + m.spec.name + "': " +
                             (m.ugv ? "a UGV takes wheel speeds or a body velocity" : "a quadrotor takes rotor speeds"));
    }
    const double limit = m.ugv ? std::get<UgvParams>(m.spec.params).max_wheel_speed_radps
                               : std::get<QuadrotorParams>(m.spec.params).max_rotor_speed_radps;
    const double low = m.ugv ? -limit : 0.0;
    for (const double w : command->radps) {
      if (!std::isfinite(w) || w < low || w > limit) {
        throw core::InputError("vehicle '" + m.spec.name + "': speed " + Fixed(w, 3) + " rad/s, expected one in [" +
                               Fixed(low, 1) + ", " + Fixed(limit, 1) + "]");
      }
    }
  }
  m.external = std::move(command);
  m.stall_s = 0.0;
}

void Fleet::Redirect(std::size_t k, const MissionWaypoint& to, double wait_s) {
  Member& m = *members_.at(k);
  if (!ground_.Height(to.xy_W.x(), to.xy_W.y())) {
    throw core::InputError("vehicle '" + m.spec.name + "': a waypoint at local (" + Fixed(to.xy_W.x(), 2) + ", " +
                           Fixed(to.xy_W.y(), 2) + ") m is off the DEM");
  }
  if (!(to.speed_mps >= 0.01 && to.speed_mps <= 20.0)) {
    throw core::InputError("vehicle '" + m.spec.name + "': waypoint speed " + Fixed(to.speed_mps, 3) + " m/s, expected one in [0.01, 20]");
  }
  if (!(to.agl_m >= 0.0 && to.agl_m <= 1e4) || (m.ugv && to.agl_m != 0.0)) {
    throw core::InputError("vehicle '" + m.spec.name + "': waypoint height " + Fixed(to.agl_m, 2) + " m above the ground, expected " +
                           (m.ugv ? "0 for a UGV" : "one in [0, 10000]"));
  }
  m.external.reset();
  m.redirect = to;
  m.redirect->hold_s = 0.0;
  m.redirect_wait_s = std::max(0.0, wait_s);
  m.stall_s = 0.0;
}

bool Fleet::stopped(std::size_t k) const { return members_.at(k)->stopped; }
const std::vector<VehicleFault>& Fleet::faults(std::size_t k) const { return members_.at(k)->faults; }
const std::vector<std::string>& Fleet::state_header(std::size_t k) const { return members_.at(k)->header; }

std::optional<std::array<double, 4>> Fleet::WheelAngles(std::size_t k) const {
  const Member& m = *members_.at(k);
  if (!m.ugv) return std::nullopt;
  std::array<double, 4> a{};
  for (int w = 0; w < 4; ++w) a[w] = m.ugv->wheels()[w].angle_rad;
  return a;
}

std::vector<double> Fleet::StateRow(std::size_t k) const {
  const Member& m = *members_.at(k);
  std::vector<double> row;
  if (m.ugv) {
    for (const auto& w : m.ugv->wheels()) row.push_back(w.speed_radps);
    for (const auto& w : m.ugv->wheels()) row.push_back(w.contact.normal_n);
    for (const auto& w : m.ugv->wheels()) row.push_back(w.contact.traction_n);
  } else {
    for (double w : m.quad->rotor_speeds()) row.push_back(w);
    for (double f : m.quad->thrusts_n()) row.push_back(f);
  }
  return row;
}

MissionFigures Fleet::Figures(std::size_t k) const {
  const Member& m = *members_.at(k);
  const MissionProgress& p = m.progress();
  return {p.cross_track_rms_m(), p.cross_track_max_m(), m.ugv ? m.ugv->energy_j() : m.quad->energy_j(), p.done()};
}

FleetLog::FleetLog(const Fleet& fleet, core::Time end, std::vector<bool> wheel_angles_of)
    : end_(end),
      state_every_(std::max(1, static_cast<int>(std::lround(fleet.physics_rate_hz() / kStateRateHz)))),
      wheel_angles_of_(std::move(wheel_angles_of)) {
  wheel_angles_of_.resize(fleet.size(), false);
  for (std::size_t k = 0; k < fleet.size(); ++k) {
    truth_.emplace_back(std::vector<Waypoint>{{fleet.time(), fleet.X_NB(k)}});
    states_.push_back({fleet.state_header(k), {}});
    wheel_angles_.emplace_back();
  }
  Record(fleet);
}

void FleetLog::Record(const Fleet& fleet) {
  const Time t = fleet.time();
  if (t > end_) return;
  for (std::size_t k = 0; k < fleet.size(); ++k) {
    if (t > truth_[k].end_time()) truth_[k].Append({t, fleet.X_NB(k)});
    WheelAngleLog& wheels = wheel_angles_[k];
    const auto angles = wheel_angles_of_[k] ? fleet.WheelAngles(k) : std::nullopt;
    if (angles && (wheels.t.empty() || t > wheels.t.back())) {
      wheels.t.push_back(t);
      wheels.angle_rad.push_back(*angles);
    }
    if (steps_ % state_every_ != 0) continue;
    std::vector<double> row{core::ToSeconds(t)};
    const std::vector<double> state = fleet.StateRow(k);
    row.insert(row.end(), state.begin(), state.end());
    states_[k].rows.push_back(std::move(row));
  }
  ++steps_;
}

void FleetLog::DropWheelAnglesBefore(std::size_t k, core::Time t) {
  WheelAngleLog& log = wheel_angles_.at(k);
  if (log.t.empty()) return;
  // Everything before the last step at or before t.
  const auto drop = static_cast<std::ptrdiff_t>(core::BracketTime(log.t, t, [](core::Time step) { return step; }).a);
  log.t.erase(log.t.begin(), log.t.begin() + drop);
  log.angle_rad.erase(log.angle_rad.begin(), log.angle_rad.begin() + drop);
}

std::vector<VehicleRun> SimulateMissions(PhysicsWorld& world, const std::vector<VehicleSpec>& specs, double duration_s,
                                         double rate_hz, const std::function<void(double)>& progress) {
  Fleet fleet(world, specs, rate_hz);
  const Time end = core::FromSeconds(duration_s);
  FleetLog log(fleet, end);
  while (fleet.time() < end) {
    const Time t = fleet.time();
    fleet.Step();
    log.Record(fleet);
    if (progress && t % core::kNanosecondsPerSecond < fleet.step()) progress(core::ToSeconds(t));
  }
  std::vector<VehicleRun> runs(specs.size());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    runs[k].truth = log.truth(k).waypoints();
    runs[k].states = log.states(k);
    runs[k].faults = fleet.faults(k);
    runs[k].figures = fleet.Figures(k);
  }
  return runs;
}

}  // namespace marssim::vehicles
