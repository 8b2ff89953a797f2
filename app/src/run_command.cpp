#include <chrono>
#include <iostream>

#include "marssim/app/commands.hpp"
#include "marssim/app/outputs.hpp"
#include "marssim/app/runner.hpp"
#include "marssim/app/scene_config.hpp"
#include "marssim/app/world.hpp"

namespace marssim::app {

void RunCommand(const RunCommandOptions& o) {
  SceneConfig config = LoadScene(o.scene);
  if (o.seed) config.seed = *o.seed;
  const ProgressLine progress(o.progress);
  const auto start = std::chrono::steady_clock::now();
  const World world = BuildWorld(config, [&](double sim_s) {
    progress.Update("physics", sim_s, config.duration_s,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  });
  progress.Done();
  for (const Fault& f : world.faults) {
    std::cerr << "marssim: fault: vehicle '" << f.vehicle << "' at t = " << f.t_s << " s " << f.what << "\n";
  }
  RunOptions run;
  run.out_dir = o.out;
  run.progress = o.progress;
  RunScene(world, run);
  std::cout << "wrote " << o.out << " (scene " << config.name << ", seed " << config.seed << ")\n";
}

}  // namespace marssim::app
