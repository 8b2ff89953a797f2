// `marssim sweep` and `marssim aggregate`: a scene's runs over seeds and
// variants on a local process pool, with resume, and their figures side by side.
#include <fstream>
#include <iomanip>
#include <iostream>
#include <stdexcept>

#include "aggregate.hpp"
#include "marssim/app/commands.hpp"
#include "marssim/core/atomic_file.hpp"
#include "marssim/core/error.hpp"
#include "marssim/core/parallel.hpp"
#include "process_pool.hpp"
#include "slurm_sweep.hpp"
#include "sweep_plan.hpp"

namespace marssim::app {
namespace {

namespace fs = std::filesystem;

/// Creates DIR or accepts it when it holds a sweep of the same scene; writes sweep.json.
void PrepareSweepFolder(const fs::path& dir, const SweepPlan& plan, const std::string& version) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_empty(dir, ec)) {
    if (!fs::is_directory(dir)) throw core::InputError("--out " + dir.string() + ": exists and is not a folder");
    if (!fs::exists(dir / "sweep.json")) {
      throw core::InputError("--out " + dir.string() + ": the folder is not empty and holds no sweep; choose a new folder");
    }
    const SweepPlan earlier = ReadSweepPlan(dir);
    if (earlier.scene_hash != plan.scene_hash) {
      throw core::InputError("--out " + dir.string() + ": holds a sweep of another scene (" + earlier.scene + ", hash " +
                             earlier.scene_hash + "); choose a new folder");
    }
  }
  fs::create_directories(dir / "logs", ec);
  if (ec) throw core::InputError("--out " + dir.string() + ": cannot create the folder (" + ec.message() + ")");
  core::WriteFileAtomically(dir / "sweep.json", PlanJson(plan, version).dump(2) + "\n");
}

/// The last non-empty line of a run's log: what it said when it failed.
std::string LastLine(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

void RunLocally(const SweepPlan& plan, const fs::path& dir, const std::vector<const SweepRun*>& pending, int jobs) {
  const int threads = std::max(1, core::WorkerCount() / jobs);
  std::cerr << "sweep: running " << pending.size() << ", " << jobs << " at a time, " << threads << " thread"
            << (threads == 1 ? "" : "s") << " each" << std::endl;
  const std::string self = SelfExecutable();
  std::vector<ChildProcess> children;
  for (const SweepRun* run : pending) {
    ChildProcess c;
    c.argv = RunArguments(plan, *run, dir);
    c.argv.insert(c.argv.begin(), self);
    c.environment = {"MARSSIM_THREADS=" + std::to_string(threads)};
    c.log_path = (dir / "logs" / (run->name + ".log")).string();
    children.push_back(std::move(c));
  }
  std::size_t done = 0, failed = 0;
  RunChildren(children, jobs, [&](std::size_t i, const ChildExit& e) {
    ++done;
    std::cerr << "sweep: [" << done << "/" << pending.size() << "] " << pending[i]->name;
    if (e.exit_code == 0) {
      std::cerr << " done in " << std::fixed << std::setprecision(1) << e.wall_s << " s" << std::endl;
    } else {
      ++failed;
      std::cerr << " FAILED (exit " << e.exit_code << "): " << LastLine(children[i].log_path) << "; log "
                << children[i].log_path << std::endl;
    }
  });
  if (failed > 0) {
    WriteAggregate(dir, plan);  // what did complete is still worth having
    throw std::runtime_error(std::to_string(failed) + " of " + std::to_string(pending.size()) + " runs failed (logs in " +
                             (dir / "logs").string() + "); the aggregate holds the others");
  }
}

void RunOnSlurm(const SweepPlan& plan, const fs::path& dir, const std::vector<const SweepRun*>& pending,
                const std::vector<std::string>& sbatch_options) {
  const SlurmJobs jobs = SubmitToSlurm(plan, dir, pending, SelfExecutable(), sbatch_options);
  std::cerr << "sweep: submitted " << pending.size() << " runs as Slurm job array " << jobs.array_job
            << " and the aggregate as job " << jobs.aggregate_job << " (scripts in " << (dir / "slurm").string()
            << "); following them with squeue (Ctrl-C stops following, not the jobs)" << std::endl;
  WaitForSlurm(jobs, pending.size(), 2.0);
  // The queue only says the jobs are gone (a short job may leave between two polls); the folder says how they ended.
  std::size_t failed = 0;
  for (const SweepRun* run : pending) {
    if (CompleteSummary(dir, *run)) continue;
    ++failed;
    const fs::path log = dir / "logs" / (run->name + ".log");
    std::cerr << "sweep: " << run->name << " did not complete: " << LastLine(log) << "; log " << log.string() << std::endl;
  }
  std::cerr << "sweep: Slurm jobs " << jobs.array_job << " and " << jobs.aggregate_job << " have left the queue; "
            << pending.size() - failed << " of " << pending.size() << " runs complete" << std::endl;
  if (!fs::exists(dir / "aggregate.json")) {
    throw std::runtime_error("the aggregate job " + jobs.aggregate_job + " wrote no aggregate (log in " +
                             (dir / "logs").string() + ")");
  }
  if (failed > 0) {
    throw std::runtime_error(std::to_string(failed) + " of " + std::to_string(pending.size()) + " runs failed on Slurm (logs in " +
                             (dir / "logs").string() + "); the aggregate holds the others");
  }
}

void ReportAggregate(const fs::path& dir, const AggregateCounts& counts) {
  std::cout << "aggregated " << counts.complete << " complete run" << (counts.complete == 1 ? "" : "s");
  if (counts.incomplete > 0) std::cout << " (" << counts.incomplete << " incomplete)";
  std::cout << " into " << (dir / "aggregate.csv").string() << " and aggregate.json" << std::endl;
}

}  // namespace

void SweepCommand(const SweepOptions& o) {
  if (o.out.empty()) throw core::InputError("--out: expected a folder for the sweep, got an empty path");
  if (!(o.jobs >= 1 && o.jobs <= 1024)) throw core::InputError("--jobs must be in [1, 1024], got " + std::to_string(o.jobs));
  if (o.slurm) {
    for (const char* program : {"sbatch", "squeue"}) {
      if (!OnPath(program)) {
        throw core::InputError(std::string("--slurm: ") + program +
                               " is not on the PATH (Slurm's client commands; Debian: slurm-client), or use --jobs");
      }
    }
  }
  std::vector<SweepAxis> vary;
  for (const std::string& v : o.vary) vary.push_back(ParseVary(v));
  std::optional<std::vector<std::uint64_t>> seeds;
  if (o.seeds) seeds = ParseSeeds(*o.seeds);
  const SweepPlan plan = MakeSweepPlan(o.scene, o.set, vary, seeds);  // every variant checked before anything runs
  const fs::path dir = fs::absolute(o.out).lexically_normal();  // the jobs may start elsewhere
  PrepareSweepFolder(dir, plan, o.version);
  std::vector<const SweepRun*> pending;
  for (const SweepRun& r : plan.runs) {
    if (!CompleteSummary(dir, r)) pending.push_back(&r);
  }
  std::cerr << "sweep: " << plan.runs.size() << " runs (" << plan.variants.size() << " variant"
            << (plan.variants.size() == 1 ? "" : "s") << " x " << plan.seeds.size() << " seed"
            << (plan.seeds.size() == 1 ? "" : "s") << "), " << plan.runs.size() - pending.size() << " already complete"
            << std::endl;
  if (!pending.empty() && o.slurm) {
    RunOnSlurm(plan, dir, pending, o.sbatch_options);
  } else if (!pending.empty()) {
    RunLocally(plan, dir, pending, o.jobs);
  }
  ReportAggregate(dir, WriteAggregate(dir, plan));
}

void AggregateCommand(const std::string& dir) {
  const SweepPlan plan = ReadSweepPlan(dir);
  ReportAggregate(dir, WriteAggregate(dir, plan));
}

}  // namespace marssim::app
