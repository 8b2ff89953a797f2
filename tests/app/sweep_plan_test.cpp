#include "sweep_plan.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "marssim/app/scene_config.hpp"
#include "marssim/core/error.hpp"
#include "test_support.hpp"

namespace marssim::app {
namespace {

using marssim::testing::InputErrorOf;

using marssim::testing::TempDir;
using marssim::testing::WriteFile;

/// The short scene with a seed of its own.
const std::string kScene = marssim::testing::ShortScene() + "seed: 9\n";

TEST(SweepPlan, ParsesSeedRangesAndLists) {
  EXPECT_EQ(ParseSeeds("1-4"), (std::vector<std::uint64_t>{1, 2, 3, 4}));
  EXPECT_EQ(ParseSeeds("7"), (std::vector<std::uint64_t>{7}));
  EXPECT_EQ(ParseSeeds("5,1,30"), (std::vector<std::uint64_t>{5, 1, 30}));
  for (const char* bad : {"", "4-1", "1-", "-3", "a", "1,,2", "1,1", "0-100000", "1-2-3", "+1"}) {
    EXPECT_NE(InputErrorOf([&] { ParseSeeds(bad); }).find("--seeds"), std::string::npos) << bad;
  }
  EXPECT_EQ(ParseSeeds("0-99999").size(), 100000u);
}

TEST(SweepPlan, ParsesVaryValuesOutsideBrackets) {
  const SweepAxis a = ParseVary("vehicles[0].lasers[0].turret_period_s=2,4,8");
  EXPECT_EQ(a.key_path, "vehicles[0].lasers[0].turret_period_s");
  EXPECT_EQ(a.values, (std::vector<std::string>{"2", "4", "8"}));
  EXPECT_EQ(ParseVary("p=[1, 2],[3, 4]").values, (std::vector<std::string>{"[1, 2]", "[3, 4]"}));
  EXPECT_NE(InputErrorOf([] { ParseVary("novalues"); }).find("--vary"), std::string::npos);
  EXPECT_NE(InputErrorOf([] { ParseVary("a=1,,2"); }).find("expected a value"), std::string::npos);
  EXPECT_NE(InputErrorOf([] { ParseVary("a=1,1"); }).find("given twice"), std::string::npos);
}

TEST(SweepPlan, RunsEveryVariantWithEverySeed) {
  TempDir dir;
  WriteFile(dir / "s.yaml", kScene);
  const SweepPlan plan =
      MakeSweepPlan(dir / "s.yaml", {core::ParseOverride("duration_s=0.25")},
                    {ParseVary("vehicles[0].lasers[0].turret_period_s=2,4"), ParseVary("mapping.resolution_m=0.1,0.2,0.3")},
                    std::vector<std::uint64_t>{3, 1});
  ASSERT_EQ(plan.variants.size(), 6u);
  ASSERT_EQ(plan.runs.size(), 12u);
  // --set first, then one value per --vary key, the first key outermost.
  EXPECT_EQ(plan.variants[1][0].Text(), "duration_s=0.25");
  EXPECT_EQ(plan.variants[1][1].Text(), "vehicles[0].lasers[0].turret_period_s=2");
  EXPECT_EQ(plan.variants[1][2].Text(), "mapping.resolution_m=0.2");
  EXPECT_EQ(plan.runs[0].name, "v0-seed-3");
  EXPECT_EQ(plan.runs[1].name, "v0-seed-1");
  EXPECT_EQ(plan.runs[11].name, "v5-seed-1");
  EXPECT_EQ(plan.runs[0].scene_hash, plan.runs[1].scene_hash);
  EXPECT_NE(plan.runs[0].scene_hash, plan.runs[2].scene_hash);
  EXPECT_EQ(plan.scene_hash, SceneHash(kScene, {}));
  EXPECT_EQ(plan.runs[2].scene_hash, SceneHash(kScene, plan.variants[1]));
  const std::vector<std::string> args = RunArguments(plan, plan.runs[2], "/sweep");
  EXPECT_EQ(args, (std::vector<std::string>{"run", plan.scene, "--out", "/sweep/v1-seed-3", "--seed", "3", "--no-progress",
                                            "--force", "--set", "duration_s=0.25", "--set",
                                            "vehicles[0].lasers[0].turret_period_s=2", "--set", "mapping.resolution_m=0.2"}));
}

TEST(SweepPlan, WithoutSeedsEachVariantRunsWithTheScenesSeed) {
  TempDir dir;
  WriteFile(dir / "s.yaml", kScene);
  const SweepPlan plan = MakeSweepPlan(dir / "s.yaml", {}, {}, std::nullopt);
  ASSERT_EQ(plan.runs.size(), 1u);
  EXPECT_EQ(plan.runs[0].name, "seed-9");
  EXPECT_EQ(MakeSweepPlan(dir / "s.yaml", {core::ParseOverride("seed=4")}, {}, std::nullopt).runs[0].seed, 4u);
}

TEST(SweepPlan, AWrongKeyOrValueInAnyVariantIsRefused) {
  TempDir dir;
  WriteFile(dir / "s.yaml", kScene);
  std::string e = InputErrorOf([&] { MakeSweepPlan(dir / "s.yaml", {}, {ParseVary("vehicles[0].lasers[0].turret_period=2,4")}, std::nullopt); });
  EXPECT_NE(e.find("unknown key 'vehicles[0].lasers[0].turret_period'"), std::string::npos) << e;
  e = InputErrorOf([&] { MakeSweepPlan(dir / "s.yaml", {}, {ParseVary("duration_s=1,-1")}, std::nullopt); });
  EXPECT_NE(e.find("key 'duration_s': expected a number"), std::string::npos) << e;
  e = InputErrorOf([&] { MakeSweepPlan(dir / "s.yaml", {}, {ParseVary("seed=1,2"), ParseVary("seed=3,4")}, std::nullopt); });
  EXPECT_NE(e.find("varied twice"), std::string::npos) << e;
  e = InputErrorOf([&] { MakeSweepPlan(dir / "missing.yaml", {}, {}, std::nullopt); });
  EXPECT_NE(e.find("cannot open"), std::string::npos) << e;
}

TEST(SweepPlan, SweepJsonReadsBackAsThePlan) {
  TempDir dir;
  WriteFile(dir / "s.yaml", kScene);
  const SweepPlan plan = MakeSweepPlan(dir / "s.yaml", {core::ParseOverride("duration_s=0.25")},
                                       {ParseVary("mapping.resolution_m=0.1,0.2")}, std::vector<std::uint64_t>{1, 2});
  WriteFile(dir / "sweep.json", PlanJson(plan, "9.9").dump(2));
  const SweepPlan back = ReadSweepPlan(dir.path());
  EXPECT_EQ(back.scene, plan.scene);
  EXPECT_EQ(back.scene_hash, plan.scene_hash);
  EXPECT_EQ(back.set, plan.set);
  EXPECT_EQ(back.variants, plan.variants);
  EXPECT_EQ(back.seeds, plan.seeds);
  ASSERT_EQ(back.runs.size(), plan.runs.size());
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    EXPECT_EQ(back.runs[i].name, plan.runs[i].name);
    EXPECT_EQ(back.runs[i].variant, plan.runs[i].variant);
    EXPECT_EQ(back.runs[i].seed, plan.runs[i].seed);
    EXPECT_EQ(back.runs[i].scene_hash, plan.runs[i].scene_hash);
  }
  EXPECT_NE(InputErrorOf([&] { ReadSweepPlan(dir / "nowhere"); }).find("not a sweep folder"), std::string::npos);
  WriteFile(dir / "sweep.json", "{\"scene\": 3}");
  EXPECT_NE(InputErrorOf([&] { ReadSweepPlan(dir.path()); }).find("not a sweep plan"), std::string::npos);
}

TEST(SweepPlan, ARunIsCompleteOnlyWithItsOwnHashAndSeed) {
  TempDir dir;
  const SweepRun run{"seed-2", 0, 2, "00aa"};
  EXPECT_FALSE(CompleteSummary(dir.path(), run));
  std::filesystem::create_directories(dir / "seed-2");
  WriteFile(dir / "seed-2/summary.json", "{\"scene_hash\": \"00aa\", \"seed\": 2, \"x\": 1}");
  ASSERT_TRUE(CompleteSummary(dir.path(), run));
  EXPECT_EQ((*CompleteSummary(dir.path(), run))["x"], 1);
  EXPECT_FALSE(CompleteSummary(dir.path(), SweepRun{"seed-2", 0, 3, "00aa"}));
  EXPECT_FALSE(CompleteSummary(dir.path(), SweepRun{"seed-2", 0, 2, "00ab"}));
  WriteFile(dir / "seed-2/summary.json", "{\"scene_hash\": \"00aa\", \"se");  // cut short
  EXPECT_FALSE(CompleteSummary(dir.path(), run));
}

}  // namespace
}  // namespace marssim::app
