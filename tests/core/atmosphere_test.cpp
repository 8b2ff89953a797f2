#include "marssim/core/atmosphere.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace marssim::core {

TEST(Atmosphere, MarsIsPaperEquation1) {
  const AtmosphereState s = Atmosphere(Mars(), 0.0);
  EXPECT_DOUBLE_EQ(s.pressure_pa, 699.0);
  EXPECT_NEAR(s.temperature_k, 242.15, 1e-9);
  EXPECT_NEAR(s.density_kgpm3, 0.015, 0.0005);
  EXPECT_NEAR(Atmosphere(Mars(), 10000.0).pressure_pa, 699.0 * std::exp(-0.9), 1e-9);
  EXPECT_NEAR(Atmosphere(Mars(), 8000.0).temperature_k, 273.15 - 23.4 - 0.00222 * 8000, 1e-9);
}

TEST(Atmosphere, EarthIsTheStandardAtmosphere) {
  const AtmosphereState s = Atmosphere(Earth(), 0.0);
  EXPECT_DOUBLE_EQ(s.pressure_pa, 101325.0);
  EXPECT_NEAR(s.density_kgpm3, 1.225, 0.001);
  EXPECT_NEAR(Atmosphere(Earth(), 1000.0).pressure_pa, 89875.0, 5.0);
}

// Above the troposphere, layer by layer (ISA tables, geopotential altitude):
// 20 km used to give 4328 Pa, and 45 km or more no value at all.
TEST(Atmosphere, EarthFollowsTheIsaLayersToTheBarometersCeiling) {
  EXPECT_NEAR(Atmosphere(Earth(), 11000.0).pressure_pa, 22632.1, 0.5);
  EXPECT_NEAR(Atmosphere(Earth(), 20000.0).pressure_pa, 5474.9, 0.5);
  EXPECT_NEAR(Atmosphere(Earth(), 32000.0).pressure_pa, 868.02, 0.05);
  EXPECT_NEAR(Atmosphere(Earth(), 47000.0).pressure_pa, 110.91, 0.02);
  EXPECT_NEAR(Atmosphere(Earth(), 50000.0).pressure_pa, 75.94, 0.02);
  EXPECT_NEAR(Atmosphere(Earth(), 20000.0).temperature_k, 216.65, 1e-9);
  EXPECT_NEAR(Atmosphere(Earth(), 47000.0).temperature_k, 270.65, 1e-9);
  for (double h = 0; h <= 50000; h += 250) EXPECT_TRUE(std::isfinite(Atmosphere(Earth(), h).pressure_pa)) << h;
}

TEST(Atmosphere, PressureInvertsToAltitudeAndGradientMatches) {
  for (const Planet* p : {&Mars(), &Earth()}) {
    for (double h : {-2000.0, 0.0, 1234.5, 9000.0, 15000.0, 25000.0, 40000.0, 49000.0}) {
      EXPECT_NEAR(AltitudeFromPressure(*p, Atmosphere(*p, h).pressure_pa), h, 1e-6);
      const double numeric = (Atmosphere(*p, h + 0.5).pressure_pa - Atmosphere(*p, h - 0.5).pressure_pa);
      EXPECT_NEAR(PressureGradient(*p, h), numeric, 1e-4 * std::abs(numeric));
    }
  }
}

}  // namespace marssim::core
