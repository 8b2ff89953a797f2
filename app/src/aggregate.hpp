#pragma once
// A sweep's figures side by side: one row per run with every scalar of its
// summary.json, and per variant the mean, standard deviation, minimum and
// maximum of each number (DIR/aggregate.csv and DIR/aggregate.json).
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "sweep_plan.hpp"

namespace marssim::app {

/// Every scalar (number, boolean, string) of a JSON document by its path:
/// object members joined by '.', list entries as [i] (`vehicles[0].points`),
/// in document order. Nulls, empty objects and empty lists give nothing.
std::vector<std::pair<std::string, nlohmann::ordered_json>> FlattenScalars(const nlohmann::ordered_json& document);

struct AggregateCounts {
  std::size_t complete = 0;
  std::size_t incomplete = 0;
};

/// A sweep's table, as aggregate.json and aggregate.csv hold it (docs/sweeps.md).
struct Aggregate {
  nlohmann::ordered_json json;
  std::string csv;
  AggregateCounts counts;
};

/// Reads the summary.json of each of the plan's runs under `dir`; a run that
/// has none, or one of another scene hash or seed, is listed as incomplete.
Aggregate ComputeAggregate(const std::filesystem::path& dir, const SweepPlan& plan);
/// ComputeAggregate, written to `dir`/aggregate.csv and aggregate.json.
AggregateCounts WriteAggregate(const std::filesystem::path& dir, const SweepPlan& plan);

}  // namespace marssim::app
