#include "marssim/terrain/ray_scene.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "marssim/core/error.hpp"
#include "marssim/core/parallel.hpp"

namespace marssim::terrain {
namespace {

constexpr int kTileCells = 256;  // grid primitive size: 257 x 257 vertices

void ThrowIfDeviceError(RTCDevice device, const char* what) {
  const RTCError err = rtcGetDeviceError(device);
  if (err != RTC_ERROR_NONE) {
    throw core::InputError(std::string("Embree failed to ") + what + " (error " +
                           std::to_string(static_cast<int>(err)) + ")");
  }
}

}  // namespace

void RayBatch::Resize(std::size_t n) {
  for (auto* v : {&ox, &oy, &oz, &dx, &dy, &dz, &t_max, &t_hit, &nx, &ny, &nz}) v->resize(n);
  surface.resize(n);
}

RayScene::RayScene(const HeightGrid& grid, const core::MapFrame& frame,
                   const std::vector<TriangleMesh>& meshes_M)
    : frame_(frame) {
  device_ = rtcNewDevice(nullptr);
  if (!device_) throw core::InputError("Embree device could not be created");
  scene_ = rtcNewScene(device_);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_MEDIUM);
  AddTerrain(grid);
  for (std::size_t k = 0; k < meshes_M.size(); ++k) {
    AddMesh(meshes_M[k], kFirstMeshSurface + static_cast<std::uint32_t>(k));
  }
  rtcCommitScene(scene_);
  ThrowIfDeviceError(device_, "build the ray scene");
}

RayScene::~RayScene() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

void RayScene::AddTerrain(const HeightGrid& grid) {
  const int w = grid.width(), h = grid.height();
  const std::size_t n = static_cast<std::size_t>(w) * h;
  // +1 vertex: Embree reads vertices with 16-byte loads.
  RTCBuffer vertices = rtcNewBuffer(device_, (n + 1) * 3 * sizeof(float));
  ThrowIfDeviceError(device_, "allocate the terrain vertex buffer");
  auto* v = static_cast<float*>(rtcGetBufferData(vertices));
  const Eigen::Vector3d& o = frame_.origin_M();
  // Rows in parallel: each vertex depends on its post alone, and first touching
  // the buffer's pages (gigabytes on a HiRISE-size DTM) is half the cost.
  core::ParallelFor(static_cast<std::size_t>(h), [&](std::size_t row) {
    const int j = static_cast<int>(row);
    const double north = grid.north_m(j) - o.y();
    for (int i = 0; i < w; ++i) {
      float* p = v + 3 * (static_cast<std::size_t>(j) * w + i);
      const float height = grid.valid(i, j) ? grid.at(i, j) : 0.0f;  // holes are never referenced
      p[0] = static_cast<float>(north);  // N: north, east, down
      p[1] = static_cast<float>(grid.east_m(i) - o.x());
      p[2] = static_cast<float>(-(grid.datum_m() + height - o.z()));
    }
  });
  std::vector<RTCGrid> tiles;
  std::vector<unsigned> holed_triangles;  // index triples
  auto id = [w](int i, int j) { return static_cast<unsigned>(j * w + i); };
  for (int j0 = 0; j0 < h - 1; j0 += kTileCells) {
    for (int i0 = 0; i0 < w - 1; i0 += kTileCells) {
      const int i1 = std::min(i0 + kTileCells, w - 1), j1 = std::min(j0 + kTileCells, h - 1);
      bool has_hole = false;
      for (int j = j0; j <= j1 && !has_hole; ++j)
        for (int i = i0; i <= i1 && !has_hole; ++i) has_hole = !grid.valid(i, j);
      if (!has_hole) {
        tiles.push_back({id(i0, j0), static_cast<unsigned>(w), static_cast<unsigned short>(i1 - i0 + 1),
                         static_cast<unsigned short>(j1 - j0 + 1)});
        continue;
      }
      for (int j = j0; j < j1; ++j) {
        for (int i = i0; i < i1; ++i) {
          if (!(grid.valid(i, j) && grid.valid(i + 1, j) && grid.valid(i, j + 1) && grid.valid(i + 1, j + 1)))
            continue;
          // Same split as the grid: diagonal (i+1, j)–(i, j+1).
          holed_triangles.insert(holed_triangles.end(), {id(i, j), id(i + 1, j), id(i, j + 1)});
          holed_triangles.insert(holed_triangles.end(), {id(i + 1, j + 1), id(i, j + 1), id(i + 1, j)});
        }
      }
    }
  }
  if (!tiles.empty()) {
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_GRID);
    rtcSetGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, vertices, 0,
                         3 * sizeof(float), n);
    auto* g = static_cast<RTCGrid*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_GRID, 0,
                                                            RTC_FORMAT_GRID, sizeof(RTCGrid), tiles.size()));
    std::copy(tiles.begin(), tiles.end(), g);
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(scene_, geom, kTerrainSurface);
    rtcReleaseGeometry(geom);
  }
  if (!holed_triangles.empty()) {
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, vertices, 0,
                         3 * sizeof(float), n);
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), holed_triangles.size() / 3));
    std::copy(holed_triangles.begin(), holed_triangles.end(), idx);
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(scene_, geom, kTerrainSurface + 1);
    rtcReleaseGeometry(geom);
  }
  rtcReleaseBuffer(vertices);
  ThrowIfDeviceError(device_, "build the terrain geometry");
}

void RayScene::AddMesh(const TriangleMesh& mesh_M, std::uint32_t surface) {
  RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh_M.vertices.size()));
  for (std::size_t k = 0; k < mesh_M.vertices.size(); ++k) {
    const Eigen::Vector3d p_N = frame_.ToNav(mesh_M.vertices[k]);
    for (int c = 0; c < 3; ++c) v[3 * k + c] = static_cast<float>(p_N[c]);
  }
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), mesh_M.triangles.size()));
  for (std::size_t k = 0; k < mesh_M.triangles.size(); ++k) {
    for (int c = 0; c < 3; ++c) idx[3 * k + c] = mesh_M.triangles[k][c];
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometryByID(scene_, geom, surface);
  rtcReleaseGeometry(geom);
  ThrowIfDeviceError(device_, "build a mesh geometry");
}

void RayScene::Cast(RayBatch& rays) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  const std::size_t n = rays.size();
  alignas(64) RTCRayHit16 packet;
  alignas(64) int valid[16];
  for (std::size_t base = 0; base < n; base += 16) {
    const std::size_t count = std::min<std::size_t>(16, n - base);
    for (std::size_t k = 0; k < 16; ++k) {
      const std::size_t r = base + std::min(k, count - 1);
      valid[k] = k < count ? -1 : 0;
      packet.ray.org_x[k] = rays.ox[r];
      packet.ray.org_y[k] = rays.oy[r];
      packet.ray.org_z[k] = rays.oz[r];
      packet.ray.dir_x[k] = rays.dx[r];
      packet.ray.dir_y[k] = rays.dy[r];
      packet.ray.dir_z[k] = rays.dz[r];
      packet.ray.tnear[k] = 0.0f;
      packet.ray.tfar[k] = rays.t_max[r];
      packet.ray.time[k] = 0.0f;
      packet.ray.mask[k] = 0xFFFFFFFFu;
      packet.ray.id[k] = static_cast<unsigned>(k);
      packet.ray.flags[k] = 0;
      packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, scene_, &context, &packet);
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t r = base + k;
      const unsigned geom = packet.hit.geomID[k];
      rays.surface[r] = geom;
      if (geom == RTC_INVALID_GEOMETRY_ID) {
        rays.t_hit[r] = std::numeric_limits<float>::infinity();
        rays.nx[r] = rays.ny[r] = rays.nz[r] = 0.0f;
        continue;
      }
      rays.t_hit[r] = packet.ray.tfar[k];
      const float gx = packet.hit.Ng_x[k], gy = packet.hit.Ng_y[k], gz = packet.hit.Ng_z[k];
      const float inv = 1.0f / std::sqrt(gx * gx + gy * gy + gz * gz);
      rays.nx[r] = gx * inv;
      rays.ny[r] = gy * inv;
      rays.nz[r] = gz * inv;
    }
  }
}

}  // namespace marssim::terrain
