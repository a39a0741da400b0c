#include "scene/io/obj_loader.h"

#include <tiny_obj_loader.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_map>

namespace whitted {

namespace {

Color to_color(const tinyobj::real_t c[3]) {
  return Color(static_cast<float>(std::max(0.0, static_cast<double>(c[0]))),
               static_cast<float>(std::max(0.0, static_cast<double>(c[1]))),
               static_cast<float>(std::max(0.0, static_cast<double>(c[2]))));
}

/// MTL to the Whitted model: illum 3 and up reflect Ks, 4, 6 and 7 also refract.
Material from_mtl(const tinyobj::material_t& m) {
  Material out = default_material();
  out.name = m.name;
  out.diffuse = to_color(m.diffuse);
  Color ka = to_color(m.ambient);
  out.ambient = max_component(ka) > 0.f ? ka : out.diffuse;
  out.specular = to_color(m.specular);
  out.shininess = static_cast<float>(std::max(0.0, static_cast<double>(m.shininess)));
  if (m.illum >= 3) out.reflective = out.specular;
  if (m.illum == 4 || m.illum == 6 || m.illum == 7) {
    float d = static_cast<float>(std::clamp(static_cast<double>(m.dissolve), 0.0, 1.0));
    out.transmissive = Color(d < 1.f ? 1.f - d : 1.f);
    out.ior = m.ior > 0 ? static_cast<float>(m.ior) : 1.5f;
    out.fresnel = m.illum != 4;
  }
  return out;
}

/// tinyobjloader reads "nan", "inf" or "1e999" in a vertex as 0 or infinity
/// without a word; check every number of the v, vn and vt lines first, with a line number.
void check_vertex_numbers(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  for (size_t number = 1; std::getline(in, line); ++number) {
    size_t pos = line.find_first_not_of(" \t");
    if (pos == std::string::npos || line[pos] != 'v') continue;
    std::istringstream tokens(line.substr(pos));
    std::string keyword, token;
    tokens >> keyword;
    if (keyword != "v" && keyword != "vn" && keyword != "vt") continue;
    while (tokens >> token) {
      double value = 0;
      auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
      if (ec != std::errc() || end != token.data() + token.size() || !std::isfinite(value))
        throw InputError(path + ":" + std::to_string(number) + ": '" + token +
                         "' is not a finite number (in a '" + keyword + "' line)");
    }
  }
}

}  // namespace

void load_obj_mesh(SceneBuilder& builder, const std::string& path, const DMat4& xf,
                   std::optional<uint32_t> material) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": cannot open file");
  check_vertex_numbers(path);
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;
  config.mtl_search_path = std::filesystem::path(path).parent_path().string();
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(path, config)) {
    std::string err = reader.Error();
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    throw InputError(path + ": invalid OBJ: " + (err.empty() ? "parse failed" : err));
  }
  if (!reader.Warning().empty()) {
    std::string w = reader.Warning();
    while (!w.empty() && w.back() == '\n') w.pop_back();
    builder.scene().warnings.add(path + ": " + w);
  }
  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  const size_t nv = attrib.vertices.size() / 3;
  const size_t nn = attrib.normals.size() / 3;
  std::vector<uint32_t> mtl_ids;
  if (!material) {
    for (const tinyobj::material_t& m : reader.GetMaterials())
      mtl_ids.push_back(builder.add_material(from_mtl(m)));
  }
  const DMat3 nxf = glm::transpose(glm::inverse(DMat3(xf)));
  const bool flip = glm::determinant(DMat3(xf)) < 0;

  std::vector<glm::uvec3> faces;  // file order: primitive ids follow it (BENCH_RAYS.md)
  std::vector<uint32_t> face_material;
  std::vector<DVec3> positions, normals;
  std::unordered_map<uint64_t, uint32_t> vertex_of;  // (v, vn) -> vertex, only with normals
  const bool use_normals = nn > 0;
  // NaN or infinite coordinates would poison every box above them (NUMERICS.md H9).
  for (size_t i = 0; i < attrib.vertices.size(); ++i)
    if (!std::isfinite(attrib.vertices[i]))
      throw InputError(path + ": vertex " + std::to_string(i / 3 + 1) +
                       ": coordinate is not a finite number");
  for (size_t i = 0; i < attrib.normals.size(); ++i)
    if (!std::isfinite(attrib.normals[i]))
      throw InputError(path + ": normal " + std::to_string(i / 3 + 1) +
                       ": component is not a finite number");
  if (!use_normals) {
    positions.resize(nv);
    for (size_t i = 0; i < nv; ++i)
      positions[i] = DVec3(xf * glm::dvec4(attrib.vertices[3 * i], attrib.vertices[3 * i + 1],
                                           attrib.vertices[3 * i + 2], 1.0));
  }
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    size_t offset = 0;
    for (size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      const size_t fv = shape.mesh.num_face_vertices[f];
      if (fv != 3)
        throw InputError(path + ": shape '" + shape.name + "' face " + std::to_string(f) +
                         ": expected at least 3 vertices, got " + std::to_string(fv));
      glm::uvec3 tri;
      for (size_t k = 0; k < 3; ++k) {
        const tinyobj::index_t idx = shape.mesh.indices[offset + k];
        if (idx.vertex_index < 0 || static_cast<size_t>(idx.vertex_index) >= nv)
          throw InputError(path + ": shape '" + shape.name + "' face " + std::to_string(f) +
                           ": vertex index out of range");
        if (!use_normals) {
          tri[k] = static_cast<uint32_t>(idx.vertex_index);
          continue;
        }
        if (idx.normal_index >= 0 && static_cast<size_t>(idx.normal_index) >= nn)
          throw InputError(path + ": shape '" + shape.name + "' face " + std::to_string(f) +
                           ": normal index out of range");
        uint64_t key = (static_cast<uint64_t>(idx.vertex_index) << 32) |
                       static_cast<uint32_t>(idx.normal_index);
        auto [it, inserted] = vertex_of.try_emplace(key, static_cast<uint32_t>(positions.size()));
        if (inserted) {
          const size_t v = static_cast<size_t>(idx.vertex_index);
          positions.push_back(
              DVec3(xf * glm::dvec4(attrib.vertices[3 * v], attrib.vertices[3 * v + 1],
                                    attrib.vertices[3 * v + 2], 1.0)));
          DVec3 n(0.0);
          if (idx.normal_index >= 0) {
            const size_t ni = static_cast<size_t>(idx.normal_index);
            n = nxf * DVec3(attrib.normals[3 * ni], attrib.normals[3 * ni + 1],
                            attrib.normals[3 * ni + 2]);
          }
          normals.push_back(n);
        }
        tri[k] = it->second;
      }
      if (flip) std::swap(tri.y, tri.z);
      uint32_t m = 0;
      if (material) {
        m = *material;
      } else {
        int id = shape.mesh.material_ids.empty() ? -1 : shape.mesh.material_ids[f];
        m = id >= 0 && static_cast<size_t>(id) < mtl_ids.size() ? mtl_ids[id] : 0;
      }
      faces.push_back(tri);
      face_material.push_back(m);
      offset += fv;
    }
  }
  builder.add_mesh(positions, faces, normals, face_material);
}

}  // namespace whitted
