#pragma once
// `marssim report`: one self-contained HTML file (inline SVG plots, no script,
// nothing fetched) for a run folder or a sweep folder.
#include <string>

namespace marssim::app {

/// A run folder (summary.json) gets its terrain and paths from above, heights
/// and IMU specific force against time, map coverage, wall time per phase,
/// sensor figures and faults; a sweep folder (sweep.json) one table row per
/// run and the distribution of each headline figure per variant. InputError
/// when `dir` is neither.
void WriteReport(const std::string& dir, const std::string& out);

}  // namespace marssim::app
