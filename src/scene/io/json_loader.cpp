#include "scene/io/json_loader.h"

#include "scene/io/gltf_loader.h"
#include "scene/io/json_reader.h"
#include "scene/io/load.h"
#include "scene/io/nff_loader.h"
#include "scene/io/obj_loader.h"
#include "scene/io/ply_loader.h"
#include "scene/limits.h"
#include "scene/shapes.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <map>

namespace whitted {

namespace {

using Ptr = std::string;

class JsonSceneLoader {
 public:
  JsonSceneLoader(SceneBuilder& b, const std::string& path, JsonIncludes& includes)
      : b_(b), r_(path), path_(path), includes_(includes), stack_(includes.stack) {}

  void load(const DMat4& xf, bool top_level) {
    std::shared_ptr<const Json>& cached = includes_.docs[path_];
    if (!cached) {
      const std::string text = b_.read_input(path_);
      if (text.find_first_not_of(" \t\r\n") == std::string::npos)
        throw InputError(path_ + ": empty file (expected a JSON scene object)");
      cached = std::make_shared<const Json>(r_.parse(text));
    }
    const std::shared_ptr<const Json> keep = cached;  // the map may rehash below
    const Json& doc = *keep;
    r_.expect_object(doc, "", {"camera", "image", "render", "materials", "lights", "objects"});
    if (top_level) {
      const Json* cam = JsonReader::find(doc, "camera");
      if (!cam) r_.fail("", "missing required key 'camera'");
      camera(*cam, "/camera");
      if (const Json* img = JsonReader::find(doc, "image")) image(*img, "/image");
      if (const Json* rs = JsonReader::find(doc, "render")) render(*rs, "/render");
    }
    // A file included many times defines its materials once: copies of its
    // objects then share material ids (and duplicate triangles are found).
    if (auto known = includes_.materials.find(path_); known != includes_.materials.end()) {
      material_ids_ = known->second;
    } else {
      if (const Json* m = JsonReader::find(doc, "materials")) materials(*m, "/materials");
      includes_.materials.emplace(path_, material_ids_);
    }
    if (const Json* l = JsonReader::find(doc, "lights")) lights(*l, "/lights", xf);
    if (const Json* o = JsonReader::find(doc, "objects")) objects(*o, "/objects", xf);
  }

 private:
  SceneBuilder& b_;
  JsonReader r_;
  std::string path_;
  JsonIncludes& includes_;
  std::vector<std::string>& stack_;
  std::map<std::string, uint32_t> material_ids_;

  // ---- top-level settings -------------------------------------------------
  void camera(const Json& j, const Ptr& p) {
    r_.expect_object(j, p, {"type", "eye", "look_at", "up", "fov_y_deg", "height"});
    CameraSpec c;
    const Json* type = JsonReader::find(j, "type");
    if (!type) r_.fail(p, "missing required key 'type' (perspective or orthographic)");
    std::string t = r_.string(*type, p + "/type");
    if (t == "perspective")
      c.type = CameraType::kPerspective;
    else if (t == "orthographic")
      c.type = CameraType::kOrthographic;
    else
      r_.fail(p + "/type", "expected 'perspective' or 'orthographic', got '" + t + "'");
    auto need = [&](const char* key) -> const Json& {
      const Json* v = JsonReader::find(j, key);
      if (!v) r_.fail(p, std::string("missing required key '") + key + "'");
      return *v;
    };
    c.eye = r_.vec3(need("eye"), p + "/eye");
    c.look_at = r_.vec3(need("look_at"), p + "/look_at");
    if (const Json* up = JsonReader::find(j, "up")) c.up = r_.vec3(*up, p + "/up");
    if (c.type == CameraType::kPerspective) {
      if (JsonReader::find(j, "height"))
        r_.fail(p + "/height", "only orthographic cameras take 'height'");
      if (const Json* f = JsonReader::find(j, "fov_y_deg")) {
        c.fov_y_deg = r_.number(*f, p + "/fov_y_deg");
        if (!(c.fov_y_deg > 0 && c.fov_y_deg < 180))
          r_.fail(p + "/fov_y_deg",
                  "expected a field of view in (0, 180) degrees, got " + f->dump());
      }
    } else {
      if (JsonReader::find(j, "fov_y_deg"))
        r_.fail(p + "/fov_y_deg", "only perspective cameras take 'fov_y_deg'");
      if (const Json* h = JsonReader::find(j, "height"))
        c.ortho_height = r_.positive(*h, p + "/height");
    }
    if (!(glm::length(c.look_at - c.eye) > 0))
      r_.fail(p + "/look_at", "equals eye: no view direction");
    DVec3 f = glm::normalize(c.look_at - c.eye);
    if (!(glm::length(c.up) > 0) || !(glm::length(glm::cross(f, glm::normalize(c.up))) > 1e-9))
      r_.fail(p + "/up", "is parallel to the view direction (or zero)");
    b_.set_camera(c);
  }

  void image(const Json& j, const Ptr& p) {
    r_.expect_object(j, p, {"width", "height"});
    ImageSize& s = b_.scene().image;
    if (const Json* w = JsonReader::find(j, "width"))
      s.width = static_cast<int>(r_.integer(*w, p + "/width", 1, b_.limits().image_size));
    if (const Json* h = JsonReader::find(j, "height"))
      s.height = static_cast<int>(r_.integer(*h, p + "/height", 1, b_.limits().image_size));
    const std::string film = b_.limits().check_film(s.width, s.height, false, false);
    if (!film.empty()) r_.fail(p, film);
  }

  void render(const Json& j, const Ptr& p) {
    r_.expect_object(
        j, p,
        {"max_depth", "min_contribution", "spp", "background", "ambient", "transmissive_shadows",
         "error_color", "exposure", "tonemap", "environment", "fog"});
    RenderSettings& s = b_.scene().settings;
    if (const Json* v = JsonReader::find(j, "max_depth"))
      s.max_depth = static_cast<int>(r_.integer(*v, p + "/max_depth", 0, b_.limits().depth));
    if (const Json* v = JsonReader::find(j, "min_contribution"))
      s.min_contribution = static_cast<float>(r_.non_negative(*v, p + "/min_contribution"));
    if (const Json* v = JsonReader::find(j, "spp"))
      s.spp = static_cast<int>(r_.integer(*v, p + "/spp", 1, b_.limits().spp));
    if (const Json* v = JsonReader::find(j, "background"))
      s.background = r_.color(*v, p + "/background");
    if (const Json* v = JsonReader::find(j, "ambient")) s.ambient = r_.color(*v, p + "/ambient");
    if (const Json* v = JsonReader::find(j, "transmissive_shadows"))
      s.transmissive_shadows = r_.boolean(*v, p + "/transmissive_shadows");
    if (const Json* v = JsonReader::find(j, "error_color"))
      s.error_color = r_.color(*v, p + "/error_color");
    if (const Json* v = JsonReader::find(j, "exposure")) {
      s.exposure = r_.number(*v, p + "/exposure");
      if (!(std::abs(s.exposure) <= 64)) r_.fail(p + "/exposure", "expected stops in [-64, 64]");
    }
    if (const Json* v = JsonReader::find(j, "tonemap")) {
      s.tonemap = r_.string(*v, p + "/tonemap");
      static const char* const kNames[] = {"clamp", "reinhard", "aces", "agx", "pbr-neutral"};
      if (std::find(std::begin(kNames), std::end(kNames), s.tonemap) == std::end(kNames))
        r_.fail(p + "/tonemap",
                "expected 'clamp', 'reinhard', 'aces', 'agx' or 'pbr-neutral', got '" + s.tonemap +
                    "'");
    }
    if (const Json* v = JsonReader::find(j, "environment")) environment(*v, p + "/environment");
    if (const Json* v = JsonReader::find(j, "fog")) fog(*v, p + "/fog");
  }

  /// {"mode": "linear", "start", "end"} | {"mode": "exp" | "exp2", "density"} |
  /// {"mode": "height", "density", "base", "falloff"}, each with an optional "color".
  void fog(const Json& j, const Ptr& p) {
    using Mode = RenderSettings::Fog::Mode;
    RenderSettings::Fog& f = b_.scene().settings.fog;
    if (!j.is_object()) r_.fail(p, "expected an object with a \"mode\"");
    const Json* mode = JsonReader::find(j, "mode");
    if (!mode) r_.fail(p, "missing required key 'mode'");
    const std::string m = r_.string(*mode, p + "/mode");
    auto required = [&](const char* key) -> const Json& {
      const Json* v = JsonReader::find(j, key);
      if (!v)
        r_.fail(p, std::string("missing required key '") + key + "' for fog mode '" + m + "'");
      return *v;
    };
    auto finite = [&](const char* key) {
      const double v = r_.number(required(key), p + "/" + key);
      if (!(std::abs(v) <= 3.4e38)) r_.fail(p + "/" + key, "expected a finite number");
      return static_cast<float>(v);
    };
    auto density = [&] {
      const double d = r_.non_negative(required("density"), p + "/density");
      if (!(d <= 3.4e38)) r_.fail(p + "/density", "expected a density a float can hold");
      return static_cast<float>(d);
    };
    if (m == "linear") {
      r_.expect_object(j, p, {"mode", "start", "end", "color"});
      f.mode = Mode::kLinear;
      f.start = finite("start");
      f.end = finite("end");
      if (!(f.start >= 0.f)) r_.fail(p + "/start", "expected a distance >= 0");
      if (!(f.end > f.start)) r_.fail(p + "/end", "expected a distance beyond 'start'");
    } else if (m == "exp" || m == "exp2") {
      r_.expect_object(j, p, {"mode", "density", "color"});
      f.mode = m == "exp" ? Mode::kExp : Mode::kExp2;
      f.density = density();
    } else if (m == "height") {
      r_.expect_object(j, p, {"mode", "density", "base", "falloff", "color"});
      f.mode = Mode::kHeight;
      f.density = density();
      f.base = finite("base");
      f.falloff = finite("falloff");
      if (!(f.falloff > 0.f)) r_.fail(p + "/falloff", "expected a height > 0");
    } else {
      r_.fail(p + "/mode", "expected 'linear', 'exp', 'exp2' or 'height', got '" + m + "'");
    }
    if (const Json* v = JsonReader::find(j, "color")) f.color = r_.color(*v, p + "/color");
  }

  /// "sky.exr", or {"file", "rotation_deg", "intensity"}.
  void environment(const Json& j, const Ptr& p) {
    RenderSettings::Environment& env = b_.scene().settings.environment;
    const Json* file = &j;
    if (j.is_object()) {
      r_.expect_object(j, p, {"file", "rotation_deg", "intensity"});
      file = JsonReader::find(j, "file");
      if (!file) r_.fail(p, "missing required key 'file'");
      if (const Json* v = JsonReader::find(j, "rotation_deg"))
        env.rotation_deg = static_cast<float>(r_.number(*v, p + "/rotation_deg"));
      if (const Json* v = JsonReader::find(j, "intensity"))
        env.intensity = static_cast<float>(r_.non_negative(*v, p + "/intensity"));
    }
    const Ptr fp = j.is_object() ? p + "/file" : p;
    const std::string name = resolve_relative(path_, r_.string(*file, fp));
    require_file(name, fp);
    env.texture = static_cast<int32_t>(b_.add_texture(environment_texture(name, path_ + " " + p)));
  }

  // ---- materials and lights -----------------------------------------------
  /// "absorption" (sigma_a per unit length), or glTF KHR_materials_volume's
  /// "attenuation_color" and "attenuation_distance": sigma_a = -ln(c) / d.
  void volume(const Json& m, const Ptr& mp, Material& mat) {
    const Json* absorption = JsonReader::find(m, "absorption");
    const Json* color = JsonReader::find(m, "attenuation_color");
    const Json* distance = JsonReader::find(m, "attenuation_distance");
    if (absorption && (color || distance))
      r_.fail(mp + "/absorption",
              "give either 'absorption' or 'attenuation_color' with 'attenuation_distance', not "
              "both");
    if (absorption) mat.absorption = r_.color_or_number(*absorption, mp + "/absorption");
    if (color || distance) {
      if (!color) r_.fail(mp, "'attenuation_distance' needs 'attenuation_color'");
      if (!distance) r_.fail(mp, "'attenuation_color' needs 'attenuation_distance'");
      const Color c = r_.color(*color, mp + "/attenuation_color");
      for (size_t i = 0; i < 3; ++i)
        if (!(c[static_cast<int>(i)] > 0.f && c[static_cast<int>(i)] <= 1.f))
          r_.fail(JsonReader::child(mp + "/attenuation_color", i),
                  "expected a share of light in (0, 1] left after 'attenuation_distance'");
      const double d = r_.positive(*distance, mp + "/attenuation_distance");
      if (!(d <= 3.4e38)) r_.fail(mp + "/attenuation_distance", "expected a finite distance");
      mat.absorption = -glm::log(c) / static_cast<float>(d);
      if (!std::isfinite(max_component(mat.absorption)))
        r_.fail(mp + "/attenuation_distance",
                "too short for its colour: the absorption per unit length overflows a float");
    }
  }

  void materials(const Json& j, const Ptr& p) {
    if (!j.is_object()) r_.fail(p, "expected an object mapping names to materials");
    for (auto it = j.begin(); it != j.end(); ++it) {
      const Ptr mp = JsonReader::child(p, it.key());
      const Json& m = it.value();
      r_.expect_object(
          m, mp,
          {"ambient", "diffuse", "specular", "shininess", "reflective", "transmissive", "ior",
           "fresnel", "specular_model", "diffuse_texture", "diffuse_checker", "emission",
           "priority", "absorption", "attenuation_color", "attenuation_distance"});
      Material mat = default_material();
      mat.name = it.key();
      if (const Json* v = JsonReader::find(m, "diffuse"))
        mat.diffuse = r_.color(*v, mp + "/diffuse");
      mat.ambient = mat.diffuse;
      if (const Json* v = JsonReader::find(m, "ambient"))
        mat.ambient = r_.color(*v, mp + "/ambient");
      if (const Json* v = JsonReader::find(m, "specular"))
        mat.specular = r_.color(*v, mp + "/specular");
      if (const Json* v = JsonReader::find(m, "shininess"))
        mat.shininess = static_cast<float>(r_.non_negative(*v, mp + "/shininess"));
      if (const Json* v = JsonReader::find(m, "reflective"))
        mat.reflective = r_.color_or_number(*v, mp + "/reflective");
      if (const Json* v = JsonReader::find(m, "transmissive"))
        mat.transmissive = r_.color_or_number(*v, mp + "/transmissive");
      if (const Json* v = JsonReader::find(m, "ior"))
        mat.ior = static_cast<float>(r_.positive(*v, mp + "/ior"));
      if (const Json* v = JsonReader::find(m, "fresnel"))
        mat.fresnel = r_.boolean(*v, mp + "/fresnel");
      if (const Json* v = JsonReader::find(m, "emission"))
        mat.emission = r_.color(*v, mp + "/emission");
      if (const Json* v = JsonReader::find(m, "priority"))
        mat.priority = static_cast<int32_t>(r_.integer(*v, mp + "/priority", -1000000, 1000000));
      volume(m, mp, mat);
      if (const Json* v = JsonReader::find(m, "specular_model")) {
        std::string s = r_.string(*v, mp + "/specular_model");
        if (s == "phong")
          mat.specular_model = SpecularModel::kPhong;
        else if (s == "blinn")
          mat.specular_model = SpecularModel::kBlinn;
        else
          r_.fail(mp + "/specular_model", "expected 'phong' or 'blinn', got '" + s + "'");
      }
      const Json* tex = JsonReader::find(m, "diffuse_texture");
      const Json* chk = JsonReader::find(m, "diffuse_checker");
      if (tex && chk)
        r_.fail(mp, "a material takes 'diffuse_texture' or 'diffuse_checker', not both");
      if (tex)
        mat.diffuse_texture = static_cast<int32_t>(image_texture(*tex, mp + "/diffuse_texture"));
      if (chk) mat.diffuse_texture = static_cast<int32_t>(checker(*chk, mp + "/diffuse_checker"));
      material_ids_[it.key()] = b_.add_material(std::move(mat));
    }
  }

  /// "file.png", or {"file", "wrap", "filter", "mipmap", "uv_scale", "uv_offset", "uv_rotate_deg"}.
  uint32_t image_texture(const Json& j, const Ptr& p) {
    Texture t;
    t.referenced_by = path_ + " " + p;
    const Json* file = &j;
    if (j.is_object()) {
      r_.expect_object(
          j, p, {"file", "wrap", "filter", "mipmap", "uv_scale", "uv_offset", "uv_rotate_deg"});
      file = JsonReader::find(j, "file");
      if (!file) r_.fail(p, "missing required key 'file'");
      if (const Json* w = JsonReader::find(j, "wrap")) {
        std::string v = r_.string(*w, p + "/wrap");
        if (v == "repeat")
          t.wrap_s = t.wrap_t = TextureWrap::kRepeat;
        else if (v == "clamp")
          t.wrap_s = t.wrap_t = TextureWrap::kClamp;
        else if (v == "mirror")
          t.wrap_s = t.wrap_t = TextureWrap::kMirror;
        else
          r_.fail(p + "/wrap", "expected 'repeat', 'clamp' or 'mirror', got '" + v + "'");
      }
      if (const Json* f = JsonReader::find(j, "filter")) {
        std::string v = r_.string(*f, p + "/filter");
        if (v == "nearest")
          t.filter = TextureFilter::kNearest;
        else if (v == "linear")
          t.filter = TextureFilter::kLinear;
        else if (v == "cubic")
          t.filter = TextureFilter::kCubic;
        else
          r_.fail(p + "/filter", "expected 'nearest', 'linear' or 'cubic', got '" + v + "'");
      }
      if (const Json* m = JsonReader::find(j, "mipmap")) t.mipmap = r_.boolean(*m, p + "/mipmap");
      t.uv_matrix = uv_transform(j, p);
    }
    const std::string name = r_.string(*file, j.is_object() ? p + "/file" : p);
    t.file = resolve_relative(path_, name);
    require_file(t.file, j.is_object() ? p + "/file" : p);
    return b_.add_texture(std::move(t));
  }

  /// {"colors": [a, b], "size": s, "space": "world" | "uv", plus the uv transform}.
  uint32_t checker(const Json& j, const Ptr& p) {
    r_.expect_object(j, p, {"colors", "size", "space", "uv_scale", "uv_offset", "uv_rotate_deg"});
    Texture t;
    t.kind = TextureKind::kChecker;
    t.referenced_by = path_ + " " + p;
    if (const Json* c = JsonReader::find(j, "colors")) {
      r_.expect_array(*c, p + "/colors");
      if (c->size() != 2) r_.fail(p + "/colors", "expected two colours");
      t.checker_a = r_.color_or_number((*c)[0], p + "/colors/0");
      t.checker_b = r_.color_or_number((*c)[1], p + "/colors/1");
    }
    if (const Json* v = JsonReader::find(j, "size")) {
      t.checker_size = static_cast<float>(r_.positive(*v, p + "/size"));
      if (!(t.checker_size >= std::numeric_limits<float>::min()) || !std::isfinite(t.checker_size))
        r_.fail(p + "/size", "expected a size a float can hold (1.2e-38 to 3.4e38)");
    }
    if (const Json* v = JsonReader::find(j, "space")) {
      std::string sp = r_.string(*v, p + "/space");
      if (sp == "world")
        t.checker_space = CheckerSpace::kWorld;
      else if (sp == "uv")
        t.checker_space = CheckerSpace::kUv;
      else
        r_.fail(p + "/space", "expected 'world' or 'uv', got '" + sp + "'");
    }
    t.uv_matrix = uv_transform(j, p);
    return b_.add_texture(std::move(t));
  }

  /// uv' = translate(offset) * rotate(deg) * scale(s) * uv.
  glm::mat3 uv_transform(const Json& j, const Ptr& p) const {
    Vec2 scale(1.f), offset(0.f);
    float deg = 0.f;
    auto pair = [&](const char* key, Vec2& out) {
      if (const Json* v = JsonReader::find(j, key)) {
        const Ptr kp = JsonReader::child(p, key);
        if (v->is_number()) {
          out = Vec2(static_cast<float>(r_.number(*v, kp)));
          return;
        }
        r_.expect_array(*v, kp);
        if (v->size() != 2) r_.fail(kp, "expected [u, v]");
        out = Vec2(static_cast<float>(r_.number((*v)[0], kp + "/0")),
                   static_cast<float>(r_.number((*v)[1], kp + "/1")));
      }
    };
    pair("uv_scale", scale);
    pair("uv_offset", offset);
    if (const Json* v = JsonReader::find(j, "uv_rotate_deg"))
      deg = static_cast<float>(r_.number(*v, p + "/uv_rotate_deg"));
    return uv_transform_matrix(offset, static_cast<float>(deg * kPi / 180.0), scale);
  }

  void lights(const Json& j, const Ptr& p, const DMat4& xf) {
    r_.expect_array(j, p);
    for (size_t i = 0; i < j.size(); ++i) {
      const Ptr lp = JsonReader::child(p, i);
      const Json& l = j[i];
      r_.expect_object(l, lp,
                       {"type", "position", "direction", "color", "intensity", "attenuation",
                        "inner_deg", "outer_deg"});
      const Json* type = JsonReader::find(l, "type");
      if (!type) r_.fail(lp, "missing required key 'type' (point, directional or spot)");
      std::string t = r_.string(*type, lp + "/type");
      LightSpec s;
      if (t == "point")
        s.light.type = LightType::kPoint;
      else if (t == "directional")
        s.light.type = LightType::kDirectional;
      else if (t == "spot")
        s.light.type = LightType::kSpot;
      else
        r_.fail(lp + "/type", "expected 'point', 'directional' or 'spot', got '" + t + "'");
      const bool positional = s.light.type != LightType::kDirectional;
      const bool directed = s.light.type != LightType::kPoint;
      auto need = [&](const char* key) -> const Json& {
        const Json* v = JsonReader::find(l, key);
        if (!v) r_.fail(lp, "a " + t + " light needs '" + key + "'");
        return *v;
      };
      auto refuse = [&](const char* key) {
        if (JsonReader::find(l, key))
          r_.fail(JsonReader::child(lp, key), "a " + t + " light takes no '" + key + "'");
      };
      if (positional)
        s.position = DVec3(xf * glm::dvec4(r_.vec3(need("position"), lp + "/position"), 1.0));
      else
        refuse("position");
      if (directed) {
        DVec3 d = r_.vec3(need("direction"), lp + "/direction");
        if (!(glm::length(d) > 0)) r_.fail(lp + "/direction", "is the zero vector");
        s.direction = DVec3(xf * glm::dvec4(d, 0.0));
      } else {
        refuse("direction");
      }
      Color color(1.f);
      if (const Json* v = JsonReader::find(l, "color")) color = r_.color(*v, lp + "/color");
      float intensity = 1.f;
      if (const Json* v = JsonReader::find(l, "intensity"))
        intensity = static_cast<float>(r_.non_negative(*v, lp + "/intensity"));
      s.light.radiance = color * intensity;
      if (const Json* v = JsonReader::find(l, "attenuation")) {
        if (!positional) r_.fail(lp + "/attenuation", "directional lights have no falloff");
        DVec3 a = r_.vec3(*v, lp + "/attenuation");
        if (a.x < 0 || a.y < 0 || a.z < 0 || !(a.x + a.y + a.z > 0))
          r_.fail(lp + "/attenuation",
                  "expected non-negative [constant, linear, quadratic], not all zero");
        s.light.attenuation = Vec3(a);
      }
      if (s.light.type == LightType::kSpot) {
        double inner = 0, outer = 30;
        if (const Json* v = JsonReader::find(l, "outer_deg"))
          outer = r_.number(*v, lp + "/outer_deg");
        if (const Json* v = JsonReader::find(l, "inner_deg"))
          inner = r_.number(*v, lp + "/inner_deg");
        else
          inner = outer;
        if (!(outer > 0 && outer <= 180))
          r_.fail(lp + "/outer_deg", "expected an angle in (0, 180]");
        if (!(inner >= 0 && inner <= outer))
          r_.fail(lp + "/inner_deg", "expected an angle in [0, outer_deg]");
        s.light.cos_inner = static_cast<float>(std::cos(inner * kPi / 180.0));
        s.light.cos_outer = static_cast<float>(std::cos(outer * kPi / 180.0));
      } else {
        refuse("inner_deg");
        refuse("outer_deg");
      }
      b_.add_light(s);
    }
  }

  // ---- objects ------------------------------------------------------------
  uint32_t material_ref(const Json& o, const Ptr& p) {
    const Json* m = JsonReader::find(o, "material");
    if (!m) return 0;
    std::string name = r_.string(*m, p + "/material");
    auto it = material_ids_.find(name);
    if (it == material_ids_.end()) r_.fail(p + "/material", "unknown material '" + name + "'");
    return it->second;
  }

  DMat4 transform(const Json& o, const Ptr& op, const DMat4& parent) {
    const Json* t = JsonReader::find(o, "transform");
    if (!t) return parent;
    const Ptr p = op + "/transform";
    r_.expect_object(*t, p, {"translate", "rotate_deg", "scale", "matrix"});
    DMat4 m(1.0);
    if (const Json* mat = JsonReader::find(*t, "matrix")) {
      if (t->size() != 1) r_.fail(p, "'matrix' cannot be combined with translate/rotate_deg/scale");
      if (!mat->is_array() || mat->size() != 16)
        r_.fail(p + "/matrix", "expected 16 numbers (row-major)");
      for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 4; ++col)
          m[col][row] =
              r_.number((*mat)[row * 4 + col], JsonReader::child(p + "/matrix", row * 4 + col));
      if (m[0][3] != 0 || m[1][3] != 0 || m[2][3] != 0 || m[3][3] != 1)
        r_.fail(p + "/matrix", "expected an affine matrix (last row 0 0 0 1)");
    } else {
      DVec3 scale(1.0), rot(0.0), trans(0.0);
      if (const Json* s = JsonReader::find(*t, "scale")) {
        if (s->is_number())
          scale = DVec3(r_.number(*s, p + "/scale"));
        else
          scale = r_.vec3(*s, p + "/scale");
      }
      if (const Json* r = JsonReader::find(*t, "rotate_deg")) rot = r_.vec3(*r, p + "/rotate_deg");
      if (const Json* tr = JsonReader::find(*t, "translate"))
        trans = r_.vec3(*tr, p + "/translate");
      m = glm::translate(DMat4(1.0), trans);
      m = glm::rotate(m, glm::radians(rot.z), DVec3(0, 0, 1));
      m = glm::rotate(m, glm::radians(rot.y), DVec3(0, 1, 0));
      m = glm::rotate(m, glm::radians(rot.x), DVec3(1, 0, 0));
      m = glm::scale(m, scale);
    }
    double det = glm::determinant(DMat3(m));
    if (!(std::fabs(det) > 1e-300) || !std::isfinite(det))
      r_.fail(p, "is singular (it flattens the object)");
    return parent * m;
  }

  DVec3 need_vec3(const Json& o, const Ptr& p, const char* key) {
    const Json* v = JsonReader::find(o, key);
    if (!v) r_.fail(p, std::string("missing required key '") + key + "'");
    return r_.vec3(*v, JsonReader::child(p, key));
  }
  double need_positive(const Json& o, const Ptr& p, const char* key) {
    const Json* v = JsonReader::find(o, key);
    if (!v) r_.fail(p, std::string("missing required key '") + key + "'");
    return r_.positive(*v, JsonReader::child(p, key));
  }
  DVec3 need_axis(const Json& o, const Ptr& p) {
    DVec3 a = need_vec3(o, p, "axis");
    if (!(glm::length(a) > 0)) r_.fail(p + "/axis", "is the zero vector");
    return a;
  }
  bool capped(const Json& o, const Ptr& p) {
    const Json* v = JsonReader::find(o, "capped");
    return v ? r_.boolean(*v, p + "/capped") : false;
  }

  void objects(const Json& j, const Ptr& p, const DMat4& xf) {
    r_.expect_array(j, p);
    for (size_t i = 0; i < j.size(); ++i) object(j[i], JsonReader::child(p, i), xf);
  }

  void object(const Json& o, const Ptr& p, const DMat4& parent) {
    if (!o.is_object()) r_.fail(p, "expected an object");
    const Json* type = JsonReader::find(o, "type");
    if (!type) r_.fail(p, "missing required key 'type'");
    const std::string t = r_.string(*type, p + "/type");
    if (t == "sphere") {
      r_.expect_object(o, p, {"type", "center", "radius", "material", "transform"});
      const DVec3 c = need_vec3(o, p, "center");
      const double r = need_positive(o, p, "radius");
      const uint32_t m = material_ref(o, p);
      const DMat4 xf = transform(o, p, parent);
      double s;
      if (is_similarity(xf, s))
        b_.add_sphere(DVec3(xf * glm::dvec4(c, 1.0)), r * s, m);
      else
        add_ellipsoid(b_, xf, c, DVec3(r), m);  // exact: a sheared sphere is an ellipsoid
    } else if (t == "ellipsoid") {
      r_.expect_object(o, p, {"type", "center", "radii", "material", "transform"});
      const DVec3 c = need_vec3(o, p, "center");
      const DVec3 radii = need_vec3(o, p, "radii");
      if (!(radii.x > 0 && radii.y > 0 && radii.z > 0))
        r_.fail(p + "/radii", "expected three positive radii");
      const uint32_t m = material_ref(o, p);
      add_ellipsoid(b_, transform(o, p, parent), c, radii, m);
    } else if (t == "plane") {
      r_.expect_object(o, p, {"type", "point", "normal", "material", "transform"});
      const DVec3 pt = need_vec3(o, p, "point");
      const DVec3 n = need_vec3(o, p, "normal");
      if (!(glm::length(n) > 0)) r_.fail(p + "/normal", "is the zero vector");
      const uint32_t m = material_ref(o, p);
      const DMat4 xf = transform(o, p, parent);
      const DMat3 normal_xf = glm::transpose(glm::inverse(DMat3(xf)));
      b_.add_plane(DVec3(xf * glm::dvec4(pt, 1.0)), normal_xf * n, m);
    } else if (t == "triangle") {
      r_.expect_object(o, p, {"type", "vertices", "material", "transform"});
      const Json* v = JsonReader::find(o, "vertices");
      if (!v) r_.fail(p, "missing required key 'vertices'");
      if (!v->is_array() || v->size() != 3)
        r_.fail(p + "/vertices", "expected 3 vertices [[x,y,z],[x,y,z],[x,y,z]]");
      std::vector<DVec3> pos;
      for (size_t k = 0; k < 3; ++k)
        pos.push_back(r_.vec3((*v)[k], JsonReader::child(p + "/vertices", k)));
      const uint32_t m = material_ref(o, p);
      add_mesh_data(pos, {glm::uvec3(0, 1, 2)}, {}, transform(o, p, parent), m);
    } else if (t == "mesh") {
      mesh(o, p, parent);
    } else if (t == "quadric") {
      r_.expect_object(o, p, {"type", "coefficients", "clip", "material", "transform"});
      const Json* cj = JsonReader::find(o, "coefficients");
      if (!cj) r_.fail(p, "missing required key 'coefficients'");
      if (!cj->is_array() || cj->size() != 10)
        r_.fail(p + "/coefficients", "expected 10 numbers A B C D E F G H I J");
      std::array<double, 10> c{};
      bool any_nonzero = false;
      for (size_t k = 0; k < 10; ++k) {
        c[k] = r_.number((*cj)[k], JsonReader::child(p + "/coefficients", k));
        any_nonzero = any_nonzero || (k < 9 && c[k] != 0);
      }
      if (!any_nonzero) r_.fail(p + "/coefficients", "all of A..I are zero: no surface");
      DVec3 lo(-INFINITY), hi(INFINITY);
      if (const Json* clip = JsonReader::find(o, "clip")) {
        r_.expect_object(*clip, p + "/clip", {"min", "max"});
        lo = need_vec3(*clip, p + "/clip", "min");
        hi = need_vec3(*clip, p + "/clip", "max");
        if (!(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z))
          r_.fail(p + "/clip", "min exceeds max");
      }
      const uint32_t m = material_ref(o, p);
      b_.add_quadric(c, transform(o, p, parent), lo, hi, -1.0, m, b_.new_object());
    } else if (t == "cylinder" || t == "cone" || t == "paraboloid") {
      if (t == "cone")
        r_.expect_object(
            o, p,
            {"type", "base", "axis", "radius", "top_radius", "capped", "material", "transform"});
      else
        r_.expect_object(o, p,
                         {"type", "base", "axis", "radius", "capped", "material", "transform"});
      const DVec3 base = need_vec3(o, p, "base");
      const DVec3 axis = need_axis(o, p);
      const double r = need_positive(o, p, "radius");
      double top = t == "cylinder" ? r : 0.0;
      if (const Json* tr = JsonReader::find(o, "top_radius"))
        top = r_.non_negative(*tr, p + "/top_radius");
      const bool cap = capped(o, p);
      const uint32_t m = material_ref(o, p);
      const DMat4 xf = transform(o, p, parent);
      if (t == "paraboloid")
        add_paraboloid(b_, xf, base, axis, r, cap, m);
      else
        add_cone(b_, xf, base, axis, r, top, cap, m);
    } else if (t == "hyperboloid") {
      r_.expect_object(
          o, p,
          {"type", "base", "axis", "radius", "end_radius", "capped", "material", "transform"});
      const DVec3 base = need_vec3(o, p, "base");
      const DVec3 axis = need_axis(o, p);
      const double r = need_positive(o, p, "radius");
      const double end = need_positive(o, p, "end_radius");
      if (!(end > r))
        r_.fail(p + "/end_radius", "expected a value larger than 'radius' (the waist)");
      const bool cap = capped(o, p);
      const uint32_t m = material_ref(o, p);
      add_hyperboloid(b_, transform(o, p, parent), base, axis, r, end, cap, m);
    } else if (t == "include") {
      include(o, p, parent);
    } else {
      r_.fail(p + "/type", "unknown object type '" + t +
                               "' (expected sphere, plane, triangle, mesh, quadric, ellipsoid, "
                               "cylinder, cone, paraboloid, hyperboloid or include)");
    }
  }

  void add_mesh_data(const std::vector<DVec3>& pos, std::vector<glm::uvec3> idx,
                     std::vector<DVec3> normals, const DMat4& xf, uint32_t m,
                     const std::vector<Vec2>& uvs = {}) {
    std::vector<DVec3> world(pos.size());
    for (size_t i = 0; i < pos.size(); ++i) world[i] = DVec3(xf * glm::dvec4(pos[i], 1.0));
    const DMat3 nxf = glm::transpose(glm::inverse(DMat3(xf)));
    for (DVec3& n : normals) n = nxf * n;
    // A mirroring transform reverses the winding; swap to keep (v1-v0)x(v2-v0) outward.
    if (glm::determinant(DMat3(xf)) < 0)
      for (glm::uvec3& t : idx) std::swap(t.y, t.z);
    const uint32_t mats[1] = {m};
    b_.add_mesh(world, idx, normals, uvs, mats);
  }

  void mesh(const Json& o, const Ptr& p, const DMat4& parent) {
    r_.expect_object(
        o, p, {"type", "positions", "indices", "normals", "uvs", "file", "material", "transform"});
    const Json* file = JsonReader::find(o, "file");
    const bool has_inline = JsonReader::find(o, "positions") || JsonReader::find(o, "indices") ||
                            JsonReader::find(o, "normals") || JsonReader::find(o, "uvs");
    const DMat4 xf = transform(o, p, parent);
    if (file) {
      if (has_inline)
        r_.fail(p, "a mesh takes either 'file' or inline positions/indices, not both");
      std::string name = r_.string(*file, p + "/file");
      std::string resolved = resolve_relative(path_, name);
      require_file(resolved, p + "/file");
      std::optional<uint32_t> m;
      if (JsonReader::find(o, "material")) m = material_ref(o, p);
      const std::string ext = file_extension(resolved);
      if (ext == ".obj")
        load_obj_mesh(b_, resolved, xf, m);
      else if (ext == ".ply")
        load_ply_mesh(b_, resolved, xf, m);
      else
        r_.fail(p + "/file", "unsupported mesh format '" + ext +
                                 "' (supported: .obj, .ply; include glTF with 'include')");
      return;
    }
    const Json* pj = JsonReader::find(o, "positions");
    const Json* ij = JsonReader::find(o, "indices");
    if (!pj || !ij) r_.fail(p, "a mesh needs 'positions' and 'indices' (or 'file')");
    r_.expect_array(*pj, p + "/positions");
    r_.expect_array(*ij, p + "/indices");
    if (pj->size() % 3 != 0) r_.fail(p + "/positions", "expected a flat array of x,y,z triples");
    if (ij->size() % 3 != 0) r_.fail(p + "/indices", "expected a flat array of index triples");
    const size_t nv = pj->size() / 3;
    std::vector<DVec3> pos(nv);
    for (size_t i = 0; i < nv; ++i)
      for (int k = 0; k < 3; ++k)
        pos[i][k] = r_.number((*pj)[3 * i + k], JsonReader::child(p + "/positions", 3 * i + k));
    std::vector<glm::uvec3> idx(ij->size() / 3);
    for (size_t i = 0; i < idx.size(); ++i)
      for (int k = 0; k < 3; ++k)
        idx[i][k] = static_cast<uint32_t>(r_.integer((*ij)[3 * i + k],
                                                     JsonReader::child(p + "/indices", 3 * i + k),
                                                     0, static_cast<int64_t>(nv) - 1));
    std::vector<DVec3> normals;
    if (const Json* nj = JsonReader::find(o, "normals")) {
      r_.expect_array(*nj, p + "/normals");
      if (nj->size() != pj->size()) r_.fail(p + "/normals", "expected one normal per position");
      normals.resize(nv);
      for (size_t i = 0; i < nv; ++i)
        for (int k = 0; k < 3; ++k)
          normals[i][k] = r_.number((*nj)[3 * i + k], JsonReader::child(p + "/normals", 3 * i + k));
    }
    std::vector<Vec2> uvs;
    if (const Json* uj = JsonReader::find(o, "uvs")) {
      r_.expect_array(*uj, p + "/uvs");
      if (uj->size() != 2 * nv) r_.fail(p + "/uvs", "expected one u,v pair per position");
      uvs = std::vector<Vec2>(nv, Vec2(0.f));
      for (size_t i = 0; i < nv; ++i)
        for (int k = 0; k < 2; ++k)
          uvs[i][k] = static_cast<float>(
              r_.number((*uj)[2 * i + k], JsonReader::child(p + "/uvs", 2 * i + k)));
    }
    add_mesh_data(pos, std::move(idx), std::move(normals), xf, material_ref(o, p), uvs);
  }

  /// A referenced file that is missing is this scene's error, at its pointer
  /// (the loaders would name only the missing file).
  void require_file(const std::string& resolved, const Ptr& p) {
    try {
      b_.check_input(resolved);
    } catch (const InputError& e) {
      // "NAME: no such file" -> "cannot open 'NAME' (no such file)"
      std::string why = e.what();
      if (why.compare(0, resolved.size() + 2, resolved + ": ") == 0)
        why = why.substr(resolved.size() + 2);
      r_.fail(p, "cannot open '" + resolved.substr(0, resolved.find('\0')) + "' (" + why + ")");
    }
  }

  void include(const Json& o, const Ptr& p, const DMat4& parent) {
    r_.expect_object(o, p, {"type", "file", "transform"});
    const Json* file = JsonReader::find(o, "file");
    if (!file) r_.fail(p, "missing required key 'file'");
    const std::string resolved = resolve_relative(path_, r_.string(*file, p + "/file"));
    const DMat4 xf = transform(o, p, parent);
    b_.count_instances(1, path_ + ": " + p);
    const std::string ext = file_extension(resolved);
    std::string& canonical = includes_.canonical[resolved];
    if (canonical.empty()) {
      require_file(resolved, p + "/file");
      std::error_code ec;
      canonical = std::filesystem::weakly_canonical(resolved, ec).string();
      if (ec) canonical = resolved;
    }
    if (std::find(stack_.begin(), stack_.end(), canonical) != stack_.end())
      r_.fail(p + "/file", "include cycle: '" + resolved + "' is already being loaded");
    const int64_t max_nesting = b_.limits().include_depth;
    if (static_cast<int64_t>(stack_.size()) >= max_nesting)
      r_.fail(p + "/file", "includes nested deeper than " + std::to_string(max_nesting) +
                               " (the limit include-depth; raise it with --limit include-depth=N)");
    if (ext == ".json") {
      stack_.push_back(canonical);
      JsonSceneLoader(b_, resolved, includes_).load(xf, false);
      stack_.pop_back();
    } else if (ext == ".obj") {
      load_obj_mesh(b_, resolved, xf, std::nullopt);
    } else if (ext == ".ply") {
      load_ply_mesh(b_, resolved, xf, std::nullopt);
    } else if (ext == ".nff") {
      load_nff(b_, resolved, xf, false);
    } else if (ext == ".gltf" || ext == ".glb") {
      GltfOptions g;
      g.top_level = false;
      load_gltf(b_, resolved, xf, g);
    } else {
      r_.fail(p + "/file", "unsupported include format '" + ext +
                               "' (supported: .json, .gltf, .glb, .nff, .obj, .ply)");
    }
  }
};

}  // namespace

void load_json_scene(SceneBuilder& builder, const std::string& path, const DMat4& xf,
                     JsonIncludes& includes) {
  std::error_code ec;
  std::string canonical = std::filesystem::weakly_canonical(path, ec).string();
  includes.stack.push_back(ec ? path : canonical);
  JsonSceneLoader(builder, path, includes).load(xf, includes.stack.size() == 1);
  includes.stack.pop_back();
}

}  // namespace whitted
