#pragma once
#include "marssim/core/planet.hpp"

namespace marssim::core {

struct AtmosphereState {
  double pressure_pa;
  double temperature_k;
  double density_kgpm3;
};

/// The planet's atmosphere at altitude h above its datum.
/// Mars (NASA Glenn model, paper eq. 1): p = 699·exp(−0.00009·h) Pa;
/// T = −31 − 0.000998·h °C below 7000 m, −23.4 − 0.00222·h above;
/// ρ = p[kPa] / (0.1921·(T + 273.1)) → 0.015 kg/m³ at h = 0.
/// Earth: the ISA (ICAO Doc 7488, = US Standard Atmosphere 1976 to 86 km) in
/// geopotential altitude, layer by layer to 84.85 km: troposphere −6.5 K/km to
/// 11 km, then 0, +1.0, +2.8, 0, −2.8, −2.0 K/km from 11, 20, 32, 47, 51, 71 km;
/// p = p_b·(T_b/T)^(g0/(R·L)), or p_b·exp(−g0·(h − h_b)/(R·T_b)) where L = 0.
AtmosphereState Atmosphere(const Planet& planet, double altitude_m);

/// Inverse of the pressure model: the altitude at which the pressure is p.
double AltitudeFromPressure(const Planet& planet, double pressure_pa);

/// dp/dh at altitude h [Pa/m] (negative: pressure falls with height).
double PressureGradient(const Planet& planet, double altitude_m);

}  // namespace marssim::core
