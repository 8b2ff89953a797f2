#include "navigation_consistency.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "marssim/core/random.hpp"
#include "test_support.hpp"

namespace marssim::app {
namespace {

namespace fs = std::filesystem;
using marssim::testing::TempDir;
using marssim::testing::WriteFile;

/// A run folder whose vehicle "v" has NEES rows `f(run, epoch)` at 0.1 s epochs.
template <typename F>
fs::path NeesRun(const fs::path& root, int run, int epochs, F f) {
  const fs::path dir = root / ("run" + std::to_string(run));
  fs::create_directories(dir / "estimates");
  std::string text = "t_true_s,position_nees,velocity_nees,attitude_nees\n";
  for (int e = 0; e < epochs; ++e) {
    char row[128];
    const double n = f(run, e);
    std::snprintf(row, sizeof row, "%.9f,%.6g,%.6g,%.6g\n", 0.1 * e, n, 2 * n, std::isnan(n) ? n : 100.0);
    text += row;
  }
  WriteFile((dir / "estimates" / "v_nees.csv").string(), text);
  return dir;
}

TEST(AverageNees, ConsistentRunsLieInTheBandOfTheirAverage) {
  TempDir tmp;
  core::RandomStream rng(5);
  std::vector<fs::path> runs;
  // χ²₃ draws: what a consistent filter gives; twice that is overconfident, and a constant 100 is far out.
  for (int r = 0; r < 10; ++r) {
    runs.push_back(NeesRun(fs::path(tmp.path()), r, 2000, [&](int, int) {
      double s = 0.0;
      for (int k = 0; k < 3; ++k) s += std::pow(rng.Normal(), 2);
      return s;
    }));
  }
  const auto j = AverageNees(runs);
  ASSERT_TRUE(j.contains("v")) << j.dump();
  const auto& v = j["v"];
  EXPECT_EQ(v["runs"], 10);
  EXPECT_EQ(v["epochs"], 2000);
  EXPECT_NEAR(v["band"][0].get<double>(), 16.791 / 10, 1e-3);
  EXPECT_NEAR(v["band"][1].get<double>(), 46.979 / 10, 1e-3);
  EXPECT_NEAR(v["position"]["anees_mean"].get<double>(), 3.0, 0.05);
  EXPECT_NEAR(v["position"]["in_band"].get<double>(), 0.95, 0.015);
  EXPECT_LT(v["velocity"]["in_band"].get<double>(), 0.5);  // the NEES doubled: overconfident
  EXPECT_EQ(v["attitude"]["in_band"].get<double>(), 0.0);
}

TEST(AverageNees, UndefinedEpochsAreLeftOutAndMismatchedRunsNoted) {
  TempDir tmp;
  std::vector<fs::path> runs;
  for (int r = 0; r < 2; ++r) {
    runs.push_back(NeesRun(fs::path(tmp.path()), r, 10, [](int run, int e) { return run == 1 && e < 4 ? NAN : 3.0; }));
  }
  auto j = AverageNees(runs);
  EXPECT_EQ(j["v"]["position"]["epochs"], 6);
  EXPECT_EQ(j["v"]["position"]["anees_mean"], 3.0);
  runs.push_back(NeesRun(fs::path(tmp.path()), 2, 9, [](int, int) { return 3.0; }));
  j = AverageNees(runs);
  EXPECT_TRUE(j["v"].contains("note")) << j.dump();
  EXPECT_TRUE(AverageNees({fs::path(tmp.path()) / "nowhere"}).empty());
  // A damaged row leaves the vehicle out rather than stopping the aggregate.
  const fs::path damaged = NeesRun(fs::path(tmp.path()), 3, 10, [](int, int) { return 3.0; });
  WriteFile((damaged / "estimates" / "v_nees.csv").string(), "t_true_s,position_nees,velocity_nees,attitude_nees\n0.1,3,x,3\n");
  EXPECT_TRUE(AverageNees({damaged, runs[0]})["v"].contains("note"));
}

}  // namespace
}  // namespace marssim::app
