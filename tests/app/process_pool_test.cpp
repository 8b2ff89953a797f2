#include "process_pool.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "test_support.hpp"

namespace marssim::app {
namespace {

using marssim::testing::ReadFile;
using marssim::testing::TempDir;

ChildProcess Shell(const std::string& script, const std::string& log) {
  return {{"/bin/sh", "-c", script}, {"MARSSIM_POOL_TEST=on"}, log};
}

TEST(ProcessPool, RunsEveryChildWithItsLogEnvironmentAndExitCode) {
  TempDir dir;
  std::vector<ChildProcess> children = {Shell("echo out; echo err >&2; echo $MARSSIM_POOL_TEST", dir / "a.log"),
                                        Shell("exit 3", dir / "b.log"), Shell("kill -9 $$", dir / "c.log"),
                                        {{dir / "no-such-program"}, {}, dir / "d.log"}};
  std::vector<int> codes(children.size(), -1);
  RunChildren(children, 2, [&](std::size_t i, const ChildExit& e) { codes[i] = e.exit_code; });
  EXPECT_EQ(codes, (std::vector<int>{0, 3, 128 + 9, 127}));
  EXPECT_EQ(ReadFile(dir / "a.log"), "out\nerr\non\n");
}

TEST(ProcessPool, NeverRunsMoreThanTheLimitAtOnce) {
  TempDir dir;
  // Each child holds a slot file while it runs and fails if it sees more than two.
  const std::string script = "touch " + dir.path() + "/$$; n=$(ls " + dir.path() +
                             " | grep -vc log); sleep 0.2; rm " + dir.path() + "/$$; [ $n -le 2 ]";
  std::vector<ChildProcess> children;
  for (int i = 0; i < 6; ++i) children.push_back(Shell(script, dir / ("p" + std::to_string(i) + ".log")));
  int failures = 0, finished = 0;
  RunChildren(children, 2, [&](std::size_t, const ChildExit& e) {
    ++finished;
    failures += e.exit_code != 0;
    EXPECT_GT(e.wall_s, 0.15);
  });
  EXPECT_EQ(finished, 6);
  EXPECT_EQ(failures, 0);
}

TEST(ProcessPool, FindsItsOwnExecutable) {
  EXPECT_TRUE(std::filesystem::exists(SelfExecutable()));
}

}  // namespace
}  // namespace marssim::app
