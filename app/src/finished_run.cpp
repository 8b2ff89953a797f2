#include "finished_run.hpp"

#include <fstream>
#include <string>
#include <vector>

#include "marssim/core/error.hpp"

namespace marssim::app {

FinishedRun ReadFinishedRun(const std::filesystem::path& run) {
  std::ifstream in(run / "summary.json");
  if (!in) throw core::InputError(run.string() + ": not a complete run (no summary.json)");
  FinishedRun r;
  r.summary = nlohmann::json::parse(in, nullptr, false);
  const nlohmann::json& j = r.summary;
  if (!j.is_object() || !j.contains("scene_file") || !j.contains("octomap_origin_m")) {
    throw core::InputError((run / "summary.json").string() + ": not a marssim run summary");
  }
  std::vector<core::YamlOverride> overrides;
  for (const auto& o : j.value("overrides", nlohmann::json::array())) overrides.push_back(core::ParseOverride(o.get<std::string>()));
  r.scene = LoadScene(j["scene_file"].get<std::string>(), overrides);
  if (j.contains("scene_hash") && j["scene_hash"] != r.scene.hash) {
    throw core::InputError(r.scene.file + ": has changed since the run in " + run.string() + " (its scene_hash differs)");
  }
  if (j.contains("seed") && j["seed"].is_number_unsigned()) r.scene.seed = j["seed"].get<std::uint64_t>();  // a run's --seed
  return r;
}

}  // namespace marssim::app
