// Laser odometry in a run: the vehicle's sweeps registered to its own map,
// reported per sweep, the same on one thread or two and on a replay of its
// records; on the degenerate scenes the free directions are found and left alone.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "marssim/app/runner.hpp"
#include "marssim/app/scene_config.hpp"
#include "fix_log.hpp"
#include "test_support.hpp"

namespace marssim::app {
namespace {

using marssim::testing::ReadFile;
using marssim::testing::ShortenedScene;
using marssim::testing::TempDir;

/// The statuses of a run's estimates/<v>_sweeps.csv and how many were fused.
struct SweepLog {
  std::map<std::string, int> statuses;
  int fused = 0, rows = 0;
};
SweepLog ReadSweeps(const std::string& path) {
  SweepLog log;
  for (const marssim::testing::FixRow& r : marssim::testing::ReadFixLog(path)) {
    log.statuses[r.status]++;
    log.fused += r.fused;
    ++log.rows;
  }
  return log;
}

}  // namespace

TEST(LaserOdometryRun, OnABarePlainEverySweepLeavesXYAndYawFree) {
  TempDir dir;
  Simulation(ShortenedScene("plain_degenerate.yaml", 40.0), dir / "run", false).WriteOutputs();
  SweepLog log = ReadSweeps(dir / "run/estimates/ugv_sweeps.csv");
  ASSERT_GT(log.rows, 15);
  EXPECT_EQ(log.statuses["first"], 1);
  // A bare plane: nearly every sweep free in x, y and yaw (one may also name
  // roll, a direction half in the free ones), and none fully constrained.
  EXPECT_GE(log.statuses["degenerate: free x, y, yaw"], log.rows - 3);
  EXPECT_EQ(log.statuses["full"], 0);
  EXPECT_GT(log.fused, log.rows / 2);
}

TEST(LaserOdometryRun, BesideOneCanyonWallOnlyTheAlongWallDirectionIsFree) {
  TempDir dir;
  Simulation(ShortenedScene("canyon_wall.yaml", 40.0), dir / "run", false).WriteOutputs();
  SweepLog log = ReadSweeps(dir / "run/estimates/ugv_sweeps.csv");
  ASSERT_GT(log.rows, 12);
  EXPECT_GE(log.statuses["degenerate: free x"], log.rows - 2);  // N's x: north, along the wall
  EXPECT_GT(log.fused, log.rows / 2);
}

TEST(LaserOdometryRun, TheSameOnOneThreadOrTwo) {
  TempDir dir;
  const World w = ShortenedScene("plain_degenerate.yaml", 20.0);
  for (const char* threads : {"1", "2"}) {
    setenv("MARSSIM_THREADS", threads, 1);
    Simulation(w, dir / threads, false).WriteOutputs();
  }
  unsetenv("MARSSIM_THREADS");
  for (const char* f : {"estimates/ugv_sweeps.csv", "estimates/ugv.csv", "trajectories/ugv_estimate.tum"}) {
    const std::string one = ReadFile(dir / (std::string("1/") + f));
    EXPECT_GT(one.size(), 1000u) << f;
    EXPECT_TRUE(one == ReadFile(dir / (std::string("2/") + f))) << f;
  }
}

TEST(LaserOdometryRun, NavigateOnTheRecordReproducesTheSweepsAndTheEstimate) {
  TempDir dir;
  const auto run = marssim::testing::RunMarssim({"run", marssim::testing::SourceDir() + "/scenes/plain_degenerate.yaml", "--out",
                                                 dir / "run", "--no-progress", "--set", "duration_s=16"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto again = marssim::testing::RunMarssim({"navigate", dir / "run/records/ugv.msgs", "--out", dir / "again"});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  for (const char* f : {"estimates/ugv_sweeps.csv", "trajectories/ugv_estimate.tum"}) {
    const std::string one = ReadFile(dir / (std::string("run/") + f));
    EXPECT_GT(one.size(), 500u) << f;
    EXPECT_TRUE(one == ReadFile(dir / (std::string("again/") + f))) << f;
  }
}

TEST(LaserOdometryRun, ABadKeyOrAVehicleWithoutALaserIsRefusedNamingIt) {
  TempDir dir;
  const std::string base = R"(name: t
planet: mars
duration_s: 4
terrain:
  generate: {size_m: [30, 30], resolution_m: 0.2}
vehicles:
  - name: rover
    kind: ugv
    imu: {model: adis16488, rate_hz: 200}
    wheel_encoders: {}
    mission:
      - {east_north_m: [10, 15], hold_s: 3}
      - {east_north_m: [12, 17]}
)";
  marssim::testing::WriteFile(dir / "typo.yaml", base + "    navigation: {alignment_s: 2, laser_odometry: {sweep: 2}}\n" +
                                                     "    lasers: [{name: l, mount: turret}]\n");
  const std::string typo = marssim::testing::InputErrorOf([&] { LoadScene(dir / "typo.yaml"); });
  EXPECT_NE(typo.find("laser_odometry.sweep"), std::string::npos) << typo;
  marssim::testing::WriteFile(dir / "range.yaml", base + "    navigation: {alignment_s: 2, laser_odometry: {voxel_m: 0}}\n" +
                                                      "    lasers: [{name: l, mount: turret}]\n");
  const std::string range = marssim::testing::InputErrorOf([&] { LoadScene(dir / "range.yaml"); });
  EXPECT_NE(range.find("voxel_m"), std::string::npos) << range;
  marssim::testing::WriteFile(dir / "nolaser.yaml", base + "    navigation: {alignment_s: 2, laser_odometry: {}}\n");
  const std::string nolaser = marssim::testing::InputErrorOf([&] {
    const World w = BuildWorld(LoadScene(dir / "nolaser.yaml"));
    Simulation sim(w, "", false);
  });
  EXPECT_NE(nolaser.find("laser odometry on a vehicle without a laser"), std::string::npos) << nolaser;
}

}  // namespace marssim::app
