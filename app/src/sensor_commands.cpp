#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>

#include "marssim/app/commands.hpp"
#include "marssim/app/outputs.hpp"
#include "marssim/core/atmosphere.hpp"
#include "marssim/core/gravity.hpp"
#include "marssim/core/error.hpp"
#include "marssim/core/gravity.hpp"
#include "marssim/core/rotation.hpp"
#include "marssim/sensors/allan_deviation.hpp"
#include "marssim/sensors/barometer.hpp"
#include "marssim/sensors/imu.hpp"

namespace marssim::app {
namespace {

constexpr double kRadPerSToDegPerHour = 180.0 / core::kPi * 3600.0;

/// Columns t, gx, gy, gz, ax, ay, az of an `imu static` CSV.
std::vector<std::vector<double>> ReadImuCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw core::InputError(path + ": cannot open");
  std::string line;
  std::getline(in, line);
  if (line.rfind("t_s,gx,gy,gz,ax,ay,az", 0) != 0) {
    throw core::InputError(path + ": expected the header 't_s,gx,gy,gz,ax,ay,az'");
  }
  std::vector<std::vector<double>> cols(7);
  for (int row = 2; std::getline(in, line); ++row) {
    const char* p = line.c_str();
    for (int c = 0; c < 7; ++c) {
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if (end == p || (c < 6 && *end != ',') || !std::isfinite(v)) {
        throw core::InputError(path + ":" + std::to_string(row) + ": expected 7 comma-separated numbers");
      }
      cols[c].push_back(v);
      p = end + 1;
    }
  }
  if (cols[0].size() < 100) throw core::InputError(path + ": needs at least 100 samples");
  return cols;
}

}  // namespace

void ImuStatic(const ImuStaticOptions& o) {
  if (!(o.seconds > 0.0)) throw core::InputError("--seconds must be positive");
  const core::Planet& planet = core::PlanetByName(o.planet);
  if (std::abs(o.lat_deg) > 90.0) throw core::InputError("--lat-deg must be in [-90, 90]");
  sensors::ImuConfig c;
  c.model = sensors::ImuPreset(o.model);
  c.output_rate_hz = o.rate_hz;
  c.errors = o.errors;
  sensors::Imu imu(c, core::RandomStream::Derive(o.seed, "static", o.model));
  // Level, motionless, axes north-east-down: the planet's rotation and −g.
  const core::LocalGravity gravity(planet, core::DegToRad(o.lat_deg), 0.0);
  sensors::ImuKinematics k;
  k.w_IB_B = gravity.w_IN_N();
  k.f_U_B = -gravity.g_N(Eigen::Vector3d::Zero());
  const OutputFile f = CreateOutputFile(o.out);
  std::fprintf(f.get(), "t_s,gx,gy,gz,ax,ay,az\n");
  const auto n = static_cast<std::int64_t>(std::floor(o.seconds / core::ToSeconds(imu.output_period())));
  for (std::int64_t i = 1; i <= n; ++i) {
    const sensors::ImuReading r = imu.Sample(i * imu.output_period(), [&](core::Time) { return k; });
    std::fprintf(f.get(), "%.9f,%.10e,%.10e,%.10e,%.10e,%.10e,%.10e\n", core::ToSeconds(r.t_true), r.gyro_radps.x(),
                 r.gyro_radps.y(), r.gyro_radps.z(), r.accel_mps2.x(), r.accel_mps2.y(), r.accel_mps2.z());
  }
  std::cerr << "wrote " << o.out << ": " << n << " samples at " << imu.output_rate_hz() << " Hz\n";
}

void ImuAllan(const std::string& path) {
  const auto cols = ReadImuCsv(path);
  const std::size_t n = cols[0].size();
  const double dt = (cols[0].back() - cols[0].front()) / static_cast<double>(n - 1);
  if (!(dt > 0.0)) throw core::InputError(path + ": time column must increase");
  const double record = dt * static_cast<double>(n);
  std::vector<std::vector<sensors::AllanPoint>> gyro, accel;
  for (int a = 0; a < 3; ++a) {
    gyro.push_back(sensors::OverlappingAllanVariance(cols[1 + a], dt));
    accel.push_back(sensors::OverlappingAllanVariance(cols[4 + a], dt));
  }
  const auto g = sensors::PoolAxes(gyro), acc = sensors::PoolAxes(accel);
  std::printf("tau_s,gyro_adev_x,gyro_adev_y,gyro_adev_z,accel_adev_x,accel_adev_y,accel_adev_z\n");
  for (std::size_t i = 0; i < g.size(); ++i) {
    std::printf("%.6g", g[i].tau_s);
    for (const auto* axes : {&gyro, &accel})
      for (const auto& axis : *axes) std::printf(",%.6e", std::sqrt(axis[i].variance));
    std::printf("\n");
  }
  const sensors::AllanFit fg = sensors::FitAllan(g, record), fa = sensors::FitAllan(acc, record);
  nlohmann::ordered_json j;
  j["samples"] = n;
  j["rate_hz"] = 1.0 / dt;
  j["record_s"] = record;
  j["pooled_axes"] = 3;
  j["gyro"] = {{"arw_deg_per_sqrt_h", fg.white_density * 180.0 / core::kPi * 60.0},
               {"bias_instability_deg_per_h", fg.bias_instability * kRadPerSToDegPerHour},
               {"tau_at_minimum_s", fg.tau_at_minimum_s}};
  j["accel"] = {{"vrw_m_per_s_per_sqrt_h", fa.white_density * 60.0},
                {"bias_instability_mg", fa.bias_instability / 9.80665 * 1e3},
                {"tau_at_minimum_s", fa.tau_at_minimum_s}};
  std::cout << j.dump() << std::endl;
}

void Baro(const BaroOptions& o) {
  const core::Planet& planet = core::PlanetByName(o.planet);
  if (o.altitude_m < -1e4 || o.altitude_m > 5e4) throw core::InputError("--altitude-m must be in [-10000, 50000]");
  sensors::BarometerConfig c = sensors::BarometerPreset(o.planet);
  c.errors = o.errors;
  sensors::Barometer baro(c, core::RandomStream::Derive(o.seed, "probe", "barometer"));
  const double truth = core::Atmosphere(planet, o.altitude_m).pressure_pa;
  if (truth > c.full_scale_pa) throw core::InputError("--altitude-m: the pressure there exceeds the sensor's full scale");
  const double p = baro.Read(truth);
  nlohmann::ordered_json j;
  j["planet"] = planet.name;
  j["altitude_true_m"] = o.altitude_m;
  j["pressure_true_pa"] = truth;
  j["pressure_pa"] = p;
  j["altitude_m"] = core::AltitudeFromPressure(planet, p);
  j["noise_sigma_pa"] = o.errors ? c.noise_sigma_pa : 0.0;
  j["altitude_noise_sigma_m"] = o.errors ? c.noise_sigma_pa / std::abs(core::PressureGradient(planet, o.altitude_m)) : 0.0;
  std::cout << j.dump() << std::endl;
}

}  // namespace marssim::app
