#include "marssim/core/atmosphere.hpp"

#include <array>
#include <cmath>

namespace marssim::core {
namespace {

constexpr double kMarsP0 = 699.0, kMarsK = 0.00009;

// ISA (ICAO Doc 7488 / US Standard Atmosphere 1976) in geopotential altitude:
// layers of constant lapse rate L from base height h_b; the base temperatures
// and pressures follow from sea level (288.15 K, 101325 Pa).
constexpr double kG0 = 9.80665, kRair = 287.05287;  // m/s², J/(kg·K)
struct IsaLayer {
  double h_b, lapse, t_b, p_b;
};
constexpr double kIsaBase[][2] = {{0.0, -0.0065}, {11000.0, 0.0}, {20000.0, 0.001}, {32000.0, 0.0028},
                                  {47000.0, 0.0}, {51000.0, -0.0028}, {71000.0, -0.002}};
constexpr int kIsaLayers = sizeof kIsaBase / sizeof kIsaBase[0];

double LayerPressure(const IsaLayer& l, double h) {
  if (l.lapse == 0.0) return l.p_b * std::exp(-kG0 * (h - l.h_b) / (kRair * l.t_b));
  return l.p_b * std::pow(l.t_b / (l.t_b + l.lapse * (h - l.h_b)), kG0 / (kRair * l.lapse));
}

const std::array<IsaLayer, kIsaLayers>& IsaLayers() {
  static const std::array<IsaLayer, kIsaLayers> layers = [] {
    std::array<IsaLayer, kIsaLayers> l{};
    l[0] = {kIsaBase[0][0], kIsaBase[0][1], 288.15, 101325.0};
    for (int k = 1; k < kIsaLayers; ++k) {
      const double h = kIsaBase[k][0];
      l[k] = {h, kIsaBase[k][1], l[k - 1].t_b + l[k - 1].lapse * (h - l[k - 1].h_b), LayerPressure(l[k - 1], h)};
    }
    return l;
  }();
  return layers;
}

const IsaLayer& LayerAt(double h) {
  const auto& layers = IsaLayers();
  int k = 0;
  while (k + 1 < kIsaLayers && h >= layers[k + 1].h_b) ++k;
  return layers[k];
}

bool IsMars(const Planet& p) { return p.name == "mars"; }

}  // namespace

AtmosphereState Atmosphere(const Planet& planet, double h) {
  if (IsMars(planet)) {
    const double p = kMarsP0 * std::exp(-kMarsK * h);
    const double t_c = h < 7000.0 ? -31.0 - 0.000998 * h : -23.4 - 0.00222 * h;
    return {p, t_c + 273.15, (p * 1e-3) / (0.1921 * (t_c + 273.1))};
  }
  const IsaLayer& l = LayerAt(h);
  const double t = l.t_b + l.lapse * (h - l.h_b);
  const double p = LayerPressure(l, h);
  return {p, t, p / (kRair * t)};
}

double AltitudeFromPressure(const Planet& planet, double p) {
  if (IsMars(planet)) return -std::log(p / kMarsP0) / kMarsK;
  const auto& layers = IsaLayers();
  int k = 0;
  while (k + 1 < kIsaLayers && p <= layers[k + 1].p_b) ++k;
  const IsaLayer& l = layers[k];
  if (l.lapse == 0.0) return l.h_b - kRair * l.t_b / kG0 * std::log(p / l.p_b);
  return l.h_b + l.t_b / l.lapse * (std::pow(p / l.p_b, -kRair * l.lapse / kG0) - 1.0);
}

double PressureGradient(const Planet& planet, double h) {
  const AtmosphereState s = Atmosphere(planet, h);
  if (IsMars(planet)) return -kMarsK * s.pressure_pa;
  return -s.pressure_pa * kG0 / (kRair * s.temperature_k);  // hydrostatic: dp/dh = −ρ·g0
}

}  // namespace marssim::core
