#include "sensor_recorder.hpp"

#include <cstdio>
#include <stdexcept>

namespace marssim::app {
namespace {

std::FILE* Need(const OutputFile& f, const char* what) {
  if (!f) throw std::logic_error(std::string("SensorRecorder: a ") + what + " message from a vehicle without one");
  return f.get();
}

}  // namespace

SensorRecorder::SensorRecorder(const VehicleModel& v, const std::filesystem::path& dir) : vehicle_(v) {
  std::filesystem::create_directories(dir);
  bool has_turret = false;
  for (const LaserInstance& l : v.lasers) {
    lasers_.push_back(CreateOutputFile((dir / ("laser_" + l.name + ".csv")).string()));
    std::fprintf(lasers_.back().get(), "t_true_s,stamp_s,first_step");
    for (int k = l.model.config().first_step; k <= l.model.config().last_step; ++k) {
      std::fprintf(lasers_.back().get(), ",r%d", k);
    }
    std::fprintf(lasers_.back().get(), "\n");
    has_turret |= l.mount.is_turret();
  }
  if (has_turret) {
    turret_ = CreateOutputFile((dir / "turret.csv").string());
    std::fprintf(turret_.get(), "t_true_s,stamp_s,laser,angle_rad,rate_radps\n");
  }
  if (v.imu) {
    imu_ = CreateOutputFile((dir / "imu.csv").string());
    std::fprintf(imu_.get(), "t_true_s,stamp_s,gx_radps,gy_radps,gz_radps,ax_mps2,ay_mps2,az_mps2\n");
  }
  if (v.barometer) {
    baro_ = CreateOutputFile((dir / "baro.csv").string());
    std::fprintf(baro_.get(), "t_true_s,stamp_s,pressure_pa\n");
  }
  if (v.wheel_encoders) {
    wheels_ = CreateOutputFile((dir / "wheel_encoders.csv").string());
    std::fprintf(wheels_.get(), "t_true_s,stamp_s,fl_counts,fr_counts,rl_counts,rr_counts\n");
  }
}

void SensorRecorder::Consume(const comm::Delivery& d) {
  if (!d.t_true) throw std::logic_error("SensorRecorder: a delivery without its true time");
  const double t = core::ToSeconds(*d.t_true);
  if (const auto* scan = std::get_if<comm::LaserScan>(&d.message)) {
    std::FILE* f = lasers_.at(d.source - comm::kFirstLaserSource).get();
    // Ranges in metres; an empty field is no return, -1 is "too near" (an error code).
    std::fprintf(f, "%.9f,%.9f,%d", t, core::ToSeconds(scan->stamp), scan->first_step);
    for (std::size_t k = 0; k < scan->size(); ++k) {
      switch (scan->status[k]) {
        case comm::BeamStatus::kOk: std::fprintf(f, ",%.3f", scan->range_m[k]); break;
        case comm::BeamStatus::kNoReturn: std::fputs(",", f); break;
        case comm::BeamStatus::kTooNear: std::fputs(",-1", f); break;
      }
    }
    std::fputs("\n", f);
  } else if (const auto* sync = std::get_if<comm::TurretSync>(&d.message)) {
    const std::string& laser = vehicle_.lasers.at(d.source - comm::kFirstLaserSource).name;
    std::fprintf(Need(turret_, "turret"), "%.9f,%.9f,%s,%.9f,%.9f\n", t, core::ToSeconds(sync->stamp), laser.c_str(),
                 sync->angle_rad, sync->rate_radps);
  } else if (const auto* imu = std::get_if<comm::ImuSample>(&d.message)) {
    std::fprintf(Need(imu_, "IMU"), "%.9f,%.9f,%.10e,%.10e,%.10e,%.10e,%.10e,%.10e\n", t, core::ToSeconds(imu->stamp),
                 imu->gyro_radps.x(), imu->gyro_radps.y(), imu->gyro_radps.z(), imu->accel_mps2.x(), imu->accel_mps2.y(),
                 imu->accel_mps2.z());
  } else if (const auto* baro = std::get_if<comm::BaroSample>(&d.message)) {
    std::fprintf(Need(baro_, "barometer"), "%.9f,%.9f,%.6f\n", t, core::ToSeconds(baro->stamp), baro->pressure_pa);
  } else if (const auto* wheels = std::get_if<comm::WheelEncoderSample>(&d.message)) {
    const auto& c = wheels->counts;
    std::fprintf(Need(wheels_, "wheel encoder"), "%.9f,%.9f,%lld,%lld,%lld,%lld\n", t, core::ToSeconds(wheels->stamp),
                 static_cast<long long>(c[0]), static_cast<long long>(c[1]), static_cast<long long>(c[2]),
                 static_cast<long long>(c[3]));
  }
}

}  // namespace marssim::app
