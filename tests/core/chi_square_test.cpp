#include "marssim/core/chi_square.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace marssim::core {

TEST(ChiSquareQuantile, MatchesTheTables) {
  // Abramowitz & Stegun table 26.8, and the band the evaluator uses for one run.
  EXPECT_NEAR(ChiSquareQuantile(0.025, 3), 0.2158, 1e-4);
  EXPECT_NEAR(ChiSquareQuantile(0.975, 3), 9.3484, 1e-4);
  EXPECT_NEAR(ChiSquareQuantile(0.025, 30), 16.791, 1e-3);
  EXPECT_NEAR(ChiSquareQuantile(0.975, 30), 46.979, 1e-3);
  EXPECT_NEAR(ChiSquareQuantile(0.5, 2), 2.0 * std::log(2.0), 1e-9);  // χ²₂ is exponential with mean 2
  EXPECT_NEAR(ChiSquareQuantile(0.975, 300), 349.87, 0.02);
}

}  // namespace marssim::core
