#include "marssim/core/chi_square.hpp"

#include <cmath>

namespace marssim::core {
namespace {

/// The regularised lower incomplete gamma function P(a, x): its power series
/// for x < a + 1, else 1 − Q(a, x) from Q's continued fraction evaluated by
/// Lentz's method (Abramowitz & Stegun 6.5.29 and 6.5.31).
double LowerGammaRegularised(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double log_prefix = -x + a * std::log(x) - std::lgamma(a);
  constexpr double kTiny = 1e-300, kEpsilon = 1e-15;
  if (x < a + 1.0) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 100000 && term > sum * kEpsilon; ++n) {
      term *= x / (a + n);
      sum += term;
    }
    return std::exp(log_prefix) * sum;
  }
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 100000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    c = b + an / c;
    d = 1.0 / (std::abs(d) < kTiny ? kTiny : d);
    c = std::abs(c) < kTiny ? kTiny : c;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < kEpsilon) break;
  }
  return 1.0 - std::exp(log_prefix) * h;
}

}  // namespace

double ChiSquareQuantile(double p, double k) {
  // P(χ²_k ≤ x) = P(k/2, x/2), increasing in x: bisection.
  double lo = 0.0, hi = k + 10.0 * std::sqrt(2.0 * k) + 10.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (LowerGammaRegularised(0.5 * k, 0.5 * mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace marssim::core
