#include "marssim/terrain/mesh.hpp"

#include <cstring>
#include <fstream>
#include <sstream>

#include "marssim/core/error.hpp"

namespace marssim::terrain {
namespace {

using core::InputError;

void AddPolygon(TriangleMesh& mesh, const std::vector<long>& idx, const std::string& where) {
  if (idx.size() < 3) throw InputError(where + ": a face needs at least 3 vertices");
  for (long v : idx) {
    if (v < 0 || static_cast<std::size_t>(v) >= mesh.vertices.size()) {
      throw InputError(where + ": face refers to vertex " + std::to_string(v + 1) +
                       " of " + std::to_string(mesh.vertices.size()));
    }
  }
  for (std::size_t k = 1; k + 1 < idx.size(); ++k) {
    mesh.triangles.push_back({static_cast<std::uint32_t>(idx[0]), static_cast<std::uint32_t>(idx[k]),
                              static_cast<std::uint32_t>(idx[k + 1])});
  }
}

TriangleMesh LoadObj(const std::string& path, std::istream& in) {
  TriangleMesh mesh;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    const std::string where = path + ":" + std::to_string(line_no);
    if (tag == "v") {
      double x, y, z;
      if (!(s >> x >> y >> z)) throw InputError(where + ": expected 'v x y z'");
      mesh.vertices.emplace_back(x, y, z);
    } else if (tag == "f") {
      std::vector<long> idx;
      std::string item;
      while (s >> item) {
        long v = 0;
        try {
          v = std::stol(item.substr(0, item.find('/')));
        } catch (const std::exception&) {
          throw InputError(where + ": bad face index '" + item + "'");
        }
        idx.push_back(v > 0 ? v - 1 : static_cast<long>(mesh.vertices.size()) + v);
      }
      AddPolygon(mesh, idx, where);
    }
  }
  return mesh;
}

struct PlyProperty {
  std::string name, type, list_count_type;
};

std::size_t TypeSize(const std::string& t, const std::string& where) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  throw InputError(where + ": unknown PLY type '" + t + "'");
}

double ReadBinary(std::istream& in, const std::string& t, const std::string& where) {
  unsigned char b[8];
  const std::size_t n = TypeSize(t, where);
  if (!in.read(reinterpret_cast<char*>(b), static_cast<std::streamsize>(n))) {
    throw InputError(where + ": file ends inside the data");
  }
  auto get = [&](auto v) {
    std::memcpy(&v, b, sizeof v);
    return static_cast<double>(v);
  };
  if (t == "char" || t == "int8") return get(std::int8_t{});
  if (t == "uchar" || t == "uint8") return get(std::uint8_t{});
  if (t == "short" || t == "int16") return get(std::int16_t{});
  if (t == "ushort" || t == "uint16") return get(std::uint16_t{});
  if (t == "int" || t == "int32") return get(std::int32_t{});
  if (t == "uint" || t == "uint32") return get(std::uint32_t{});
  if (t == "float" || t == "float32") return get(float{});
  return get(double{});
}

TriangleMesh LoadPly(const std::string& path, std::istream& in) {
  std::string line;
  std::getline(in, line);
  if (line.rfind("ply", 0) != 0) throw InputError(path + ": not a PLY file");
  std::string format;
  struct Element {
    std::string name;
    std::size_t count;
    std::vector<PlyProperty> props;
  };
  std::vector<Element> elements;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "format") {
      s >> format;
    } else if (tag == "element") {
      Element e;
      if (!(s >> e.name >> e.count)) throw InputError(path + ": bad PLY element line '" + line + "'");
      elements.push_back(e);
    } else if (tag == "property") {
      if (elements.empty()) throw InputError(path + ": PLY property before any element");
      PlyProperty p;
      s >> p.type;
      if (p.type == "list") s >> p.list_count_type >> p.type;
      s >> p.name;
      elements.back().props.push_back(p);
    } else if (tag == "end_header") {
      break;
    }
  }
  if (format != "ascii" && format != "binary_little_endian") {
    throw InputError(path + ": PLY format '" + format + "' is not supported (ascii or binary_little_endian)");
  }
  const bool binary = format == "binary_little_endian";
  TriangleMesh mesh;
  for (const Element& e : elements) {
    const std::string where = path + ": element '" + e.name + "'";
    // Each row must consume input, so a claimed count ends at the end of the file.
    if (e.count > 0 && e.props.empty()) throw InputError(where + ": has rows but no properties");
    for (std::size_t k = 0; k < e.count; ++k) {
      double xyz[3] = {0, 0, 0};
      std::vector<long> face;
      std::istringstream row;
      if (!binary) {
        if (!std::getline(in, line)) throw InputError(where + ": file ends inside the data");
        row.str(line);
      }
      auto next = [&](const std::string& type) {
        if (binary) return ReadBinary(in, type, where);
        double v;
        if (!(row >> v)) throw InputError(where + ": short row " + std::to_string(k));
        return v;
      };
      for (const PlyProperty& p : e.props) {
        if (!p.list_count_type.empty()) {
          const double n = next(p.list_count_type);
          if (n < 0 || n > 1e6) throw InputError(where + ": bad list length");
          for (int q = 0; q < static_cast<int>(n); ++q) face.push_back(static_cast<long>(next(p.type)));
        } else {
          const double v = next(p.type);
          if (p.name == "x") xyz[0] = v;
          if (p.name == "y") xyz[1] = v;
          if (p.name == "z") xyz[2] = v;
        }
      }
      if (e.name == "vertex") mesh.vertices.emplace_back(xyz[0], xyz[1], xyz[2]);
      if (e.name == "face") AddPolygon(mesh, face, where);
    }
  }
  return mesh;
}

}  // namespace

TriangleMesh ReadMesh(std::istream& in, const std::string& name) {
  const auto dot = name.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : name.substr(dot + 1);
  TriangleMesh mesh;
  if (ext == "obj" || ext == "OBJ") {
    mesh = LoadObj(name, in);
  } else if (ext == "ply" || ext == "PLY") {
    mesh = LoadPly(name, in);
  } else {
    throw InputError(name + ": unknown mesh format '." + ext + "' (expected .obj or .ply)");
  }
  if (mesh.triangles.empty()) throw InputError(name + ": mesh has no faces");
  for (std::size_t k = 0; k < mesh.vertices.size(); ++k) {
    if (!mesh.vertices[k].allFinite()) {
      throw InputError(name + ": vertex " + std::to_string(k + 1) + " has a coordinate that is not finite");
    }
  }
  return mesh;
}

TriangleMesh LoadMesh(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": mesh file cannot be opened");
  return ReadMesh(in, path);
}

TriangleMesh Transformed(const TriangleMesh& mesh, const Eigen::Isometry3d& X) {
  TriangleMesh out = mesh;
  for (auto& v : out.vertices) v = X * v;
  return out;
}

void Append(TriangleMesh& mesh, const TriangleMesh& other) {
  const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), other.vertices.begin(), other.vertices.end());
  for (auto t : other.triangles) mesh.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

void WriteMeshPly(const TriangleMesh& mesh, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path + ": cannot write");
  out << "ply\nformat binary_little_endian 1.0\ncomment marssim truth meshes, map coordinates\n"
      << "element vertex " << mesh.vertices.size()
      << "\nproperty double x\nproperty double y\nproperty double z\n"
      << "element face " << mesh.triangles.size() << "\nproperty list uchar uint vertex_indices\nend_header\n";
  for (const auto& v : mesh.vertices) out.write(reinterpret_cast<const char*>(v.data()), 3 * sizeof(double));
  for (const auto& t : mesh.triangles) {
    const unsigned char three = 3;
    out.write(reinterpret_cast<const char*>(&three), 1);
    out.write(reinterpret_cast<const char*>(t.data()), 3 * sizeof(std::uint32_t));
  }
}

}  // namespace marssim::terrain
