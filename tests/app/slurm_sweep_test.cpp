#include "slurm_sweep.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "process_pool.hpp"
#include "test_support.hpp"

namespace marssim::app {
namespace {

using marssim::testing::ReadFile;
using marssim::testing::RunMarssim;
using marssim::testing::ShortScene;
using marssim::testing::TempDir;
using marssim::testing::WriteFile;
using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

TEST(SlurmSweep, QuotesForTheShell) {
  EXPECT_EQ(ShellQuoted("a b"), "'a b'");
  EXPECT_EQ(ShellQuoted("it's"), "'it'\\''s'");
  EXPECT_EQ(ShellQuoted(""), "''");
  const CapturedOutput echo = RunCaptured({"sh", "-c", "printf %s " + ShellQuoted("$HOME 'x' \"y\" `z`")});
  EXPECT_EQ(echo.out, "$HOME 'x' \"y\" `z`");
}

/// A one-node Slurm cluster (munged, slurmctld, slurmd from Debian's packages)
/// configured in a temporary folder on ports of its own; stopped at destruction.
class LocalSlurm {
 public:
  LocalSlurm() {
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    const std::string name = std::string(host).substr(0, std::string(host).find('.'));
    for (const char* d : {"state", "spool"}) fs::create_directories(dir_ / d);
    {
      std::ofstream key(dir_ / "munge.key", std::ios::binary);
      for (int i = 0; i < 1024; ++i) key.put(static_cast<char>((i * 7919 + 13) & 0xff));
    }
    fs::permissions(dir_ / "munge.key", fs::perms::owner_read | fs::perms::owner_write);
    const std::string d = dir_.path();
    WriteFile(dir_ / "slurm.conf",
              "ClusterName=marssimtest\nSlurmctldHost=" + name + "(127.0.0.1)\nSlurmUser=root\nSlurmdUser=root\n"
              "AuthType=auth/munge\nAuthInfo=socket=" + d + "/munge.sock\nCredType=cred/munge\n"
              "SlurmctldPort=26817\nSlurmdPort=26818\nStateSaveLocation=" + d + "/state\nSlurmdSpoolDir=" + d + "/spool\n"
              "SlurmctldPidFile=" + d + "/slurmctld.pid\nSlurmdPidFile=" + d + "/slurmd.pid\n"
              "SlurmctldLogFile=" + d + "/slurmctld.log\nSlurmdLogFile=" + d + "/slurmd.log\n"
              "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\nJobAcctGatherType=jobacct_gather/none\n"
              "AccountingStorageType=accounting_storage/none\nJobCompType=jobcomp/none\nSchedulerType=sched/builtin\n"
              "SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\nMpiDefault=none\nReturnToService=2\n"
              "NodeName=" + name + " NodeAddr=127.0.0.1 CPUs=" + std::to_string(std::thread::hardware_concurrency()) +
              " State=UNKNOWN\nPartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP\n");
    setenv("SLURM_CONF", (d + "/slurm.conf").c_str(), 1);
    Start({"munged", "--force", "--socket=" + d + "/munge.sock", "--key-file=" + d + "/munge.key",
           "--log-file=" + d + "/munged.log", "--pid-file=" + d + "/munged.pid", "--seed-file=" + d + "/munged.seed"});
    Start({"slurmctld"});
    Start({"slurmd", "-N", name});
    for (int i = 0; i < 60 && !ready_; ++i) {
      ready_ = RunCaptured({"sinfo", "--noheader", "--format=%t"}).out.rfind("idle", 0) == 0;
      if (!ready_) std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
  }
  ~LocalSlurm() {
    RunCaptured({"scontrol", "shutdown"});
    for (const char* pid_file : {"slurmd.pid", "slurmctld.pid", "munged.pid"}) {
      std::ifstream in(dir_ / pid_file);
      pid_t pid = 0;
      if (!(in >> pid) || pid <= 0) continue;
      for (int i = 0; i < 50 && kill(pid, 0) == 0; ++i) {
        if (i == 10 || std::string(pid_file) == "munged.pid") kill(pid, SIGTERM);
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
      if (kill(pid, 0) == 0) kill(pid, SIGKILL);
    }
    unsetenv("SLURM_CONF");
  }
  bool ready() const { return ready_; }
  std::string logs() const {
    return ReadFile(dir_ / "slurmctld.log") + ReadFile(dir_ / "slurmd.log") + ReadFile(dir_ / "munged.log");
  }

 private:
  void Start(const std::vector<std::string>& argv) {
    const CapturedOutput r = RunCaptured(argv);  // each daemon forks into the background
    ASSERT_EQ(r.exit_code, 0) << argv[0] << " did not start";
  }
  TempDir dir_;
  bool ready_ = false;
};

/// A JSON document without its wall-clock figures.
Json WithoutWallTime(Json j) {
  if (j.is_object()) {
    Json kept = Json::object();
    for (auto& [k, v] : j.items()) {
      if (k.find("wall_time") == std::string::npos && k.find("real_time_factor") == std::string::npos) kept[k] = WithoutWallTime(v);
    }
    return kept;
  }
  if (j.is_array()) {
    for (auto& v : j) v = WithoutWallTime(v);
  }
  return j;
}

/// The CSV without its wall-clock columns.
std::string CsvWithoutWallTime(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    rows.emplace_back();
    std::string field;
    bool quoted = false;
    for (const char c : line) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) {
        rows.back().push_back(field);
        field.clear();
      } else {
        field += c;
      }
    }
    rows.back().push_back(field);
  }
  std::string out;
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      const std::string& head = rows[0][c];
      if (head.find("wall_time") == std::string::npos && head.find("real_time_factor") == std::string::npos) out += row[c] + ",";
    }
    out += "\n";
  }
  return out;
}

TEST(SlurmSweep, AJobArrayOnALocalClusterGivesTheOutputsOfTheLocalPool) {
  ASSERT_EQ(geteuid(), 0u) << "starting slurmd needs root (the README's test command runs as root)";
  TempDir dir;
  WriteFile(dir / "s.yaml", ShortScene());

  const std::vector<std::string> sweep = {"sweep", dir / "s.yaml", "--seeds", "1-2", "--vary", "mapping.resolution_m=0.1,0.2"};
  auto with = [&](std::vector<std::string> extra, const std::string& out) {
    std::vector<std::string> args = sweep;
    args.insert(args.begin() + 2, {"--out", out});
    args.insert(args.end(), extra.begin(), extra.end());
    return RunMarssim(args);
  };
  const auto local = with({"--jobs", "2"}, dir / "local");
  ASSERT_EQ(local.exit_code, 0) << local.err;
  {
    LocalSlurm slurm;
    ASSERT_TRUE(slurm.ready()) << slurm.logs();
    const auto r = with({"--slurm", "--time=10"}, dir / "slurm");
    ASSERT_EQ(r.exit_code, 0) << r.err << slurm.logs();
    EXPECT_NE(r.err.find("submitted 4 runs as Slurm job array"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("have left the queue; 4 of 4 runs complete"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(dir / "slurm/slurm/array.sh"));
  }
  std::size_t compared = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir / "local")) {
    const fs::path rel = fs::relative(entry.path(), dir / "local");
    const std::string top = rel.begin()->string();
    if (!entry.is_regular_file() || top == "logs") continue;
    const std::string a = ReadFile(entry.path().string()), b = ReadFile((fs::path(dir / "slurm") / rel).string());
    const std::string name = rel.filename().string();
    if (name == "summary.json" || name == "aggregate.json") {
      EXPECT_EQ(WithoutWallTime(Json::parse(a)), WithoutWallTime(Json::parse(b))) << rel;
    } else if (name == "aggregate.csv") {
      EXPECT_EQ(CsvWithoutWallTime(a), CsvWithoutWallTime(b));
    } else {
      EXPECT_TRUE(a == b) << rel << " differs";
    }
    ++compared;
  }
  EXPECT_GT(compared, 4u * 10u);
  EXPECT_EQ(Json::parse(ReadFile(dir / "slurm/aggregate.json"))["runs"].size(), 4u);
}

TEST(SlurmSweep, WithoutSbatchOnThePathSlurmIsRefused) {
  TempDir dir;
  WriteFile(dir / "s.yaml", "name: t\n");
  const char* path = std::getenv("PATH");
  const std::string saved = path ? path : "";
  setenv("PATH", dir.path().c_str(), 1);
  const auto r = RunMarssim({"sweep", dir / "s.yaml", "--out", dir / "out", "--slurm"});
  setenv("PATH", saved.c_str(), 1);
  marssim::testing::ExpectOneLineError(r, "--slurm: sbatch is not on the PATH");
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace marssim::app
