#include "scene/io/gltf_loader.h"

#include "scene/io/gltf_compression.h"
#include "scene/io/load.h"
#include "scene/limits.h"

#include <tiny_gltf.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

namespace whitted {

Material classify_gltf_material(const GltfMaterialParams& p) {
  Material m = default_material();
  m.name = p.name;
  apply_pbr(p, m);
  return m;
}

namespace {

using Ptr = std::string;

/// Extensions whose meaning we map; any other in extensionsUsed gets a warning,
/// in extensionsRequired an error (the spec forbids rendering without them).
const std::set<std::string> kSupportedExtensions = {
    "KHR_lights_punctual",   "KHR_materials_transmission",
    "KHR_materials_ior",     "KHR_materials_volume",
    "KHR_texture_transform", "KHR_materials_emissive_strength",
    "KHR_mesh_quantization", kDracoExtension,
    kMeshoptExtension};

/// Keeps encoded image bytes as they are: OpenImageIO decodes them later, and
/// only for images a material actually uses.
bool keep_image_bytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void*) {
  if (size < 0) return false;
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

bool file_exists(const std::string& path, void*) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

bool read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                     void* builder) {
  try {
    const std::string bytes = static_cast<SceneBuilder*>(builder)->read_input(path);
    out->assign(bytes.begin(), bytes.end());
    return true;
  } catch (const InputError& e) {
    if (err) *err += std::string(e.what()) + "\n";
    return false;
  }
}

bool refuse_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "writing files is not allowed while loading\n";
  return false;
}

double number_or(const tinygltf::Value& obj, const char* key, double fallback) {
  if (!obj.IsObject() || !obj.Has(key)) return fallback;
  const tinygltf::Value& v = obj.Get(key);
  return v.IsNumber() ? v.GetNumberAsDouble() : fallback;
}

class GltfLoader {
 public:
  GltfLoader(SceneBuilder& b, std::string path, const GltfOptions& options)
      : b_(b), path_(std::move(path)), options_(options) {}

  void load(const DMat4& xf) {
    b_.check_input(path_);
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(keep_image_bytes, nullptr);
    // Buffers and images are read through our checks too (no FIFO, device or
    // directory; file-mb), and recorded as inputs.
    loader.SetFsCallbacks(
        {&file_exists, &tinygltf::ExpandFilePath, &read_whole_file, &refuse_write, &b_});
    std::string err, warn;
    const bool binary = file_extension(path_) == ".glb";
    const std::string text = binary ? std::string() : b_.read_input(path_);
    if (!binary && text.find_first_not_of(" \t\r\n") == std::string::npos)
      throw InputError(path_ + ": empty file (expected a glTF JSON document)");
    std::string bin;
    const std::string json_text = binary ? glb_chunks(bin) : text;
    check_required_extensions(json_text);
    const std::optional<std::string> decoded =
        decompress_gltf(path_, json_text, bin, b_.limits().accessor_numbers);
    const std::string base_dir = std::filesystem::path(path_).parent_path().string();
    const bool ok =
        decoded ? loader.LoadBinaryFromMemory(
                      &model_, &err, &warn, reinterpret_cast<const unsigned char*>(decoded->data()),
                      static_cast<unsigned int>(decoded->size()), base_dir)
        : binary ? loader.LoadBinaryFromFile(&model_, &err, &warn, path_)
                 : loader.LoadASCIIFromFile(&model_, &err, &warn, path_);
    if (!ok) {
      trim(err);
      throw InputError(path_ + ": invalid glTF: " + (err.empty() ? "parse failed" : err));
    }
    if (!warn.empty()) {
      trim(warn);
      b_.scene().warnings.add(path_ + ": " + warn);
    }
    for (const std::string& e : model_.extensionsRequired)
      if (!kSupportedExtensions.count(e))
        throw InputError(path_ + ": /extensionsRequired: extension '" + e + "' is not supported");
    for (const std::string& e : model_.extensionsUsed)
      if (!kSupportedExtensions.count(e))
        b_.scene().warnings.add(path_ + ": extension '" + e + "' is not supported; ignored");

    if (!model_.animations.empty())
      b_.scene().warnings.add(path_ + ": " + std::to_string(model_.animations.size()) +
                              " animation(s) not played; nodes and morph weights are drawn as "
                              "stored");
    materials_.assign(model_.materials.size(), UINT32_MAX);
    std::vector<int> roots;
    if (!model_.scenes.empty()) {
      int s = model_.defaultScene >= 0 ? model_.defaultScene : 0;
      if (s >= static_cast<int>(model_.scenes.size()))
        fail("/scene", "scene " + std::to_string(s) + " does not exist");
      roots = model_.scenes[static_cast<size_t>(s)].nodes;
      if (options_.top_level) {
        for (const tinygltf::Scene& sc : model_.scenes)
          b_.scene().catalogue.scenes.push_back(sc.name);
        b_.scene().catalogue.scene = s;
      }
      root_ptr_ = "/scenes/" + std::to_string(s) + "/nodes";
    } else {
      // No scenes: every node that is nobody's child is a root.
      std::vector<char> is_child(model_.nodes.size(), 0);
      for (const tinygltf::Node& n : model_.nodes)
        for (int c : n.children)
          if (c >= 0 && static_cast<size_t>(c) < is_child.size()) is_child[c] = 1;
      for (size_t i = 0; i < model_.nodes.size(); ++i)
        if (!is_child[i]) roots.push_back(static_cast<int>(i));
      root_ptr_ = "/nodes";
    }
    on_path_.assign(model_.nodes.size(), 0);
    node_world_.assign(model_.nodes.size(), DMat4(1.0));
    world_known_.assign(model_.nodes.size(), 0);
    for (int r : roots) place(r, xf, 0);
    for (size_t i = 0; i < roots.size(); ++i)
      node(roots[i], root_ptr_ + "/" + std::to_string(i), xf, 0);

    if (!options_.top_level) return;
    choose_camera();
    // glTF viewers show PBR Neutral; 8-bit output follows them unless told otherwise.
    if (b_.scene().settings.tonemap.empty()) b_.scene().settings.tonemap = "pbr-neutral";
    if (!b_.has_lights() && options_.default_lights) {
      b_.scene().warnings.add(path_ +
                              ": no KHR_lights_punctual lights; using the default lights "
                              "(--default-lights none: none)");
      b_.use_default_lights();
    }
  }

 private:
  SceneBuilder& b_;
  std::string path_;
  GltfOptions options_;
  tinygltf::Model model_;
  std::string root_ptr_;
  std::vector<uint32_t> materials_;  ///< glTF material -> ours, made on first use
  uint32_t default_material_ = UINT32_MAX;
  std::vector<char> on_path_;      ///< cycle detection in the node graph
  std::vector<DMat4> node_world_;  ///< place(): every node's world transform
  std::vector<char> world_known_;
  bool warned_occlusion_ = false, warned_no_uvs_ = false;
  struct CameraNode {
    int node, camera;
    DMat4 world;
  };
  std::vector<CameraNode> cameras_;  ///< depth-first order

  /// The JSON chunk of a GLB file (and its BIN chunk into `bin`), or "" when the
  /// header is not one (tinygltf then reports what is wrong).
  std::string glb_chunks(std::string& bin) const {
    std::ifstream in(path_, std::ios::binary);
    unsigned char head[20];
    if (!in.read(reinterpret_cast<char*>(head), sizeof head)) return {};
    auto u32 = [&](int at) {
      return uint32_t(head[at]) | uint32_t(head[at + 1]) << 8 | uint32_t(head[at + 2]) << 16 |
             uint32_t(head[at + 3]) << 24;
    };
    if (std::memcmp(head, "glTF", 4) != 0 || std::memcmp(head + 16, "JSON", 4) != 0) return {};
    const uint32_t length = u32(12);
    std::error_code ec;
    if (length > std::filesystem::file_size(path_, ec)) return {};
    std::string json(length, '\0');
    if (!in.read(json.data(), length)) return {};
    unsigned char chunk[8];
    if (in.read(reinterpret_cast<char*>(chunk), 8) && std::memcmp(chunk + 4, "BIN", 4) == 0) {
      const uint32_t n = uint32_t(chunk[0]) | uint32_t(chunk[1]) << 8 | uint32_t(chunk[2]) << 16 |
                         uint32_t(chunk[3]) << 24;
      if (n <= std::filesystem::file_size(path_, ec)) {
        bin.resize(n);
        if (!in.read(bin.data(), n)) bin.clear();
      }
    }
    return json;
  }

  /// Refuses a file that requires an extension we do not decode, with its name,
  /// before tinygltf reads its buffers (it would fail on them with a message
  /// about accessors, or read data it does not understand).
  void check_required_extensions(const std::string& json_text) const {
    const nlohmann::json doc = nlohmann::json::parse(json_text, nullptr, false);
    if (!doc.is_object()) return;  // tinygltf reports the syntax error
    if (!doc.contains("extensionsRequired")) return;
    const nlohmann::json& required = doc.at("extensionsRequired");
    if (!required.is_array()) return;
    size_t i = 0;
    for (const nlohmann::json& e : required) {
      if (e.is_string() && !kSupportedExtensions.count(e.get<std::string>()))
        throw InputError(path_ + ": /extensionsRequired/" + std::to_string(i) + ": extension '" +
                         e.get<std::string>() + "' is not supported");
      ++i;
    }
  }

  [[noreturn]] void fail(const Ptr& ptr, const std::string& what) const {
    throw InputError(path_ + ": " + ptr + ": " + what);
  }
  static void trim(std::string& s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  }
  template <class T>
  const T& at(const std::vector<T>& v, int index, const char* what, const Ptr& ptr) const {
    if (index < 0 || static_cast<size_t>(index) >= v.size())
      fail(ptr, std::string("refers to ") + what + " " + std::to_string(index) +
                    ", which does not exist (" + std::to_string(v.size()) + " in the file)");
    return v[static_cast<size_t>(index)];
  }

  // ---- nodes ----------------------------------------------------------------
  DMat4 local_transform(const tinygltf::Node& n, const Ptr& p) const {
    auto finite = [&](const std::vector<double>& v, const char* key) {
      for (double x : v)
        if (!std::isfinite(x)) fail(p + "/" + key, "expected finite numbers");
    };
    if (!n.matrix.empty()) {
      if (n.matrix.size() != 16) fail(p + "/matrix", "expected 16 numbers");
      finite(n.matrix, "matrix");
      return glm::make_mat4(n.matrix.data());  // column-major, like glm
    }
    DMat4 m(1.0);
    if (!n.translation.empty()) {
      if (n.translation.size() != 3) fail(p + "/translation", "expected 3 numbers");
      finite(n.translation, "translation");
      m = glm::translate(m, DVec3(n.translation[0], n.translation[1], n.translation[2]));
    }
    if (!n.rotation.empty()) {
      if (n.rotation.size() != 4) fail(p + "/rotation", "expected a quaternion of 4 numbers");
      finite(n.rotation, "rotation");
      glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
      const double len = glm::length(q);
      if (!(len > 0)) fail(p + "/rotation", "expected a non-zero quaternion");
      m = m * glm::mat4_cast(q / len);
    }
    if (!n.scale.empty()) {
      if (n.scale.size() != 3) fail(p + "/scale", "expected 3 numbers");
      finite(n.scale, "scale");
      m = glm::scale(m, DVec3(n.scale[0], n.scale[1], n.scale[2]));
    }
    return m;
  }

  /// Every node's world transform, once each (the first path that reaches it:
  /// glTF makes the node graph a tree), for the joints of skins. Cycles and
  /// depth are reported by node(), which walks the same graph afterwards.
  void place(int index, const DMat4& parent, int depth) {
    if (index < 0 || static_cast<size_t>(index) >= model_.nodes.size() || depth > 1024) return;
    if (world_known_[static_cast<size_t>(index)]) return;
    world_known_[static_cast<size_t>(index)] = 1;
    const tinygltf::Node& n = model_.nodes[static_cast<size_t>(index)];
    const DMat4 world = parent * local_transform(n, "/nodes/" + std::to_string(index));
    node_world_[static_cast<size_t>(index)] = world;
    for (int c : n.children) place(c, world, depth + 1);
  }

  /// The skinning matrices of skin `index` in its rest pose: each joint's world
  /// transform times its inverse bind matrix.
  std::vector<DMat4> joint_matrices(int index, const Ptr& ref) const {
    const tinygltf::Skin& sk = at(model_.skins, index, "skin", ref);
    const Ptr sp = "/skins/" + std::to_string(index);
    std::vector<double> ibm;
    if (sk.inverseBindMatrices >= 0) {
      ibm = read_accessor(sk.inverseBindMatrices, sp + "/inverseBindMatrices", TINYGLTF_TYPE_MAT4,
                          {TINYGLTF_COMPONENT_TYPE_FLOAT}, "inverseBindMatrices");
      if (ibm.size() < sk.joints.size() * 16)
        fail(sp + "/inverseBindMatrices", "fewer matrices than joints");
    }
    std::vector<DMat4> joints(sk.joints.size());
    for (size_t k = 0; k < sk.joints.size(); ++k) {
      const int j = sk.joints[k];
      at(model_.nodes, j, "node", sp + "/joints/" + std::to_string(k));
      DMat4 inverse_bind(1.0);
      if (!ibm.empty()) {
        inverse_bind = glm::make_mat4(&ibm[16 * k]);
        for (int c = 0; c < 4; ++c)
          for (int r = 0; r < 4; ++r)
            if (!std::isfinite(inverse_bind[c][r]))
              fail(sp + "/inverseBindMatrices", "expected finite numbers");
      }
      joints[k] = node_world_[static_cast<size_t>(j)] * inverse_bind;
    }
    return joints;
  }

  void node(int index, const Ptr& ref, const DMat4& parent, int depth) {
    const tinygltf::Node& n = at(model_.nodes, index, "node", ref);
    const Ptr p = "/nodes/" + std::to_string(index);
    if (on_path_[static_cast<size_t>(index)]) fail(p, "node is its own ancestor (a cycle)");
    b_.count_instances(1, path_ + ": " + ref);
    if (depth > 1024) fail(p, "node hierarchy deeper than 1024");
    on_path_[static_cast<size_t>(index)] = 1;
    const DMat4 world = parent * local_transform(n, p);
    if (n.skin < -1) fail(p + "/skin", "expected a non-negative index");
    if (n.mesh >= 0 || n.mesh < -1) mesh(n.mesh, p + "/mesh", world, n.weights, n.skin, p);
    if (n.camera != -1) {
      at(model_.cameras, n.camera, "camera", p + "/camera");
      cameras_.push_back({index, n.camera, world});
    }
    auto ext = n.extensions.find("KHR_lights_punctual");
    if (ext != n.extensions.end()) {
      const tinygltf::Value& v = ext->second;
      if (!v.IsObject() || !v.Has("light") || !v.Get("light").IsNumber())
        fail(p + "/extensions/KHR_lights_punctual", "expected an object with a 'light' index");
      light(v.Get("light").GetNumberAsInt(), p + "/extensions/KHR_lights_punctual/light", world);
    }
    for (size_t i = 0; i < n.children.size(); ++i)
      node(n.children[i], p + "/children/" + std::to_string(i), world, depth + 1);
    on_path_[static_cast<size_t>(index)] = 0;
  }

  // ---- accessors ------------------------------------------------------------
  /// Reads accessor `index` as doubles, `components` per element, checking that
  /// every byte it names lies inside its buffer (tinygltf does not).
  std::vector<double> read_accessor(int index, const Ptr& ref, int type,
                                    std::initializer_list<int> component_types,
                                    const char* what) const {
    const tinygltf::Accessor& a = at(model_.accessors, index, "accessor", ref);
    const Ptr p = "/accessors/" + std::to_string(index);
    if (a.type != type) fail(p + "/type", std::string("unexpected element type for ") + what);
    if (std::find(component_types.begin(), component_types.end(), a.componentType) ==
        component_types.end())
      fail(p + "/componentType", std::string("unsupported component type ") +
                                     std::to_string(a.componentType) + " for " + what);
    const int comps = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
    const int64_t max_numbers = b_.limits().accessor_numbers;
    if (a.count > static_cast<size_t>(max_numbers / comps))
      fail(p + "/count", "more than " + std::to_string(max_numbers) +
                             " numbers in one accessor (the limit accessor-numbers; raise it "
                             "with --limit accessor-numbers=N)");
    if (a.bufferView < -1) fail(p + "/bufferView", "expected a non-negative index");
    // Check that the data exists before allocating for a count the file may invent.
    if (a.bufferView >= 0)
      read_view(a.bufferView, p + "/bufferView", a.byteOffset, a.count, comps, a.componentType,
                a.normalized, nullptr);
    std::vector<double> out(a.count * static_cast<size_t>(comps), 0.0);
    if (a.bufferView >= 0)
      read_view(a.bufferView, p + "/bufferView", a.byteOffset, a.count, comps, a.componentType,
                a.normalized, out.data());
    if (a.sparse.isSparse) {
      const int n = a.sparse.count;
      if (n < 0 || static_cast<size_t>(n) > a.count)
        fail(p + "/sparse/count", "expected at most the accessor's count");
      const int itype = a.sparse.indices.componentType;
      if (itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
          itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
          itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        fail(p + "/sparse/indices/componentType", "expected an unsigned integer type");
      read_view(a.sparse.indices.bufferView, p + "/sparse/indices/bufferView",
                static_cast<size_t>(std::max(0, a.sparse.indices.byteOffset)),
                static_cast<size_t>(n), 1, itype, false, nullptr);
      read_view(a.sparse.values.bufferView, p + "/sparse/values/bufferView",
                static_cast<size_t>(std::max(0, a.sparse.values.byteOffset)),
                static_cast<size_t>(n), comps, a.componentType, a.normalized, nullptr);
      std::vector<double> idx(static_cast<size_t>(n));
      read_view(a.sparse.indices.bufferView, p + "/sparse/indices/bufferView",
                static_cast<size_t>(std::max(0, a.sparse.indices.byteOffset)),
                static_cast<size_t>(n), 1, itype, false, idx.data());
      std::vector<double> values(static_cast<size_t>(n) * comps);
      read_view(a.sparse.values.bufferView, p + "/sparse/values/bufferView",
                static_cast<size_t>(std::max(0, a.sparse.values.byteOffset)),
                static_cast<size_t>(n), comps, a.componentType, a.normalized, values.data());
      for (int i = 0; i < n; ++i) {
        const double k = idx[static_cast<size_t>(i)];
        if (!(k < static_cast<double>(a.count)))
          fail(p + "/sparse/indices", "index beyond the accessor's count");
        for (int c = 0; c < comps; ++c)
          out[static_cast<size_t>(k) * comps + c] = values[static_cast<size_t>(i) * comps + c];
      }
    }
    return out;
  }

  /// Checks that `count` elements lie inside the view and its buffer; reads them
  /// into `out` unless it is null.
  void read_view(int view_index, const Ptr& ref, size_t offset, size_t count, int comps,
                 int component_type, bool normalized, double* out) const {
    const tinygltf::BufferView& v = at(model_.bufferViews, view_index, "bufferView", ref);
    const Ptr vp = "/bufferViews/" + std::to_string(view_index);
    const tinygltf::Buffer& buf = at(model_.buffers, v.buffer, "buffer", vp + "/buffer");
    if (v.byteOffset > buf.data.size() || v.byteLength > buf.data.size() - v.byteOffset)
      fail(vp, "byteOffset + byteLength exceeds buffer " + std::to_string(v.buffer) + "'s " +
                   std::to_string(buf.data.size()) + " bytes");
    const size_t csize = static_cast<size_t>(
        tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(component_type)));
    const size_t elem = csize * static_cast<size_t>(comps);
    const size_t stride = v.byteStride ? v.byteStride : elem;
    if (stride < elem) fail(vp + "/byteStride", "smaller than one element");
    if (count > 0 && (offset > v.byteLength || (count - 1) > (v.byteLength - offset) / stride ||
                      (count - 1) * stride + elem > v.byteLength - offset))
      fail(ref, "elements run past the end of bufferView " + std::to_string(view_index));
    if (!out) return;  // only checking
    const unsigned char* base = buf.data.data() + v.byteOffset + offset;
    for (size_t i = 0; i < count; ++i) {
      const unsigned char* e = base + i * stride;
      for (int c = 0; c < comps; ++c)
        out[i * comps + c] = component(e + c * csize, component_type, normalized);
    }
  }

  static double component(const unsigned char* p, int type, bool normalized) {
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float f;
        std::memcpy(&f, p, 4);
        return f;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return normalized ? p[0] / 255.0 : p[0];
      case TINYGLTF_COMPONENT_TYPE_BYTE: {
        const double x = static_cast<signed char>(p[0]);
        return normalized ? std::max(x / 127.0, -1.0) : x;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t u;
        std::memcpy(&u, p, 2);
        return normalized ? u / 65535.0 : u;
      }
      case TINYGLTF_COMPONENT_TYPE_SHORT: {
        int16_t s;
        std::memcpy(&s, p, 2);
        return normalized ? std::max(s / 32767.0, -1.0) : s;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        uint32_t u;
        std::memcpy(&u, p, 4);
        return u;
      }
    }
    return 0.0;
  }

  // ---- meshes -----------------------------------------------------------------
  /// KHR_mesh_quantization lets positions, normals, tangents and texture
  /// coordinates be stored as (normalized) integers; colours may be too in core glTF.
  static constexpr std::initializer_list<int> kAnyComponent = {
      TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
      TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT,
      TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT};

  /// An attribute of `prim` read as doubles, `comps` per vertex (VEC3 or VEC4
  /// for colours: `alt_type`), or empty when the primitive has none.
  std::vector<double> attribute(const std::map<std::string, int>& attributes, const char* name,
                                const Ptr& p, int type, size_t nv, int& comps,
                                int alt_type = -1) const {
    auto it = attributes.find(name);
    if (it == attributes.end()) return {};
    const tinygltf::Accessor& a =
        at(model_.accessors, it->second, "accessor", p + "/attributes/" + name);
    const int t = alt_type >= 0 && a.type == alt_type ? alt_type : type;
    comps = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(t));
    std::vector<double> v =
        read_accessor(it->second, p + "/attributes/" + name, t, kAnyComponent, name);
    if (v.size() != nv * static_cast<size_t>(comps))
      fail(p + "/attributes/" + name, "count differs from POSITION");
    return v;
  }

  /// The morph weights in force: the node's, else the mesh's, else zero.
  static std::vector<double> morph_weights(const tinygltf::Mesh& m,
                                           const std::vector<double>& node_weights) {
    return node_weights.empty() ? m.weights : node_weights;
  }

  /// Per vertex, the blend of the joint matrices by JOINTS_n / WEIGHTS_n (n = 0, 1);
  /// empty when the primitive is not skinned.
  std::vector<DMat4> skin_transforms(const tinygltf::Primitive& prim, const Ptr& p,
                                     const std::vector<DMat4>& joints, size_t nv) const {
    if (joints.empty()) return {};
    std::vector<DMat4> out(nv, DMat4(0.0));
    std::vector<double> total(nv, 0.0);
    for (int set = 0; set < 2; ++set) {
      const std::string js = "JOINTS_" + std::to_string(set), ws = "WEIGHTS_" + std::to_string(set);
      int jc = 0, wc = 0;
      const std::vector<double> j =
          attribute(prim.attributes, js.c_str(), p, TINYGLTF_TYPE_VEC4, nv, jc);
      const std::vector<double> w =
          attribute(prim.attributes, ws.c_str(), p, TINYGLTF_TYPE_VEC4, nv, wc);
      if (j.empty() != w.empty()) fail(p + "/attributes", js + " and " + ws + " go together");
      for (size_t i = 0; i < j.size() / 4; ++i)
        for (int k = 0; k < 4; ++k) {
          const double weight = w[4 * i + static_cast<size_t>(k)];
          if (weight == 0.0) continue;
          const double joint = j[4 * i + static_cast<size_t>(k)];
          if (!(joint >= 0 && joint < static_cast<double>(joints.size())) || !std::isfinite(weight))
            fail(p + "/attributes/" + js, "joint " + std::to_string(joint) +
                                              " out of range (the skin has " +
                                              std::to_string(joints.size()) + ")");
          out[i] += weight * joints[static_cast<size_t>(joint)];
          total[i] += weight;
        }
    }
    bool any = false;
    for (size_t i = 0; i < nv; ++i) {
      if (total[i] > 0) {
        out[i] /= total[i];  // the spec asks for weights that sum to 1; tolerate others
        any = true;
      } else {
        out[i] = joints[0];
      }
    }
    return any ? out : std::vector<DMat4>{};
  }

  void mesh(int index, const Ptr& ref, const DMat4& world, const std::vector<double>& node_weights,
            int skin, const Ptr& node_ptr) {
    const tinygltf::Mesh& m = at(model_.meshes, index, "mesh", ref);
    // A skinned mesh is placed by its joints (the node's own transform is
    // ignored, as the spec says), in the pose the nodes are stored in.
    const std::vector<DMat4> joints =
        skin >= 0 ? joint_matrices(skin, node_ptr + "/skin") : std::vector<DMat4>{};
    const Ptr mp = "/meshes/" + std::to_string(index);
    const DMat3 nxf = glm::transpose(glm::inverse(DMat3(world)));
    const DMat3 txf = DMat3(world);
    const bool flip = glm::determinant(DMat3(world)) < 0;
    const std::vector<double> weights = morph_weights(m, node_weights);
    for (size_t pi = 0; pi < m.primitives.size(); ++pi) {
      const tinygltf::Primitive& prim = m.primitives[pi];
      const Ptr p = mp + "/primitives/" + std::to_string(pi);
      if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
          prim.mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        b_.warn_once("gltf-points",
                     path_ + ": " + p + ": points and lines are not rendered; skipped");
        continue;
      }
      auto pos_it = prim.attributes.find("POSITION");
      if (pos_it == prim.attributes.end()) fail(p + "/attributes", "missing POSITION");
      std::vector<double> pos = read_accessor(pos_it->second, p + "/attributes/POSITION",
                                              TINYGLTF_TYPE_VEC3, kAnyComponent, "POSITION");
      const size_t nv = pos.size() / 3;
      // A small file can name one big accessor from many primitives: counted
      // per use, before the other attributes are decoded.
      b_.count_vertices(nv, path_ + ": " + p + "/attributes/POSITION");
      int comps = 0;
      std::vector<double> n =
          attribute(prim.attributes, "NORMAL", p, TINYGLTF_TYPE_VEC3, nv, comps);
      // Morph targets at the weights in force (animations are not played).
      for (size_t ti = 0; ti < prim.targets.size() && ti < weights.size(); ++ti) {
        const double w = weights[ti];
        if (!std::isfinite(w)) fail(mp + "/weights", "expected finite numbers");
        if (w == 0.0) continue;
        const Ptr tp = p + "/targets/" + std::to_string(ti);
        int tc = 0;
        const std::vector<double> dp =
            attribute(prim.targets[ti], "POSITION", tp, TINYGLTF_TYPE_VEC3, nv, tc);
        for (size_t i = 0; i < dp.size(); ++i) pos[i] += w * dp[i];
        if (!n.empty()) {
          const std::vector<double> dn =
              attribute(prim.targets[ti], "NORMAL", tp, TINYGLTF_TYPE_VEC3, nv, tc);
          for (size_t i = 0; i < dn.size(); ++i) n[i] += w * dn[i];
        }
      }
      for (double x : pos)
        if (!std::isfinite(x))
          fail("/accessors/" + std::to_string(pos_it->second), "POSITION is not finite");
      const std::vector<DMat4> skinned = skin_transforms(prim, p, joints, nv);
      auto xf_of = [&](size_t i) -> const DMat4& { return skinned.empty() ? world : skinned[i]; };
      const bool mirrored = skinned.empty() ? flip : glm::determinant(DMat3(skinned.front())) < 0;
      std::vector<DVec3> world_pos(nv), normals;
      for (size_t i = 0; i < nv; ++i)
        world_pos[i] =
            DVec3(xf_of(i) * glm::dvec4(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2], 1.0));
      if (!n.empty()) {
        normals.assign(nv, DVec3(0.0));
        for (size_t i = 0; i < nv; ++i) {
          DVec3 v(n[3 * i], n[3 * i + 1], n[3 * i + 2]);
          const DMat3 nx = skinned.empty() ? nxf : glm::transpose(glm::inverse(DMat3(skinned[i])));
          normals[i] = std::isfinite(v.x + v.y + v.z) ? nx * v : DVec3(0.0);
        }
      }
      auto texcoords = [&](const char* name) {
        int c = 0;
        const std::vector<double> t =
            attribute(prim.attributes, name, p, TINYGLTF_TYPE_VEC2, nv, c);
        std::vector<Vec2> uvs(t.size() / 2);
        for (size_t i = 0; i < uvs.size(); ++i) {
          uvs[i] = Vec2(static_cast<float>(t[2 * i]), static_cast<float>(t[2 * i + 1]));
          if (!std::isfinite(uvs[i].x + uvs[i].y)) uvs[i] = Vec2(0.f);
        }
        return uvs;
      };
      const std::vector<Vec2> uvs = texcoords("TEXCOORD_0"), uvs1 = texcoords("TEXCOORD_1");
      std::vector<glm::vec4> colors;
      {
        int c = 0;
        const std::vector<double> col =
            attribute(prim.attributes, "COLOR_0", p, TINYGLTF_TYPE_VEC3, nv, c, TINYGLTF_TYPE_VEC4);
        if (!col.empty()) {
          colors.resize(nv);
          for (size_t i = 0; i < nv; ++i) {
            glm::vec4 v(1.f);
            for (int k = 0; k < c; ++k)
              v[k] = static_cast<float>(col[i * static_cast<size_t>(c) + static_cast<size_t>(k)]);
            colors[i] =
                std::isfinite(v.x + v.y + v.z + v.w) ? glm::clamp(v, 0.f, 1e4f) : glm::vec4(1.f);
          }
        }
      }
      std::vector<glm::vec4> tangents;
      {
        int c = 0;
        const std::vector<double> t =
            attribute(prim.attributes, "TANGENT", p, TINYGLTF_TYPE_VEC4, nv, c);
        if (!t.empty()) {
          tangents.resize(nv);
          for (size_t i = 0; i < nv; ++i) {
            const DVec3 d = (skinned.empty() ? txf : DMat3(skinned[i])) *
                            DVec3(t[4 * i], t[4 * i + 1], t[4 * i + 2]);
            const double len = glm::length(d);
            // A mirroring transform flips the bitangent's handedness.
            const double w = (t[4 * i + 3] < 0 ? -1.0 : 1.0) * (mirrored ? -1.0 : 1.0);
            tangents[i] = len > 0 && std::isfinite(len)
                              ? glm::vec4(Vec3(d / len), static_cast<float>(w))
                              : glm::vec4(0.f);
          }
        }
      }
      std::vector<uint32_t> idx;
      if (prim.indices >= 0) {
        const std::vector<double> raw = read_accessor(
            prim.indices, p + "/indices", TINYGLTF_TYPE_SCALAR,
            {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
             TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
            "indices");
        idx.reserve(raw.size());
        for (double r : raw) {
          if (!(r < static_cast<double>(nv)))
            fail("/accessors/" + std::to_string(prim.indices),
                 "index " + std::to_string(static_cast<uint64_t>(r)) + " out of range (" +
                     std::to_string(nv) + " vertices)");
          idx.push_back(static_cast<uint32_t>(r));
        }
      } else {
        idx.resize(nv);
        for (size_t i = 0; i < nv; ++i) idx[i] = static_cast<uint32_t>(i);
      }
      std::vector<glm::uvec3> tris;
      if (prim.mode == TINYGLTF_MODE_TRIANGLES) {
        if (idx.size() % 3 != 0)
          fail(prim.indices >= 0 ? p + "/indices" : p + "/attributes/POSITION",
               "triangle list length is not a multiple of 3");
        for (size_t i = 0; i + 2 < idx.size(); i += 3)
          tris.emplace_back(idx[i], idx[i + 1], idx[i + 2]);
      } else if (prim.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (size_t i = 0; i + 2 < idx.size(); ++i)
          tris.push_back(i % 2 == 0 ? glm::uvec3(idx[i], idx[i + 1], idx[i + 2])
                                    : glm::uvec3(idx[i + 1], idx[i], idx[i + 2]));
      } else {
        for (size_t i = 1; i + 1 < idx.size(); ++i) tris.emplace_back(idx[0], idx[i], idx[i + 1]);
      }
      if (mirrored)
        for (glm::uvec3& t : tris) std::swap(t.y, t.z);
      if (tris.empty()) continue;
      const uint32_t mats[1] = {material(prim.material, p + "/material", !uvs.empty())};
      MeshExtras extras;
      extras.uvs1 = uvs1;
      extras.colors = colors;
      extras.tangents = tangents;
      b_.add_mesh(world_pos, tris, normals, uvs, mats, extras);
    }
  }

  // ---- materials ----------------------------------------------------------------
  uint32_t material(int index, const Ptr& ref, bool has_uvs) {
    if (index == -1) {
      // The spec's default material (white, fully metallic and rough).
      if (default_material_ == UINT32_MAX) {
        GltfMaterialParams d;
        d.name = "glTF default";
        Material m = classify_gltf_material(d);
        m.pbr = static_cast<const PbrParams&>(d);  // COLOR_0 still tints it per hit
        m.double_sided = false;
        default_material_ = b_.add_material(std::move(m));
      }
      return default_material_;
    }
    const tinygltf::Material& gm = at(model_.materials, index, "material", ref);
    uint32_t& id = materials_[static_cast<size_t>(index)];
    if (id != UINT32_MAX) return id;
    const Ptr p = "/materials/" + std::to_string(index);
    GltfMaterialParams mp;
    mp.name = gm.name;
    const auto& pbr = gm.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() >= 3)
      mp.base_color = Color(static_cast<float>(pbr.baseColorFactor[0]),
                            static_cast<float>(pbr.baseColorFactor[1]),
                            static_cast<float>(pbr.baseColorFactor[2]));
    mp.metallic = static_cast<float>(pbr.metallicFactor);
    mp.roughness = static_cast<float>(pbr.roughnessFactor);
    for (float v : {mp.base_color.r, mp.base_color.g, mp.base_color.b, mp.metallic, mp.roughness})
      if (!std::isfinite(v)) fail(p + "/pbrMetallicRoughness", "expected finite factors");
    if (auto e = gm.extensions.find("KHR_materials_transmission"); e != gm.extensions.end())
      mp.transmission = static_cast<float>(number_or(e->second, "transmissionFactor", 0.0));
    if (auto e = gm.extensions.find("KHR_materials_ior"); e != gm.extensions.end())
      mp.ior = static_cast<float>(number_or(e->second, "ior", 1.5));
    if (auto e = gm.extensions.find("KHR_materials_volume"); e != gm.extensions.end()) {
      const tinygltf::Value& v = e->second;
      mp.thickness = static_cast<float>(number_or(v, "thicknessFactor", 0.0));
      if (v.IsObject() && v.Has("thicknessTexture"))
        b_.scene().warnings.add(path_ + ": " + p +
                                ": thicknessTexture is not read (thicknessFactor > 0 alone makes "
                                "the mesh a refracting volume)");
      mp.attenuation_distance = static_cast<float>(number_or(v, "attenuationDistance", kInfinity));
      if (v.IsObject() && v.Has("attenuationColor") && v.Get("attenuationColor").IsArray() &&
          v.Get("attenuationColor").ArrayLen() == 3) {
        const tinygltf::Value& c = v.Get("attenuationColor");
        for (int k = 0; k < 3; ++k)
          if (c.Get(k).IsNumber())
            mp.attenuation_color[k] = static_cast<float>(c.Get(k).GetNumberAsDouble());
      }
    }
    for (float v : {mp.transmission, mp.ior, mp.thickness, mp.attenuation_color.r,
                    mp.attenuation_color.g, mp.attenuation_color.b})
      if (!std::isfinite(v)) fail(p + "/extensions", "expected finite numbers");
    if (!(mp.ior >= 1.f) && mp.ior != 0.f)
      fail(p + "/extensions/KHR_materials_ior/ior", "expected >= 1");
    if (mp.ior == 0.f) mp.ior = 1.5f;  // the extension's "0: infinitely thin" is not ours to model
    double alpha = pbr.baseColorFactor.size() >= 4 ? pbr.baseColorFactor[3] : 1.0;
    if (!std::isfinite(alpha)) fail(p + "/pbrMetallicRoughness", "expected finite factors");
    if (pbr.metallicRoughnessTexture.index >= 0)
      mp.metallic_roughness_texture = static_cast<int32_t>(
          texture(pbr.metallicRoughnessTexture,
                  p + "/pbrMetallicRoughness/metallicRoughnessTexture", false, has_uvs));
    if (auto e = gm.extensions.find("KHR_materials_transmission"); e != gm.extensions.end())
      mp.transmission_texture = optional_texture(
          e->second, "transmissionTexture",
          p + "/extensions/KHR_materials_transmission/transmissionTexture", has_uvs);
    Material m = classify_gltf_material(mp);
    m.pbr = static_cast<const PbrParams&>(mp);
    if (pbr.baseColorTexture.index >= 0)
      m.diffuse_texture = static_cast<int32_t>(texture(
          pbr.baseColorTexture, p + "/pbrMetallicRoughness/baseColorTexture", true, has_uvs));
    // Emission: factor x texture x KHR_materials_emissive_strength.
    if (gm.emissiveFactor.size() == 3) {
      m.emission =
          Color(static_cast<float>(gm.emissiveFactor[0]), static_cast<float>(gm.emissiveFactor[1]),
                static_cast<float>(gm.emissiveFactor[2]));
      if (!std::isfinite(m.emission.r + m.emission.g + m.emission.b) ||
          glm::any(glm::lessThan(m.emission, Color(0.f))))
        fail(p + "/emissiveFactor", "expected three non-negative numbers");
    }
    if (auto e = gm.extensions.find("KHR_materials_emissive_strength"); e != gm.extensions.end()) {
      const double strength = number_or(e->second, "emissiveStrength", 1.0);
      if (!(strength >= 0 && std::isfinite(strength)))
        fail(p + "/extensions/KHR_materials_emissive_strength/emissiveStrength",
             "expected a non-negative number");
      m.emission *= static_cast<float>(strength);
    }
    if (gm.emissiveTexture.index >= 0) {
      m.emission_texture =
          static_cast<int32_t>(texture(gm.emissiveTexture, p + "/emissiveTexture", true, has_uvs));
      if (gm.emissiveFactor.size() != 3) m.emission = Color(0.f);  // the spec's default factor
    }
    if (gm.normalTexture.index >= 0) {
      m.normal_texture = static_cast<int32_t>(
          texture(gm.normalTexture.index, gm.normalTexture.texCoord, gm.normalTexture.extensions,
                  p + "/normalTexture", false, has_uvs));
      m.normal_scale = static_cast<float>(gm.normalTexture.scale);
      if (!std::isfinite(m.normal_scale)) fail(p + "/normalTexture/scale", "expected a number");
    }
    if (gm.occlusionTexture.index >= 0 && !warned_occlusion_) {
      b_.scene().warnings.add(path_ + ": " + p +
                              ": occlusionTexture is not used (Whitted's ambient term has no "
                              "occlusion)");
      warned_occlusion_ = true;
    }
    // Alpha: the base colour's alpha (factor x texture x COLOR_0) against the cutoff.
    m.alpha = static_cast<float>(std::clamp(alpha, 0.0, 1.0));
    m.alpha_from_diffuse_texture = m.diffuse_texture >= 0;
    if (gm.alphaMode == "MASK") {
      m.alpha_mode = AlphaMode::kMask;
      m.alpha_cutoff = static_cast<float>(gm.alphaCutoff);
      if (!std::isfinite(m.alpha_cutoff) || m.alpha_cutoff < 0.f)
        fail(p + "/alphaCutoff", "expected a non-negative number");
    } else if (gm.alphaMode == "BLEND") {
      m.alpha_mode = AlphaMode::kBlend;
    } else if (gm.alphaMode != "OPAQUE" && !gm.alphaMode.empty()) {
      fail(p + "/alphaMode", "expected 'OPAQUE', 'MASK' or 'BLEND', got '" + gm.alphaMode + "'");
    }
    m.double_sided = gm.doubleSided;
    id = b_.add_material(std::move(m));
    return id;
  }

  /// A texture named inside an extension object (`key`: {"index": …, "texCoord": …}), or -1.
  int32_t optional_texture(const tinygltf::Value& ext, const char* key, const Ptr& p,
                           bool has_uvs) {
    if (!ext.IsObject() || !ext.Has(key)) return -1;
    const tinygltf::Value& info = ext.Get(key);
    if (!info.IsObject() || !info.Has("index") || !info.Get("index").IsNumber())
      fail(p, "expected an object with a texture 'index'");
    const int tex_coord = info.Has("texCoord") && info.Get("texCoord").IsNumber()
                              ? info.Get("texCoord").GetNumberAsInt()
                              : 0;
    tinygltf::ExtensionMap extensions;
    if (info.Has("extensions") && info.Get("extensions").IsObject()) {
      const tinygltf::Value& e = info.Get("extensions");
      for (const std::string& k : e.Keys()) extensions[k] = e.Get(k);
    }
    return static_cast<int32_t>(
        texture(info.Get("index").GetNumberAsInt(), tex_coord, extensions, p, false, has_uvs));
  }

  uint32_t texture(const tinygltf::TextureInfo& info, const Ptr& p, bool srgb, bool has_uvs) {
    return texture(info.index, info.texCoord, info.extensions, p, srgb, has_uvs);
  }

  uint32_t texture(int index, int tex_coord, const tinygltf::ExtensionMap& extensions, const Ptr& p,
                   bool srgb, bool has_uvs) {
    const tinygltf::Texture& t = at(model_.textures, index, "texture", p + "/index");
    const Ptr tp = "/textures/" + std::to_string(index);
    const tinygltf::Image& img = at(model_.images, t.source, "image", tp + "/source");
    const Ptr ip = "/images/" + std::to_string(t.source);
    Texture tex;
    tex.flip_v = false;  // glTF's uv (0, 0) is the first pixel, as for OIIO
    tex.srgb = srgb;     // colour (base, emissive) is sRGB by the spec; data is linear
    tex.referenced_by = path_ + " " + p;
    const bool external = !img.uri.empty() && img.uri.rfind("data:", 0) != 0;
    if (external) {
      tex.file = resolve_relative(path_, percent_decoded(img.uri));
      try {
        b_.check_input(tex.file);
      } catch (const InputError& e) {
        fail(ip + "/uri", std::string("image: ") + e.what());
      }
    } else {
      if (img.image.empty()) fail(ip, "image has no data");
      tex.file = path_ + "#images/" + std::to_string(t.source);
      tex.embedded = std::make_shared<const std::vector<unsigned char>>(img.image);
      const auto& d = img.image;
      if (d.size() >= 8 && std::memcmp(d.data(), "\x89PNG", 4) == 0)
        tex.embedded_format = "png";
      else if (d.size() >= 3 && d[0] == 0xFF && d[1] == 0xD8)
        tex.embedded_format = "jpeg";
      else
        fail(ip, "embedded image is neither PNG nor JPEG");
    }
    if (t.sampler >= 0) {
      const tinygltf::Sampler& s = at(model_.samplers, t.sampler, "sampler", tp + "/sampler");
      auto wrap = [](int w) {
        return w == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE     ? TextureWrap::kClamp
               : w == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT ? TextureWrap::kMirror
                                                            : TextureWrap::kRepeat;
      };
      tex.wrap_s = wrap(s.wrapS);
      tex.wrap_t = wrap(s.wrapT);
      if (s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST) tex.filter = TextureFilter::kNearest;
      if (s.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST ||
          s.minFilter == TINYGLTF_TEXTURE_FILTER_LINEAR)
        tex.mipmap = false;
    }
    if (auto e = extensions.find("KHR_texture_transform"); e != extensions.end()) {
      const tinygltf::Value& v = e->second;
      if (v.IsObject() && v.Has("texCoord") && v.Get("texCoord").IsNumber())
        tex_coord = v.Get("texCoord").GetNumberAsInt();
      auto pair = [&](const char* key, Vec2 fallback) {
        if (!v.IsObject() || !v.Has(key) || !v.Get(key).IsArray() || v.Get(key).ArrayLen() != 2)
          return fallback;
        const tinygltf::Value& a = v.Get(key);
        if (!a.Get(0).IsNumber() || !a.Get(1).IsNumber()) return fallback;
        return Vec2(static_cast<float>(a.Get(0).GetNumberAsDouble()),
                    static_cast<float>(a.Get(1).GetNumberAsDouble()));
      };
      const Vec2 offset = pair("offset", Vec2(0.f)), scale = pair("scale", Vec2(1.f));
      const float rot = static_cast<float>(number_or(v, "rotation", 0.0));
      if (!std::isfinite(offset.x + offset.y + scale.x + scale.y + rot))
        fail(p + "/extensions/KHR_texture_transform", "expected finite numbers");
      // The extension's README matrix turns the image the wrong way in glTF's
      // v-down coordinates (KhronosGroup/glTF issue 1563); glTF viewers (Babylon.js,
      // three.js, Blender's importer) turn it by -rotation in v-up terms.
      tex.uv_matrix = uv_transform_matrix(offset, -rot, scale);
    }
    if (tex_coord < 0 || tex_coord > 1) {
      b_.scene().warnings.add(
          path_ + ": " + p + "/texCoord: TEXCOORD_" + std::to_string(tex_coord) +
          " is not supported (TEXCOORD_0 and TEXCOORD_1 are); using TEXCOORD_0");
      tex_coord = 0;
    }
    tex.uv_set = tex_coord;
    if (!has_uvs && !warned_no_uvs_) {
      b_.scene().warnings.add(path_ + ": " + p + ": texture on a primitive without TEXCOORD_0");
      warned_no_uvs_ = true;
    }
    return b_.add_texture(std::move(tex));
  }

  // ---- lights and cameras -----------------------------------------------------------
  void light(int index, const Ptr& ref, const DMat4& world) {
    const tinygltf::Light& l = at(model_.lights, index, "light", ref);
    const Ptr p = "/extensions/KHR_lights_punctual/lights/" + std::to_string(index);
    LightSpec s;
    Color color(1.f);
    if (l.color.size() == 3)
      color = Color(static_cast<float>(l.color[0]), static_cast<float>(l.color[1]),
                    static_cast<float>(l.color[2]));
    if (!std::isfinite(color.r + color.g + color.b) || glm::any(glm::lessThan(color, Color(0.f))))
      fail(p + "/color", "expected three non-negative numbers");
    if (!std::isfinite(l.intensity) || l.intensity < 0)
      fail(p + "/intensity", "expected a non-negative number");
    // Candela (point, spot) and lux (directional) are radiometric here through the
    // Lambertian 1/pi: kd L (n.l) then equals (kd / pi) E (n.l), glTF's own result.
    s.light.radiance = color * static_cast<float>(l.intensity / kPi);
    s.position = DVec3(world * glm::dvec4(0, 0, 0, 1));
    s.direction = DVec3(world * glm::dvec4(0, 0, -1, 0));
    if (!(glm::length(s.direction) > 0)) s.direction = DVec3(0, 0, -1);
    if (l.type == "directional") {
      s.light.type = LightType::kDirectional;
    } else if (l.type == "point" || l.type == "spot") {
      s.light.type = l.type == "point" ? LightType::kPoint : LightType::kSpot;
      s.light.attenuation = Vec3(0.f, 0.f, 1.f);  // inverse square
      if (l.range > 0 && std::isfinite(l.range)) s.light.range = static_cast<float>(l.range);
      if (l.type == "spot") {
        const double inner = l.spot.innerConeAngle, outer = l.spot.outerConeAngle;
        if (!(inner >= 0 && inner < outer && outer <= kPi / 2 + 1e-9))
          fail(p + "/spot", "expected 0 <= innerConeAngle < outerConeAngle <= pi/2");
        s.light.cos_inner = static_cast<float>(std::cos(inner));
        s.light.cos_outer = static_cast<float>(std::cos(outer));
        s.light.spot_falloff = SpotFalloff::kLinearSquared;
      }
    } else {
      fail(p + "/type", "expected 'directional', 'point' or 'spot', got '" + l.type + "'");
    }
    b_.add_light(s);
  }

  void choose_camera() {
    if (cameras_.empty()) {
      if (!options_.camera.empty())
        throw InputError(path_ + ": --camera " + options_.camera + ": the file has no cameras");
      b_.scene().warnings.add(path_ + ": no camera in glTF file; using the default framing");
      return;
    }
    size_t chosen = 0;
    if (!options_.camera.empty()) {
      const std::string& want = options_.camera;
      bool found = false;
      if (want.find_first_not_of("0123456789") == std::string::npos && want.size() < 10) {
        chosen = std::stoul(want);
        found = chosen < cameras_.size();
      } else {
        for (size_t i = 0; i < cameras_.size() && !found; ++i)
          if (model_.nodes[static_cast<size_t>(cameras_[i].node)].name == want ||
              model_.cameras[static_cast<size_t>(cameras_[i].camera)].name == want) {
            chosen = i;
            found = true;
          }
      }
      if (!found)
        throw InputError(path_ + ": --camera " + want + ": no such camera (the file has " +
                         std::to_string(cameras_.size()) + ", numbered from 0, or give a name)");
    }
    for (const CameraNode& c : cameras_) {
      const tinygltf::Camera& cam = model_.cameras[static_cast<size_t>(c.camera)];
      std::string label = model_.nodes[static_cast<size_t>(c.node)].name;
      if (!cam.name.empty()) label += (label.empty() ? "" : " / ") + cam.name;
      b_.scene().catalogue.cameras.push_back((label.empty() ? "(unnamed)" : label) + " (" +
                                             cam.type + ")");
    }
    b_.scene().catalogue.camera = static_cast<int>(chosen);
    const CameraNode& cn = cameras_[chosen];
    const tinygltf::Camera& c = model_.cameras[static_cast<size_t>(cn.camera)];
    const Ptr p = "/cameras/" + std::to_string(cn.camera);
    CameraSpec spec;
    spec.eye = DVec3(cn.world * glm::dvec4(0, 0, 0, 1));
    const DVec3 forward = DVec3(cn.world * glm::dvec4(0, 0, -1, 0));
    spec.look_at = spec.eye + forward;
    spec.up = DVec3(cn.world * glm::dvec4(0, 1, 0, 0));
    double aspect = 0;
    if (c.type == "perspective") {
      const double yfov = c.perspective.yfov;
      if (!(yfov > 0 && yfov < kPi)) fail(p + "/perspective/yfov", "expected radians in (0, pi)");
      spec.type = CameraType::kPerspective;
      spec.fov_y_deg = yfov * 180.0 / kPi;
      aspect = c.perspective.aspectRatio;
    } else if (c.type == "orthographic") {
      const double ymag = c.orthographic.ymag, xmag = c.orthographic.xmag;
      if (!(ymag > 0 && std::isfinite(ymag)))
        fail(p + "/orthographic/ymag", "expected a positive number");
      spec.type = CameraType::kOrthographic;
      spec.ortho_height = 2.0 * ymag;  // ymag is a half extent
      if (xmag > 0 && std::isfinite(xmag)) aspect = xmag / ymag;
    } else {
      fail(p + "/type", "expected 'perspective' or 'orthographic'");
    }
    b_.set_camera(spec);
    // No image size in glTF: 480 rows, the camera's aspect when it gives one.
    if (aspect > 0 && std::isfinite(aspect)) {
      ImageSize& img = b_.scene().image;
      img.height = 480;
      img.width =
          static_cast<int>(std::clamp(std::lround(480 * aspect), 1L, long{b_.limits().image_size}));
    }
  }
};

}  // namespace

void load_gltf(SceneBuilder& builder, const std::string& path, const DMat4& xf,
               const GltfOptions& options) {
  GltfLoader(builder, path, options).load(xf);
}

}  // namespace whitted
