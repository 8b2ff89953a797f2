// Prior-map matching in a run: the UGV finds its local terrain in the orbital
// prior and fuses its whole pose; on a bare plain only its height and tilt; the
// fixes are the same on one thread or two and on a replay of its records, and
// so is the refined DEM on one thread or two.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "marssim/app/runner.hpp"
#include "marssim/app/scene_config.hpp"
#include "fix_log.hpp"
#include "test_support.hpp"

namespace marssim::app {
namespace {

using marssim::testing::ReadFile;
using marssim::testing::ShortenedScene;
using marssim::testing::TempDir;

/// The rows of estimates/<v>_prior.csv: how many, how many fused, their
/// statuses, and how many fix only the height and tilt (its ninth column, constrained, is 3).
struct PriorLog {
  int rows = 0, fused = 0, full = 0, free_yaw = 0, free_north_east_yaw = 0, vertical_only = 0;
};
PriorLog ReadPriorLog(const std::string& path) {
  PriorLog log;
  const std::string text = ReadFile(path);
  for (std::size_t at = text.find('\n') + 1; at < text.size(); at = text.find('\n', at) + 1) {
    std::size_t field = at;
    for (int k = 0; k < 8; ++k) field = text.find(',', field) + 1;
    log.vertical_only += text.compare(field, 2, "3,") == 0;
  }
  for (const marssim::testing::FixRow& r : marssim::testing::ReadFixLog(path)) {
    log.full += r.status == "full";
    log.free_yaw += r.status == "degenerate: free yaw";
    log.free_north_east_yaw += r.status == "degenerate: free x, y, yaw";
    log.fused += r.fused;
    ++log.rows;
  }
  return log;
}

}  // namespace

TEST(PriorMatchingRun, OnReliefTheFixesAreFusedAndHoldThePosition) {
  TempDir dir;
  Simulation(ShortenedScene("ugv_traverse_prior.yaml", 90.0), dir / "run", false).WriteOutputs();
  const PriorLog log = ReadPriorLog(dir / "run/estimates/ugv_prior.csv");
  ASSERT_GE(log.rows, 8);
  // Every match passes the gate (each fixes the height and tilt at least); north and east
  // are fixed in at least half of the windows (the gentle relief often leaves yaw free).
  EXPECT_EQ(log.fused, log.rows);
  EXPECT_GE(2 * (log.full + log.free_yaw), log.rows);
  const std::string summary = ReadFile(dir / "run/summary.json");
  const std::size_t at = summary.find("\"position_ate_rms_m\"");
  ASSERT_NE(at, std::string::npos);
  EXPECT_LT(std::stod(summary.substr(summary.find(':', at) + 1)), 0.3);
}

TEST(PriorMatchingRun, OnABarePlainOnlyTheHeightAndTiltAreFused) {
  TempDir dir;
  SceneConfig config = LoadScene(marssim::testing::SourceDir() + "/scenes/plain_degenerate.yaml");
  config.duration_s = 60.0;
  config.prior = PriorConfig{};
  config.prior->vertical_sigma_m = 0.05;
  config.vehicles[0].navigation->laser_odometry.reset();
  config.vehicles[0].navigation->prior_matching = estimation::PriorMatchingConfig{};
  Simulation(BuildWorld(config), dir / "run", false).WriteOutputs();
  const PriorLog log = ReadPriorLog(dir / "run/estimates/ugv_prior.csv");
  ASSERT_GE(log.rows, 4);
  EXPECT_EQ(log.free_north_east_yaw, log.rows);
  EXPECT_EQ(log.vertical_only, log.rows);
  EXPECT_EQ(log.fused, log.rows);
}

TEST(PriorMatchingRun, TheSameOnOneThreadOrTwoAndOnTheRecordsReplay) {
  TempDir dir;
  const World w = ShortenedScene("ugv_traverse_prior.yaml", 35.0);
  for (const char* threads : {"1", "2"}) {
    setenv("MARSSIM_THREADS", threads, 1);
    Simulation(w, dir / threads, false).WriteOutputs();
  }
  unsetenv("MARSSIM_THREADS");
  const auto again = marssim::testing::RunMarssim({"navigate", dir / "1/records/ugv.msgs", "--out", dir / "again"});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  for (const char* f : {"estimates/ugv_prior.csv", "estimates/ugv.csv", "trajectories/ugv_estimate.tum"}) {
    const std::string one = ReadFile(dir / (std::string("1/") + f));
    EXPECT_GT(one.size(), 300u) << f;
    EXPECT_TRUE(one == ReadFile(dir / (std::string("2/") + f))) << f;
    if (std::string(f) != "estimates/ugv.csv") {  // a replay has no true times to write
      EXPECT_TRUE(one == ReadFile(dir / (std::string("again/") + f))) << f;
    }
  }
  // The refined DEM, mapped from the placed scans on the worker threads.
  const std::string dem = ReadFile(dir / "1/maps/ugv_dem.tif");
  EXPECT_GT(dem.size(), 10000u);
  EXPECT_TRUE(dem == ReadFile(dir / "2/maps/ugv_dem.tif"));
}

}  // namespace marssim::app
