#include "aggregate.hpp"

#include <cmath>
#include <map>
#include <optional>

#include "marssim/core/atomic_file.hpp"
#include "navigation_consistency.hpp"

namespace marssim::app {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

void Flatten(const Json& j, const std::string& path, std::vector<std::pair<std::string, Json>>* out) {
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) Flatten(value, path.empty() ? key : path + "." + key, out);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) Flatten(j[i], path + "[" + std::to_string(i) + "]", out);
  } else if (!j.is_null()) {
    out->emplace_back(path, j);
  }
}

/// A number or boolean (true = 1) as a double, for the statistics.
std::optional<double> Numeric(const Json& v) {
  if (v.is_boolean()) return v.get<bool>() ? 1.0 : 0.0;
  if (v.is_number()) return v.get<double>();
  return std::nullopt;
}

/// Mean, sample standard deviation (n − 1; null for one value), min and max.
Json Statistics(const std::vector<double>& x) {
  double sum = 0, lo = x.front(), hi = x.front();
  for (const double v : x) {
    sum += v;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  const double mean = sum / static_cast<double>(x.size());
  double squares = 0;
  for (const double v : x) squares += (v - mean) * (v - mean);
  Json s;
  s["count"] = x.size();
  s["mean"] = mean;
  s["std"] = x.size() > 1 ? Json(std::sqrt(squares / static_cast<double>(x.size() - 1))) : Json(nullptr);
  s["min"] = lo;
  s["max"] = hi;
  return s;
}

/// One CSV field: JSON's own text for numbers and booleans (the summary's
/// digits exactly), RFC 4180 quoting for text.
std::string CsvField(const Json& v) {
  if (v.is_null()) return "";
  if (!v.is_string()) return v.dump();
  const std::string s = v.get<std::string>();
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string quoted = "\"";
  for (const char c : s) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

struct RunRow {
  const SweepRun* run;
  std::map<std::string, Json> figures;
};


}  // namespace

std::vector<std::pair<std::string, Json>> FlattenScalars(const Json& document) {
  std::vector<std::pair<std::string, Json>> out;
  Flatten(document, "", &out);
  return out;
}

Aggregate ComputeAggregate(const fs::path& dir, const SweepPlan& plan) {
  std::vector<std::string> keys;  // in order of first appearance
  std::map<std::string, bool> known;
  std::vector<RunRow> rows;
  Json j;
  j["scene"] = plan.scene;
  j["scene_hash"] = plan.scene_hash;
  j["runs"] = Json::array();
  j["incomplete"] = Json::array();
  AggregateCounts counts;
  for (const SweepRun& run : plan.runs) {
    const std::optional<Json> summary = CompleteSummary(dir, run);
    if (!summary) {
      j["incomplete"].push_back(run.name);
      ++counts.incomplete;
      continue;
    }
    ++counts.complete;
    RunRow row{&run, {}};
    Json figures = Json::object();
    for (auto& [key, value] : FlattenScalars(*summary)) {
      if (!known[key]) {
        known[key] = true;
        keys.push_back(key);
      }
      figures[key] = value;
      row.figures[key] = std::move(value);
    }
    j["runs"].push_back({{"dir", run.name}, {"variant", run.variant}, {"seed", run.seed}, {"figures", figures}});
    rows.push_back(std::move(row));
  }
  std::string csv = "row,dir,variant";
  for (const std::string& k : keys) csv += "," + CsvField(k);
  csv += "\n";
  for (const RunRow& r : rows) {
    csv += "run," + CsvField(r.run->name) + "," + std::to_string(r.run->variant);
    for (const std::string& k : keys) {
      const auto it = r.figures.find(k);
      csv += "," + (it == r.figures.end() ? std::string() : CsvField(it->second));
    }
    csv += "\n";
  }
  j["variants"] = Json::array();
  for (std::size_t v = 0; v < plan.variants.size(); ++v) {
    Json variant;
    variant["variant"] = v;
    variant["overrides"] = Json::array();
    for (const core::YamlOverride& o : plan.variants[v]) variant["overrides"].push_back(o.Text());
    std::size_t runs = 0;
    Json stats = Json::object();
    for (const std::string& k : keys) {
      std::vector<double> values;
      for (const RunRow& r : rows) {
        if (r.run->variant != v) continue;
        const auto it = r.figures.find(k);
        if (it == r.figures.end()) continue;
        if (const auto x = Numeric(it->second)) values.push_back(*x);
      }
      if (!values.empty()) stats[k] = Statistics(values);
    }
    std::vector<fs::path> run_dirs;
    for (const RunRow& r : rows) {
      if (r.run->variant == v) run_dirs.push_back(dir / r.run->name);
    }
    runs = run_dirs.size();
    variant["runs"] = runs;
    variant["figures"] = stats;
    if (Json consistency = AverageNees(run_dirs); !consistency.empty()) variant["navigation_consistency"] = consistency;
    for (const char* statistic : {"mean", "std", "min", "max"}) {
      csv += std::string(statistic) + ",," + std::to_string(v);
      for (const std::string& k : keys) csv += "," + (stats.contains(k) ? CsvField(stats[k][statistic]) : std::string());
      csv += "\n";
    }
    j["variants"].push_back(variant);
  }
  return Aggregate{std::move(j), std::move(csv), counts};
}

AggregateCounts WriteAggregate(const fs::path& dir, const SweepPlan& plan) {
  const Aggregate a = ComputeAggregate(dir, plan);
  core::WriteFileAtomically(dir / "aggregate.csv", a.csv);
  core::WriteFileAtomically(dir / "aggregate.json", a.json.dump(2) + "\n");
  return a.counts;
}

}  // namespace marssim::app
