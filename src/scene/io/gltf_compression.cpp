#include "scene/io/gltf_compression.h"

#include "core/error.h"
#include "scene/io/load.h"

#include <draco/compression/decode.h>
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include <cstring>
#include <filesystem>
#include <set>

namespace whitted {

namespace {

using nlohmann::json;

std::string base64_decoded(const std::string& text, size_t from) {
  std::string out;
  uint32_t acc = 0;
  int bits = 0;
  for (size_t i = from; i < text.size(); ++i) {
    const char c = text[i];
    int v = c >= 'A' && c <= 'Z'   ? c - 'A'
            : c >= 'a' && c <= 'z' ? c - 'a' + 26
            : c >= '0' && c <= '9' ? c - '0' + 52
            : c == '+'             ? 62
            : c == '/'             ? 63
                                   : -1;
    if (v < 0) continue;  // '=' padding, line breaks
    acc = acc << 6 | static_cast<uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((acc >> bits) & 0xFF);
    }
  }
  return out;
}

size_t aligned4(size_t n) {
  return (n + 3) & ~size_t{3};
}

class Decompressor {
 public:
  Decompressor(std::string path, json doc, std::string bin, int64_t max_numbers)
      : path_(std::move(path)),
        doc_(std::move(doc)),
        bin_(std::move(bin)),
        max_bytes_(static_cast<uint64_t>(std::max<int64_t>(max_numbers, 0)) * 4) {}

  std::string run() {
    json& buffers = doc_["buffers"];
    if (!buffers.is_array()) fail("/buffers", "expected an array");
    // The decoded data goes into the GLB's binary chunk, which is buffer 0:
    // the file's own chunk when it has one, else a new buffer 0 (every other
    // buffer index moves up by one).
    const bool own_chunk =
        !bin_.empty() && !buffers.empty() && buffers[0].is_object() && !buffers[0].contains("uri");
    sources_.resize(buffers.size());
    if (own_chunk) {
      sources_[0] = bin_;
      loaded_.assign(buffers.size(), 0);
      loaded_[0] = 1;
    } else {
      loaded_.assign(buffers.size(), 0);
      bin_.clear();
      shift_ = 1;
    }
    bin_.resize(aligned4(bin_.size()), '\0');
    decode_meshopt_views();
    decode_draco_primitives();
    if (bin_.empty()) bin_.assign(4, '\0');
    // A buffer without data of its own (meshopt's fallback) is read by nothing
    // now; in a GLB it would claim the binary chunk, so it shrinks to one byte.
    for (size_t i = own_chunk ? 1 : 0; i < buffers.size(); ++i)
      if (buffers[i].is_object() && !buffers[i].contains("uri")) buffers[i]["byteLength"] = 1;
    if (!doc_.contains("bufferViews") || !doc_["bufferViews"].is_array())
      doc_["bufferViews"] = json::array();
    json& views = doc_["bufferViews"];
    for (size_t vi = 0; vi < views.size(); ++vi) {
      json& v = views[vi];
      if (decoded_.count(vi))
        v["buffer"] = 0;
      else if (shift_ && v.is_object() && v.contains("buffer") && v["buffer"].is_number_integer())
        v["buffer"] = v["buffer"].get<int64_t>() + 1;
    }
    if (shift_)
      buffers.insert(buffers.begin(), json{{"byteLength", bin_.size()}});
    else
      buffers[0]["byteLength"] = bin_.size();
    for (const char* ext : {kDracoExtension, kMeshoptExtension}) {
      for (const char* list : {"extensionsUsed", "extensionsRequired"}) {
        if (!doc_.contains(list) || !doc_[list].is_array()) continue;
        json kept = json::array();
        for (const json& e : doc_[list])
          if (!(e.is_string() && e.get<std::string>() == ext)) kept.push_back(e);
        doc_[list] = kept;
      }
    }
    return glb();
  }

 private:
  std::string path_;
  json doc_;
  std::string bin_;  ///< the new binary chunk
  uint64_t max_bytes_;
  uint64_t decoded_bytes_ = 0;
  int shift_ = 0;
  std::vector<std::string> sources_;  ///< the file's buffers, read when a compressed view needs one
  std::vector<char> loaded_;

  [[noreturn]] void fail(const std::string& ptr, const std::string& what) const {
    throw InputError(path_ + ": " + ptr + ": " + what);
  }

  void count(uint64_t bytes, const std::string& ptr) {
    decoded_bytes_ += bytes;
    if (decoded_bytes_ > max_bytes_)
      fail(ptr, "decodes to more than " + std::to_string(max_bytes_ / 4) +
                    " numbers (the limit accessor-numbers; raise it with --limit "
                    "accessor-numbers=N)");
  }

  static int64_t integer(const json& obj, const char* key, const std::string& ptr,
                         const Decompressor& d, int64_t fallback = -1) {
    if (!obj.contains(key)) {
      if (fallback >= 0) return fallback;
      d.fail(ptr, std::string("missing '") + key + "'");
    }
    const json& v = obj.at(key);
    if (!v.is_number_integer() || v.get<int64_t>() < 0)
      d.fail(ptr + "/" + key, "expected a non-negative integer");
    return v.get<int64_t>();
  }

  /// The bytes of the file's buffer `index`.
  const std::string& source(int64_t index, const std::string& ptr) {
    const json& buffers = doc_["buffers"];
    if (index < 0 || static_cast<size_t>(index) >= sources_.size())
      fail(ptr, "refers to buffer " + std::to_string(index) + ", which does not exist");
    const size_t i = static_cast<size_t>(index);
    if (loaded_[i]) return sources_[i];
    const json& b = buffers[i];
    if (!b.is_object() || !b.contains("uri") || !b["uri"].is_string())
      fail("/buffers/" + std::to_string(i), "has no data (no uri, and it is not the GLB chunk)");
    const std::string uri = b["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0) {
      const size_t comma = uri.find(',');
      if (comma == std::string::npos || uri.find(";base64", 0) > comma)
        fail("/buffers/" + std::to_string(i) + "/uri", "expected a base64 data URI");
      sources_[i] = base64_decoded(uri, comma + 1);
    } else {
      const std::string file = resolve_relative(path_, percent_decoded(uri));
      try {
        // The default file-mb, or the decoded-size bound if that is larger.
        sources_[i] = read_file(file, std::max<uint64_t>(max_bytes_, uint64_t{4096} << 20));
      } catch (const InputError& e) {
        fail("/buffers/" + std::to_string(i) + "/uri", std::string("cannot open: ") + e.what());
      }
    }
    loaded_[i] = 1;
    return sources_[i];
  }

  /// The `length` bytes at `offset` in buffer `buffer`, checked.
  std::string_view bytes(int64_t buffer, uint64_t offset, uint64_t length, const std::string& ptr) {
    const std::string& s = source(buffer, ptr + "/buffer");
    if (offset > s.size() || length > s.size() - offset)
      fail(ptr, "byteOffset + byteLength runs past buffer " + std::to_string(buffer) + "'s " +
                    std::to_string(s.size()) + " bytes");
    return std::string_view(s).substr(offset, length);
  }

  /// Appends decoded bytes to the binary chunk; returns their offset there.
  size_t append(const void* data, size_t size) {
    const size_t at = bin_.size();
    bin_.append(static_cast<const char*>(data), size);
    bin_.resize(aligned4(bin_.size()), '\0');
    return at;
  }

  void decode_meshopt_views() {
    if (!doc_.contains("bufferViews") || !doc_["bufferViews"].is_array()) return;
    json& views = doc_["bufferViews"];
    for (size_t vi = 0; vi < views.size(); ++vi) {
      json& v = views[vi];
      if (!v.is_object() || !v.contains("extensions") || !v["extensions"].is_object() ||
          !v["extensions"].contains(kMeshoptExtension))
        continue;
      const std::string p =
          "/bufferViews/" + std::to_string(vi) + "/extensions/" + kMeshoptExtension;
      const json& e = v["extensions"][kMeshoptExtension];
      if (!e.is_object()) fail(p, "expected an object");
      const int64_t buffer = integer(e, "buffer", p, *this);
      const uint64_t offset = static_cast<uint64_t>(integer(e, "byteOffset", p, *this, 0));
      const uint64_t length = static_cast<uint64_t>(integer(e, "byteLength", p, *this));
      const uint64_t stride = static_cast<uint64_t>(integer(e, "byteStride", p, *this));
      const uint64_t n = static_cast<uint64_t>(integer(e, "count", p, *this));
      const std::string mode = e.value("mode", "");
      const std::string filter = e.value("filter", "NONE");
      if (stride == 0 || stride > 256) fail(p + "/byteStride", "expected 1 to 256");
      if (n > max_bytes_ / stride) count(max_bytes_ + 1, p + "/count");
      count(n * stride, p + "/count");
      const std::string_view src = bytes(buffer, offset, length, p);
      std::vector<unsigned char> out(n * stride);
      const auto* in = reinterpret_cast<const unsigned char*>(src.data());
      int rc = -1;
      if (mode == "ATTRIBUTES") {
        if (stride % 4 != 0) fail(p + "/byteStride", "expected a multiple of 4 for ATTRIBUTES");
        rc = meshopt_decodeVertexBuffer(out.data(), n, stride, in, src.size());
        if (rc == 0 && filter == "OCTAHEDRAL") {
          if (stride != 4 && stride != 8) fail(p + "/filter", "OCTAHEDRAL needs byteStride 4 or 8");
          meshopt_decodeFilterOct(out.data(), n, stride);
        } else if (rc == 0 && filter == "QUATERNION") {
          if (stride != 8) fail(p + "/filter", "QUATERNION needs byteStride 8");
          meshopt_decodeFilterQuat(out.data(), n, stride);
        } else if (rc == 0 && filter == "EXPONENTIAL") {
          meshopt_decodeFilterExp(out.data(), n, stride);
        } else if (filter != "NONE") {
          fail(p + "/filter",
               "expected NONE, OCTAHEDRAL, QUATERNION or EXPONENTIAL, got '" + filter + "'");
        }
      } else if (mode == "TRIANGLES" || mode == "INDICES") {
        if (stride != 2 && stride != 4) fail(p + "/byteStride", "expected 2 or 4 for indices");
        if (mode == "TRIANGLES" && n % 3 != 0) fail(p + "/count", "expected a multiple of 3");
        rc = mode == "TRIANGLES"
                 ? meshopt_decodeIndexBuffer(out.data(), n, stride, in, src.size())
                 : meshopt_decodeIndexSequence(out.data(), n, stride, in, src.size());
      } else {
        fail(p + "/mode", "expected ATTRIBUTES, TRIANGLES or INDICES, got '" + mode + "'");
      }
      if (rc != 0) fail(p, "corrupt meshopt data (meshoptimizer error " + std::to_string(rc) + ")");
      const size_t at = append(out.data(), out.size());
      v["byteOffset"] = at;
      v["byteLength"] = out.size();
      v["extensions"].erase(kMeshoptExtension);
      if (v["extensions"].empty()) v.erase("extensions");
      decoded_.insert(vi);  // buffer 0 once every other index has moved
    }
  }

  std::set<size_t> decoded_;  ///< views whose data is now in the binary chunk

  /// A new bufferView over `data` in the binary chunk and an accessor on it.
  int64_t add_accessor(const void* data, size_t size, int component_type, const char* type,
                       size_t n) {
    json& views = doc_["bufferViews"];
    if (!views.is_array()) views = json::array();
    const size_t at = append(data, size);
    views.push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", size}});
    decoded_.insert(views.size() - 1);
    json& accessors = doc_["accessors"];
    accessors.push_back({{"bufferView", views.size() - 1},
                         {"componentType", component_type},
                         {"count", n},
                         {"type", type}});
    return static_cast<int64_t>(accessors.size() - 1);
  }

  void decode_draco_primitives() {
    if (!doc_.contains("meshes") || !doc_["meshes"].is_array()) return;
    json& meshes = doc_["meshes"];
    for (size_t mi = 0; mi < meshes.size(); ++mi) {
      if (!meshes[mi].is_object() || !meshes[mi].contains("primitives") ||
          !meshes[mi]["primitives"].is_array())
        continue;
      json& prims = meshes[mi]["primitives"];
      for (size_t pi = 0; pi < prims.size(); ++pi) {
        json& prim = prims[pi];
        if (!prim.is_object() || !prim.contains("extensions") || !prim["extensions"].is_object() ||
            !prim["extensions"].contains(kDracoExtension))
          continue;
        const std::string p = "/meshes/" + std::to_string(mi) + "/primitives/" +
                              std::to_string(pi) + "/extensions/" + kDracoExtension;
        decode_draco(prim, p);
        prim["extensions"].erase(kDracoExtension);
        if (prim["extensions"].empty()) prim.erase("extensions");
      }
    }
  }

  void decode_draco(json& prim, const std::string& p) {
    const json& e = prim["extensions"][kDracoExtension];
    if (!e.is_object()) fail(p, "expected an object");
    const int64_t view_index = integer(e, "bufferView", p, *this);
    const json& views = doc_["bufferViews"];
    if (!views.is_array() || static_cast<size_t>(view_index) >= views.size())
      fail(p + "/bufferView", "refers to a bufferView that does not exist");
    const json& view = views[static_cast<size_t>(view_index)];
    const std::string vp = "/bufferViews/" + std::to_string(view_index);
    const uint64_t offset = static_cast<uint64_t>(integer(view, "byteOffset", vp, *this, 0));
    const uint64_t length = static_cast<uint64_t>(integer(view, "byteLength", vp, *this));
    // A view meshopt decoded already lies in the new chunk.
    const bool in_chunk = decoded_.count(static_cast<size_t>(view_index)) > 0;
    if (in_chunk && (offset > bin_.size() || length > bin_.size() - offset))
      fail(vp, "byteOffset + byteLength runs past the decoded data");
    const std::string_view src =
        in_chunk ? std::string_view(bin_).substr(offset, length)
                 : bytes(integer(view, "buffer", vp, *this), offset, length, vp);
    draco::DecoderBuffer buffer;
    buffer.Init(src.data(), src.size());
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decoded.ok()) fail(p, "corrupt Draco data (" + decoded.status().error_msg_string() + ")");
    const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
    const uint64_t points = mesh->num_points(), faces = mesh->num_faces();
    count(faces * 3 * 4, p);
    // Indices: three per face, as 32-bit integers.
    std::vector<uint32_t> indices(faces * 3);
    for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f)
      for (int k = 0; k < 3; ++k) indices[f.value() * 3 + k] = mesh->face(f)[k].value();
    prim["indices"] =
        add_accessor(indices.data(), indices.size() * 4, 5125, "SCALAR", indices.size());
    if (!e.contains("attributes") || !e["attributes"].is_object())
      fail(p + "/attributes", "expected an object mapping attributes to Draco ids");
    if (!prim.contains("attributes") || !prim["attributes"].is_object())
      fail(p, "the primitive has no attributes");
    for (auto it = e["attributes"].begin(); it != e["attributes"].end(); ++it) {
      const std::string ap = p + "/attributes/" + it.key();
      if (!it->is_number_integer() || it->get<int64_t>() < 0) fail(ap, "expected a Draco id");
      const draco::PointAttribute* att =
          mesh->GetAttributeByUniqueId(static_cast<uint32_t>(it->get<int64_t>()));
      if (!att) fail(ap, "no such attribute in the Draco stream");
      const int comps = att->num_components();
      if (comps < 1 || comps > 4) fail(ap, "expected 1 to 4 components");
      count(points * static_cast<uint64_t>(comps) * 4, ap);
      std::vector<float> values(points * static_cast<size_t>(comps));
      for (draco::PointIndex i(0); i < mesh->num_points(); ++i)
        if (!att->ConvertValue<float>(att->mapped_index(i), static_cast<int8_t>(comps),
                                      &values[i.value() * static_cast<size_t>(comps)]))
          fail(ap, "cannot convert the decoded values");
      static const char* const kTypes[] = {"SCALAR", "VEC2", "VEC3", "VEC4"};
      prim["attributes"][it.key()] =
          add_accessor(values.data(), values.size() * 4, 5126, kTypes[comps - 1], points);
    }
  }

  std::string glb() {
    std::string text = doc_.dump();
    text.resize(aligned4(text.size()), ' ');
    auto u32 = [](std::string& s, uint32_t v) {
      for (int k = 0; k < 4; ++k) s += static_cast<char>((v >> (8 * k)) & 0xFF);
    };
    std::string out = "glTF";
    u32(out, 2);
    u32(out, static_cast<uint32_t>(12 + 8 + text.size() + 8 + bin_.size()));
    u32(out, static_cast<uint32_t>(text.size()));
    out += "JSON";
    out += text;
    u32(out, static_cast<uint32_t>(bin_.size()));
    out.append("BIN\0", 4);
    out += bin_;
    return out;
  }
};

}  // namespace

std::optional<std::string> decompress_gltf(const std::string& path, const std::string& json_text,
                                           const std::string& bin_chunk, int64_t max_numbers) {
  json doc = json::parse(json_text, nullptr, false);
  if (!doc.is_object() || !doc.contains("extensionsUsed") || !doc["extensionsUsed"].is_array())
    return std::nullopt;
  bool used = false;
  for (const json& e : doc["extensionsUsed"])
    used = used || (e.is_string() && (e.get<std::string>() == kDracoExtension ||
                                      e.get<std::string>() == kMeshoptExtension));
  if (!used) return std::nullopt;
  return Decompressor(path, std::move(doc), bin_chunk, max_numbers).run();
}

}  // namespace whitted
