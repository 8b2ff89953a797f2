#include "vehicle_motion.hpp"

namespace marssim::app {

VehicleMotion::VehicleMotion(const World& w) : w_(w), end_(core::FromSeconds(w.config.duration_s)) {
  std::vector<vehicles::VehicleSpec> specs;
  std::vector<bool> wheel_angles_of;  // per fleet member: only wheel encoders read them
  for (std::size_t v = 0; v < w.vehicles.size(); ++v) {
    const VehicleModel& m = w.vehicles[v];
    if (m.mission) {
      fleet_index_.push_back(specs.size());
      fleet_vehicle_.push_back(v);
      specs.push_back(*m.mission);
      wheel_angles_of.push_back(m.wheel_encoders.has_value());
      scripted_.emplace_back(std::vector<vehicles::Waypoint>{vehicles::Waypoint{}});
    } else {
      fleet_index_.push_back(kNone);
      scripted_.push_back(ScriptedTruth(w, v, &scripted_faults_));
    }
  }
  if (specs.empty()) return;
  physics_ = std::make_unique<vehicles::PhysicsWorld>(*w.grid, w.frame, *w.planet, w.meshes_M);
  fleet_ = std::make_unique<vehicles::Fleet>(*physics_, std::move(specs), w.config.physics_rate_hz);
  log_ = std::make_unique<vehicles::FleetLog>(*fleet_, end_, std::move(wheel_angles_of));
}

VehicleMotion::~VehicleMotion() = default;

const vehicles::Trajectory& VehicleMotion::truth(std::size_t v) const {
  return has_mission(v) ? log_->truth(fleet_index_[v]) : scripted_[v];
}

void VehicleMotion::DropTruthBefore(std::size_t v, core::Time t) {
  if (has_mission(v)) log_->DropTruthBefore(fleet_index_[v], t);
}

void VehicleMotion::AdvanceTo(core::Time t) {
  if (!fleet_) return;
  t = std::min(t, end_);
  while (fleet_->time() < t) {
    fleet_->Step();
    log_->Record(*fleet_);
  }
}

void VehicleMotion::Step(const std::vector<std::optional<vehicles::FollowedState>>& followed) {
  if (!fleet_ || fleet_->time() >= end_) return;
  std::vector<vehicles::FollowedState> by_member;
  for (std::size_t k = 0; k < fleet_->size(); ++k) {
    const std::optional<vehicles::FollowedState>& f = followed.at(fleet_vehicle_[k]);
    by_member.push_back(f ? *f : fleet_->Truth(k));
  }
  fleet_->Step(by_member);
  log_->Record(*fleet_);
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
