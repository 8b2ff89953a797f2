#pragma once
// A sweep's runs on a Slurm cluster: one job array whose task i runs the i-th
// pending run, and an aggregation job that starts when the array has ended
// (sbatch --dependency=afterany). Slurm schedules; marssim only writes the job
// scripts, submits them and follows them with squeue.
#include <filesystem>
#include <string>
#include <vector>

#include "sweep_plan.hpp"

namespace marssim::app {

struct SlurmJobs {
  std::string array_job;      // job id of the run array
  std::string aggregate_job;  // job id of `marssim aggregate DIR`
};

/// Writes DIR/slurm/array.sh and DIR/slurm/aggregate.sh and submits them with
/// `sbatch_options` (the user's, e.g. --partition, --time, --cpus-per-task).
/// Each task runs with MARSSIM_THREADS = SLURM_CPUS_PER_TASK (1 when unset).
/// `dir` must be absolute and shared with the compute nodes, as must `marssim`.
SlurmJobs SubmitToSlurm(const SweepPlan& plan, const std::filesystem::path& dir, const std::vector<const SweepRun*>& pending,
                        const std::string& marssim, const std::vector<std::string>& sbatch_options);

/// Follows both jobs with squeue every `poll_s` seconds, printing the tasks
/// pending, running and finished as they change, until both have left the queue.
void WaitForSlurm(const SlurmJobs& jobs, std::size_t tasks, double poll_s);

/// `text` quoted for a POSIX shell.
std::string ShellQuoted(const std::string& text);

}  // namespace marssim::app
