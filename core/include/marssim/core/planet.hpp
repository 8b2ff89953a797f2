#pragma once
#include <string>

namespace marssim::core {

/// Immutable planet constants (ARCHITECTURE.md, "Planet facts").
struct Planet {
  std::string name;
  double surface_gravity_mps2;   // magnitude of g at the surface
  double rotation_rate_radps;    // sidereal rotation rate
  double equatorial_radius_m;
  double polar_radius_m;         // of the reference ellipsoid
  double gm_m3ps2;               // gravitational parameter GM
  double j2;                     // second zonal harmonic (unnormalised)
};

/// Mars: g = 3.71 m/s², ω = 7.0882e-5 rad/s (14.62 °/h; the paper's "°/s" is a typo);
/// IAU 2000 ellipsoid 3396.19 / 3376.20 km; GM 4.2828e13 m³/s², J2 1.96045e-3 (ARCHITECTURE.md).
const Planet& Mars();
/// Earth test field: g = 9.81 m/s², ω = 7.2921e-5 rad/s; WGS 84 ellipsoid, GM and J2.
const Planet& Earth();
/// "mars" or "earth"; anything else is an InputError naming the value.
const Planet& PlanetByName(const std::string& name);

}  // namespace marssim::core
