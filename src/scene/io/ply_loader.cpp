#include "scene/io/ply_loader.h"

#include "scene/polygon.h"

#include "scene/io/load.h"

#include <bit>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <sstream>

namespace whitted {

namespace {

/// A number as the file would write it: 9, not 9.000000.
std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

enum class Format { kAscii, kLittle, kBig };
enum class Type { kI8, kU8, kI16, kU16, kI32, kU32, kF32, kF64 };

struct Property {
  std::string name;
  Type type = Type::kF32;
  bool is_list = false;
  Type count_type = Type::kU8;
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> properties;
};

int size_of(Type t) {
  switch (t) {
    case Type::kI8:
    case Type::kU8:
      return 1;
    case Type::kI16:
    case Type::kU16:
      return 2;
    case Type::kI32:
    case Type::kU32:
    case Type::kF32:
      return 4;
    case Type::kF64:
      return 8;
  }
  return 4;
}

bool parse_type(const std::string& s, Type& t) {
  static const std::pair<const char*, Type> kNames[] = {
      {"char", Type::kI8},    {"int8", Type::kI8},     {"uchar", Type::kU8},
      {"uint8", Type::kU8},   {"short", Type::kI16},   {"int16", Type::kI16},
      {"ushort", Type::kU16}, {"uint16", Type::kU16},  {"int", Type::kI32},
      {"int32", Type::kI32},  {"uint", Type::kU32},    {"uint32", Type::kU32},
      {"float", Type::kF32},  {"float32", Type::kF32}, {"double", Type::kF64},
      {"float64", Type::kF64}};
  for (const auto& [name, type] : kNames)
    if (s == name) {
      t = type;
      return true;
    }
  return false;
}

/// Reads values from the body in the file's encoding.
class Body {
 public:
  Body(const std::string& path, const std::string& data, size_t pos, Format f)
      : path_(path), data_(data), pos_(pos), format_(f) {}

  double read(Type t, const char* what) {
    if (format_ == Format::kAscii) return read_ascii(what);
    const int n = size_of(t);
    if (pos_ + n > data_.size()) fail(what);
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    pos_ += n;
    const bool swap = (format_ == Format::kBig) == (std::endian::native == std::endian::little);
    if (swap) std::reverse(b, b + n);
    switch (t) {
      case Type::kI8:
        return static_cast<int8_t>(b[0]);
      case Type::kU8:
        return b[0];
      case Type::kI16: {
        int16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case Type::kU16: {
        uint16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case Type::kI32: {
        int32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::kU32: {
        uint32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::kF32: {
        float v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::kF64: {
        double v;
        std::memcpy(&v, b, 8);
        return v;
      }
    }
    return 0;
  }
  size_t remaining() const { return data_.size() - pos_; }

 private:
  double read_ascii(const char* what) {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    if (pos_ >= data_.size()) fail(what);
    double v = 0;
    auto [end, ec] = std::from_chars(data_.data() + pos_, data_.data() + data_.size(), v);
    if (ec != std::errc()) throw InputError(path_ + ": invalid number in " + what);
    pos_ = static_cast<size_t>(end - data_.data());
    return v;
  }
  [[noreturn]] void fail(const char* what) const {
    throw InputError(path_ + ": file ends inside " + std::string(what) +
                     " (the body is shorter than the header says)");
  }
  const std::string& path_;
  const std::string& data_;
  size_t pos_;
  Format format_;
};

}  // namespace

void load_ply_mesh(SceneBuilder& builder, const std::string& path, const DMat4& xf,
                   std::optional<uint32_t> material) {
  const std::string data = builder.read_input(path);
  // ---- header
  size_t pos = 0, line_no = 0;
  auto next_line = [&](std::string& line) {
    if (pos >= data.size()) return false;
    size_t end = data.find('\n', pos);
    if (end == std::string::npos) end = data.size();
    line = data.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = end + 1;
    ++line_no;
    return true;
  };
  auto fail = [&](const std::string& what) -> void {
    throw InputError(path + ":" + std::to_string(line_no) + ": " + what);
  };
  std::string line;
  if (!next_line(line) || line != "ply") fail("not a PLY file (expected 'ply' on the first line)");
  Format format = Format::kAscii;
  bool have_format = false, ended = false;
  std::vector<Element> elements;
  while (next_line(line)) {
    std::istringstream in(line);
    std::string word;
    in >> word;
    if (word == "comment" || word == "obj_info" || word.empty()) continue;
    if (word == "format") {
      std::string f, version;
      in >> f >> version;
      if (f == "ascii")
        format = Format::kAscii;
      else if (f == "binary_little_endian")
        format = Format::kLittle;
      else if (f == "binary_big_endian")
        format = Format::kBig;
      else
        fail("unknown format '" + f +
             "' (expected ascii, binary_little_endian or binary_big_endian)");
      have_format = true;
    } else if (word == "element") {
      Element e;
      std::string count;
      in >> e.name >> count;
      auto [end, ec] = std::from_chars(count.data(), count.data() + count.size(), e.count);
      if (ec != std::errc() || end != count.data() + count.size())
        fail("element count '" + count + "' is not a number");
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) fail("property before any element");
      Property p;
      std::string type;
      in >> type;
      if (type == "list") {
        std::string count_type, item_type;
        in >> count_type >> item_type >> p.name;
        p.is_list = true;
        if (!parse_type(count_type, p.count_type) || !parse_type(item_type, p.type))
          fail("unknown list property type");
      } else {
        in >> p.name;
        if (!parse_type(type, p.type)) fail("unknown property type '" + type + "'");
      }
      elements.back().properties.push_back(p);
    } else if (word == "end_header") {
      ended = true;
      break;
    } else {
      fail("unexpected header line '" + line + "'");
    }
  }
  if (!ended) fail("header has no end_header");
  if (!have_format) fail("header has no format line");

  // A body cannot hold more entries than it has bytes for (binary: the sizes of
  // the properties; ascii: at least one character each): refuse absurd counts
  // before allocating or looping.
  {
    for (const Element& e : elements) {
      uint64_t min_bytes = 0;
      for (const Property& p : e.properties)
        min_bytes += format == Format::kAscii ? 1
                     : p.is_list              ? size_of(p.count_type)
                                              : size_of(p.type);
      if (min_bytes > 0 && e.count > (data.size() - pos) / min_bytes + 1)
        throw InputError(path + ": element '" + e.name + "' declares " + std::to_string(e.count) +
                         " entries, more than the file's " + std::to_string(data.size() - pos) +
                         " body bytes can hold");
    }
  }

  // ---- body
  Body body(path, data, pos, format);
  std::vector<DVec3> positions, normals;
  std::vector<glm::uvec3> faces;
  std::vector<glm::vec4> colors;
  std::vector<DVec3> corner_pos;
  bool have_normals = false, have_colors = false;
  int ired = -1, igreen = -1, iblue = -1, ialpha = -1;
  for (const Element& e : elements) {
    const bool is_vertex = e.name == "vertex";
    const bool is_strips = e.name == "tristrips", is_face = e.name == "face" || is_strips;
    int ix = -1, iy = -1, iz = -1, inx = -1, iny = -1, inz = -1, ilist = -1;
    for (size_t k = 0; k < e.properties.size(); ++k) {
      const std::string& n = e.properties[k].name;
      if (is_vertex && n == "x") ix = int(k);
      if (is_vertex && n == "y") iy = int(k);
      if (is_vertex && n == "z") iz = int(k);
      if (is_vertex && n == "nx") inx = int(k);
      if (is_vertex && n == "ny") iny = int(k);
      if (is_vertex && n == "nz") inz = int(k);
      if (is_vertex && (n == "red" || n == "diffuse_red")) ired = int(k);
      if (is_vertex && (n == "green" || n == "diffuse_green")) igreen = int(k);
      if (is_vertex && (n == "blue" || n == "diffuse_blue")) iblue = int(k);
      if (is_vertex && n == "alpha") ialpha = int(k);
      if (is_face && (n == "vertex_indices" || n == "vertex_index") && e.properties[k].is_list)
        ilist = int(k);
    }
    if (is_vertex) {
      if (ix < 0 || iy < 0 || iz < 0) throw InputError(path + ": vertex element lacks x, y or z");
      have_normals = inx >= 0 && iny >= 0 && inz >= 0;
      have_colors = ired >= 0 && igreen >= 0 && iblue >= 0;
      positions.reserve(e.count);
    }
    if (is_face && ilist < 0)
      throw InputError(path + ": " + e.name + " element lacks a vertex_indices list");
    if (e.properties.empty()) continue;  // nothing to read, however many it declares
    std::vector<double> values(e.properties.size());
    std::vector<uint32_t> polygon;
    for (uint64_t i = 0; i < e.count; ++i) {
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const Property& p = e.properties[k];
        if (!p.is_list) {
          values[k] = body.read(p.type, is_vertex ? "the vertex list" : "an element");
          continue;
        }
        const double n = body.read(p.count_type, "a list length");
        if (!(n >= 0) || n > 1e6)
          throw InputError(path + ": " + e.name + " " + std::to_string(i) +
                           ": invalid list length");
        polygon.clear();
        for (int v = 0; v < static_cast<int>(n); ++v) {
          const double idx = body.read(p.type, "the face list");
          if (int(k) == ilist) {
            if (is_strips && idx == -1) {  // a strip restarts
              polygon.push_back(UINT32_MAX);
              continue;
            }
            if (!(idx >= 0) || idx >= static_cast<double>(positions.size()))
              throw InputError(path + ": face " + std::to_string(i) + ": vertex index " +
                               number_text(idx) + " out of range (" +
                               std::to_string(positions.size()) + " vertices)");
            polygon.push_back(static_cast<uint32_t>(idx));
          }
        }
        if (int(k) == ilist && is_strips) {
          // Alternate windings, as every strip; -1 starts a new strip.
          size_t start = 0;
          for (size_t v = 0; v < polygon.size(); ++v) {
            if (polygon[v] == UINT32_MAX) {
              start = v + 1;
              continue;
            }
            if (v < start + 2) continue;
            const uint32_t a = polygon[v - 2], b = polygon[v - 1], c = polygon[v];
            const glm::uvec3 t = (v - start) % 2 == 0 ? glm::uvec3(a, b, c) : glm::uvec3(b, a, c);
            if (a != b && b != c && a != c) faces.push_back(t);
          }
        } else if (int(k) == ilist) {
          if (polygon.size() < 3)
            throw InputError(path + ": face " + std::to_string(i) +
                             ": expected at least 3 vertices, got " +
                             std::to_string(polygon.size()));
          if (polygon.size() == 3) {
            faces.push_back({polygon[0], polygon[1], polygon[2]});
          } else {
            corner_pos.resize(polygon.size());
            for (size_t v = 0; v < polygon.size(); ++v) corner_pos[v] = positions[polygon[v]];
            const size_t first = faces.size();
            triangulate_polygon(corner_pos, faces);
            for (size_t f = first; f < faces.size(); ++f)
              faces[f] = glm::uvec3(polygon[faces[f].x], polygon[faces[f].y], polygon[faces[f].z]);
          }
        }
      }
      if (is_vertex) {
        const DVec3 p(values[ix], values[iy], values[iz]);
        if (!is_finite(p))
          throw InputError(path + ": vertex " + std::to_string(i) + ": not a finite number");
        positions.push_back(DVec3(xf * glm::dvec4(p, 1.0)));
        if (have_normals) normals.push_back(DVec3(values[inx], values[iny], values[inz]));
        if (have_colors) {
          // Integer colours are 8- or 16-bit display values (sRGB); floats are linear.
          auto channel = [&](int at, bool srgb) {
            const Type t = e.properties[static_cast<size_t>(at)].type;
            const double full = t == Type::kU8 ? 255.0 : t == Type::kU16 ? 65535.0 : 1.0;
            double v =
                std::clamp(values[static_cast<size_t>(at)] / full, 0.0, full == 1.0 ? 1e4 : 1.0);
            if (!std::isfinite(v)) v = 1.0;
            if (srgb && full != 1.0)
              v = v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
            return static_cast<float>(v);
          };
          colors.emplace_back(channel(ired, true), channel(igreen, true), channel(iblue, true),
                              ialpha >= 0 ? channel(ialpha, false) : 1.f);
        }
      }
    }
  }
  const DMat3 nxf = glm::transpose(glm::inverse(DMat3(xf)));
  for (DVec3& n : normals) n = is_finite(n) ? nxf * n : DVec3(0.0);
  if (glm::determinant(DMat3(xf)) < 0)
    for (glm::uvec3& f : faces) std::swap(f.y, f.z);
  if (faces.empty())
    throw InputError(path +
                     ": no faces (expected a 'face' or 'tristrips' element with "
                     "triangles; points are not rendered)");
  const uint32_t mats[1] = {material.value_or(0)};
  MeshExtras extras;
  extras.colors = colors;
  builder.add_mesh(positions, faces, normals, {}, mats, extras);
}

}  // namespace whitted
