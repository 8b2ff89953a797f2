#pragma once
// What a sweep runs: every (variant, seed) of a scene, where a variant is the
// scene with `--set` overrides and one value of each `--vary` key. The plan is
// checked before anything runs and is written to DIR/sweep.json; each run's
// folder is complete when its summary.json carries the run's scene hash and seed.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "marssim/core/yaml_override.hpp"

namespace marssim::app {

/// One `--vary KEY=V1,V2,...`: a key path and the values it takes in turn.
struct SweepAxis {
  std::string key_path;
  std::vector<std::string> values;
};

/// "KEY=V1,V2,..."; the values split at commas outside brackets, so that
/// `pos=[1, 2],[3, 4]` gives two lists. InputError on malformed text.
SweepAxis ParseVary(const std::string& text);
/// "A-B" (inclusive) or "S1,S2,..." of integers in [0, 2^63 − 1], at most 100 000 of them, no repeats.
std::vector<std::uint64_t> ParseSeeds(const std::string& text);

struct SweepRun {
  std::string name;        // its folder under the sweep's DIR
  std::size_t variant = 0;
  std::uint64_t seed = 0;
  std::string scene_hash;  // SceneHash of the scene with its variant's overrides
};

struct SweepPlan {
  std::string scene;       // absolute path of the scene file
  std::string scene_hash;  // SceneHash of the scene file alone: which scene a sweep folder belongs to
  std::vector<core::YamlOverride> set;
  std::vector<SweepAxis> vary;
  std::vector<std::vector<core::YamlOverride>> variants;  // `set`, then one value of each `vary` key
  std::vector<std::uint64_t> seeds;
  std::vector<SweepRun> runs;  // variant-major, seeds in the given order
};

/// The plan of a sweep. Every variant is loaded by the strict scene loader, so
/// a wrong key path or value is an InputError before any run starts. Without
/// `seeds` each variant runs once, with its scene's own seed.
SweepPlan MakeSweepPlan(const std::string& scene, const std::vector<core::YamlOverride>& set,
                        const std::vector<SweepAxis>& vary, const std::optional<std::vector<std::uint64_t>>& seeds);

/// sweep.json: the plan, the scene's hash and the marssim version.
nlohmann::ordered_json PlanJson(const SweepPlan& plan, const std::string& version);
/// The plan a sweep folder's sweep.json holds; InputError naming the folder
/// when it is not a sweep.
SweepPlan ReadSweepPlan(const std::filesystem::path& dir);

/// The run's summary.json, when it exists, parses, and carries the run's scene
/// hash and seed (a run writes it last, so its presence means the run finished).
std::optional<nlohmann::ordered_json> CompleteSummary(const std::filesystem::path& dir, const SweepRun& run);

/// The `marssim` arguments (after the program name) that make one run.
std::vector<std::string> RunArguments(const SweepPlan& plan, const SweepRun& run, const std::filesystem::path& dir);

}  // namespace marssim::app
