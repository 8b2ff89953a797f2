#pragma once
// A closed range of allowed values, written once beside the config field it
// bounds, so that the scene loader and the config's Validate() agree.

namespace marssim::core {

struct Interval {
  double min;
  double max;
  constexpr bool Contains(double x) const { return x >= min && x <= max; }  // false for NaN
};

}  // namespace marssim::core
