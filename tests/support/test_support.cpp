#include "test_support.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "marssim/core/error.hpp"

namespace marssim::testing {

std::string InputErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

std::string ShortScene(double duration_s) {
  std::ostringstream d;
  d << duration_s;
  return "name: t\nduration_s: " + d.str() +
         "\nterrain:\n  generate: {size_m: [20, 20], resolution_m: 0.5}\nvehicles:\n  - name: ugv\n    kind: ugv\n"
         "    trajectory: [{t_s: 0, east_north_m: [8, 10]}, {t_s: " + d.str() + ", east_north_m: [9, 10]}]\n"
         "    lasers: [{name: l, mount: turret}]\n    imu: {model: adis16488, rate_hz: 100}\n";
}

void ExpectOneLineError(const CommandResult& r, const std::string& needle) {
  EXPECT_FALSE(r.signalled) << r.err;
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(LineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
}

CommandResult RunMarssim(const std::vector<std::string>& args) {
  static int counter = 0;
  const std::string base = std::filesystem::temp_directory_path().string() + "/marssim_cmd_" +
                           std::to_string(getpid()) + "_" + std::to_string(counter++);
  std::string command = std::string("'") + MARSSIM_BINARY + "'";
  for (const auto& a : args) {
    std::string quoted;
    for (char c : a) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    command += " '" + quoted + "'";
  }
  command += " >" + base + ".out 2>" + base + ".err </dev/null";
  const int status = std::system(command.c_str());
  CommandResult r;
  // system() runs sh -c; a crash of marssim shows as exit code 128 + signal.
  if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
    r.signalled = r.exit_code > 128;
  } else {
    r.signalled = true;
  }
  r.out = ReadFile(base + ".out");
  r.err = ReadFile(base + ".err");
  std::filesystem::remove(base + ".out");
  std::filesystem::remove(base + ".err");
  return r;
}

TempDir::TempDir() {
  std::random_device rd;
  path_ = (std::filesystem::temp_directory_path() /
           ("marssim_test_" + std::to_string(getpid()) + "_" + std::to_string(rd())))
              .string();
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string SharedDtmDir() {
  if (const char* env = std::getenv("MARSSIM_SHARED_DATA")) return std::string(env) + "/dtm";
  return std::string(MARSSIM_SHARED_DATA_DIR) + "/dtm";
}

std::string SourceDir() { return MARSSIM_SOURCE_DIR; }

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<double> LastTumLine(const std::string& path) {
  const std::string text = ReadFile(path);
  std::istringstream last(text.substr(text.rfind('\n', text.size() - 2) + 1));
  std::vector<double> fields(8);
  for (double& f : fields) last >> f;
  return fields;
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

int LineCount(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

}  // namespace marssim::testing
