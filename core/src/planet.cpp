#include "marssim/core/planet.hpp"

#include "marssim/core/error.hpp"

namespace marssim::core {

const Planet& Mars() {
  static const Planet p{"mars", 3.71, 7.0882e-5, 3396.19e3, 3376.20e3, 4.2828e13, 1.96045e-3};
  return p;
}

const Planet& Earth() {
  static const Planet p{"earth", 9.81, 7.2921e-5, 6378.137e3, 6356.7523142e3, 3.986004418e14, 1.082627e-3};
  return p;
}

const Planet& PlanetByName(const std::string& name) {
  if (name == "mars") return Mars();
  if (name == "earth") return Earth();
  throw InputError("unknown planet '" + name + "': expected 'mars' or 'earth'");
}

}  // namespace marssim::core
