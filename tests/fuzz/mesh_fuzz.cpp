// Fuzz target for the mesh readers (OBJ and PLY, chosen by the input's first
// bytes as a file's content would be): any bytes either give a mesh whose
// triangles index its vertices and whose vertices are finite, or an InputError.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "marssim/core/error.hpp"
#include "marssim/terrain/mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  std::istringstream in(bytes);
  const std::string name = bytes.rfind("ply", 0) == 0 ? "fuzz.ply" : "fuzz.obj";
  try {
    const marssim::terrain::TriangleMesh mesh = marssim::terrain::ReadMesh(in, name);
    if (mesh.triangles.empty()) std::abort();
    for (const auto& t : mesh.triangles) {
      for (const std::uint32_t v : t) {
        if (v >= mesh.vertices.size()) std::abort();
      }
    }
    for (const auto& p : mesh.vertices) {
      if (!p.allFinite()) std::abort();
    }
  } catch (const marssim::core::InputError&) {
  }
  return 0;
}
