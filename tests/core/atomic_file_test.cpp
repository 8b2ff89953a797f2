#include "marssim/core/atomic_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "marssim/core/error.hpp"

namespace marssim::core {
namespace {

std::string Read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(WriteFileAtomically, ReplacesTheFileWholeAndLeavesNoPartial) {
  const auto dir = std::filesystem::temp_directory_path() / "marssim_atomic_file_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto file = dir / "sweep.json";
  WriteFileAtomically(file, "first\n");
  WriteFileAtomically(file, std::string(100000, 'x'));
  EXPECT_EQ(Read(file), std::string(100000, 'x'));
  EXPECT_FALSE(std::filesystem::exists(dir / "sweep.json.partial"));
  std::filesystem::remove_all(dir);
}

TEST(WriteFileAtomically, AFolderThatCannotBeWrittenIsNamed) {
  const auto file = std::filesystem::path("/nonexistent-marssim-folder") / "summary.json";
  try {
    WriteFileAtomically(file, "x");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-marssim-folder/summary.json.partial"), std::string::npos)
        << e.what();
  }
}

}  // namespace marssim::core
