#pragma once
#include <Eigen/Geometry>
#include <osg/Camera>
#include <osg/Geometry>
#include <osg/Group>
#include <osg/MatrixTransform>
#include <osg/ref_ptr>
#include <osgText/Text>

#include <array>
#include <string>
#include <vector>

#include "marssim/render/layers.hpp"
#include "marssim/terrain/height_grid.hpp"
#include "marssim/terrain/mesh.hpp"

namespace marssim::render {

/// A vehicle as drawn: body pose (forward-left-up axes) and scanner poses, in W.
struct VehiclePose {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Isometry3d> X_WL;
};

/// The beams of one scan: from the scanner to each return, in W.
struct BeamFan {
  Eigen::Vector3f origin_W;
  std::vector<Eigen::Vector3f> ends_W;
};

/// An occupied OctoMap leaf: centre in W and edge length.
struct Voxel {
  Eigen::Vector3f centre_W;
  float size_m;
};

using Rgb = std::array<std::uint8_t, 3>;

/// The scene graph of a frame, one switchable branch per Layer. Render
/// coordinates W are local ENU at the scene origin (camera.hpp). The static
/// branches (terrain, meshes) are built once; the others are replaced or grown
/// by the setters as the simulation runs. Knows nothing of the simulator: the
/// callers turn their state into these plain inputs.
class SceneGraph {
 public:
  /// `grid` (may be null: no terrain) must outlive the graph; `kinds` are "ugv" or "uav" per vehicle.
  SceneGraph(const terrain::HeightGrid* grid, const Eigen::Vector3d& origin_M,
             const std::vector<terrain::TriangleMesh>& meshes_M, const std::vector<std::string>& kinds);

  osg::Group* root() const { return root_.get(); }
  /// The terrain's LOD node (null without terrain), for LastTerrainDrawStats.
  const osg::Node* terrain() const { return terrain_.get(); }
  void SetLayers(const LayerSet& layers);
  const LayerSet& layers() const { return layers_; }

  void SetVehiclePoses(const std::vector<VehiclePose>& poses);
  void SetBeams(const std::vector<BeamFan>& fans);
  /// Appends points to cloud `cloud` (created on first use), one colour per point or one for all.
  void AppendCloud(std::size_t cloud, const std::vector<Eigen::Vector3f>& points_W, const std::vector<Rgb>& colours);
  void SetVoxels(const std::vector<Voxel>& voxels);
  void SetTrajectories(const std::vector<std::vector<Eigen::Vector3f>>& paths_W);
  /// The HUD's text, laid out for a viewport of width × height pixels.
  void SetHud(const std::string& text, int width, int height);

  /// The box the meshes occupy, if any; else the terrain's.
  void GetStaticBounds(Eigen::Vector3d* min_W, Eigen::Vector3d* max_W) const;

 private:
  osg::Group* Branch(Layer l) const { return branches_[static_cast<std::size_t>(l)].get(); }

  osg::ref_ptr<osg::Group> root_;
  osg::ref_ptr<osg::Node> terrain_;
  std::array<osg::ref_ptr<osg::Group>, kLayerCount> branches_;
  LayerSet layers_ = LayerSet::All();
  std::vector<std::string> kinds_;
  std::vector<osg::ref_ptr<osg::MatrixTransform>> bodies_;
  std::vector<std::vector<osg::ref_ptr<osg::MatrixTransform>>> scanners_;
  std::vector<osg::ref_ptr<osg::Geometry>> clouds_;
  osg::ref_ptr<osg::Camera> hud_camera_;
  osg::ref_ptr<osgText::Text> hud_text_;
  osg::BoundingBox static_box_;
};

/// Render colour of a height between low and high (OctoMap's height colouring, octovis).
osg::Vec4 HeightColour(float z, float low, float high);
/// An Eigen pose as an OSG matrix (OSG's row-vector layout is Eigen's column-major storage).
osg::Matrixd ToOsg(const Eigen::Isometry3d& X);

}  // namespace marssim::render
