// `marssim navigate` runs a vehicle's stack again on its message record: the
// estimate comes out byte for byte the run's, closed loop and with scans in the
// record; a truncated, corrupt or foreign record is one line, exit 2, and no
// estimate left behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>

#include "test_support.hpp"

namespace marssim::app {
namespace {

namespace fs = std::filesystem;
using marssim::testing::ReadFile;
using marssim::testing::RunMarssim;
using marssim::testing::TempDir;

/// A UGV aligning 2 s, then driving on its estimate with ADIS16488 errors and a turret laser.
const char* kScene = R"(name: nav
planet: mars
duration_s: 6
terrain:
  generate: {size_m: [30, 30], resolution_m: 0.2}
vehicles:
  - name: rover
    kind: ugv
    imu: {model: adis16488, rate_hz: 200}
    barometer: {rate_hz: 10}
    wheel_encoders: {}
    navigation: {alignment_s: 2}
    mission:
      - {east_north_m: [10, 15], hold_s: 3}
      - {east_north_m: [12, 15], speed_mps: 0.5}
    lasers: [{name: l, mount: turret, turret_period_s: 2}]
)";

class Navigate : public ::testing::Test {
 protected:
  void SetUp() override {
    marssim::testing::WriteFile(dir_ / "s.yaml", kScene);
    const auto r = RunMarssim({"run", dir_ / "s.yaml", "--out", dir_ / "run", "--no-progress"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  /// A copy of the run whose record `edit` changes.
  std::string EditedRun(const std::string& name, const std::function<void(std::string&)>& edit) {
    fs::copy(dir_ / "run", dir_ / name, fs::copy_options::recursive);
    std::string bytes = ReadFile(dir_ / (name + "/records/rover.msgs"));
    edit(bytes);
    marssim::testing::WriteFile(dir_ / (name + "/records/rover.msgs"), bytes);
    return dir_ / (name + "/records/rover.msgs");
  }
  TempDir dir_;
};

}  // namespace

TEST_F(Navigate, ReproducesTheRunsEstimateByteForByte) {
  const auto r = RunMarssim({"navigate", dir_ / "run/records/rover.msgs", "--out", dir_ / "again"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("IMU samples"), std::string::npos) << r.out;
  for (const char* f : {"trajectories/rover_estimate.tum", "estimates/rover.csv"}) {
    const std::string run = ReadFile(dir_ / (std::string("run/") + f));
    EXPECT_GT(run.size(), 1000u) << f;
    EXPECT_TRUE(run == ReadFile(dir_ / (std::string("again/") + f))) << f;
  }
}

TEST_F(Navigate, ATruncatedCorruptOrForeignRecordIsOneLineAndLeavesNoEstimate) {
  struct Case {
    const char* name;
    std::function<void(std::string&)> edit;
    const char* needle;
  };
  const Case cases[] = {
      {"truncated", [](std::string& b) { b.resize(b.size() - 5); }, ": byte "},
      {"corrupt", [](std::string& b) { b[b.size() / 2] ^= 0x5a, b[b.size() / 2 + 1] ^= 0x5a, b[b.size() / 2 + 2] ^= 0x5a; }, ": byte "},
      {"foreign", [](std::string& b) { b[8] = 9; }, "written by another marssim version"},
      {"not_a_record", [](std::string& b) { b = "hello"; }, "byte 0: expected a marssim message record"},
  };
  for (const Case& c : cases) {
    const std::string record = EditedRun(c.name, c.edit);
    const std::string out = dir_ / (std::string(c.name) + "_out");
    marssim::testing::ExpectOneLineError(RunMarssim({"navigate", record, "--out", out}), c.needle);
    EXPECT_FALSE(fs::exists(out + "/trajectories/rover_estimate.tum")) << c.name;
    EXPECT_FALSE(fs::exists(out + "/estimates/rover.csv")) << c.name;
  }
  marssim::testing::ExpectOneLineError(RunMarssim({"navigate", dir_ / "run/summary.json", "--out", dir_ / "x"}),
                                       "expected a run's records/<vehicle>.msgs");
}

}  // namespace marssim::app
