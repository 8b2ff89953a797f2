#pragma once
#include <functional>
#include <string>
#include <vector>

namespace marssim::testing {

struct CommandResult {
  int exit_code = -1;
  bool signalled = false;  // killed by a signal (a crash)
  std::string out, err;
};

/// Runs the marssim executable with `args` (each passed as one argument).
CommandResult RunMarssim(const std::vector<std::string>& args);

/// Bad input as the CLI must report it: no crash, exit 2, one stderr line containing `needle`.
void ExpectOneLineError(const CommandResult& r, const std::string& needle);

/// A fresh empty folder under the system temp dir, removed at destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

/// ../shared/data/dtm beside the checkout (MARSSIM_SHARED_DATA overrides).
std::string SharedDtmDir();
std::string SourceDir();
std::string ReadFile(const std::string& path);
void WriteFile(const std::string& path, const std::string& text);
/// The fields of a TUM file's last line: t, x, y, z, qx, qy, qz, qw.
std::vector<double> LastTumLine(const std::string& path);
/// The message of the core::InputError that `f` throws, or "" when it throws none.
std::string InputErrorOf(const std::function<void()>& f);

/// A scene of `duration_s`: one scripted UGV on 20 m of generated terrain with
/// a turret laser and an IMU, for tests that run many short runs.
std::string ShortScene(double duration_s = 0.5);

/// Number of '\n'-terminated lines in text.
int LineCount(const std::string& text);

}  // namespace marssim::testing
