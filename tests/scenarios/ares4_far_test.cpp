// The real, uncropped Ares4 cube with a rover 6 km from the DEM's centre,
// beyond the ±3.3 km one OctoMap reaches at 0.1 m: the maps tile themselves,
// nothing floods stderr, and the octomap tools open tiles whose voxels are
// occupied where the rover's beams ended.
#include <gtest/gtest.h>
#include <Eigen/Core>
#include <octomap/OcTree.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "test_support.hpp"

namespace marssim {
namespace {

std::vector<Eigen::Vector3d> ReadPly(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line) && line != "end_header") std::sscanf(line.c_str(), "element vertex %zu", &n);
  std::vector<Eigen::Vector3d> points(n);
  for (auto& p : points) {
    char record[27];
    in.read(record, sizeof record);
    std::memcpy(p.data(), record, 24);
  }
  return points;
}

TEST(Ares4FarFromCentre, MapsTileAndHoldTheScannedPoints) {
  marssim::testing::TempDir dir;
  const std::string dem = marssim::testing::SharedDtmDir() + "/Ares4_Marth_Crater_3557E_126N_ngate_03_lowres.cub";
  // The DEM's centre post is at about (10417500, 749500); the rover is 6 km north of it.
  marssim::testing::WriteFile(dir / "scene.yaml", "name: ares4_far\nplanet: mars\nduration_s: 2.0\nterrain: {dem: \"" + dem +
                                                      "\"}\nvehicles:\n  - name: ugv\n    kind: ugv\n    trajectory:\n"
                                                      "      - {t_s: 0, east_north_m: [10417500.0, 755500.0], agl_m: 0.5}\n"
                                                      "      - {t_s: 2, east_north_m: [10417501.0, 755500.0], agl_m: 0.5}\n"
                                                      "    lasers:\n      - {name: turret, mount: turret, position_m: [0, 0, -0.2],"
                                                      " turret_height_m: 0.25, turret_period_s: 4.0}\n");
  const auto r = marssim::testing::RunMarssim({"run", dir / "scene.yaml", "--out", dir / "out", "--no-progress"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("out of bounds"), std::string::npos) << r.err.substr(0, 500);
  EXPECT_LE(marssim::testing::LineCount(r.err), 2) << r.err.substr(0, 500);

  const auto summary = nlohmann::json::parse(marssim::testing::ReadFile(dir / "out/summary.json"));
  const Eigen::Vector3d origin_M(summary["octomap_origin_m"][0], summary["octomap_origin_m"][1],
                                 summary["octomap_origin_m"][2]);
  const auto index = nlohmann::json::parse(marssim::testing::ReadFile(dir / "out/maps/ugv.tiles.json"));
  ASSERT_EQ(index["tiles"].size(), 1u);
  const auto& tile = index["tiles"][0];
  EXPECT_EQ(tile["index"], nlohmann::json::parse("[0, 2, 0]"));
  const std::string tile_file = dir / ("out/maps/" + tile["file"].get<std::string>());
  const Eigen::Vector3d tile_origin(tile["origin_m"][0], tile["origin_m"][1], tile["origin_m"][2]);

  // octomap-tools read it: bt2vrml converts every tile.
  for (const std::string& f : {tile_file, dir / "out/maps/merged.tile_0_2_0.bt"}) {
    const std::string cmd = "bt2vrml '" + f + "' > /dev/null 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(tile_file));
  const auto points = ReadPly(dir / "out/clouds/ugv.ply");
  ASSERT_GT(points.size(), 10000u);
  std::size_t occupied = 0;
  for (const Eigen::Vector3d& p_M : points) {
    const Eigen::Vector3d p = p_M - origin_M - tile_origin;
    const octomap::OcTreeNode* node = tree.search(p.x(), p.y(), p.z());
    if (node && tree.isNodeOccupied(node)) ++occupied;
  }
  // End points in the map's range (20 m) are occupied; beams beyond it only carve free space.
  EXPECT_GT(static_cast<double>(occupied), 0.9 * static_cast<double>(points.size()))
      << occupied << " of " << points.size();
  EXPECT_EQ(summary["vehicles"][0]["map_tiles"], 1);
}

}  // namespace
}  // namespace marssim
