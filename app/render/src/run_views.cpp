// `marssim render --run`: the paper's figure 9 views (side, top, OctoMap) of a
// finished run, drawn from its output folder alone (docs/outputs.md).
#include <nlohmann/json.hpp>
#include <octomap/OcTree.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "marssim/core/error.hpp"
#include "marssim/render/commands.hpp"
#include "marssim/render/offscreen_renderer.hpp"
#include "marssim/render/scene_graph.hpp"
#include "marssim/terrain/dem_io.hpp"

namespace marssim::render {
namespace {

namespace fs = std::filesystem;

struct RunVehicle {
  std::string name, kind;
  std::vector<Eigen::Vector3f> path_W;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // last pose, forward-left-up
};

fs::path Need(const fs::path& run, const std::string& rel) {
  const fs::path p = run / rel;
  if (!fs::exists(p)) {
    throw core::InputError(run.string() + " is not a marssim run folder: " + rel +
                           " is missing (expected the --out folder of 'marssim run')");
  }
  return p;
}

/// The merged cloud as app::PlyStream writes it: binary PLY, double x y z (map), uchar r g b.
void ReadCloud(const fs::path& path, const Eigen::Vector3d& origin_M, std::vector<Eigen::Vector3f>* points_W,
               std::vector<Rgb>* colours) {
  std::ifstream in(path, std::ios::binary);
  std::string line, header;
  std::size_t n = 0;
  while (std::getline(in, line) && line != "end_header") {
    header += line + "\n";
    std::sscanf(line.c_str(), "element vertex %zu", &n);
  }
  const char* expected =
      "property double x\nproperty double y\nproperty double z\nproperty uchar red\nproperty uchar green\n"
      "property uchar blue\n";
  if (!in || header.find("format binary_little_endian") == std::string::npos || header.find(expected) == std::string::npos) {
    throw core::InputError(path.string() + ": not a marssim cloud (binary PLY with double x, y, z and uchar colours)");
  }
  points_W->reserve(n);
  colours->reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    char record[27];
    if (!in.read(record, sizeof record)) throw core::InputError(path.string() + ": truncated at point " + std::to_string(k));
    double p[3];
    std::memcpy(p, record, sizeof p);
    points_W->push_back((Eigen::Vector3d(p[0], p[1], p[2]) - origin_M).cast<float>());
    colours->push_back({static_cast<std::uint8_t>(record[24]), static_cast<std::uint8_t>(record[25]),
                        static_cast<std::uint8_t>(record[26])});
  }
}

/// A TUM trajectory (t x y z qx qy qz qw; map position, R_MB with B forward-right-down).
void ReadTrajectory(const fs::path& path, const Eigen::Vector3d& origin_M, RunVehicle* v) {
  std::ifstream in(path);
  std::string line;
  int row = 0;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream f(line);
    double t, x, y, z, qx, qy, qz, qw;
    if (!(f >> t >> x >> y >> z >> qx >> qy >> qz >> qw)) {
      throw core::InputError(path.string() + ":" + std::to_string(row) + ": expected 't x y z qx qy qz qw'");
    }
    v->X_WB.translation() = Eigen::Vector3d(x, y, z) - origin_M;
    v->X_WB.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix() *
                       Eigen::Vector3d(1, -1, -1).asDiagonal();
    v->path_W.push_back(v->X_WB.translation().cast<float>());
  }
}

std::vector<Voxel> ReadVoxels(const fs::path& path) {
  octomap::OcTree tree(0.1);
  std::ifstream in(path, std::ios::binary);
  // liboctomap announces every read on std::cerr; a run's files are ours, so it is hushed.
  std::streambuf* cerr = std::cerr.rdbuf(nullptr);
  const bool read = tree.readBinary(in);
  std::cerr.rdbuf(cerr);
  if (!read) throw core::InputError(path.string() + ": not an OctoMap .bt file");
  std::vector<Voxel> voxels;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    voxels.push_back({Eigen::Vector3f(it.getX(), it.getY(), it.getZ()), static_cast<float>(it.getSize())});
  }
  return voxels;
}

}  // namespace

void RenderRunViews(const std::string& run_dir, const std::string& out, int width, int height,
                    const std::string& layers) {
  const fs::path run(run_dir);
  if (!fs::is_directory(run)) throw core::InputError(run_dir + ": no such folder (expected the --out folder of 'marssim run')");
  nlohmann::json summary;
  try {
    std::ifstream(Need(run, "summary.json")) >> summary;
    const auto& o = summary.at("octomap_origin_m");
    summary["origin"] = {o.at(0).get<double>(), o.at(1).get<double>(), o.at(2).get<double>()};
    for (const auto& v : summary.at("vehicles")) {
      if (v.at("name").get<std::string>().empty() || v.at("kind").get<std::string>().empty()) {
        throw core::InputError((run / "summary.json").string() + ": a vehicle without a name or kind");
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError((run / "summary.json").string() + ": not a marssim run summary (" + e.what() + ")");
  }
  const Eigen::Vector3d origin_M(summary["origin"][0].get<double>(), summary["origin"][1].get<double>(),
                                 summary["origin"][2].get<double>());
  const terrain::HeightGrid grid = terrain::LoadDem(Need(run, "truth/terrain.tif").string());
  std::vector<terrain::TriangleMesh> meshes;
  // A run writes truth/meshes.ply only when its scene has meshes.
  if (fs::exists(run / "truth/meshes.ply")) meshes.push_back(terrain::LoadMesh((run / "truth/meshes.ply").string()));

  std::vector<RunVehicle> vehicles;
  std::vector<std::string> kinds;
  for (const auto& v : summary["vehicles"]) {
    vehicles.push_back({v["name"].get<std::string>(), v["kind"].get<std::string>(), {}, {}});
    kinds.push_back(vehicles.back().kind);
    ReadTrajectory(Need(run, "trajectories/" + vehicles.back().name + "_truth.tum"), origin_M, &vehicles.back());
  }
  SceneGraph graph(&grid, origin_M, meshes, kinds);
  std::vector<Eigen::Vector3f> points;
  std::vector<Rgb> colours;
  ReadCloud(Need(run, "clouds/merged.ply"), origin_M, &points, &colours);
  graph.SetVoxels(ReadVoxels(Need(run, "maps/merged.bt")));
  std::vector<VehiclePose> poses;
  std::vector<std::vector<Eigen::Vector3f>> paths;
  for (const RunVehicle& v : vehicles) {
    poses.push_back({v.X_WB, {}});
    paths.push_back(v.path_W);
  }
  graph.SetVehiclePoses(poses);
  graph.SetTrajectories(paths);

  // Figure 9 frames the scanned object: the meshes if the run had any, else the cloud.
  CameraContext context;
  Eigen::Vector3d lo, hi;
  if (!meshes.empty()) {
    graph.GetStaticBounds(&lo, &hi);
  } else {
    Eigen::AlignedBox3f box;
    for (const auto& p : points) box.extend(p);
    if (box.isEmpty()) box.extend(Eigen::Vector3f::Zero());
    lo = box.min().cast<double>();
    hi = box.max().cast<double>();
  }
  context.focus_min_W = lo - Eigen::Vector3d::Constant(1.0);
  context.focus_max_W = hi + Eigen::Vector3d::Constant(1.0);
  // The figure shows the points on and around the object (its footprint plus 1 m), as the paper does.
  std::vector<Eigen::Vector3f> shown;
  std::vector<Rgb> shown_colours;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector3d p = points[k].cast<double>();
    if (p.x() < context.focus_min_W.x() || p.x() > context.focus_max_W.x() || p.y() < context.focus_min_W.y() ||
        p.y() > context.focus_max_W.y()) {
      continue;
    }
    shown.push_back(points[k]);
    shown_colours.push_back(colours[k]);
  }
  graph.AppendCloud(0, shown, shown_colours);
  graph.SetHud(summary.value("scene", std::string("run")) + "   " + std::to_string(shown.size()) + " points   run " +
                   run.filename().string(),
               width, height);

  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw core::InputError(out + ": cannot create the folder (" + ec.message() + ")");
  const LayerSet cloud_layers = layers.empty() ? LayerSet::Parse("terrain,clouds,hud") : LayerSet::Parse(layers);
  const double aspect = static_cast<double>(width) / height;
  OffscreenRenderer renderer(width, height);
  struct Figure {
    const char* file;
    const char* camera;
    LayerSet layers;
  };
  for (const Figure& f : {Figure{"side.png", "side", cloud_layers}, Figure{"top.png", "top", cloud_layers},
                          Figure{"octomap.png", "orbit", LayerSet::Parse("terrain,octomap,hud")}}) {
    graph.SetLayers(f.layers);
    WritePng(*renderer.Render(graph.root(), ViewAt(CameraSpec::Parse(f.camera), context, 0.0, aspect)),
             (fs::path(out) / f.file).string());
  }
  std::printf("wrote side.png, top.png and octomap.png to %s (%zu of %zu points around the object)\n", out.c_str(),
              shown.size(), points.size());
}

}  // namespace marssim::render
