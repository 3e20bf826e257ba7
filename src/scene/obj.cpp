#include "scene/obj.h"

#include <fmt/format.h>
#include <tiny_obj_loader.h>

#include <map>
#include <tuple>

#include "util/error.h"

namespace prism {

TriangleMeshData read_obj(const std::filesystem::path& path) {
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.mtl_search_path = path.parent_path().string();
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(path.string(), config)) {
    std::string message = reader.Error();
    while (!message.empty() && (message.back() == '\n' || message.back() == '\r')) message.pop_back();
    for (char& c : message)
      if (c == '\n') c = ' ';
    throw InputError(fmt::format("{}: cannot read OBJ: {}", path.string(), message.empty() ? "unknown error" : message));
  }
  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  TriangleMeshData mesh;
  // OBJ indexes positions, normals and texture coordinates separately; prism's meshes index
  // vertices, so each distinct (position, normal, uv) triple becomes one vertex.
  std::map<std::tuple<int, int, int>, int> vertex_of;
  bool all_normals = true, all_uvs = true;
  for (const tinyobj::shape_t& shape : reader.GetShapes())
    for (const tinyobj::index_t& i : shape.mesh.indices) {
      all_normals = all_normals && i.normal_index >= 0;
      all_uvs = all_uvs && i.texcoord_index >= 0;
    }
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    for (const tinyobj::index_t& i : shape.mesh.indices) {
      const auto key = std::make_tuple(i.vertex_index, all_normals ? i.normal_index : -1, all_uvs ? i.texcoord_index : -1);
      auto [it, inserted] = vertex_of.try_emplace(key, int(mesh.p.size()));
      if (inserted) {
        // Indices as size_t before the arithmetic: a huge index must not overflow int.
        if (i.vertex_index < 0 || 3 * std::size_t(i.vertex_index) + 2 >= attrib.vertices.size())
          throw InputError(fmt::format("{}: vertex index {} out of range", path.string(), i.vertex_index));
        const float* v = &attrib.vertices[3 * std::size_t(i.vertex_index)];
        mesh.p.emplace_back(v[0], v[1], v[2]);
        if (all_normals) {
          if (3 * std::size_t(i.normal_index) + 2 >= attrib.normals.size())
            throw InputError(fmt::format("{}: normal index {} out of range", path.string(), i.normal_index));
          const float* n = &attrib.normals[3 * std::size_t(i.normal_index)];
          mesh.n.emplace_back(n[0], n[1], n[2]);
        }
        if (all_uvs) {
          if (2 * std::size_t(i.texcoord_index) + 1 >= attrib.texcoords.size())
            throw InputError(fmt::format("{}: texture coordinate index {} out of range", path.string(), i.texcoord_index));
          const float* t = &attrib.texcoords[2 * std::size_t(i.texcoord_index)];
          mesh.uv.push_back({t[0], t[1]});
        }
      }
      mesh.indices.push_back(it->second);
    }
  }
  if (mesh.indices.empty()) throw InputError(fmt::format("{}: the OBJ file has no faces", path.string()));
  return mesh;
}

}  // namespace prism
