#include "marssim/render/terrain_node.hpp"

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/PolygonOffset>
#include <osgUtil/CullVisitor>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

#include "marssim/core/error.hpp"

namespace marssim::render {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// What every tile reads: the grid, the colour scale and the light; plus the
/// draw statistics of the current frame.
struct TerrainSource : osg::Referenced {
  TerrainSource(const terrain::HeightGrid& g, const Eigen::Vector3d& o, const TerrainStyle& s)
      : grid(g), origin_M(o), style(s) {}
  const terrain::HeightGrid& grid;
  Eigen::Vector3d origin_M;
  TerrainStyle style;
  float low = 0, high = 1;      // heights (relative to the datum) at the ends of the colour ramp
  Eigen::Vector3f sun_W;        // unit vector toward the sun
  unsigned frame = std::numeric_limits<unsigned>::max();
  TerrainDrawStats stats;
};

/// Mars ramp, dark basalt-brown to dusty tan, at u in [0, 1].
osg::Vec3f RampColour(float u) {
  static const std::array<osg::Vec3f, 3> stops{osg::Vec3f(0.30f, 0.17f, 0.10f), osg::Vec3f(0.70f, 0.43f, 0.25f),
                                               osg::Vec3f(0.95f, 0.82f, 0.62f)};
  u = std::clamp(u, 0.0f, 1.0f) * 2.0f;
  const int k = std::min(1, static_cast<int>(u));
  const float f = u - static_cast<float>(k);
  return stops[k] * (1.0f - f) + stops[k + 1] * f;
}

float HeightOr(const terrain::HeightGrid& g, int i, int j, float fallback) {
  i = std::clamp(i, 0, g.width() - 1);
  j = std::clamp(j, 0, g.height() - 1);
  return g.valid(i, j) ? g.at(i, j) : fallback;
}

/// Elevation colour times hillshade at post (i, j), with the slope taken over
/// ±stride posts so that a coarse tile is shaded like its own mesh.
osg::Vec4ub PostColour(const TerrainSource& src, int i, int j, int stride) {
  const terrain::HeightGrid& g = src.grid;
  const float z = HeightOr(g, i, j, src.low);
  const double dx = 2.0 * stride * g.georef().spacing_x_m, dy = 2.0 * stride * g.georef().spacing_y_m;
  const float dzdx = static_cast<float>((HeightOr(g, i + stride, j, z) - HeightOr(g, i - stride, j, z)) / dx);
  const float dzdy = static_cast<float>((HeightOr(g, i, j + stride, z) - HeightOr(g, i, j - stride, z)) / dy);
  const Eigen::Vector3f n = Eigen::Vector3f(-dzdx, -dzdy, 1.0f).normalized();
  const float shade = 0.3f + 0.7f * std::max(0.0f, n.dot(src.sun_W));
  const osg::Vec3f c = RampColour((z - src.low) / std::max(1e-3f, src.high - src.low)) * shade;
  auto byte = [](float v) { return static_cast<unsigned char>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); };
  return osg::Vec4ub(byte(c.x()), byte(c.y()), byte(c.z()), 255);
}

void AddTriangle(osg::DrawElementsUInt& t, unsigned a, unsigned b, unsigned c) {
  t.push_back(a);
  t.push_back(b);
  t.push_back(c);
}

/// The post indices a tile samples at `stride`: every stride-th, and always the last.
std::vector<int> Samples(int first, int last, int stride) {
  std::vector<int> s;
  for (int k = first; k < last; k += stride) s.push_back(k);
  s.push_back(last);
  return s;
}

/// One tile: posts [i0, i1] × [j0, j1], its meshes by stride, built on demand.
class TerrainTile : public osg::NodeCallback {
 public:
  TerrainTile(osg::ref_ptr<TerrainSource> src, int i0, int j0, int i1, int j1)
      : src_(std::move(src)), i0_(i0), j0_(j0), i1_(i1), j1_(j1) {
    const terrain::HeightGrid& g = src_->grid;
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        if (!g.valid(i, j)) continue;
        lo = std::min(lo, g.at(i, j));
        hi = std::max(hi, g.at(i, j));
      }
    }
    any_valid_ = lo <= hi;
    if (!any_valid_) lo = hi = 0;
    relief_ = hi - lo;
    const double oz = src_->origin_M.z() - g.datum_m();
    box_.set(static_cast<float>(g.east_m(i0) - src_->origin_M.x()), static_cast<float>(g.north_m(j0) - src_->origin_M.y()),
             static_cast<float>(lo - oz), static_cast<float>(g.east_m(i1) - src_->origin_M.x()),
             static_cast<float>(g.north_m(j1) - src_->origin_M.y()), static_cast<float>(hi - oz));
  }

  bool any_valid() const { return any_valid_; }
  osg::BoundingSphere bound() const { return osg::BoundingSphere(box_); }

  void operator()(osg::Node*, osg::NodeVisitor* nv) override {
    auto* cv = dynamic_cast<osgUtil::CullVisitor*>(nv);
    if (cv == nullptr) return;
    osg::Geode* mesh = MeshAt(ChooseStride(*cv));
    TerrainSource& s = *src_;
    const unsigned frame = nv->getFrameStamp() ? nv->getFrameStamp()->getFrameNumber() : 0;
    if (frame != s.frame) {
      s.frame = frame;
      s.stats = {};
    }
    ++s.stats.tiles_drawn;
    s.stats.triangles += triangles_[mesh];
    mesh->accept(*nv);
  }

 private:
  /// The coarsest stride whose quad edge, at the tile's nearest point to the eye, stays under the pixel budget.
  int ChooseStride(osgUtil::CullVisitor& cv) const {
    const osg::Vec3 eye = cv.getEyeLocal();
    const osg::Vec3 nearest(std::clamp(eye.x(), box_.xMin(), box_.xMax()), std::clamp(eye.y(), box_.yMin(), box_.yMax()),
                            std::clamp(eye.z(), box_.zMin(), box_.zMax()));
    const float spacing = static_cast<float>(src_->grid.georef().spacing_x_m);
    const float pixels_per_post = cv.pixelSize(nearest, spacing);
    const int max_stride = src_->style.tile_quads;
    int stride = 1;
    while (stride < max_stride && 2.0f * stride * pixels_per_post <= src_->style.max_pixels_per_quad) stride *= 2;
    return stride;
  }

  osg::Geode* MeshAt(int stride) {
    auto it = meshes_.find(stride);
    if (it == meshes_.end()) it = meshes_.emplace(stride, Build(stride)).first;
    return it->second.get();
  }

  osg::ref_ptr<osg::Geode> Build(int stride) {
    const TerrainSource& s = *src_;
    const terrain::HeightGrid& g = s.grid;
    const std::vector<int> is = Samples(i0_, i1_, stride), js = Samples(j0_, j1_, stride);
    const int nx = static_cast<int>(is.size()), ny = static_cast<int>(js.size());
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec4ubArray> c = new osg::Vec4ubArray;
    const double oz = s.origin_M.z() - g.datum_m();
    for (int b = 0; b < ny; ++b) {
      for (int a = 0; a < nx; ++a) {
        const int i = is[a], j = js[b];
        const float z = g.valid(i, j) ? static_cast<float>(g.at(i, j) - oz) : 0.0f;
        v->push_back(osg::Vec3(static_cast<float>(g.east_m(i) - s.origin_M.x()),
                               static_cast<float>(g.north_m(j) - s.origin_M.y()), z));
        c->push_back(PostColour(s, i, j, stride));
      }
    }
    osg::ref_ptr<osg::DrawElementsUInt> tris = new osg::DrawElementsUInt(GL_TRIANGLES);
    auto valid = [&](int a, int b) { return g.valid(is[a], js[b]); };
    auto index = [&](int a, int b) { return static_cast<unsigned>(b * nx + a); };
    for (int b = 0; b + 1 < ny; ++b) {
      for (int a = 0; a + 1 < nx; ++a) {
        // Each quad as two counter-clockwise triangles (seen from above); a hole post drops the triangles it touches.
        if (valid(a, b) && valid(a + 1, b) && valid(a + 1, b + 1)) {
          AddTriangle(*tris, index(a, b), index(a + 1, b), index(a + 1, b + 1));
        }
        if (valid(a, b) && valid(a + 1, b + 1) && valid(a, b + 1)) {
          AddTriangle(*tris, index(a, b), index(a + 1, b + 1), index(a, b + 1));
        }
      }
    }
    AddSkirts(stride, nx, ny, valid, index, *v, *c, *tris);
    osg::ref_ptr<osg::Geometry> geometry = new osg::Geometry;
    geometry->setUseDisplayList(false);
    geometry->setUseVertexBufferObjects(true);
    geometry->setVertexArray(v);
    geometry->setColorArray(c, osg::Array::BIND_PER_VERTEX);
    geometry->addPrimitiveSet(tris);
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(geometry);
    triangles_[geode.get()] = tris->size() / 3;
    return geode;
  }

  /// A curtain hanging from each tile edge, deeper than any crack a coarser neighbour can open.
  template <class Valid, class Index>
  void AddSkirts(int stride, int nx, int ny, const Valid& valid, const Index& index, osg::Vec3Array& v,
                 osg::Vec4ubArray& c, osg::DrawElementsUInt& tris) const {
    const float depth = relief_ + static_cast<float>(stride * src_->grid.georef().spacing_x_m);
    auto edge = [&](int a0, int b0, int da, int db, int n) {
      for (int k = 0; k + 1 < n; ++k) {
        const int a = a0 + k * da, b = b0 + k * db;
        if (!valid(a, b) || !valid(a + da, b + db)) continue;
        const unsigned top0 = index(a, b), top1 = index(a + da, b + db);
        const auto low0 = static_cast<unsigned>(v.size());
        v.push_back(v[top0] - osg::Vec3(0, 0, depth));
        v.push_back(v[top1] - osg::Vec3(0, 0, depth));
        c.push_back(c[top0]);
        c.push_back(c[top1]);
        AddTriangle(tris, top0, top1, low0 + 1);
        AddTriangle(tris, top0, low0 + 1, low0);
      }
    };
    edge(0, 0, 1, 0, nx);
    edge(0, ny - 1, 1, 0, nx);
    edge(0, 0, 0, 1, ny);
    edge(nx - 1, 0, 0, 1, ny);
  }

  osg::ref_ptr<TerrainSource> src_;
  int i0_, j0_, i1_, j1_;
  bool any_valid_ = false;
  float relief_ = 0;
  osg::BoundingBox box_;
  std::map<int, osg::ref_ptr<osg::Geode>> meshes_;
  std::map<const osg::Geode*, std::size_t> triangles_;
};

}  // namespace

osg::ref_ptr<osg::Node> MakeTerrainNode(const terrain::HeightGrid& grid, const Eigen::Vector3d& origin_M,
                                        const TerrainStyle& style) {
  if (style.tile_quads < 1 || (style.tile_quads & (style.tile_quads - 1)) != 0) {
    throw core::InputError("terrain tile_quads " + std::to_string(style.tile_quads) + ": expected a power of two");
  }
  osg::ref_ptr<TerrainSource> src = new TerrainSource(grid, origin_M, style);
  const terrain::ElevationStats stats = grid.Stats();
  src->low = static_cast<float>(stats.min_m - grid.datum_m());
  src->high = static_cast<float>(stats.max_m - grid.datum_m());
  const double az = style.sun_azimuth_deg * kPi / 180.0, el = style.sun_elevation_deg * kPi / 180.0;
  src->sun_W = Eigen::Vector3f(static_cast<float>(std::sin(az) * std::cos(el)),
                               static_cast<float>(std::cos(az) * std::cos(el)), static_cast<float>(std::sin(el)));

  osg::ref_ptr<osg::Group> root = new osg::Group;
  root->setUserData(src);
  const int q = style.tile_quads;
  for (int j0 = 0; j0 + 1 < grid.height(); j0 += q) {
    for (int i0 = 0; i0 + 1 < grid.width(); i0 += q) {
      osg::ref_ptr<TerrainTile> tile =
          new TerrainTile(src, i0, j0, std::min(i0 + q, grid.width() - 1), std::min(j0 + q, grid.height() - 1));
      if (!tile->any_valid()) continue;
      osg::ref_ptr<osg::Group> node = new osg::Group;
      node->setInitialBound(tile->bound());
      node->setCullCallback(tile);
      root->addChild(node);
    }
  }
  osg::StateSet* ss = root->getOrCreateStateSet();
  ss->setMode(GL_LIGHTING, osg::StateAttribute::OFF | osg::StateAttribute::PROTECTED);
  // Pushed back a little so points, beams and lines lying on the surface win the depth test.
  ss->setAttributeAndModes(new osg::PolygonOffset(2.0f, 8.0f));
  return root;
}

TerrainDrawStats LastTerrainDrawStats(const osg::Node& terrain_node) {
  const auto* src = dynamic_cast<const TerrainSource*>(terrain_node.getUserData());
  return src ? src->stats : TerrainDrawStats{};
}

}  // namespace marssim::render
