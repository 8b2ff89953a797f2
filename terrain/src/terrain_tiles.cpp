#include "terrain_tiles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "marssim/core/error.hpp"
#include "marssim/core/parallel.hpp"

namespace marssim::terrain {

void ThrowIfEmbreeError(RTCDevice device, const char* what) {
  const RTCError err = rtcGetDeviceError(device);
  if (err != RTC_ERROR_NONE) {
    throw core::InputError(std::string("Embree failed to ") + what + " (error " +
                           std::to_string(static_cast<int>(err)) + ")");
  }
}

struct TerrainTiles::Tile {
  HeightGrid::Tile window{};
  bool holed = false;           // has no-data posts: triangles over its valid cells only
  double origin_N[2] = {0, 0};  // the south-west post's north and east in N
  RTCBounds bounds_N{};
  std::once_flag once;
  RTCScene scene = nullptr;
};

namespace {

/// Widens [lo, hi] by more than float rounding of the vertices, so no hit is culled.
void Pad(float& lo, float& hi) {
  const float pad = 1e-3f + 1e-6f * std::max(std::abs(lo), std::abs(hi));
  lo -= pad;
  hi += pad;
}

}  // namespace

TerrainTiles::TerrainTiles(RTCDevice device, const HeightGrid& grid, const core::MapFrame& frame)
    : device_(device), grid_(grid), frame_(frame) {
  const std::vector<HeightGrid::Tile> windows = grid.Tiles(kTileCells);
  count_ = windows.size();
  tiles_ = std::make_unique<Tile[]>(count_);
  const Eigen::Vector3d& o = frame.origin_M();
  for (std::size_t k = 0; k < count_; ++k) {
    Tile& t = tiles_[k];
    t.window = windows[k];
    t.holed = t.window.nodata > 0;
    const float lo = t.window.min_h, hi = t.window.max_h;
    t.origin_N[0] = grid.north_m(t.window.j0) - o.y();
    t.origin_N[1] = grid.east_m(t.window.i0) - o.x();
    // N is north, east, down: the highest post is the smallest z.
    float x0 = static_cast<float>(t.origin_N[0]);
    float x1 = static_cast<float>(grid.north_m(t.window.j0 + t.window.posts_y - 1) - o.y());
    float y0 = static_cast<float>(t.origin_N[1]);
    float y1 = static_cast<float>(grid.east_m(t.window.i0 + t.window.posts_x - 1) - o.x());
    float z0 = static_cast<float>(-(grid.datum_m() + hi - o.z()));
    float z1 = static_cast<float>(-(grid.datum_m() + lo - o.z()));
    if (!(lo <= hi)) z0 = z1 = std::numeric_limits<float>::quiet_NaN();  // no valid post: never hit
    Pad(x0, x1);
    Pad(y0, y1);
    Pad(z0, z1);
    t.bounds_N = {x0, y0, z0, 0.0f, x1, y1, z1, 0.0f};
  }
}

TerrainTiles::~TerrainTiles() {
  for (std::size_t k = 0; k < count_; ++k) {
    if (tiles_[k].scene) rtcReleaseScene(tiles_[k].scene);
  }
}

void TerrainTiles::AttachTo(RTCScene scene, unsigned geom_id) {
  geom_id_ = geom_id;
  RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(geom, static_cast<unsigned>(count_));
  rtcSetGeometryUserData(geom, this);
  rtcSetGeometryBoundsFunction(geom, &TerrainTiles::Bounds, this);
  rtcSetGeometryIntersectFunction(geom, &TerrainTiles::Intersect);
  rtcCommitGeometry(geom);
  rtcAttachGeometryByID(scene, geom, geom_id);
  rtcReleaseGeometry(geom);
  ThrowIfEmbreeError(device_, "attach the terrain tiles");
}

void TerrainTiles::BuildAll() {
  core::ParallelFor(count_, [&](std::size_t k) { Built(tiles_[k]); });
  ThrowIfBuildFailed();
}

void TerrainTiles::ThrowIfBuildFailed() const {
  const std::lock_guard<std::mutex> lock(failure_mutex_);
  if (!failure_.empty()) throw core::InputError(failure_);
}

void TerrainTiles::Bounds(const RTCBoundsFunctionArguments* args) {
  const auto* self = static_cast<const TerrainTiles*>(args->geometryUserPtr);
  *args->bounds_o = self->tiles_[args->primID].bounds_N;
}

RTCScene TerrainTiles::Built(Tile& tile) {
  std::call_once(tile.once, [&] {
    try {
      tile.scene = BuildScene(tile);
      built_.fetch_add(1);
    } catch (const std::exception& e) {
      const std::lock_guard<std::mutex> lock(failure_mutex_);
      if (failure_.empty()) failure_ = e.what();
    }
  });
  return tile.scene;
}

RTCScene TerrainTiles::BuildScene(const Tile& t) const {
  const HeightGrid::Tile& w = t.window;
  RTCScene scene = rtcNewScene(device_);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_MEDIUM);
  rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_COMPACT);
  RTCGeometry geom = rtcNewGeometry(device_, t.holed ? RTC_GEOMETRY_TYPE_TRIANGLE : RTC_GEOMETRY_TYPE_GRID);
  const std::size_t n = static_cast<std::size_t>(w.posts_x) * static_cast<std::size_t>(w.posts_y);
  auto* v = static_cast<float*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), n));
  if (!v) {
    rtcReleaseGeometry(geom);
    rtcReleaseScene(scene);
    ThrowIfEmbreeError(device_, "allocate a terrain tile");
  }
  const Eigen::Vector3d& o = frame_.origin_M();
  for (int j = 0; j < w.posts_y; ++j) {
    for (int i = 0; i < w.posts_x; ++i) {
      float* p = v + 3 * (static_cast<std::size_t>(j) * w.posts_x + i);
      const float z = grid_.at(w.i0 + i, w.j0 + j);
      const float height = z == z ? z : 0.0f;  // holes: never referenced
      p[0] = static_cast<float>(grid_.north_m(w.j0 + j) - grid_.north_m(w.j0));  // tile-local north
      p[1] = static_cast<float>(grid_.east_m(w.i0 + i) - grid_.east_m(w.i0));    // tile-local east
      p[2] = static_cast<float>(-(grid_.datum_m() + height - o.z()));             // N down
    }
  }
  if (!t.holed) {
    auto* g = static_cast<RTCGrid*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_GRID, 0, RTC_FORMAT_GRID, sizeof(RTCGrid), 1));
    *g = {0, static_cast<unsigned>(w.posts_x), static_cast<unsigned short>(w.posts_x),
          static_cast<unsigned short>(w.posts_y)};
  } else {
    std::vector<unsigned> triangles;  // index triples
    auto id = [&w](int i, int j) { return static_cast<unsigned>(j * w.posts_x + i); };
    auto valid = [&](int i, int j) { return grid_.valid(w.i0 + i, w.j0 + j); };
    for (int j = 0; j + 1 < w.posts_y; ++j) {
      for (int i = 0; i + 1 < w.posts_x; ++i) {
        if (!(valid(i, j) && valid(i + 1, j) && valid(i, j + 1) && valid(i + 1, j + 1))) continue;
        // Same split as the grid: diagonal (i+1, j)–(i, j+1).
        triangles.insert(triangles.end(), {id(i, j), id(i + 1, j), id(i, j + 1)});
        triangles.insert(triangles.end(), {id(i + 1, j + 1), id(i, j + 1), id(i + 1, j)});
      }
    }
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles.size() / 3));
    if (idx) std::copy(triangles.begin(), triangles.end(), idx);
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene);
  if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) {
    rtcReleaseScene(scene);
    throw core::InputError("Embree failed to build the terrain tile at posts (" + std::to_string(w.i0) + ", " +
                           std::to_string(w.j0) + ")");
  }
  return scene;
}

void TerrainTiles::Intersect(const RTCIntersectFunctionNArguments* args) {
  auto* self = static_cast<TerrainTiles*>(args->geometryUserPtr);
  Tile& tile = self->tiles_[args->primID];
  const RTCScene scene = self->Built(tile);
  if (!scene) return;
  const unsigned n = args->N;
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, n);
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, n);
  // The packet, moved into the tile's frame: t, directions and normals are unchanged.
  alignas(64) RTCRayHit16 local;
  alignas(64) int valid[16];
  for (unsigned k = 0; k < 16; ++k) {
    const unsigned r = k < n ? k : 0;
    valid[k] = k < n && args->valid[k] != 0 ? -1 : 0;
    local.ray.org_x[k] = static_cast<float>(RTCRayN_org_x(ray, n, r) - tile.origin_N[0]);
    local.ray.org_y[k] = static_cast<float>(RTCRayN_org_y(ray, n, r) - tile.origin_N[1]);
    local.ray.org_z[k] = RTCRayN_org_z(ray, n, r);
    local.ray.dir_x[k] = RTCRayN_dir_x(ray, n, r);
    local.ray.dir_y[k] = RTCRayN_dir_y(ray, n, r);
    local.ray.dir_z[k] = RTCRayN_dir_z(ray, n, r);
    local.ray.tnear[k] = RTCRayN_tnear(ray, n, r);
    local.ray.tfar[k] = RTCRayN_tfar(ray, n, r);
    local.ray.time[k] = 0.0f;
    local.ray.mask[k] = 0xFFFFFFFFu;
    local.ray.id[k] = k;
    local.ray.flags[k] = 0;
    local.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    local.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = args->context->flags;
  rtcIntersect16(valid, scene, &context, &local);
  const unsigned surface = self->geom_id_ + (tile.holed ? 1u : 0u);
  for (unsigned k = 0; k < n; ++k) {
    if (!valid[k] || local.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
    RTCRayN_tfar(ray, n, k) = local.ray.tfar[k];
    RTCHitN_Ng_x(hit, n, k) = local.hit.Ng_x[k];
    RTCHitN_Ng_y(hit, n, k) = local.hit.Ng_y[k];
    RTCHitN_Ng_z(hit, n, k) = local.hit.Ng_z[k];
    RTCHitN_u(hit, n, k) = local.hit.u[k];
    RTCHitN_v(hit, n, k) = local.hit.v[k];
    RTCHitN_primID(hit, n, k) = args->primID;
    RTCHitN_geomID(hit, n, k) = surface;
    RTCHitN_instID(hit, n, k, 0) = RTC_INVALID_GEOMETRY_ID;
  }
}

}  // namespace marssim::terrain
