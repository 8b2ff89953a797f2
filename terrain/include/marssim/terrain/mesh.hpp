#pragma once
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace marssim::terrain {

/// A triangle mesh in double precision (map coordinates need it).
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// Loads a Wavefront OBJ (v/f records; polygons are fan-triangulated) or a PLY
/// (ascii or binary_little_endian; vertex x, y, z and a face vertex index list).
/// Malformed files are an InputError naming the file and the line or element.
TriangleMesh LoadMesh(const std::string& path);
/// The same, from a stream; `name` gives the format (its extension) and names the input in messages.
TriangleMesh ReadMesh(std::istream& in, const std::string& name);

/// The mesh with every vertex mapped through X (p' = X·p).
TriangleMesh Transformed(const TriangleMesh& mesh, const Eigen::Isometry3d& X);

/// Appends `other` to `mesh`.
void Append(TriangleMesh& mesh, const TriangleMesh& other);

/// Writes a binary little-endian PLY with double vertices (CloudCompare and
/// MeshLab read it; double keeps map coordinates exact).
void WriteMeshPly(const TriangleMesh& mesh, const std::string& path);

}  // namespace marssim::terrain
