#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "marssim/app/world.hpp"

namespace marssim::app {

/// What the inertial sensors of a vehicle feel, from its dense truth samples:
/// angular rate and acceleration by central differences (linear in between),
/// plus the planet's rotation at the scene's latitude and its gravity,
/// ω_IB_B = R_NBᵀ·ω_IN_N + ω_NB_B, f_B = R_NBᵀ·(a_N − g_N).
class VehicleKinematics {
 public:
  VehicleKinematics(const vehicles::Trajectory& truth, const core::Planet& planet, double latitude_rad);
  sensors::ImuKinematics At(core::Time t) const;

 private:
  struct Sample {
    core::Time t;
    Eigen::Vector3d w_IB_B, dw_IB_B, f_B;
  };
  std::vector<Sample> samples_;
};

/// A sensor held at the end of its range during a run (summary.json: `saturation`).
struct Saturation {
  std::string vehicle, sensor;  // sensor: gyro, accelerometer or barometer
  std::size_t samples = 0;
  double first_t_s = 0.0, last_t_s = 0.0;
};

/// Writes OUT/sensors/<vehicle>/imu.csv and baro.csv for every vehicle that has
/// those sensors, from its truth (`truth_NB[v]`) and stamped by its clock; the
/// first two columns are t_true_s and stamp_s. Returns every sensor that
/// saturated, with its sample count and first and last times.
std::vector<Saturation> WriteInertialStreams(const World& world, const std::vector<const vehicles::Trajectory*>& truth_NB,
                                             const std::vector<sensors::ReadoutClock>& clocks,
                                             const std::filesystem::path& out_dir);

}  // namespace marssim::app
