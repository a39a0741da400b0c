#include "scene/io/obj_loader.h"

#include "scene/io/load.h"
#include "scene/polygon.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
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

/// An istream over bytes already read (tinyobjloader reads streams), without a copy.
class MemoryStream : private std::streambuf, public std::istream {
 public:
  explicit MemoryStream(std::string& bytes) : std::istream(static_cast<std::streambuf*>(this)) {
    setg(bytes.data(), bytes.data(), bytes.data() + bytes.size());
  }
};

/// MTL to the Whitted model: illum 3 and up reflect Ks, 4, 6 and 7 also refract.
/// tinyobjloader's MaterialFileReader, except that only a regular file is
/// opened: an `mtllib` naming a device (../dev/zero) would be read forever.
class RegularMtlReader : public tinyobj::MaterialReader {
 public:
  RegularMtlReader(std::filesystem::path dir, SceneBuilder& b) : dir_(std::move(dir)), b_(b) {}
  bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* names, std::string* warning,
                  std::string* error) override {
    const std::string file = (dir_ / name).string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec) || file.find('\0') != std::string::npos) {
      missing.push_back(file);
      return false;
    }
    std::string text = b_.read_input(file);  // a file beyond file-mb is an error
    MemoryStream in(text);
    tinyobj::LoadMtl(names, materials, &in, warning, error);
    return true;
  }

  std::vector<std::string> missing;  ///< mtllib files that could not be opened

 private:
  std::filesystem::path dir_;
  SceneBuilder& b_;
};

Material from_mtl(const tinyobj::material_t& m) {
  Material out = default_material();
  out.name = m.name;
  out.diffuse = to_color(m.diffuse);
  Color ka = to_color(m.ambient);
  out.ambient = max_component(ka) > 0.f ? ka : out.diffuse;
  out.specular = to_color(m.specular);
  out.shininess = static_cast<float>(std::max(0.0, static_cast<double>(m.shininess)));
  if (m.illum >= 3) out.reflective = out.specular;
  const float d = static_cast<float>(std::clamp(static_cast<double>(m.dissolve), 0.0, 1.0));
  if (m.illum == 4 || m.illum == 6 || m.illum == 7) {
    out.transmissive = Color(d < 1.f ? 1.f - d : 1.f);
    out.ior = m.ior > 0 ? static_cast<float>(m.ior) : 1.5f;
    out.fresnel = m.illum != 4;
  } else if (d < 1.f) {
    // Dissolve on an opaque model: coverage, the rest of the light passing straight on.
    out.alpha_mode = AlphaMode::kBlend;
    out.alpha = d;
  }
  out.emission = to_color(m.emission);
  return out;
}

/// tinyobjloader reads "nan", "inf" or "1e999" in a vertex as 0 or infinity
/// without a word; check every number of the v, vn and vt lines first, with a line number.
/// Face, line and point indices must fit 32 bits: tinyobjloader's parser
/// wraps 4294967299 to 3 silently.
void check_indices(const std::string& path, size_t number, const char* k, const char* eol) {
  while (k < eol) {
    if (*k < '0' || *k > '9') {
      ++k;
      continue;
    }
    const char* t = k;
    while (k < eol && *k >= '0' && *k <= '9') ++k;
    if (k - t > 10 || (k - t == 10 && std::string_view(t, 10) > "2147483647"))
      throw InputError(path + ":" + std::to_string(number) + ": index '" + std::string(t, k) +
                       "' does not fit 32 bits (at most 2147483647)");
  }
}

void check_numbers(const std::string& path, const std::string& text) {
  // One pass over the bytes (a stream and a string per token took 0.4 s on a
  // 1M-triangle file, longer than tinyobjloader's own parse).
  const char* p = text.data();
  const char* const end = p + text.size();
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
  for (size_t number = 1; p < end; ++number) {
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
    if (!eol) eol = end;
    const char* q = p;
    p = eol + 1;
    while (q < eol && blank(*q)) ++q;
    if (q == eol || (*q != 'v' && *q != 'f' && *q != 'l' && *q != 'p')) continue;
    const char* k = q;
    while (k < eol && !blank(*k)) ++k;
    const std::string_view keyword(q, static_cast<size_t>(k - q));
    if (keyword == "f" || keyword == "l" || keyword == "p") {
      check_indices(path, number, k, eol);
      continue;
    }
    if (keyword != "v" && keyword != "vn" && keyword != "vt") continue;
    for (;;) {
      while (k < eol && blank(*k)) ++k;
      if (k == eol) break;
      const char* t = k;
      while (k < eol && !blank(*k)) ++k;
      double value = 0;
      auto [stop, ec] = std::from_chars(t, k, value);
      if (ec != std::errc() || stop != k || !std::isfinite(value))
        throw InputError(path + ":" + std::to_string(number) + ": '" + std::string(t, k) +
                         "' is not a finite number (in a '" + std::string(keyword) + "' line)");
    }
  }
}

/// An MTL texture map (map_Kd, map_Ke, map_d, map_Bump) with its -s (scale),
/// -o (offset) and -clamp options; nullopt, with one warning, when the file is missing.
std::optional<Texture> texture_map(const std::string& texname, const tinyobj::texture_option_t& o,
                                   const char* keyword, const tinyobj::material_t& m,
                                   const std::string& dir, const std::string& obj,
                                   Warnings& warnings) {
  Texture t;
  std::string name = texname;
  std::replace(name.begin(), name.end(), '\\', '/');  // files written on Windows
  t.file = (std::filesystem::path(dir) / name).lexically_normal().string();
  t.referenced_by = obj + " material '" + m.name + "' " + keyword;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(t.file, ec)) {
    warnings.add(obj + ": material '" + m.name + "': " + keyword + " '" + t.file +
                 "' does not exist; drawn without it" +
                 (std::string(keyword) == "map_Kd" ? " in placeholder magenta" : ""));
    return std::nullopt;
  }
  if (o.clamp) t.wrap_s = t.wrap_t = TextureWrap::kClamp;
  const float su = static_cast<float>(o.scale[0]), sv = static_cast<float>(o.scale[1]);
  const float ou = static_cast<float>(o.origin_offset[0]),
              ov = static_cast<float>(o.origin_offset[1]);
  if (std::isfinite(su + sv + ou + ov)) t.uv_matrix = uv_transform_matrix({ou, ov}, 0.f, {su, sv});
  return t;
}

/// The textures of an MTL material: map_Kd multiplies the diffuse colour,
/// map_Ke the emission, map_d (first channel) cuts out where it is below 0.5,
/// and map_Bump (a height map) is named in a warning: only normal maps are used.
/// Returns whether any texture reads texture coordinates.
bool add_mtl_textures(SceneBuilder& builder, const tinyobj::material_t& m, const std::string& dir,
                      const std::string& obj, Material& mat) {
  Warnings& w = builder.scene().warnings;
  bool any = false;
  if (!m.diffuse_texname.empty()) {
    if (auto t = texture_map(m.diffuse_texname, m.diffuse_texopt, "map_Kd", m, dir, obj, w)) {
      mat.diffuse_texture = static_cast<int32_t>(builder.add_texture(std::move(*t)));
      any = true;
    } else {
      mat.diffuse = mat.ambient = Color(1.f, 0.f, 1.f);  // as Blender shows a missing image
    }
  }
  if (!m.emissive_texname.empty()) {
    if (auto t = texture_map(m.emissive_texname, m.emissive_texopt, "map_Ke", m, dir, obj, w)) {
      mat.emission_texture = static_cast<int32_t>(builder.add_texture(std::move(*t)));
      if (!mat.is_emissive()) mat.emission = Color(1.f);  // map_Ke without Ke: the map itself
      any = true;
    }
  }
  if (!m.alpha_texname.empty()) {
    if (auto t = texture_map(m.alpha_texname, m.alpha_texopt, "map_d", m, dir, obj, w)) {
      t->srgb = false;  // coverage is data
      mat.alpha_texture = static_cast<int32_t>(builder.add_texture(std::move(*t)));
      mat.alpha_mode = AlphaMode::kMask;
      mat.alpha_cutoff = 0.5f;
      any = true;
    }
  }
  if (!m.bump_texname.empty())
    w.add(obj + ": material '" + m.name +
          "': map_Bump (a height map) is not used; give a normal map in a glTF or JSON scene");
  return any;
}

}  // namespace

void load_obj_mesh(SceneBuilder& builder, const std::string& path, const DMat4& xf,
                   std::optional<uint32_t> material) {
  std::string text = builder.read_input(path);
  check_numbers(path, text);
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warning, error;
  {
    MemoryStream in(text);
    RegularMtlReader mtl(std::filesystem::path(path).parent_path(), builder);
    // Polygons are triangulated here (ear clipping), not by tinyobjloader's fan.
    if (!in || !tinyobj::LoadObj(&attrib, &shapes, &materials, &warning, &error, &in, &mtl,
                                 /*triangulate=*/false, /*default_vcols_fallback=*/false)) {
      while (!error.empty() && (error.back() == '\n' || error.back() == '\r')) error.pop_back();
      throw InputError(path + ": invalid OBJ: " + (error.empty() ? "parse failed" : error));
    }
    for (const std::string& f : mtl.missing)
      builder.scene().warnings.add(
          path + ": mtllib '" + f +
          "' not found or not a regular file; its materials are the default grey");
    if (!mtl.missing.empty()) {
      // tinyobjloader's own lines about the same files say it again, less clearly.
      std::string kept, line;
      std::istringstream lines(warning);
      while (std::getline(lines, line))
        if (line.find("aterial") == std::string::npos) kept += line + "\n";
      warning = kept;
    }
  }
  if (!warning.empty()) {
    std::string w = warning;
    while (!w.empty() && w.back() == '\n') w.pop_back();
    // tinyobjloader drops a face of fewer than 3 vertices with a warning;
    // DESIGN.md 4.4 makes it an error.
    if (w.find("Degenerated face") != std::string::npos)
      throw InputError(path + ": a face with fewer than 3 vertices (expected 3 or more)");
    builder.scene().warnings.add(path + ": " + w);
  }
  const size_t nv = attrib.vertices.size() / 3;
  const size_t nn = attrib.normals.size() / 3;
  std::vector<uint32_t> mtl_ids;
  bool textured = false;
  if (!material) {
    const std::string dir = std::filesystem::path(path).parent_path().string();
    for (const tinyobj::material_t& m : materials) {
      Material mat = from_mtl(m);
      textured = add_mtl_textures(builder, m, dir, path, mat) || textured;
      mtl_ids.push_back(builder.add_material(std::move(mat)));
    }
  }
  const size_t nt = attrib.texcoords.size() / 2;
  const bool use_uvs = textured && nt > 0;
  const DMat3 nxf = glm::transpose(glm::inverse(DMat3(xf)));
  const bool flip = glm::determinant(DMat3(xf)) < 0;

  std::vector<glm::uvec3> faces;  // file order: primitive ids follow it (BENCH_RAYS.md)
  std::vector<uint32_t> face_material;
  std::vector<DVec3> positions, normals;
  std::vector<Vec2> uvs;
  struct Corner {
    int v, n, t;
    bool operator==(const Corner&) const = default;
  };
  struct CornerHash {
    size_t operator()(const Corner& c) const {
      uint64_t h = static_cast<uint32_t>(c.v);
      h = h * 0x9E3779B97F4A7C15ull ^ static_cast<uint32_t>(c.n);
      h = h * 0x9E3779B97F4A7C15ull ^ static_cast<uint32_t>(c.t);
      return static_cast<size_t>(h ^ (h >> 29));
    }
  };
  // (v, vn, vt) -> vertex, only when normals or texture coordinates split vertices.
  std::unordered_map<Corner, uint32_t, CornerHash> vertex_of;
  const bool use_normals = nn > 0;
  const bool split = use_normals || use_uvs;
  // NaN or infinite coordinates would poison every box above them (NUMERICS.md H9).
  for (size_t i = 0; i < attrib.vertices.size(); ++i)
    if (!std::isfinite(attrib.vertices[i]))
      throw InputError(path + ": vertex " + std::to_string(i / 3 + 1) +
                       ": coordinate is not a finite number");
  for (size_t i = 0; i < attrib.normals.size(); ++i)
    if (!std::isfinite(attrib.normals[i]))
      throw InputError(path + ": normal " + std::to_string(i / 3 + 1) +
                       ": component is not a finite number");
  if (!split) {
    positions.resize(nv);
    for (size_t i = 0; i < nv; ++i)
      positions[i] = DVec3(xf * glm::dvec4(attrib.vertices[3 * i], attrib.vertices[3 * i + 1],
                                           attrib.vertices[3 * i + 2], 1.0));
  }
  std::vector<uint32_t> corner;
  std::vector<DVec3> corner_pos;
  std::vector<glm::uvec3> local;
  size_t triangles = 0;
  for (const tinyobj::shape_t& shape : shapes)
    for (const unsigned int fv : shape.mesh.num_face_vertices) triangles += fv >= 3 ? fv - 2 : 0;
  faces.reserve(triangles);
  face_material.reserve(triangles);
  if (split) positions.reserve(nv);
  for (const tinyobj::shape_t& shape : shapes) {
    size_t offset = 0;
    for (size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      const size_t fv = shape.mesh.num_face_vertices[f];
      if (fv < 3)
        throw InputError(path + ": shape '" + shape.name + "' face " + std::to_string(f) +
                         ": expected at least 3 vertices, got " + std::to_string(fv));
      if (offset + fv > shape.mesh.indices.size())
        throw InputError(path + ": shape '" + shape.name + "' face " + std::to_string(f) +
                         ": more corners than indices");
      corner.resize(fv);
      for (size_t k = 0; k < fv; ++k) {
        const tinyobj::index_t idx = shape.mesh.indices[offset + k];
        if (idx.vertex_index < 0 || static_cast<size_t>(idx.vertex_index) >= nv)
          throw InputError(path + ": shape '" + shape.name + "' face " + std::to_string(f) +
                           ": vertex index out of range");
        if (!split) {
          corner[k] = static_cast<uint32_t>(idx.vertex_index);
          continue;
        }
        if (idx.normal_index >= 0 && static_cast<size_t>(idx.normal_index) >= nn)
          throw InputError(path + ": shape '" + shape.name + "' face " + std::to_string(f) +
                           ": normal index out of range");
        if (idx.texcoord_index >= 0 && static_cast<size_t>(idx.texcoord_index) >= nt)
          throw InputError(path + ": shape '" + shape.name + "' face " + std::to_string(f) +
                           ": texture coordinate index out of range");
        const Corner key{idx.vertex_index, use_normals ? idx.normal_index : -1,
                         use_uvs ? idx.texcoord_index : -1};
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
          if (use_normals) normals.push_back(n);
          if (use_uvs) {
            Vec2 uv(0.f);
            if (idx.texcoord_index >= 0) {
              const size_t ti = static_cast<size_t>(idx.texcoord_index);
              uv = Vec2(static_cast<float>(attrib.texcoords[2 * ti]),
                        static_cast<float>(attrib.texcoords[2 * ti + 1]));
            }
            uvs.push_back(uv);
          }
        }
        corner[k] = it->second;
      }
      uint32_t m = 0;
      if (material) {
        m = *material;
      } else {
        int id = shape.mesh.material_ids.empty() ? -1 : shape.mesh.material_ids[f];
        m = id >= 0 && static_cast<size_t>(id) < mtl_ids.size() ? mtl_ids[id] : 0;
      }
      local.clear();
      if (fv == 3) {
        local.emplace_back(0, 1, 2);
      } else {
        corner_pos.resize(fv);
        for (size_t k = 0; k < fv; ++k) corner_pos[k] = positions[corner[k]];
        triangulate_polygon(corner_pos, local);
      }
      for (const glm::uvec3& l : local) {
        glm::uvec3 tri(corner[l.x], corner[l.y], corner[l.z]);
        if (flip) std::swap(tri.y, tri.z);
        faces.push_back(tri);
        face_material.push_back(m);
      }
      offset += fv;
    }
  }
  if (faces.empty())
    throw InputError(path + ": no faces (expected at least one 'f' line of 3 or more vertices)");
  builder.add_mesh(positions, faces, normals, uvs, face_material);
}

}  // namespace whitted
