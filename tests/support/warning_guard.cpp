// The test main: GoogleTest plus a listener that fails any test which prints an
// unexpected warning to stderr, as MuJoCo's test fixture does with mju_warning.
//
// Each test's stderr (fd 2, so C stdio, iostreams and libraries such as OctoMap
// and GDAL alike) goes to a temporary file while it runs; at its end the text is
// echoed to the real stderr and scanned. A listener cannot add a failure to a
// test that has ended, so an unexpected warning names the test and makes the
// process exit non-zero: CTest runs one test per process, so that test fails.
#include "warning_guard.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <vector>

#include "marssim/core/sanitizer_options.hpp"

#ifdef MARSSIM_SANITIZE
#include <sanitizer/common_interface_defs.h>
#endif

MARSSIM_SANITIZER_DEFAULT_OPTIONS()

namespace marssim::testing {
namespace {

std::vector<std::string>& ExpectedWarnings() {
  static std::vector<std::string> expected;
  return expected;
}

bool IsWarning(std::string line) {
  std::transform(line.begin(), line.end(), line.begin(), [](unsigned char c) { return std::tolower(c); });
  return line.find("warning") != std::string::npos;
}

class WarningGuard : public ::testing::EmptyTestEventListener {
 public:
  explicit WarningGuard(int real_stderr) : real_stderr_(real_stderr) {}
  bool failed() const { return failed_; }

 private:
  void OnTestStart(const ::testing::TestInfo&) override {
    ExpectedWarnings().clear();
    std::cerr.flush();
    std::fflush(stderr);
    capture_ = std::tmpfile();
    if (capture_) dup2(fileno(capture_), STDERR_FILENO);
  }

  void OnTestEnd(const ::testing::TestInfo& info) override {
    if (!capture_) return;
    std::cerr.flush();
    std::fflush(stderr);
    dup2(real_stderr_, STDERR_FILENO);
    std::string text;
    std::rewind(capture_);
    char buffer[4096];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, capture_)) > 0;) text.append(buffer, n);
    std::fclose(capture_);
    capture_ = nullptr;
    std::fwrite(text.data(), 1, text.size(), stderr);
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
      if (!IsWarning(line)) continue;
      const auto& expected = ExpectedWarnings();
      if (std::any_of(expected.begin(), expected.end(),
                      [&](const std::string& e) { return line.find(e) != std::string::npos; })) {
        continue;
      }
      std::fprintf(stderr, "FAILED: %s.%s printed an unexpected warning: %s\n", info.test_suite_name(),
                   info.name(), line.c_str());
      failed_ = true;
    }
  }

  int real_stderr_;
  std::FILE* capture_ = nullptr;
  bool failed_ = false;
};

}  // namespace

void ExpectWarning(const std::string& needle) { ExpectedWarnings().push_back(needle); }

}  // namespace marssim::testing

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const int real_stderr = dup(STDERR_FILENO);
#ifdef MARSSIM_SANITIZE
  // Sanitizer reports bypass the capture, so a crash mid-test is still seen.
  __sanitizer_set_report_fd(reinterpret_cast<void*>(static_cast<std::intptr_t>(real_stderr)));
#endif
  auto* guard = new marssim::testing::WarningGuard(real_stderr);
  ::testing::UnitTest::GetInstance()->listeners().Append(guard);  // owned by GoogleTest
  const int result = RUN_ALL_TESTS();
  return result != 0 || guard->failed() ? 1 : 0;
}
