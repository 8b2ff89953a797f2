#include "slurm_sweep.hpp"

#include <sys/stat.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "process_pool.hpp"

namespace marssim::app {
namespace {

namespace fs = std::filesystem;

void WriteScript(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out.flush()) throw std::runtime_error(path.string() + ": cannot write the job script");
  out.close();
  fs::permissions(path, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec | fs::perms::others_read);
}

std::string Command(const std::vector<std::string>& argv) {
  std::string line;
  for (const std::string& a : argv) line += (line.empty() ? "" : " ") + ShellQuoted(a);
  return line;
}

/// `sbatch --parsable ...`: the new job's id ("ID" or "ID;cluster").
std::string Submit(std::vector<std::string> argv) {
  argv.insert(argv.begin(), {"sbatch", "--parsable"});
  const CapturedOutput r = RunCaptured(argv);
  const std::string id = r.out.substr(0, r.out.find_first_of(";\n"));
  if (r.exit_code != 0 || id.empty()) {
    throw std::runtime_error("sbatch refused the sweep (exit " + std::to_string(r.exit_code) + "): " + Command(argv));
  }
  return id;
}

}  // namespace

std::string ShellQuoted(const std::string& text) {
  std::string q = "'";
  for (const char c : text) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

SlurmJobs SubmitToSlurm(const SweepPlan& plan, const fs::path& dir, const std::vector<const SweepRun*>& pending,
                        const std::string& marssim, const std::vector<std::string>& sbatch_options) {
  const fs::path scripts = dir / "slurm";
  fs::create_directories(scripts);
  std::ostringstream array;
  array << "#!/bin/bash\n# Written by marssim sweep: array task i runs the i-th pending run of " << plan.scene << ".\n"
        << "export MARSSIM_THREADS=\"${SLURM_CPUS_PER_TASK:-1}\"\ncase \"$SLURM_ARRAY_TASK_ID\" in\n";
  for (std::size_t i = 0; i < pending.size(); ++i) {
    std::vector<std::string> argv = RunArguments(plan, *pending[i], dir);
    argv.insert(argv.begin(), marssim);
    array << "  " << i << ") exec " << Command(argv) << " > " << ShellQuoted((dir / "logs" / (pending[i]->name + ".log")).string())
          << " 2>&1 ;;\n";
  }
  array << "  *) echo \"marssim sweep: no run for array task $SLURM_ARRAY_TASK_ID\" >&2; exit 2 ;;\nesac\n";
  WriteScript(scripts / "array.sh", array.str());
  WriteScript(scripts / "aggregate.sh", "#!/bin/bash\n# Written by marssim sweep: the aggregate once the array has ended.\nexec " +
                                            Command({marssim, "aggregate", dir.string()}) + "\n");
  const std::string logs = (dir / "logs").string();
  std::vector<std::string> run_array = {"--job-name=marssim-sweep", "--array=0-" + std::to_string(pending.size() - 1),
                                        "--output=" + logs + "/slurm-%A_%a.out"};
  run_array.insert(run_array.end(), sbatch_options.begin(), sbatch_options.end());
  run_array.push_back((scripts / "array.sh").string());
  SlurmJobs jobs;
  jobs.array_job = Submit(run_array);
  std::vector<std::string> aggregate = {"--job-name=marssim-aggregate", "--dependency=afterany:" + jobs.array_job,
                                        "--output=" + logs + "/slurm-aggregate-%j.out"};
  aggregate.insert(aggregate.end(), sbatch_options.begin(), sbatch_options.end());
  aggregate.push_back((scripts / "aggregate.sh").string());
  jobs.aggregate_job = Submit(aggregate);
  return jobs;
}

void WaitForSlurm(const SlurmJobs& jobs, std::size_t tasks, double poll_s) {
  std::string shown;
  for (;;) {
    // One line per array task (-r) or job still queued: "<job id> <state>".
    const CapturedOutput q =
        RunCaptured({"squeue", "--noheader", "--array", "--jobs=" + jobs.array_job + "," + jobs.aggregate_job, "--format=%i %T"});
    // squeue refuses ids it has already forgotten: then both jobs are over.
    if (q.exit_code != 0 && q.out.empty()) return;
    std::size_t pending = 0, running = 0;
    bool aggregating = false;
    std::istringstream lines(q.out);
    for (std::string id, state; lines >> id >> state;) {
      if (id == jobs.aggregate_job) {
        aggregating = true;
        continue;
      }
      (state == "PENDING" ? pending : running) += 1;
    }
    if (!aggregating && pending + running == 0) return;
    const std::size_t finished = tasks - std::min(tasks, pending + running);
    std::ostringstream line;
    line << "sweep: slurm job " << jobs.array_job << ": " << pending << " pending, " << running << " running, " << finished
         << " of " << tasks << " finished" << (aggregating ? "; aggregate job " + jobs.aggregate_job + " queued" : "");
    if (line.str() != shown) std::cerr << line.str() << std::endl;
    shown = line.str();
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_s));
  }
}

}  // namespace marssim::app
