#include "marssim/core/interval.hpp"

#include <cstdio>

#include "marssim/core/error.hpp"

namespace marssim::core {

std::string FormatNumber(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

void RequireInside(const std::string& context, const std::string& key, double value, const Interval& allowed) {
  if (allowed.Contains(value)) return;
  throw InputError(context + ": " + key + " must be in [" + FormatNumber(allowed.min) + ", " + FormatNumber(allowed.max) +
                   "], got " + FormatNumber(value));
}

}  // namespace marssim::core
