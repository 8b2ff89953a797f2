// The README's default scene runs end to end and meets the laser accuracy bound.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace marssim {

TEST(MarsDefaultScene, RunsAndWritesEveryOutput) {
  marssim::testing::TempDir dir;
  const auto r = marssim::testing::RunMarssim(
      {"run", marssim::testing::SourceDir() + "/scenes/mars_crater_field.yaml", "--out", dir / "out", "--no-progress"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"summary.json", "clouds/ugv.ply", "clouds/uav.ply", "clouds/merged.ply", "maps/ugv.bt",
                        "maps/uav.bt", "maps/merged.bt", "trajectories/ugv_truth.tum", "trajectories/uav_truth.tum",
                        "truth/terrain.tif", "truth/meshes.ply", "frames/frame_0000_t00000.000.png",
                        "frames/frame_0002_t00020.000.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / ("out/" + std::string(f)))) << f;
  }
  const auto s = nlohmann::json::parse(marssim::testing::ReadFile(dir / "out/summary.json"));
  EXPECT_EQ(s["planet"], "mars");
  EXPECT_TRUE(s["faults"].empty());
  EXPECT_NE(s["map_crs"].get<std::string>().find("Mars"), std::string::npos);
  for (const auto& v : s["vehicles"]) {
    EXPECT_GT(v["points"].get<int>(), 50000);
    EXPECT_LE(v["surface_distance"]["rms_m"].get<double>(), 0.02);
  }
}

}  // namespace marssim
