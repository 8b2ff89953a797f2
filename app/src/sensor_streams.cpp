#include "marssim/app/sensor_streams.hpp"

#include "marssim/app/outputs.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>

#include "marssim/core/atmosphere.hpp"
#include "marssim/core/error.hpp"

namespace marssim::app {
namespace {

using core::Time;

/// ω_NB_B between two attitudes dt apart: log(R_aᵀR_b)/dt.
Eigen::Vector3d BodyRate(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b, double dt) {
  const Eigen::AngleAxisd d(R_a.transpose() * R_b);
  return d.axis() * d.angle() / dt;
}

}  // namespace

VehicleKinematics::VehicleKinematics(const vehicles::Trajectory& truth, const core::Planet& planet,
                                     double latitude) {
  const auto& w = truth.waypoints();
  const Eigen::Vector3d w_IN_N = planet.rotation_rate_radps * Eigen::Vector3d(std::cos(latitude), 0, -std::sin(latitude));
  const Eigen::Vector3d g_N(0, 0, planet.surface_gravity_mps2);
  for (std::size_t k = 0; k < w.size(); ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = std::min(k + 1, w.size() - 1);
    Sample s{w[k].t, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    const Eigen::Matrix3d& R = w[k].X_NB.linear();
    Eigen::Vector3d a_N = Eigen::Vector3d::Zero(), w_NB_B = Eigen::Vector3d::Zero();
    if (b > a) {
      const double span = core::ToSeconds(w[b].t - w[a].t);
      w_NB_B = R.transpose() * w[a].X_NB.linear() * BodyRate(w[a].X_NB.linear(), w[b].X_NB.linear(), span);
      if (a < k && k < b) {
        const double h1 = core::ToSeconds(w[k].t - w[a].t), h2 = core::ToSeconds(w[b].t - w[k].t);
        const Eigen::Vector3d v1 = (w[k].X_NB.translation() - w[a].X_NB.translation()) / h1;
        const Eigen::Vector3d v2 = (w[b].X_NB.translation() - w[k].X_NB.translation()) / h2;
        a_N = (v2 - v1) / (0.5 * (h1 + h2));
      }
    }
    s.w_IB_B = R.transpose() * w_IN_N + w_NB_B;
    s.f_B = R.transpose() * (a_N - g_N);
    samples_.push_back(s);
  }
  for (std::size_t k = 0; k + 1 < samples_.size(); ++k) {
    samples_[k].dw_IB_B = (samples_[k + 1].w_IB_B - samples_[k].w_IB_B) / core::ToSeconds(samples_[k + 1].t - samples_[k].t);
  }
}

sensors::ImuKinematics VehicleKinematics::At(Time t) const {
  sensors::ImuKinematics q;
  if (t <= samples_.front().t || samples_.size() == 1) {
    q.w_IB_B = samples_.front().w_IB_B;
    q.f_B = samples_.front().f_B;
    return q;
  }
  if (t >= samples_.back().t) {
    q.w_IB_B = samples_.back().w_IB_B;
    q.f_B = samples_.back().f_B;
    return q;
  }
  const auto next = std::upper_bound(samples_.begin(), samples_.end(), t,
                                     [](Time v, const Sample& s) { return v < s.t; });
  const Sample& b = *next;
  const Sample& a = *(next - 1);
  const double s = static_cast<double>(t - a.t) / static_cast<double>(b.t - a.t);
  q.w_IB_B = (1 - s) * a.w_IB_B + s * b.w_IB_B;
  q.dw_IB_B = a.dw_IB_B;
  q.f_B = (1 - s) * a.f_B + s * b.f_B;
  return q;
}

std::vector<Saturation> WriteInertialStreams(const World& w, const std::vector<const vehicles::Trajectory*>& truth_NB,
                                             const std::vector<sensors::ReadoutClock>& clocks,
                                             const std::filesystem::path& out) {
  const Time end = core::FromSeconds(w.config.duration_s);
  std::vector<Saturation> saturated;
  auto note = [&](Saturation& s, bool held, Time t) {
    if (!held) return;
    if (s.samples++ == 0) s.first_t_s = core::ToSeconds(t);
    s.last_t_s = core::ToSeconds(t);
  };
  auto keep = [&](const Saturation& s) {
    if (s.samples > 0) saturated.push_back(s);
  };
  for (std::size_t k = 0; k < w.vehicles.size(); ++k) {
    const VehicleModel& v = w.vehicles[k];
    const vehicles::Trajectory& truth = *truth_NB[k];
    const sensors::ReadoutClock& clock = clocks[k];
    if (!v.imu && !v.barometer) continue;
    const std::filesystem::path dir = out / "sensors" / v.name;
    std::filesystem::create_directories(dir);
    if (v.imu) {
      const VehicleKinematics kinematics(truth, *w.planet, w.latitude_rad);
      sensors::Imu imu(*v.imu, core::RandomStream::Derive(w.config.seed, v.name, "imu"));
      const OutputFile f = CreateOutputFile((dir / "imu.csv").string());
      std::fprintf(f.get(), "t_true_s,stamp_s,gx_radps,gy_radps,gz_radps,ax_mps2,ay_mps2,az_mps2\n");
      Saturation gyro{v.name, "gyro"}, accel{v.name, "accelerometer"};
      for (Time t = imu.output_period(); t <= end; t += imu.output_period()) {
        const sensors::ImuReading r = imu.Sample(t, [&](Time ti) { return kinematics.At(ti); });
        note(gyro, r.gyro_saturated, t);
        note(accel, r.accel_saturated, t);
        std::fprintf(f.get(), "%.9f,%.9f,%.10e,%.10e,%.10e,%.10e,%.10e,%.10e\n", core::ToSeconds(t),
                     core::ToSeconds(clock.Stamp(t)), r.gyro_radps.x(), r.gyro_radps.y(), r.gyro_radps.z(),
                     r.accel_mps2.x(), r.accel_mps2.y(), r.accel_mps2.z());
      }
      keep(gyro);
      keep(accel);
    }
    if (v.barometer) {
      sensors::Barometer baro(*v.barometer, core::RandomStream::Derive(w.config.seed, v.name, "barometer"));
      const OutputFile f = CreateOutputFile((dir / "baro.csv").string());
      std::fprintf(f.get(), "t_true_s,stamp_s,pressure_pa\n");
      Saturation held{v.name, "barometer"};
      for (Time t = 0; t <= end; t += baro.period()) {
        // Altitude above the planet's datum: the map elevation of the body origin.
        const double h = w.frame.ToMap(truth.X_NB(t).translation()).z();
        bool at_limit = false;
        const double reading = baro.Read(core::Atmosphere(*w.planet, h).pressure_pa, &at_limit);
        note(held, at_limit, t);
        std::fprintf(f.get(), "%.9f,%.9f,%.6f\n", core::ToSeconds(t), core::ToSeconds(clock.Stamp(t)), reading);
      }
      keep(held);
    }
  }
  return saturated;
}

}  // namespace marssim::app
