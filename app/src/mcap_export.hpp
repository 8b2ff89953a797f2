#pragma once
// `marssim export mcap`: a finished run as one MCAP file that Foxglove shows
// without plugins (JSON messages, JSON-schema channels named after Foxglove's
// schemas). Read from the run folder alone (and the scene's laser order).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <string>

namespace marssim::app {

struct McapExport {
  std::map<std::string, std::size_t> messages_by_topic;
  std::size_t messages = 0;
};

/// Writes `out` from the run in `run_dir` (docs/outputs.md, "MCAP export"):
///  /terrain                   foxglove.Grid, truth/terrain.tif (at most 1000 cells a side)
///  /<vehicle>/truth/pose      foxglove.PoseInFrame, every pose of trajectories/<vehicle>_truth.tum
///  /<vehicle>/truth/path      foxglove.PosesInFrame, that path once, at its end (at most 5000 poses)
///  /<vehicle>/imu             marssim.ImuSample, every row of sensors/<vehicle>/imu.csv
///  /<vehicle>/baro            marssim.BarometerSample, every row of sensors/<vehicle>/baro.csv
///  /<vehicle>/<laser>/points  foxglove.PointCloud, each scan's points from clouds/<vehicle>.ply
/// Positions are in frame "map_local": map coordinates less the run's
/// octomap_origin_m (float32 clouds keep millimetres). Log times are truth
/// times in ns. InputError when the folder is not a complete run.
/// `written` (optional) is handed every message as it goes into the file: its
/// channel id, log time [ns] and bytes (a test reads them back against it).
McapExport ExportMcap(const std::string& run_dir, const std::string& out,
                      const std::function<void(std::uint16_t, std::uint64_t, const std::string&)>& written = {});

}  // namespace marssim::app
