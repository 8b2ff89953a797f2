#include "marssim/core/yaml_reader.hpp"

#include <gtest/gtest.h>

#include "marssim/core/error.hpp"
#include "test_support.hpp"

namespace marssim::core {
namespace {

using marssim::testing::InputErrorOf;

using marssim::testing::TempDir;
using marssim::testing::WriteFile;

}  // namespace

TEST(YamlReader, ReadsTypedValuesWithDefaults) {
  TempDir dir;
  WriteFile(dir / "a.yaml", "x: 2.5\nn: 3\nname: bus\nflag: true\nv: [1, 2, 3]\nsub: {k: 1.0}\n");
  const YamlReader r = YamlReader::LoadFile(dir / "a.yaml");
  EXPECT_DOUBLE_EQ(r.Real("x", 0, 10), 2.5);
  EXPECT_EQ(r.Integer("n", 0, 0, 10), 3);
  EXPECT_EQ(r.Text("name"), "bus");
  EXPECT_TRUE(r.Flag("flag", false));
  EXPECT_EQ(r.Reals("v", 3, 0, 10), (std::vector<double>{1, 2, 3}));
  EXPECT_DOUBLE_EQ(r.Real("missing", 7.0, 0, 10), 7.0);
  const YamlReader sub = r.Map("sub");
  EXPECT_DOUBLE_EQ(sub.Real("k", 0, 2), 1.0);
  sub.Finish();
  r.Finish();
}

TEST(YamlReader, UnknownKeyNamesFileLineColumnAndKey) {
  TempDir dir;
  WriteFile(dir / "a.yaml", "x: 1\nsub:\n  k: 1\n  kk: 2\n");
  const YamlReader r = YamlReader::LoadFile(dir / "a.yaml");
  r.Real("x", 0, 2);
  const YamlReader sub = r.Map("sub");
  sub.Real("k", 0, 2);
  const std::string e = InputErrorOf([&] { sub.Finish(); });
  EXPECT_NE(e.find("a.yaml:4:3"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'sub.kk'"), std::string::npos) << e;
}

TEST(YamlReader, OutOfRangeAndWrongTypeAreErrors) {
  TempDir dir;
  WriteFile(dir / "a.yaml", "x: -5\ny: abc\nz: [1, 2]\n");
  const YamlReader r = YamlReader::LoadFile(dir / "a.yaml");
  std::string e = InputErrorOf([&] { r.Real("x", 0, 30); });
  EXPECT_NE(e.find("a.yaml:1:4: key 'x': expected a number in [0, 30], got '-5'"), std::string::npos) << e;
  e = InputErrorOf([&] { r.Real("y", 0, 30); });
  EXPECT_NE(e.find("got 'abc'"), std::string::npos) << e;
  e = InputErrorOf([&] { r.Reals("z", 3, 0, 30); });
  EXPECT_NE(e.find("expected a list of 3 numbers"), std::string::npos) << e;
  e = InputErrorOf([&] { r.Text("absent"); });
  EXPECT_NE(e.find("key 'absent': is required"), std::string::npos) << e;
}

TEST(YamlReader, SyntaxErrorAndDuplicateKeyAreErrors) {
  TempDir dir;
  WriteFile(dir / "bad.yaml", "x: [1, 2\ny: 3\n");
  std::string e = InputErrorOf([&] { YamlReader::LoadFile(dir / "bad.yaml"); });
  EXPECT_NE(e.find("bad.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
  WriteFile(dir / "dup.yaml", "x: 1\nx: 2\n");
  e = InputErrorOf([&] { YamlReader::LoadFile(dir / "dup.yaml"); });
  EXPECT_NE(e.find("appears twice"), std::string::npos) << e;
  e = InputErrorOf([&] { YamlReader::LoadFile(dir / "none.yaml"); });
  EXPECT_NE(e.find("cannot open"), std::string::npos) << e;
}

TEST(YamlReader, ChoiceListsTheOptions) {
  TempDir dir;
  WriteFile(dir / "a.yaml", "kind: boat\n");
  const YamlReader r = YamlReader::LoadFile(dir / "a.yaml");
  const std::string e = InputErrorOf([&] { r.Choice("kind", "ugv", {"ugv", "uav"}); });
  EXPECT_NE(e.find("expected one of ugv, uav, got 'boat'"), std::string::npos) << e;
}

}  // namespace marssim::core

namespace marssim::core {

TEST(YamlReader, RealListTakesAnyLengthAndChecksEachValue) {
  TempDir dir;
  WriteFile(dir / "a.yaml", "t: [0.5, 2, 7]\nnone: []\nbad: [1, 20]\nscalar: 3\n");
  const YamlReader r = YamlReader::LoadFile(dir / "a.yaml");
  EXPECT_EQ(r.RealList("t", 0, 10), (std::vector<double>{0.5, 2, 7}));
  EXPECT_TRUE(r.RealList("none", 0, 10).empty());
  EXPECT_TRUE(r.RealList("absent", 0, 10).empty());
  EXPECT_NE(InputErrorOf([&] { r.RealList("bad", 0, 10); }).find("key 'bad': expected a number in [0, 10], got '20'"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] { r.RealList("scalar", 0, 10); }).find("expected a list of numbers"), std::string::npos);
}

}  // namespace marssim::core
