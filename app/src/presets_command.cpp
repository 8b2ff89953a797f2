// `marssim presets`: every preset a scene can name, with the figures it sets.
// The values come from the same parameter structs the simulation builds, so
// the list cannot drift from what runs.
#include <cmath>
#include <cstdio>
#include <string>

#include "marssim/app/commands.hpp"
#include "marssim/core/rotation.hpp"
#include "marssim/sensors/barometer.hpp"
#include "marssim/sensors/imu.hpp"
#include "marssim/sensors/utm30lx.hpp"
#include "marssim/vehicles/quadrotor.hpp"
#include "marssim/vehicles/ugv.hpp"

namespace marssim::app {
namespace {

constexpr double kStandardGravity = 9.80665;        // m/s² per g (datasheets' unit)
constexpr double kSecondsPerHour = 3600.0;

void PrintVehicles() {
  std::printf("vehicles[].physics.preset\n");
  const vehicles::UgvParams u;
  std::printf("  %-10s ugv  %.1f kg (+ payload 0-30 kg), wheels r %.3f m, wheelbase %.2f m, track %.2f m, "
              "torque <= %.0f N m, wheel speed <= %.0f rad/s (%.1f m/s)\n",
              "jaguar4x4", u.chassis_mass_kg, u.wheel_radius_m, u.wheelbase_m, u.track_m, u.max_wheel_torque_nm,
              u.max_wheel_speed_radps, u.max_wheel_speed_radps * u.wheel_radius_m);
  for (const std::string& name : vehicles::QuadrotorPresetNames()) {
    const vehicles::QuadrotorParams q = vehicles::QuadrotorPreset(name);
    std::printf("  %-10s uav  %.1f kg, arm %.2f m, rotors r %.3f m, rotor speed <= %.0f rad/s, C_T %.4f, "
                "motor tau %.2f s\n",
                name.c_str(), q.mass_kg, q.arm_m, q.rotor_radius_m, q.max_rotor_speed_radps, q.thrust_coefficient,
                q.motor_time_constant_s);
  }
}

void PrintImus() {
  std::printf("vehicles[].imu.model\n");
  for (const std::string& name : sensors::ImuPresetNames()) {
    const sensors::ImuModel& m = sensors::ImuPreset(name);
    std::printf("  %-10s gyro +-%.0f deg/s, ARW %.2f deg/sqrt(h), bias instability %.1f deg/h; "
                "accel +-%.0f g, VRW %.3f m/s/sqrt(h), bias instability %.2f mg; sampled at %.0f Hz\n",
                name.c_str(), core::RadToDeg(m.gyro.range),
                core::RadToDeg(m.gyro.noise_density) * std::sqrt(kSecondsPerHour),
                core::RadToDeg(m.gyro.bias_instability) * kSecondsPerHour, m.accel.range / kStandardGravity,
                m.accel.noise_density * std::sqrt(kSecondsPerHour), m.accel.bias_instability / kStandardGravity * 1e3,
                m.internal_rate_hz);
  }
}

void PrintBarometers() {
  std::printf("vehicles[].barometer.preset (default: the scene's planet)\n");
  for (const std::string& name : sensors::BarometerPresetNames()) {
    const sensors::BarometerConfig b = sensors::BarometerPreset(name);
    std::printf("  %-10s full scale %.0f Pa, noise sigma %.3g Pa, LSB %.3g Pa, turn-on bias sigma %.3g Pa\n",
                name.c_str(), b.full_scale_pa, b.noise_sigma_pa, b.resolution_pa, b.turn_on_bias_sigma_pa);
  }
}

void PrintLasers() {
  const sensors::Utm30lxConfig l;
  std::printf("vehicles[].lasers[] (every laser is a Hokuyo UTM-30LX)\n");
  std::printf("  utm30lx    steps %d-%d of 0.25 deg (270 deg), %.0f ms per scan, range %.1f-%.0f m\n", l.first_step,
              l.last_step, core::ToSeconds(sensors::kUtmScanPeriod) * 1e3, l.min_range_m, l.max_range_m);
  std::printf("vehicles[].lasers[].mount\n");
  std::printf("  fixed        on the body at position_m, turned by ypr_deg\n");
  std::printf("  uav_vertical scan plane the body y-z plane, front step straight down (paper eq. 2-3; UAV)\n");
  std::printf("  turret       scan plane vertical, on a turret about the body's up axis, one turn per "
              "turret_period_s (paper eq. 5-6; UGV)\n");
}

}  // namespace

void PrintPresets() {
  PrintVehicles();
  PrintImus();
  PrintBarometers();
  PrintLasers();
}

}  // namespace marssim::app
