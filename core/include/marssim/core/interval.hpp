#pragma once
// A closed range of allowed values, written once beside the config field it
// bounds, so that the scene loader and the config's Validate() agree.
#include <string>

namespace marssim::core {

struct Interval {
  double min;
  double max;
  constexpr bool Contains(double x) const { return x >= min && x <= max; }  // false for NaN
};

/// A figure as a scene file would write it (%g).
std::string FormatNumber(double x);

/// InputError "<context>: <key> must be in [min, max], got <value>" unless
/// `allowed` contains `value`.
void RequireInside(const std::string& context, const std::string& key, double value, const Interval& allowed);

}  // namespace marssim::core
