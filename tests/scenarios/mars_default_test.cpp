// The README's default scene runs end to end and meets the laser accuracy bound.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace marssim {

TEST(MarsDefaultScene, RunsAndWritesEveryOutput) {
  marssim::testing::TempDir dir;
  const auto r = marssim::testing::RunMarssim(
      {"run", marssim::testing::SourceDir() + "/scenes/mars_crater_field.yaml", "--out", dir / "out", "--no-progress"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"summary.json", "clouds/ugv.ply", "clouds/uav.ply", "clouds/merged.ply", "maps/ugv.bt",
                        "maps/uav.bt", "maps/merged.bt", "clouds/ugv_truth_poses.ply", "maps/ugv_truth_poses.bt",
                        "clouds/merged_truth_poses.ply", "maps/merged_truth_poses.bt", "trajectories/ugv_truth.tum", "trajectories/uav_truth.tum",
                        "truth/terrain.tif", "frames/frame_0000_t00000.000.png",
                        "frames/frame_0002_t00020.000.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / ("out/" + std::string(f)))) << f;
  }
  // Both on-board stacks ran laser SLAM and matched the prior: a header and at
  // least one sweep or window each.
  for (const char* f : {"estimates/ugv_sweeps.csv", "estimates/uav_sweeps.csv", "estimates/ugv_prior.csv", "estimates/uav_prior.csv"}) {
    const std::string text = marssim::testing::ReadFile(dir / ("out/" + std::string(f)));
    EXPECT_GE(std::count(text.begin(), text.end(), '\n'), 2) << f;
  }
  const auto s = nlohmann::ordered_json::parse(marssim::testing::ReadFile(dir / "out/summary.json"));  // in file order
  EXPECT_EQ(s["planet"], "mars");
  EXPECT_TRUE(s["faults"].empty());
  EXPECT_TRUE(s["saturation"].empty()) << s["saturation"].dump();
  // Start-up is timed too, first: the terrain's load and the raycaster's build;
  // then the stepped phases, vehicle physics among them.
  {
    std::vector<std::string> phases;
    for (const auto& [phase, seconds] : s["wall_time_by_phase_s"].items()) {
      EXPECT_TRUE(seconds.is_number()) << phase;
      phases.push_back(phase);
    }
    ASSERT_GE(phases.size(), 6u);
    EXPECT_EQ(std::vector<std::string>(phases.begin(), phases.begin() + 2), (std::vector<std::string>{"load", "build"}));
    for (const char* p : {"physics", "lasers", "mapping", "writing"}) {
      EXPECT_NE(std::find(phases.begin(), phases.end(), p), phases.end()) << p;
    }
  }
  EXPECT_NE(s["map_crs"].get<std::string>().find("Mars"), std::string::npos);
  for (const auto& v : s["vehicles"]) {
    EXPECT_GT(v["points"].get<int>(), 50000);
    EXPECT_LE(v["surface_distance"]["rms_m"].get<double>(), 0.02);
  }
  // The rover starts settled: its largest acceleration over the first 2 s stays
  // within 1.5 g of Mars (it used to start tilted 49° on a rock, be thrown up
  // and land at 29 g). Second differences of its 500 Hz truth over 10 ms.
  {
    std::ifstream tum(dir / "out/trajectories/ugv_truth.tum");
    std::vector<Eigen::Vector4d> p;
    std::string line;
    while (std::getline(tum, line)) {
      if (line[0] == '#') continue;
      double t, x, y, z;
      std::sscanf(line.c_str(), "%lf %lf %lf %lf", &t, &x, &y, &z);
      if (t > 2.0) break;
      p.emplace_back(t, x, y, z);
    }
    ASSERT_GT(p.size(), 900u);
    double worst = 0.0;
    for (std::size_t k = 5; k + 5 < p.size(); ++k) {
      const double h = p[k + 5][0] - p[k][0];
      worst = std::max(worst, ((p[k + 5] - 2 * p[k] + p[k - 5]).tail<3>() / (h * h)).norm());
    }
    EXPECT_LE(worst, 1.5 * 3.71) << worst;
  }
  // No meshes, no truth/meshes.ply: and `render --run` draws the run all the
  // same (it used to refuse the empty meshes.ply the run had written).
  EXPECT_FALSE(std::filesystem::exists(dir / "out/truth/meshes.ply"));
  const auto fig = marssim::testing::RunMarssim({"render", "--run", dir / "out", "--out", dir / "fig", "--size", "320x180"});
  ASSERT_EQ(fig.exit_code, 0) << fig.err;
  for (const char* f : {"side.png", "top.png", "octomap.png"}) EXPECT_TRUE(std::filesystem::exists(dir / ("fig/" + std::string(f)))) << f;
}

}  // namespace marssim
