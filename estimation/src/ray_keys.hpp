#pragma once
// The voxels a scan's beams pass through and end in, as Morton codes (private
// to the mapper, octree_update.cpp and occupancy_mapper.cpp).
#include <octomap/OcTree.h>

#include <cstdint>
#include <vector>

namespace marssim::estimation {

/// Appends (Morton << 1 | occupied) for the free voxels of every beam from
/// `origin` to points[begin, end) and the occupied end points, with the very
/// arithmetic of octomap 1.9's OccupancyOcTreeBase::computeUpdate and
/// OcTreeBaseImpl::computeRayKeys (Amanatides & Woo 1987 voxel traversal), so
/// the set of voxels is theirs. A voxel may appear more than once
/// (SortUnique merges them); a beam's voxels that equal its predecessor's at
/// the same step are skipped, which removes most repeats near the origin.
void CastRays(const octomap::OcTree& tree, const octomap::point3d& origin, const std::vector<octomap::point3d>& points,
              std::size_t begin, std::size_t end, double max_range, std::vector<std::uint64_t>* out);

/// Sorts codes ascending (LSD radix sort for long lists) and keeps one entry
/// per voxel, occupied if any entry is.
void SortUnique(std::vector<std::uint64_t>* codes);

}  // namespace marssim::estimation
