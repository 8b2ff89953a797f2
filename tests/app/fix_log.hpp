#pragma once
// What the run tests of laser odometry and prior matching read back: the rows
// of a fix log (estimates/<v>_sweeps.csv, estimates/<v>_prior.csv), and the
// first seconds of a scene from scenes/.
#include <string>
#include <vector>

#include "marssim/app/world.hpp"
#include "test_support.hpp"

namespace marssim::testing {

/// One row of a fix log: its status (the quoted last column) and its fused column (the one before it).
struct FixRow {
  std::string status;
  bool fused = false;
};

inline std::vector<FixRow> ReadFixLog(const std::string& path) {
  std::vector<FixRow> rows;
  const std::string text = ReadFile(path);
  for (std::size_t at = text.find('\n') + 1; at < text.size();) {
    const std::size_t end = text.find('\n', at);
    const std::string line = text.substr(at, end - at);
    const std::size_t quote = line.find('"');
    rows.push_back({line.substr(quote + 1, line.size() - quote - 2), line[line.rfind(',', quote - 2) + 1] == '1'});
    at = end + 1;
  }
  return rows;
}

/// The first `seconds` of scenes/`scene`, built.
inline app::World ShortenedScene(const std::string& scene, double seconds) {
  app::SceneConfig config = app::LoadScene(SourceDir() + "/scenes/" + scene);
  config.duration_s = seconds;
  return app::BuildWorld(config);
}

}  // namespace marssim::testing
