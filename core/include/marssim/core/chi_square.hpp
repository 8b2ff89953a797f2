#pragma once
// The χ² distribution, for consistency tests: the evaluator's NEES bands and
// the on-board filter's innovation gates.

namespace marssim::core {

/// The χ² distribution's quantile: the x with P(χ²_k ≤ x) = p, 0 < p < 1, k > 0.
double ChiSquareQuantile(double p, double k);

}  // namespace marssim::core
