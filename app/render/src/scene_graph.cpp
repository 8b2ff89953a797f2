#include "marssim/render/scene_graph.hpp"

#include <osg/Depth>
#include <osg/Geode>
#include <osg/LightSource>
#include <osg/LineWidth>
#include <osg/Point>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_set>

#include "marssim/render/terrain_node.hpp"
#include "marssim/render/vehicle_models.hpp"

namespace marssim::render {
namespace {

osg::ref_ptr<osg::Geometry> NewGeometry(GLenum mode) {
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  g->setUseDisplayList(false);
  g->setUseVertexBufferObjects(true);
  g->setVertexArray(new osg::Vec3Array);
  g->addPrimitiveSet(new osg::DrawArrays(mode, 0, 0));
  return g;
}

osg::ref_ptr<osg::Vec4Array> OneColour(const osg::Vec4& c) {
  osg::ref_ptr<osg::Vec4Array> a = new osg::Vec4Array;
  a->push_back(c);
  return a;
}

osg::Vec3 ToVec(const Eigen::Vector3f& p) { return osg::Vec3(p.x(), p.y(), p.z()); }

/// Unlit lines and points: their colour is their meaning (source, beam).
void Unlit(osg::Node& n) { n.getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF); }

osg::ref_ptr<osg::Geode> MeshGeode(const std::vector<terrain::TriangleMesh>& meshes_M, const Eigen::Vector3d& o,
                                   osg::BoundingBox* box) {
  osg::ref_ptr<osg::Geometry> g = NewGeometry(GL_TRIANGLES);
  auto* v = static_cast<osg::Vec3Array*>(g->getVertexArray());
  osg::ref_ptr<osg::Vec3Array> n = new osg::Vec3Array;
  // Flat shading: each triangle gets its own vertices and face normal, which shows the edges of a CAD model.
  for (const terrain::TriangleMesh& m : meshes_M) {
    for (const auto& t : m.triangles) {
      const Eigen::Vector3d a = m.vertices[t[0]] - o, b = m.vertices[t[1]] - o, c = m.vertices[t[2]] - o;
      const Eigen::Vector3d normal = (b - a).cross(c - a).normalized();
      for (const Eigen::Vector3d* p : {&a, &b, &c}) {
        v->push_back(osg::Vec3(static_cast<float>(p->x()), static_cast<float>(p->y()), static_cast<float>(p->z())));
        n->push_back(osg::Vec3(static_cast<float>(normal.x()), static_cast<float>(normal.y()),
                               static_cast<float>(normal.z())));
        box->expandBy(v->back());
      }
    }
  }
  g->setNormalArray(n, osg::Array::BIND_PER_VERTEX);
  osg::ref_ptr<osg::Vec4Array> c = OneColour(osg::Vec4(0.82f, 0.82f, 0.80f, 1.0f));
  g->setColorArray(c, osg::Array::BIND_OVERALL);
  static_cast<osg::DrawArrays*>(g->getPrimitiveSet(0))->setCount(static_cast<GLsizei>(v->size()));
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->addDrawable(g);
  // Both sides lit: meshes from scans or CAD often have inconsistent winding.
  geode->getOrCreateStateSet()->setMode(GL_CULL_FACE, osg::StateAttribute::OFF);
  return geode;
}

/// The sun as light 0, fixed in W (a directional light from the hillshade's direction).
osg::ref_ptr<osg::LightSource> Sun() {
  osg::ref_ptr<osg::Light> light = new osg::Light(0);
  light->setPosition(osg::Vec4(-0.5f, 0.5f, 0.7071f, 0.0f));
  light->setAmbient(osg::Vec4(0.35f, 0.35f, 0.35f, 1));
  light->setDiffuse(osg::Vec4(0.75f, 0.75f, 0.75f, 1));
  light->setSpecular(osg::Vec4(0, 0, 0, 1));
  osg::ref_ptr<osg::LightSource> sun = new osg::LightSource;
  sun->setLight(light);
  return sun;
}

}  // namespace

osg::Matrixd ToOsg(const Eigen::Isometry3d& X) { return osg::Matrixd(X.matrix().data()); }

osg::Vec4 HeightColour(float z, float low, float high) {
  // Hue from blue (low) through green to red (high), as octovis colours by height.
  const float u = std::clamp((z - low) / std::max(1e-3f, high - low), 0.0f, 1.0f);
  const float h = (1.0f - u) * 4.0f;  // 0..4 sextants: red, yellow, green, cyan, blue
  const int k = std::min(3, static_cast<int>(h));
  const float f = h - static_cast<float>(k);
  switch (k) {
    case 0: return osg::Vec4(1, f, 0, 1);
    case 1: return osg::Vec4(1 - f, 1, 0, 1);
    case 2: return osg::Vec4(0, 1, f, 1);
    default: return osg::Vec4(0, 1 - f, 1, 1);
  }
}

SceneGraph::SceneGraph(const terrain::HeightGrid* grid, const Eigen::Vector3d& origin_M,
                       const std::vector<terrain::TriangleMesh>& meshes_M, const std::vector<std::string>& kinds)
    : root_(new osg::Group), kinds_(kinds) {
  osg::ref_ptr<osg::LightSource> sun = Sun();
  root_->addChild(sun);
  root_->getOrCreateStateSet()->setMode(GL_LIGHT0, osg::StateAttribute::ON);
  root_->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::ON);
  root_->getOrCreateStateSet()->setMode(GL_NORMALIZE, osg::StateAttribute::ON);
  // Each layer draws in its own render bin, in Layer order, so that the draw order
  // (which decides the depth test where a point lies exactly on the terrain) is the
  // same whichever other layers are shown. Beams, translucent, sort back to front last.
  for (std::size_t k = 0; k < kLayerCount; ++k) {
    branches_[k] = new osg::Group;
    const bool translucent = static_cast<Layer>(k) == Layer::kBeams;
    branches_[k]->getOrCreateStateSet()->setRenderBinDetails(translucent ? 100 : static_cast<int>(k) + 1,
                                                             translucent ? "DepthSortedBin" : "RenderBin");
    root_->addChild(branches_[k]);
  }
  if (grid != nullptr) {
    terrain_ = MakeTerrainNode(*grid, origin_M);
    Branch(Layer::kTerrain)->addChild(terrain_);
  }
  if (!meshes_M.empty()) Branch(Layer::kMeshes)->addChild(MeshGeode(meshes_M, origin_M, &static_box_));
  if (!static_box_.valid() && grid != nullptr) {
    const terrain::ElevationStats s = grid->Stats();
    static_box_.set(static_cast<float>(grid->east_m(0) - origin_M.x()), static_cast<float>(grid->north_m(0) - origin_M.y()),
                    static_cast<float>(s.min_m - origin_M.z()), static_cast<float>(grid->east_edge_m() - origin_M.x()),
                    static_cast<float>(grid->north_edge_m() - origin_M.y()), static_cast<float>(s.max_m - origin_M.z()));
  }
  for (const std::string& kind : kinds_) {
    bodies_.push_back(new osg::MatrixTransform);
    bodies_.back()->addChild(kind == "uav" ? MakeQuadrotorModel() : MakeRoverModel());
    Branch(Layer::kVehicles)->addChild(bodies_.back());
    scanners_.emplace_back();
  }
  for (Layer l : {Layer::kBeams, Layer::kClouds, Layer::kTrajectories}) Unlit(*Branch(l));
  Branch(Layer::kClouds)->getOrCreateStateSet()->setAttributeAndModes(new osg::Point(2.0f));
  // Every ground return lies exactly on the terrain: a depth range pulled in by 10⁻⁵
  // (about 170 steps of a 24-bit depth buffer) lets points and paths win that tie
  // always, instead of by rounding (which flipped with the rest of the frame).
  for (Layer l : {Layer::kClouds, Layer::kTrajectories}) {
    Branch(l)->getOrCreateStateSet()->setAttributeAndModes(new osg::Depth(osg::Depth::LESS, 0.0, 1.0 - 1e-5));
  }
  osg::StateSet* beams = Branch(Layer::kBeams)->getOrCreateStateSet();
  beams->setMode(GL_BLEND, osg::StateAttribute::ON);
  Branch(Layer::kTrajectories)->getOrCreateStateSet()->setAttributeAndModes(new osg::LineWidth(2.0f));

  // HUD: an orthographic overlay drawn after the scene, in pixels.
  hud_camera_ = new osg::Camera;
  hud_camera_->setReferenceFrame(osg::Transform::ABSOLUTE_RF);
  hud_camera_->setClearMask(GL_DEPTH_BUFFER_BIT);
  hud_camera_->setRenderOrder(osg::Camera::POST_RENDER);
  hud_camera_->setAllowEventFocus(false);
  hud_camera_->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
  hud_text_ = new osgText::Text;
  // DejaVu Sans (fonts-dejavu-core) when installed; OSG's built-in font lacks some glyphs.
  const char* font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  if (std::FILE* f = std::fopen(font, "rb")) {
    std::fclose(f);
    hud_text_->setFont(font);
  }
  hud_text_->setColor(osg::Vec4(1, 1, 1, 1));
  hud_text_->setBackdropType(osgText::Text::OUTLINE);
  hud_text_->setDataVariance(osg::Object::DYNAMIC);
  osg::ref_ptr<osg::Geode> hud = new osg::Geode;
  hud->addDrawable(hud_text_);
  hud_camera_->addChild(hud);
  Branch(Layer::kHud)->addChild(hud_camera_);
}

void SceneGraph::SetLayers(const LayerSet& layers) {
  layers_ = layers;
  for (std::size_t k = 0; k < kLayerCount; ++k) branches_[k]->setNodeMask(layers.has(static_cast<Layer>(k)) ? ~0u : 0u);
}

void SceneGraph::SetVehiclePoses(const std::vector<VehiclePose>& poses) {
  for (std::size_t v = 0; v < poses.size() && v < bodies_.size(); ++v) {
    bodies_[v]->setMatrix(ToOsg(poses[v].X_WB));
    auto& scanners = scanners_[v];
    while (scanners.size() < poses[v].X_WL.size()) {
      scanners.push_back(new osg::MatrixTransform);
      scanners.back()->addChild(MakeScannerModel());
      Branch(Layer::kVehicles)->addChild(scanners.back());
    }
    for (std::size_t l = 0; l < poses[v].X_WL.size(); ++l) scanners[l]->setMatrix(ToOsg(poses[v].X_WL[l]));
  }
}

void SceneGraph::SetBeams(const std::vector<BeamFan>& fans) {
  osg::Group* b = Branch(Layer::kBeams);
  b->removeChildren(0, b->getNumChildren());
  osg::ref_ptr<osg::Geometry> g = NewGeometry(GL_LINES);
  auto* v = static_cast<osg::Vec3Array*>(g->getVertexArray());
  for (const BeamFan& f : fans) {
    for (const auto& e : f.ends_W) {
      v->push_back(ToVec(f.origin_W));
      v->push_back(ToVec(e));
    }
  }
  // Translucent, so that a fan of 1081 beams does not hide what it scans.
  g->setColorArray(OneColour(osg::Vec4(0.3f, 1.0f, 0.3f, 0.2f)), osg::Array::BIND_OVERALL);
  static_cast<osg::DrawArrays*>(g->getPrimitiveSet(0))->setCount(static_cast<GLsizei>(v->size()));
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->addDrawable(g);
  b->addChild(geode);
}

void SceneGraph::AppendCloud(std::size_t cloud, const std::vector<Eigen::Vector3f>& points_W,
                             const std::vector<Rgb>& colours) {
  while (clouds_.size() <= cloud) {
    clouds_.push_back(NewGeometry(GL_POINTS));
    clouds_.back()->setColorArray(new osg::Vec4ubArray, osg::Array::BIND_PER_VERTEX);
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(clouds_.back());
    Branch(Layer::kClouds)->addChild(geode);
  }
  osg::Geometry& g = *clouds_[cloud];
  auto* v = static_cast<osg::Vec3Array*>(g.getVertexArray());
  auto* c = static_cast<osg::Vec4ubArray*>(g.getColorArray());
  for (std::size_t k = 0; k < points_W.size(); ++k) {
    v->push_back(ToVec(points_W[k]));
    const Rgb& rgb = colours.size() == 1 ? colours[0] : colours[k];
    c->push_back(osg::Vec4ub(rgb[0], rgb[1], rgb[2], 255));
  }
  v->dirty();
  c->dirty();
  static_cast<osg::DrawArrays*>(g.getPrimitiveSet(0))->setCount(static_cast<GLsizei>(v->size()));
  g.dirtyBound();
}

void SceneGraph::SetVoxels(const std::vector<Voxel>& voxels) {
  osg::Group* b = Branch(Layer::kOctomap);
  b->removeChildren(0, b->getNumChildren());
  if (voxels.empty()) return;
  float low = std::numeric_limits<float>::infinity(), high = -low;
  for (const Voxel& x : voxels) {
    low = std::min(low, x.centre_W.z());
    high = std::max(high, x.centre_W.z());
  }
  osg::ref_ptr<osg::Geometry> g = NewGeometry(GL_QUADS);
  auto* v = static_cast<osg::Vec3Array*>(g->getVertexArray());
  osg::ref_ptr<osg::Vec3Array> n = new osg::Vec3Array;
  osg::ref_ptr<osg::Vec4ubArray> c = new osg::Vec4ubArray;
  v->reserve(8 * voxels.size());  // a surface voxel shows about two faces
  n->reserve(8 * voxels.size());
  c->reserve(8 * voxels.size());
  // The six faces of a unit cube, counter-clockwise from outside: normal axis, then four corners.
  static const int kFaces[6][4][3] = {
      {{1, -1, -1}, {1, 1, -1}, {1, 1, 1}, {1, -1, 1}},     {{-1, -1, -1}, {-1, -1, 1}, {-1, 1, 1}, {-1, 1, -1}},
      {{-1, 1, -1}, {-1, 1, 1}, {1, 1, 1}, {1, 1, -1}},     {{-1, -1, -1}, {1, -1, -1}, {1, -1, 1}, {-1, -1, 1}},
      {{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}},     {{-1, -1, -1}, {-1, 1, -1}, {1, 1, -1}, {1, -1, -1}}};
  static const osg::Vec3 kNormals[6] = {osg::Vec3(1, 0, 0), osg::Vec3(-1, 0, 0), osg::Vec3(0, 1, 0),
                                        osg::Vec3(0, -1, 0), osg::Vec3(0, 0, 1),  osg::Vec3(0, 0, -1)};
  // A face shared with an occupied neighbour of the same size is never seen: skipping
  // those keeps only the map's surface (about a third of the faces of a scanned wall).
  float finest = std::numeric_limits<float>::infinity();
  for (const Voxel& x : voxels) finest = std::min(finest, x.size_m);
  auto key = [finest](const osg::Vec3& p, float size) {
    auto q = [&](float u) { return static_cast<std::int64_t>(std::lround(2.0f * u / finest)) & 0xFFFFF; };
    return (q(p.x()) << 40) ^ (q(p.y()) << 20) ^ q(p.z()) ^ (static_cast<std::int64_t>(std::lround(size / finest)) << 60);
  };
  std::unordered_set<std::int64_t> occupied;
  occupied.reserve(voxels.size());
  for (const Voxel& x : voxels) occupied.insert(key(ToVec(x.centre_W), x.size_m));
  for (const Voxel& x : voxels) {
    const osg::Vec4 rgba = HeightColour(x.centre_W.z(), low, high) * 255.0f;
    const osg::Vec4ub colour(static_cast<unsigned char>(rgba.r()), static_cast<unsigned char>(rgba.g()),
                             static_cast<unsigned char>(rgba.b()), 255);
    const float h = 0.5f * x.size_m;
    for (int f = 0; f < 6; ++f) {
      if (occupied.count(key(ToVec(x.centre_W) + kNormals[f] * x.size_m, x.size_m)) != 0) continue;
      for (const auto& corner : kFaces[f]) {
        v->push_back(ToVec(x.centre_W) + osg::Vec3(corner[0] * h, corner[1] * h, corner[2] * h));
        n->push_back(kNormals[f]);
        c->push_back(colour);
      }
    }
  }
  g->setNormalArray(n, osg::Array::BIND_PER_VERTEX);
  g->setColorArray(c, osg::Array::BIND_PER_VERTEX);
  static_cast<osg::DrawArrays*>(g->getPrimitiveSet(0))->setCount(static_cast<GLsizei>(v->size()));
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->addDrawable(g);
  b->addChild(geode);
}

void SceneGraph::SetTrajectories(const std::vector<std::vector<Eigen::Vector3f>>& paths_W) {
  osg::Group* b = Branch(Layer::kTrajectories);
  b->removeChildren(0, b->getNumChildren());
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  for (std::size_t k = 0; k < paths_W.size(); ++k) {
    if (paths_W[k].size() < 2) continue;
    osg::ref_ptr<osg::Geometry> g = NewGeometry(GL_LINE_STRIP);
    auto* v = static_cast<osg::Vec3Array*>(g->getVertexArray());
    for (const auto& p : paths_W[k]) v->push_back(ToVec(p));
    // Truth paths in the colour of the vehicle's kind, lightened so that they stand out from its cloud.
    const bool uav = k < kinds_.size() && kinds_[k] == "uav";
    g->setColorArray(OneColour(uav ? osg::Vec4(0.55f, 0.8f, 1.0f, 1) : osg::Vec4(1.0f, 0.75f, 0.3f, 1)),
                     osg::Array::BIND_OVERALL);
    static_cast<osg::DrawArrays*>(g->getPrimitiveSet(0))->setCount(static_cast<GLsizei>(v->size()));
    geode->addDrawable(g);
  }
  b->addChild(geode);
}

void SceneGraph::SetHud(const std::string& text, int width, int height) {
  hud_camera_->setProjectionMatrixAsOrtho2D(0, width, 0, height);
  hud_camera_->setViewMatrix(osg::Matrix::identity());
  const float size = std::max(12.0f, static_cast<float>(height) / 36.0f);
  hud_text_->setCharacterSize(size);
  hud_text_->setPosition(osg::Vec3(0.6f * size, static_cast<float>(height) - 1.4f * size, 0));
  hud_text_->setText(text);
}

void SceneGraph::GetStaticBounds(Eigen::Vector3d* min_W, Eigen::Vector3d* max_W) const {
  const osg::BoundingBox& b = static_box_.valid() ? static_box_ : osg::BoundingBox(-1, -1, -1, 1, 1, 1);
  *min_W = Eigen::Vector3d(b.xMin(), b.yMin(), b.zMin());
  *max_W = Eigen::Vector3d(b.xMax(), b.yMax(), b.zMax());
}

}  // namespace marssim::render
