#include "marssim/sensors/barometer.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "marssim/core/atmosphere.hpp"
#include "marssim/core/error.hpp"

namespace marssim::sensors {

TEST(Barometer, ReadsTheMarsDatumPressureWithErrorsOff) {
  BarometerConfig c = BarometerPreset("mars");
  c.errors = false;
  Barometer b(c, core::RandomStream(1));
  EXPECT_DOUBLE_EQ(b.Read(core::Atmosphere(core::Mars(), 0.0).pressure_pa), 699.0);
}

class BaroInversion : public ::testing::TestWithParam<const core::Planet*> {};

TEST_P(BaroInversion, RecoversAltitudeWithinTheDocumentedNoise) {
  const core::Planet& planet = *GetParam();
  const double h = 500.0;
  const BarometerConfig c = BarometerPreset(planet.name);
  const double gradient = std::abs(core::PressureGradient(planet, h));
  // Documented: altitude error σ = √(σ_noise² + σ_turn_on²) / |dp/dh| for a single reading.
  const double sigma_h = std::hypot(c.noise_sigma_pa, c.turn_on_bias_sigma_pa) / gradient;
  double sum2 = 0;
  const int runs = 400;
  for (int s = 0; s < runs; ++s) {
    Barometer b(c, core::RandomStream::Derive(s, "baro", planet.name));
    const double err = core::AltitudeFromPressure(planet, b.Read(core::Atmosphere(planet, h).pressure_pa)) - h;
    EXPECT_LT(std::abs(err), 5.0 * sigma_h);
    sum2 += err * err;
  }
  EXPECT_NEAR(std::sqrt(sum2 / runs), sigma_h, 0.15 * sigma_h);
  std::printf("%s: altitude error %.3f m RMS (documented σ %.3f m)\n", planet.name.c_str(), std::sqrt(sum2 / runs), sigma_h);
}

INSTANTIATE_TEST_SUITE_P(Planets, BaroInversion, ::testing::Values(&core::Mars(), &core::Earth()),
                         [](const auto& test_param) { return std::string(test_param.param->name); });

TEST(Barometer, ClampsToFullScaleAndQuantises) {
  BarometerConfig c = BarometerPreset("mars");
  c.turn_on_bias_sigma_pa = c.noise_sigma_pa = c.drift_pa_per_sqrt_s = 0.0;
  Barometer b(c, core::RandomStream(1));
  EXPECT_DOUBLE_EQ(b.Read(5000.0), c.full_scale_pa);
  const double y = b.Read(600.123456789);
  EXPECT_NEAR(std::remainder(y / c.resolution_pa, 1.0), 0.0, 1e-6);
  EXPECT_THROW(BarometerPreset("venus"), core::InputError);
}

}  // namespace marssim::sensors
