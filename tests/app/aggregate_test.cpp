#include "aggregate.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_support.hpp"

namespace marssim::app {
namespace {

using marssim::testing::ReadFile;
using marssim::testing::TempDir;
using marssim::testing::WriteFile;
using Json = nlohmann::ordered_json;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

TEST(Aggregate, FlattensEveryScalarByItsPathInDocumentOrder) {
  const Json j = Json::parse(R"({"b": 1, "a": {"x": true, "y": "t"}, "v": [{"n": 2.5}, 3], "z": null, "e": [], "o": {}})");
  const auto flat = FlattenScalars(j);
  ASSERT_EQ(flat.size(), 5u);
  EXPECT_EQ(flat[0].first, "b");
  EXPECT_EQ(flat[1].first, "a.x");
  EXPECT_EQ(flat[2].first, "a.y");
  EXPECT_EQ(flat[3].first, "v[0].n");
  EXPECT_EQ(flat[4].first, "v[1]");
  EXPECT_EQ(flat[3].second, 2.5);
}

/// A plan of two variants × two seeds whose run folders hold hand-made summaries.
struct Fixture {
  TempDir dir;
  SweepPlan plan;
  Fixture() {
    plan.scene = "/s.yaml";
    plan.scene_hash = "h";
    plan.variants = {{core::ParseOverride("a=1")}, {core::ParseOverride("a=2")}};
    plan.seeds = {1, 2};
    plan.runs = {{"v0-seed-1", 0, 1, "h0"}, {"v0-seed-2", 0, 2, "h0"}, {"v1-seed-1", 1, 1, "h1"}, {"v1-seed-2", 1, 2, "h1"}};
  }
  void Summary(const SweepRun& r, const std::string& figures) const {
    std::filesystem::create_directories(dir / r.name);
    WriteFile(dir / (r.name + "/summary.json"),
              "{\"scene\": \"t, \\\"quoted\\\"\", \"scene_hash\": \"" + r.scene_hash + "\", \"seed\": " + std::to_string(r.seed) +
                  ", " + figures + "}");
  }
};

TEST(Aggregate, RowsEqualTheSummariesAndStatisticsArePerVariant) {
  Fixture f;
  f.Summary(f.plan.runs[0], R"("rms_m": 1.5, "ok": true, "v": [{"n": 10}])");
  f.Summary(f.plan.runs[1], R"("rms_m": 2.5, "ok": false, "v": [{"n": 20}])");
  f.Summary(f.plan.runs[2], R"("rms_m": 0.1, "ok": true, "v": [{"n": 7}], "extra": 4)");
  // runs[3] has no summary: incomplete.
  const AggregateCounts counts = WriteAggregate(f.dir.path(), f.plan);
  EXPECT_EQ(counts.complete, 3u);
  EXPECT_EQ(counts.incomplete, 1u);
  const Json j = Json::parse(ReadFile(f.dir / "aggregate.json"));
  ASSERT_EQ(j["runs"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    Json flat = Json::object();
    for (const auto& [k, v] : FlattenScalars(Json::parse(ReadFile(f.dir / (f.plan.runs[i].name + "/summary.json"))))) flat[k] = v;
    EXPECT_EQ(j["runs"][i]["figures"], flat) << i;
  }
  EXPECT_EQ(j["incomplete"], Json::array({"v1-seed-2"}));
  const Json& s0 = j["variants"][0]["figures"];
  EXPECT_DOUBLE_EQ(s0["rms_m"]["mean"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(s0["rms_m"]["std"].get<double>(), std::sqrt(0.5));  // sample deviation, n − 1
  EXPECT_DOUBLE_EQ(s0["rms_m"]["min"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(s0["rms_m"]["max"].get<double>(), 2.5);
  EXPECT_DOUBLE_EQ(s0["ok"]["mean"].get<double>(), 0.5);  // booleans count as 0 and 1
  EXPECT_FALSE(s0.contains("scene"));                     // text has no statistics
  const Json& s1 = j["variants"][1]["figures"];
  EXPECT_EQ(j["variants"][1]["runs"], 1);
  EXPECT_TRUE(s1["rms_m"]["std"].is_null());  // one run: no deviation
  EXPECT_EQ(s1["extra"]["count"], 1);

  const std::vector<std::string> csv = Lines(ReadFile(f.dir / "aggregate.csv"));
  ASSERT_EQ(csv.size(), 1u + 3u + 2u * 4u);
  EXPECT_EQ(csv[0], "row,dir,variant,scene,scene_hash,seed,rms_m,ok,v[0].n,extra");
  EXPECT_EQ(csv[1], "run,v0-seed-1,0,\"t, \"\"quoted\"\"\",h0,1,1.5,true,10,");
  EXPECT_EQ(csv[3], "run,v1-seed-1,1,\"t, \"\"quoted\"\"\",h1,1,0.1,true,7,4");
  EXPECT_EQ(csv[4], "mean,,0,,,1.5,2.0,0.5,15.0,");
  EXPECT_EQ(csv[9].substr(0, 9), "std,,1,,,");
}

TEST(Aggregate, AnEmptySweepStillWritesBothFiles) {
  Fixture f;
  const AggregateCounts counts = WriteAggregate(f.dir.path(), f.plan);
  EXPECT_EQ(counts.complete, 0u);
  EXPECT_EQ(counts.incomplete, 4u);
  EXPECT_EQ(Json::parse(ReadFile(f.dir / "aggregate.json"))["runs"].size(), 0u);
  EXPECT_EQ(Lines(ReadFile(f.dir / "aggregate.csv")).size(), 1u + 2u * 4u);
}

}  // namespace
}  // namespace marssim::app
