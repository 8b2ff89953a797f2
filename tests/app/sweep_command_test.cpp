// `marssim sweep` and `marssim aggregate` through the command line, on a scene
// of half a second.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

#include "test_support.hpp"

namespace {

using marssim::testing::ExpectOneLineError;
using marssim::testing::ReadFile;
using marssim::testing::RunMarssim;
using marssim::testing::ShortScene;
using marssim::testing::TempDir;
using marssim::testing::WriteFile;
using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

/// Every run of the sweep has a row whose figures are its own summary.json, flattened.
void ExpectRowsEqualSummaries(const std::string& dir, std::size_t runs) {
  const Json j = Json::parse(ReadFile(dir + "/aggregate.json"));
  ASSERT_EQ(j["runs"].size(), runs);
  for (const Json& row : j["runs"]) {
    const Json summary = Json::parse(ReadFile(dir + "/" + row["dir"].get<std::string>() + "/summary.json"));
    EXPECT_EQ(row["figures"]["wall_time_s"], summary["wall_time_s"]);
    EXPECT_EQ(row["figures"]["seed"], summary["seed"]);
    EXPECT_EQ(row["figures"]["vehicles[0].points"], summary["vehicles"][0]["points"]);
    std::size_t scalars = 0;
    for (const auto& [key, value] : row["figures"].items()) scalars += value.is_null() ? 0 : 1;
    EXPECT_GT(scalars, 20u);
  }
}

TEST(SweepCommand, RunsEachSeedOnceAndResumesOnlyWhatIsIncomplete) {
  TempDir dir;
  WriteFile(dir / "s.yaml", ShortScene());
  const std::string out = dir / "sweep";
  auto r = RunMarssim({"sweep", dir / "s.yaml", "--out", out, "--seeds", "1-3", "--jobs", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* run : {"seed-1", "seed-2", "seed-3"}) EXPECT_TRUE(fs::exists(out + "/" + run + "/summary.json")) << run;
  EXPECT_NE(r.err.find("[3/3]"), std::string::npos) << r.err;
  ExpectRowsEqualSummaries(out, 3);
  const Json plan = Json::parse(ReadFile(out + "/sweep.json"));
  EXPECT_EQ(plan["runs"].size(), 3u);
  EXPECT_FALSE(plan["marssim_version"].get<std::string>().empty());

  // Again: nothing runs, and the aggregate is the same.
  const std::string aggregate = ReadFile(out + "/aggregate.csv");
  const auto written = fs::last_write_time(out + "/seed-1/summary.json");
  r = RunMarssim({"sweep", dir / "s.yaml", "--out", out, "--seeds", "1-3", "--jobs", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("3 already complete"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("[1/"), std::string::npos) << r.err;
  EXPECT_EQ(fs::last_write_time(out + "/seed-1/summary.json"), written);
  EXPECT_EQ(ReadFile(out + "/aggregate.csv"), aggregate);

  // Without its summary.json, exactly that run runs again.
  fs::remove(out + "/seed-2/summary.json");
  r = RunMarssim({"sweep", dir / "s.yaml", "--out", out, "--seeds", "1-3", "--jobs", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("[1/1] seed-2 done"), std::string::npos) << r.err;
  EXPECT_EQ(fs::last_write_time(out + "/seed-1/summary.json"), written);
  ExpectRowsEqualSummaries(out, 3);

  // `marssim aggregate` rebuilds the same files from the folders alone.
  fs::remove(out + "/aggregate.csv");
  fs::remove(out + "/aggregate.json");
  const std::string before = ReadFile(out + "/sweep.json");
  r = RunMarssim({"aggregate", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("aggregated 3 complete runs"), std::string::npos) << r.out;
  ExpectRowsEqualSummaries(out, 3);
  EXPECT_EQ(ReadFile(out + "/sweep.json"), before);
}

TEST(SweepCommand, VaryGivesOneRunPerValueAndSeed) {
  TempDir dir;
  WriteFile(dir / "s.yaml", ShortScene());
  const std::string out = dir / "sweep";
  const auto r = RunMarssim({"sweep", dir / "s.yaml", "--out", out, "--seeds", "4,5", "--jobs", "2", "--set",
                             "duration_s=0.25", "--vary", "vehicles[0].lasers[0].turret_period_s=2,8"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* run : {"v0-seed-4", "v0-seed-5", "v1-seed-4", "v1-seed-5"}) {
    EXPECT_TRUE(fs::exists(out + "/" + run + "/summary.json")) << run;
  }
  const Json summary = Json::parse(ReadFile(out + "/v1-seed-5/summary.json"));
  EXPECT_EQ(summary["seed"], 5);
  EXPECT_EQ(summary["overrides"], Json::array({"duration_s=0.25", "vehicles[0].lasers[0].turret_period_s=8"}));
  EXPECT_EQ(summary["sim_time_s"], 0.25);
  const Json j = Json::parse(ReadFile(out + "/aggregate.json"));
  ASSERT_EQ(j["variants"].size(), 2u);
  EXPECT_EQ(j["variants"][1]["runs"], 2);
  EXPECT_EQ(j["variants"][1]["figures"]["seed"]["mean"], 4.5);
}

TEST(SweepCommand, RefusesBadInputBeforeAnyRun) {
  TempDir dir;
  WriteFile(dir / "s.yaml", ShortScene());
  WriteFile(dir / "other.yaml", ShortScene() + "seed: 3\n");
  const std::string out = dir / "sweep";
  auto r = RunMarssim({"sweep", dir / "s.yaml", "--out", out, "--vary", "vehicles[0].lasers[0].turret_perio=2,4"});
  ExpectOneLineError(r, "unknown key 'vehicles[0].lasers[0].turret_perio'");
  EXPECT_FALSE(fs::exists(out));
  r = RunMarssim({"sweep", dir / "s.yaml", "--out", out, "--seeds", "3-1"});
  ExpectOneLineError(r, "--seeds '3-1'");
  r = RunMarssim({"sweep", dir / "s.yaml", "--out", out, "--vary", "duration_s"});
  ExpectOneLineError(r, "--vary 'duration_s': expected KEY=V1,V2,...");
  r = RunMarssim({"sweep", dir / "s.yaml", "--out", out, "--jobs", "0"});
  ExpectOneLineError(r, "--jobs");
  EXPECT_FALSE(fs::exists(out));

  ASSERT_EQ(RunMarssim({"sweep", dir / "s.yaml", "--out", out}).exit_code, 0);
  r = RunMarssim({"sweep", dir / "other.yaml", "--out", out});
  ExpectOneLineError(r, "holds a sweep of another scene");
  fs::create_directories(dir / "busy");
  WriteFile(dir / "busy/x", "");
  r = RunMarssim({"sweep", dir / "s.yaml", "--out", dir / "busy"});
  ExpectOneLineError(r, "holds no sweep");
  r = RunMarssim({"aggregate", dir / "busy"});
  ExpectOneLineError(r, "not a sweep folder");
}

TEST(SweepCommand, AFailedRunIsReportedAndTheOthersAreAggregated) {
  TempDir dir;
  WriteFile(dir / "s.yaml", ShortScene());
  const std::string out = dir / "sweep";
  ASSERT_EQ(RunMarssim({"sweep", dir / "s.yaml", "--out", out, "--seeds", "1"}).exit_code, 0);
  WriteFile(out + "/seed-2", "in the way of the run's folder");
  const auto r = RunMarssim({"sweep", dir / "s.yaml", "--out", out, "--seeds", "1-3"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("seed-2 FAILED (exit 2): marssim: error: --out"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1 of 2 runs failed"), std::string::npos) << r.err;
  const Json j = Json::parse(ReadFile(out + "/aggregate.json"));
  EXPECT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(j["incomplete"], Json::array({"seed-2"}));
}

}  // namespace
