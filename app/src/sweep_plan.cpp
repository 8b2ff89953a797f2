#include "sweep_plan.hpp"

#include <fstream>
#include <set>

#include "marssim/app/scene_config.hpp"
#include "marssim/core/error.hpp"
#include "marssim/core/text_fields.hpp"
#include "marssim/core/yaml_reader.hpp"

namespace marssim::app {
namespace {

namespace fs = std::filesystem;
constexpr std::size_t kMaxSeeds = 100'000;

/// Commas at bracket depth 0 separate the values.
std::vector<std::string> TopLevelValues(const std::string& text) {
  std::vector<std::string> values(1);
  int depth = 0;
  for (const char c : text) {
    if (c == '[' || c == '{') ++depth;
    if (c == ']' || c == '}') --depth;
    if (c == ',' && depth == 0) {
      values.emplace_back();
    } else {
      values.back() += c;
    }
  }
  return values;
}

/// Every combination of one value per axis, the first axis outermost.
std::vector<std::vector<core::YamlOverride>> Combinations(const std::vector<SweepAxis>& vary) {
  std::vector<std::vector<core::YamlOverride>> out(1);
  for (const SweepAxis& axis : vary) {
    std::vector<std::vector<core::YamlOverride>> next;
    for (const auto& partial : out) {
      for (const std::string& v : axis.values) {
        next.push_back(partial);
        next.back().push_back({axis.key_path, v});
      }
    }
    out = std::move(next);
  }
  return out;
}

nlohmann::ordered_json OverridesJson(const std::vector<core::YamlOverride>& overrides) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const core::YamlOverride& o : overrides) j.push_back(o.Text());
  return j;
}

std::vector<core::YamlOverride> OverridesFrom(const nlohmann::json& j) {
  std::vector<core::YamlOverride> out;
  for (const auto& text : j) out.push_back(core::ParseOverride(text.get<std::string>()));
  return out;
}

}  // namespace

SweepAxis ParseVary(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) throw core::InputError("--vary '" + text + "': expected KEY=V1,V2,...");
  SweepAxis axis{text.substr(0, eq), TopLevelValues(text.substr(eq + 1))};
  std::set<std::string> seen;
  for (const std::string& v : axis.values) {
    core::ParseOverride(axis.key_path + "=" + v);  // the key path's grammar, and no empty value
    if (!seen.insert(v).second) throw core::InputError("--vary " + axis.key_path + ": the value '" + v + "' is given twice");
  }
  return axis;
}

std::vector<std::uint64_t> ParseSeeds(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  const std::size_t dash = text.find('-');
  if (dash != std::string::npos && dash > 0) {
    const std::uint64_t a = core::ParseSeed(text.substr(0, dash), "--seeds");
    const std::uint64_t b = core::ParseSeed(text.substr(dash + 1), "--seeds");
    if (b < a) throw core::InputError("--seeds '" + text + "': the range A-B needs A <= B");
    if (b - a >= kMaxSeeds) throw core::InputError("--seeds '" + text + "': at most 100000 seeds");
    for (std::uint64_t s = a; s <= b; ++s) seeds.push_back(s);
    return seeds;
  }
  std::set<std::uint64_t> seen;
  for (const std::string& field : core::SplitFields(text)) {
    seeds.push_back(core::ParseSeed(field, "--seeds"));
    if (!seen.insert(seeds.back()).second) throw core::InputError("--seeds '" + text + "': seed " + field + " is given twice");
  }
  if (seeds.size() > kMaxSeeds) throw core::InputError("--seeds '" + text + "': at most 100000 seeds");
  return seeds;
}

SweepPlan MakeSweepPlan(const std::string& scene, const std::vector<core::YamlOverride>& set,
                        const std::vector<SweepAxis>& vary, const std::optional<std::vector<std::uint64_t>>& seeds) {
  SweepPlan plan;
  std::error_code ec;
  plan.scene = fs::absolute(scene, ec).lexically_normal().string();
  const std::string text = core::YamlReader::FileText(scene);
  plan.scene_hash = SceneHash(text, {});
  plan.set = set;
  plan.vary = vary;
  std::set<std::string> varied;
  for (const SweepAxis& axis : vary) {
    if (!varied.insert(axis.key_path).second) throw core::InputError("--vary " + axis.key_path + ": the key is varied twice");
  }
  for (const auto& combination : Combinations(vary)) {
    plan.variants.push_back(set);
    plan.variants.back().insert(plan.variants.back().end(), combination.begin(), combination.end());
  }
  std::vector<std::string> hashes;
  std::uint64_t own_seed = 0;
  for (const auto& overrides : plan.variants) {
    const SceneConfig config = ParseScene(text, scene, overrides);  // refuses what `run` would refuse
    hashes.push_back(config.hash);
    own_seed = config.seed;
  }
  plan.seeds = seeds ? *seeds : std::vector<std::uint64_t>{own_seed};
  for (std::size_t v = 0; v < plan.variants.size(); ++v) {
    for (const std::uint64_t seed : plan.seeds) {
      const std::string name = (vary.empty() ? "" : "v" + std::to_string(v) + "-") + "seed-" + std::to_string(seed);
      plan.runs.push_back({name, v, seed, hashes[v]});
    }
  }
  return plan;
}

nlohmann::ordered_json PlanJson(const SweepPlan& plan, const std::string& version) {
  nlohmann::ordered_json j;
  j["marssim_version"] = version;
  j["scene"] = plan.scene;
  j["scene_hash"] = plan.scene_hash;
  j["set"] = OverridesJson(plan.set);
  j["vary"] = nlohmann::ordered_json::array();
  for (const SweepAxis& a : plan.vary) j["vary"].push_back({{"key", a.key_path}, {"values", a.values}});
  j["seeds"] = plan.seeds;
  j["variants"] = nlohmann::ordered_json::array();
  for (const auto& v : plan.variants) j["variants"].push_back(OverridesJson(v));
  j["runs"] = nlohmann::ordered_json::array();
  for (const SweepRun& r : plan.runs) {
    j["runs"].push_back({{"dir", r.name}, {"variant", r.variant}, {"seed", r.seed}, {"scene_hash", r.scene_hash}});
  }
  return j;
}

SweepPlan ReadSweepPlan(const fs::path& dir) {
  const fs::path file = dir / "sweep.json";
  std::ifstream in(file);
  if (!in) throw core::InputError(dir.string() + ": not a sweep folder (no sweep.json)");
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    SweepPlan plan;
    plan.scene = j.at("scene").get<std::string>();
    plan.scene_hash = j.at("scene_hash").get<std::string>();
    plan.set = OverridesFrom(j.at("set"));
    for (const auto& a : j.at("vary")) plan.vary.push_back({a.at("key"), a.at("values").get<std::vector<std::string>>()});
    plan.seeds = j.at("seeds").get<std::vector<std::uint64_t>>();
    for (const auto& v : j.at("variants")) plan.variants.push_back(OverridesFrom(v));
    for (const auto& r : j.at("runs")) {
      SweepRun run{r.at("dir"), r.at("variant"), r.at("seed"), r.at("scene_hash")};
      if (run.variant >= plan.variants.size() || run.name.empty() || run.name.find('/') != std::string::npos) {
        throw core::InputError(file.string() + ": run '" + run.name + "' is malformed");
      }
      plan.runs.push_back(std::move(run));
    }
    return plan;
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError(file.string() + ": not a sweep plan (" + e.what() + ")");
  }
}

std::optional<nlohmann::ordered_json> CompleteSummary(const fs::path& dir, const SweepRun& run) {
  std::ifstream in(dir / run.name / "summary.json");
  if (!in) return std::nullopt;
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || j.value("scene_hash", "") != run.scene_hash || !j.contains("seed") || j["seed"] != run.seed) {
    return std::nullopt;
  }
  return j;
}

std::vector<std::string> RunArguments(const SweepPlan& plan, const SweepRun& run, const fs::path& dir) {
  std::vector<std::string> args{"run", plan.scene, "--out", (dir / run.name).string(), "--seed",
                                std::to_string(run.seed), "--no-progress", "--force"};
  for (const core::YamlOverride& o : plan.variants[run.variant]) {
    args.push_back("--set");
    args.push_back(o.Text());
  }
  return args;
}

}  // namespace marssim::app
