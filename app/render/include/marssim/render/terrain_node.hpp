#pragma once
#include <Eigen/Core>
#include <osg/Node>
#include <osg/ref_ptr>

#include "marssim/terrain/height_grid.hpp"

namespace marssim::render {

struct TerrainStyle {
  int tile_quads = 128;             // posts per tile side, minus one; a power of two
  double max_pixels_per_quad = 4.0;  // a tile takes the coarsest stride whose quads stay under this on screen
  double sun_azimuth_deg = 315.0;   // hillshade light: from north toward east (315 = north-west, cartographic)
  double sun_elevation_deg = 45.0;
};

/// The terrain as a chunked level-of-detail mesh (Ulrich 2002, "Rendering
/// massive terrains using chunked LOD"): square tiles, each drawn at the coarsest
/// power-of-two post stride whose quads stay under `max_pixels_per_quad` on screen
/// (picked per tile in every cull traversal), with skirts that hide the cracks
/// between neighbours at different strides. A tile's mesh at a stride is built
/// on first use and kept, so a 4096² DEM costs only what the view needs.
/// Colour is elevation (a Mars ramp) times a hillshade (Horn's normal, Lambert's
/// law for the sun), baked into vertex colours so no light is needed.
/// Vertices are in W (local ENU at origin_M). `grid` must outlive the node.
osg::ref_ptr<osg::Node> MakeTerrainNode(const terrain::HeightGrid& grid, const Eigen::Vector3d& origin_M,
                                        const TerrainStyle& style = {});

/// Mesh statistics of what the last cull traversal drew, for benchmarks.
struct TerrainDrawStats {
  std::size_t tiles_drawn = 0;
  std::size_t triangles = 0;
};
TerrainDrawStats LastTerrainDrawStats(const osg::Node& terrain_node);

}  // namespace marssim::render
