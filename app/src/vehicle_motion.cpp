#include "vehicle_motion.hpp"

#include <cmath>

namespace marssim::app {
namespace {

constexpr double kStateRateHz = 100.0;

}  // namespace

VehicleMotion::VehicleMotion(const World& w) : w_(w), end_(core::FromSeconds(w.config.duration_s)) {
  std::vector<vehicles::VehicleSpec> specs;
  for (std::size_t v = 0; v < w.vehicles.size(); ++v) {
    const VehicleModel& m = w.vehicles[v];
    if (m.mission) {
      fleet_index_.push_back(specs.size());
      fleet_vehicle_.push_back(v);
      specs.push_back(*m.mission);
      truth_.emplace_back(std::vector<vehicles::Waypoint>{vehicles::Waypoint{}});  // replaced at the first Record
    } else {
      fleet_index_.push_back(kNone);
      truth_.push_back(ScriptedTruth(w, v, &scripted_faults_));
    }
  }
  if (specs.empty()) return;
  physics_ = std::make_unique<vehicles::PhysicsWorld>(*w.grid, w.frame, *w.planet, w.meshes_M);
  fleet_ = std::make_unique<vehicles::Fleet>(*physics_, std::move(specs), w.config.physics_rate_hz);
  state_every_ = std::max(1, static_cast<int>(std::lround(w.config.physics_rate_hz / kStateRateHz)));
  for (std::size_t k = 0; k < fleet_->size(); ++k) states_.push_back({fleet_->state_header(k), {}});
  Record();
}

VehicleMotion::~VehicleMotion() = default;

void VehicleMotion::AdvanceTo(core::Time t) {
  if (!fleet_) return;
  t = std::min(t, end_);
  while (fleet_->time() < t) {
    fleet_->Step();
    ++steps_;
    Record();
  }
}

void VehicleMotion::Record() {
  const core::Time t = fleet_->time();
  if (t > end_) return;  // a last step past an end that is no whole number of steps
  for (std::size_t k = 0; k < fleet_->size(); ++k) {
    const vehicles::Waypoint sample{t, fleet_->X_NB(k)};
    vehicles::Trajectory& truth = truth_[fleet_vehicle_[k]];
    if (t == 0) {
      truth = vehicles::Trajectory({sample});
    } else {
      truth.Append(sample);
    }
    if (steps_ % state_every_ != 0) continue;
    std::vector<double> row{core::ToSeconds(t)};
    const std::vector<double> state = fleet_->StateRow(k);
    row.insert(row.end(), state.begin(), state.end());
    states_[k].rows.push_back(std::move(row));
  }
}

std::vector<Fault> VehicleMotion::faults() const {
  std::vector<Fault> all = scripted_faults_;
  if (!fleet_) return all;
  for (std::size_t k = 0; k < fleet_->size(); ++k) {
    for (const vehicles::VehicleFault& f : fleet_->faults(k)) all.push_back({w_.vehicles[fleet_vehicle_[k]].name, f.t_s, f.what});
  }
  return all;
}

}  // namespace marssim::app
