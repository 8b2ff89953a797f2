#pragma once
// The consistency of a sweep's navigation: each epoch's NEES averaged over the
// seeds of a variant, against the χ² band of that average (the ANEES test of
// Bar-Shalom, Li & Kirubarajan 2001, §5.4.2). Private to `marssim sweep`.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <vector>

namespace marssim::app {

/// For each vehicle whose `estimates/<v>_nees.csv` every run in `run_dirs`
/// holds, on the same epochs: for the position, velocity and attitude NEES, the
/// mean over the epochs of their average over the N runs, and the fraction of
/// the epochs where that average lies inside χ²(3N)/N's two-sided 95 % band.
/// An epoch where a run's NEES is undefined (NaN) is left out of that NEES.
/// Vehicles whose files disagree in their epochs are left out with a note.
nlohmann::ordered_json AverageNees(const std::vector<std::filesystem::path>& run_dirs);

}  // namespace marssim::app
