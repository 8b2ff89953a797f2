#pragma once
// A finished run folder as the commands that read one back see it: its
// summary and the scene it ran, loaded again with the run's overrides and seed.
#include <nlohmann/json.hpp>

#include <filesystem>

#include "marssim/app/scene_config.hpp"

namespace marssim::app {

struct FinishedRun {
  nlohmann::json summary;
  SceneConfig scene;
};

/// InputErrors name the folder or file: no summary.json (not a complete run), a
/// summary marssim did not write, or a scene file changed since the run.
FinishedRun ReadFinishedRun(const std::filesystem::path& run);

}  // namespace marssim::app
