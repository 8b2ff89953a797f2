#include "marssim/core/yaml_override.hpp"

#include <gtest/gtest.h>

#include <functional>

#include "marssim/core/error.hpp"
#include "marssim/core/yaml_reader.hpp"
#include "test_support.hpp"

namespace marssim::core {
namespace {

using marssim::testing::InputErrorOf;

const char* kScene = "seed: 1\nvehicles:\n  - name: a\n    lasers:\n      - period_s: 4\n  - name: b\n";

TEST(YamlOverride, ParsesKeyAndValueAtTheFirstEquals) {
  const YamlOverride o = ParseOverride("vehicles[0].lasers[12].x=a=b");
  EXPECT_EQ(o.key_path, "vehicles[0].lasers[12].x");
  EXPECT_EQ(o.value, "a=b");
  EXPECT_EQ(o.Text(), "vehicles[0].lasers[12].x=a=b");
}

TEST(YamlOverride, RefusesMalformedText) {
  for (const char* bad : {"novalue", "=1", "a.=1", ".a=1", "a..b=1", "a[=1", "a[x]=1", "a[1=1", "a b=1", "a=", "a]=1"}) {
    const std::string e = InputErrorOf([&] { ParseOverride(bad); });
    EXPECT_NE(e.find("--set"), std::string::npos) << bad << ": " << e;
  }
}

TEST(YamlOverride, SetsNestedValuesAndListEntries) {
  YAML::Node root = YAML::Load(kScene);
  ApplyOverride(root, ParseOverride("vehicles[0].lasers[0].period_s=2.5"));
  ApplyOverride(root, ParseOverride("vehicles[1].name=c"));
  ApplyOverride(root, ParseOverride("mapping.resolution_m=0.2"));  // a mapping the file did not have
  ApplyOverride(root, ParseOverride("seed=7"));
  ApplyOverride(root, ParseOverride("pos=[1, 2, 3]"));
  EXPECT_DOUBLE_EQ(root["vehicles"][0]["lasers"][0]["period_s"].as<double>(), 2.5);
  EXPECT_EQ(root["vehicles"][1]["name"].as<std::string>(), "c");
  EXPECT_EQ(root["vehicles"][0]["name"].as<std::string>(), "a");
  EXPECT_DOUBLE_EQ(root["mapping"]["resolution_m"].as<double>(), 0.2);
  EXPECT_EQ(root["seed"].as<int>(), 7);
  ASSERT_TRUE(root["pos"].IsSequence());
  EXPECT_EQ(root["pos"].size(), 3u);
  EXPECT_EQ(root["vehicles"].size(), 2u);
}

TEST(YamlOverride, RefusesPathsTheDocumentCannotHold) {
  YAML::Node root = YAML::Load(kScene);
  std::string e = InputErrorOf([&] { ApplyOverride(root, ParseOverride("vehicles[2].name=x")); });
  EXPECT_NE(e.find("--set vehicles[2].name: 'vehicles' has 2 entries, no index 2"), std::string::npos) << e;
  e = InputErrorOf([&] { ApplyOverride(root, ParseOverride("seed.x=1")); });
  EXPECT_NE(e.find("'seed' is not a mapping"), std::string::npos) << e;
  e = InputErrorOf([&] { ApplyOverride(root, ParseOverride("seed[0]=1")); });
  EXPECT_NE(e.find("'seed' is not a list"), std::string::npos) << e;
  e = InputErrorOf([&] { ApplyOverride(root, ParseOverride("meshes[0].file=a")); });
  EXPECT_NE(e.find("the scene has no list 'meshes'"), std::string::npos) << e;
  e = InputErrorOf([&] { ApplyOverride(root, ParseOverride("seed=[1, 2")); });
  EXPECT_NE(e.find("is not valid YAML"), std::string::npos) << e;
  e = InputErrorOf([&] { ApplyOverride(root, ParseOverride("seed=~")); });
  EXPECT_NE(e.find("expected a value"), std::string::npos) << e;
}

TEST(YamlOverride, TheStrictReaderChecksAnOverriddenValueAndNamesSet) {
  const YamlReader r = YamlReader::Parse(kScene, "s.yaml", {ParseOverride("seed=-3"), ParseOverride("typo=1")});
  std::string e = InputErrorOf([&] { r.Integer("seed", 1, 0, 10); });
  EXPECT_NE(e.find("s.yaml (command-line override): key 'seed': expected an integer in [0, 10], got '-3'"), std::string::npos) << e;
  r.Sequence("vehicles");
  e = InputErrorOf([&] { r.Finish(); });
  EXPECT_NE(e.find("s.yaml (command-line override): unknown key 'typo'"), std::string::npos) << e;
  // A value from the file keeps its line and column.
  const YamlReader plain = YamlReader::Parse("seed: -3\n", "s.yaml", {});
  e = InputErrorOf([&] { plain.Integer("seed", 1, 0, 10); });
  EXPECT_NE(e.find("s.yaml:1:7: key 'seed'"), std::string::npos) << e;
}

}  // namespace
}  // namespace marssim::core
