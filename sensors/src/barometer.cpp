#include "marssim/sensors/barometer.hpp"

#include <algorithm>
#include <cmath>

#include "marssim/core/error.hpp"

namespace marssim::sensors {

void BarometerConfig::Validate() const {
  auto fail = [](const std::string& what) { throw core::InputError("barometer: " + what); };
  if (!(full_scale_pa > 0.0)) fail("full_scale_pa must be > 0");
  if (noise_sigma_pa < 0.0 || turn_on_bias_sigma_pa < 0.0 || drift_pa_per_sqrt_s < 0.0) fail("noise terms must be >= 0");
  if (!(resolution_pa > 0.0)) fail("resolution_pa must be > 0");
  if (!(rate_hz > 0.0 && rate_hz <= 1000.0)) fail("rate_hz must be in (0, 1000]");
}

const std::vector<std::string>& BarometerPresetNames() {
  static const std::vector<std::string> names = {"mars", "earth"};
  return names;
}

BarometerConfig BarometerPreset(const std::string& name) {
  BarometerConfig c;
  double fs = 0.0;
  if (name == "mars") {
    fs = 1100.0;
  } else if (name == "earth") {
    fs = 110000.0;
  } else {
    throw core::InputError("unknown barometer preset '" + name + "': expected mars or earth");
  }
  c.full_scale_pa = fs;
  c.noise_sigma_pa = 1.1e-5 * fs;
  c.resolution_pa = fs / 16777216.0;
  c.turn_on_bias_sigma_pa = 1e-4 * fs;
  c.drift_pa_per_sqrt_s = 1e-5 * fs / 60.0;
  return c;
}

Barometer::Barometer(const BarometerConfig& config, core::RandomStream rng) : config_(config), rng_(rng) {
  config_.Validate();
  if (config_.errors) bias_pa_ = config_.turn_on_bias_sigma_pa * rng_.Normal();
}

core::Time Barometer::period() const { return core::FromSeconds(1.0 / config_.rate_hz); }

double Barometer::Read(double p, bool* saturated) {
  if (!config_.errors) return p;
  bias_pa_ += config_.drift_pa_per_sqrt_s * std::sqrt(1.0 / config_.rate_hz) * rng_.Normal();
  const double raw = p + bias_pa_ + config_.noise_sigma_pa * rng_.Normal();
  if (saturated) *saturated = raw <= 0.0 || raw >= config_.full_scale_pa;
  const double y = std::clamp(raw, 0.0, config_.full_scale_pa);
  return std::round(y / config_.resolution_pa) * config_.resolution_pa;
}

}  // namespace marssim::sensors
