#pragma once
#include <string>
#include <vector>

#include "marssim/core/planet.hpp"
#include "marssim/core/random.hpp"
#include "marssim/core/time.hpp"

namespace marssim::sensors {

/// A static-pressure sensor. The presets keep the same relative performance
/// (noise 1.1e-5 of full scale, 24-bit output — an MS5611-class part at its
/// highest oversampling) so that docs/barometer.md compares like with like:
///  - "mars":  0–1100 Pa (≈11 hPa full scale): noise σ 0.012 Pa, LSB 0.066 mPa
///  - "earth": 0–110000 Pa (1100 hPa):          noise σ 1.2 Pa,   LSB 6.6 mPa
/// Bias: a turn-on offset (σ 1e-4 FS) plus a random-walk drift (1e-5 FS/√h).
struct BarometerConfig {
  double full_scale_pa = 1100.0;
  double noise_sigma_pa = 0.012;
  double resolution_pa = 1100.0 / 16777216.0;
  double turn_on_bias_sigma_pa = 0.11;
  double drift_pa_per_sqrt_s = 0.011 / 60.0;
  double rate_hz = 10.0;
  bool errors = true;
  void Validate() const;  // InputError naming the field
};

/// "mars" or "earth".
BarometerConfig BarometerPreset(const std::string& name);
const std::vector<std::string>& BarometerPresetNames();

/// A running barometer (its bias drifts).
class Barometer {
 public:
  Barometer(const BarometerConfig& config, core::RandomStream rng);
  /// The reading of the true pressure at one instant; sample at the config's
  /// rate. `saturated` (optional) says whether it was held at 0 or full scale.
  double Read(double true_pressure_pa, bool* saturated = nullptr);
  core::Time period() const;

 private:
  BarometerConfig config_;
  core::RandomStream rng_;
  double bias_pa_ = 0.0;
};

}  // namespace marssim::sensors
