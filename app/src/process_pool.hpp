#pragma once
// Child processes run a bounded number at a time (a sweep's local pool).
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace marssim::app {

struct ChildProcess {
  std::vector<std::string> argv;          // argv[0] is the program's path
  std::vector<std::string> environment;   // NAME=VALUE set on top of this process's environment
  std::string log_path;                   // stdout and stderr go here (created or truncated)
};

struct ChildExit {
  int exit_code = 0;    // the child's exit status; 128 + N when killed by signal N; 127 when it could not start
  double wall_s = 0.0;
};

/// Starts the children in order, at most `parallel` at a time, and waits for
/// all of them; `on_exit(index, exit)` is called in this thread as each ends.
void RunChildren(const std::vector<ChildProcess>& children, int parallel,
                 const std::function<void(std::size_t, const ChildExit&)>& on_exit);

struct CapturedOutput {
  int exit_code = 0;   // as ChildExit::exit_code
  std::string out;     // its standard output
};
/// Runs `argv` (argv[0] searched on the PATH) to its end and returns what it
/// printed; its standard error goes to `error_log` when given, else to ours.
CapturedOutput RunCaptured(const std::vector<std::string>& argv, const std::string& error_log = "");

/// Whether `program` is an executable file in one of the PATH's folders.
bool OnPath(const std::string& program);

/// The path of the running executable (/proc/self/exe), for starting itself.
std::string SelfExecutable();

}  // namespace marssim::app
