#include "scene/io/nff_loader.h"

#include "scene/polygon.h"

#include "scene/io/load.h"
#include "scene/shapes.h"

#include <charconv>
#include <cmath>

namespace whitted {

namespace {

struct Token {
  std::string_view text;
  int line;
};

class Tokens {
 public:
  Tokens(const std::string& path, const std::string& text) : path_(path) {
    int line = 1;
    size_t i = 0;
    while (i < text.size()) {
      const char c = text[i];
      if (c == '\n') {
        ++line;
        ++i;
      } else if (c == '#') {
        while (i < text.size() && text[i] != '\n') ++i;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++i;
      } else {
        const size_t start = i;
        while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i])) &&
               text[i] != '#')
          ++i;
        tokens_.push_back({std::string_view(text).substr(start, i - start), line});
      }
    }
  }

  bool done() const { return pos_ >= tokens_.size(); }
  const Token& peek() const { return tokens_[pos_]; }
  int line() const {
    return tokens_.empty() ? 1 : tokens_[std::min(pos_, tokens_.size() - 1)].line;
  }
  std::string_view word() { return tokens_[pos_++].text; }

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path_ + ":" + std::to_string(line()) + ": " + what);
  }

  bool next_is_number() const {
    if (done()) return false;
    double v;
    auto t = tokens_[pos_].text;
    auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    return ec == std::errc() && p == t.data() + t.size();
  }

  double number(const char* what) {
    if (done()) fail(std::string("file ends; expected ") + what);
    const Token& t = tokens_[pos_];
    double v = 0;
    auto [p, ec] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
    if (ec != std::errc() || p != t.text.data() + t.text.size() || !std::isfinite(v))
      fail("expected " + std::string(what) + " (a finite number), got '" + std::string(t.text) +
           "'");
    ++pos_;
    return v;
  }
  DVec3 vec3(const char* what) {
    const double x = number(what), y = number(what), z = number(what);
    return {x, y, z};
  }
  int count(const char* what, int lo, int hi) {
    const double v = number(what);
    if (v != std::floor(v) || v < lo || v > hi)
      fail("expected " + std::string(what) + " (an integer in [" + std::to_string(lo) + ", " +
           std::to_string(hi) + "])");
    return static_cast<int>(v);
  }
  void expect(std::string_view keyword) {
    if (done() || peek().text != keyword) fail("expected '" + std::string(keyword) + "'");
    ++pos_;
  }

 private:
  std::string path_;
  std::vector<Token> tokens_;
  size_t pos_ = 0;
};

}  // namespace

std::vector<glm::uvec3> triangulate_polygon(const std::vector<DVec3>& poly) {
  std::vector<glm::uvec3> out;
  const size_t n = poly.size();
  if (n < 3) return out;
  if (n == 3) return {glm::uvec3(0, 1, 2)};
  if (n > kMaxEarClipCorners) {  // ear clipping is quadratic: fan a huge polygon
    for (size_t k = 1; k + 1 < n; ++k)
      out.emplace_back(0, static_cast<uint32_t>(k), static_cast<uint32_t>(k + 1));
    return out;
  }
  // Project onto the plane most perpendicular to the normal (Newell's method).
  DVec3 normal(0.0);
  for (size_t i = 0; i < n; ++i) {
    const DVec3& a = poly[i];
    const DVec3& b = poly[(i + 1) % n];
    normal +=
        DVec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
  }
  const DVec3 an = glm::abs(normal);
  const int drop = an.x > an.y ? (an.x > an.z ? 0 : 2) : (an.y > an.z ? 1 : 2);
  const int u = drop == 0 ? 1 : 0, v = drop == 2 ? 1 : 2;
  const double orient = normal[drop] >= 0 ? 1.0 : -1.0;
  auto cross2 = [&](size_t a, size_t b, size_t c) {
    return orient * ((poly[b][u] - poly[a][u]) * (poly[c][v] - poly[a][v]) -
                     (poly[b][v] - poly[a][v]) * (poly[c][u] - poly[a][u]));
  };
  std::vector<size_t> idx(n);
  for (size_t i = 0; i < n; ++i) idx[i] = i;
  size_t guard = 0;
  while (idx.size() > 3 && guard++ < 4 * n * n) {
    bool clipped = false;
    for (size_t k = 0; k < idx.size(); ++k) {
      const size_t a = idx[(k + idx.size() - 1) % idx.size()], b = idx[k],
                   c = idx[(k + 1) % idx.size()];
      if (cross2(a, b, c) <= 0) continue;  // reflex or degenerate corner
      bool ear = true;
      for (size_t m : idx) {
        if (m == a || m == b || m == c) continue;
        if (cross2(a, b, m) >= 0 && cross2(b, c, m) >= 0 && cross2(c, a, m) >= 0) {
          ear = false;
          break;
        }
      }
      if (!ear) continue;
      out.push_back(glm::uvec3(a, b, c));
      idx.erase(idx.begin() + static_cast<long>(k));
      clipped = true;
      break;
    }
    if (!clipped) break;  // numerically degenerate remainder: fan it
  }
  for (size_t k = 1; k + 1 < idx.size(); ++k) out.push_back(glm::uvec3(idx[0], idx[k], idx[k + 1]));
  return out;
}

void load_nff(SceneBuilder& b, const std::string& path, const DMat4& xf, bool top_level) {
  const std::string text = b.read_input(path);
  Tokens in(path, text);
  if (in.done()) throw InputError(path + ": empty file (expected an NFF scene)");
  std::vector<LightSpec> lights;
  uint32_t material = 0;
  // NFF has no objects: the polygons that follow one 'f' line, up to the next
  // primitive of another kind, are one object, so that a glass gear's faces
  // are one medium to enter and leave (render/interfaces.h).
  uint32_t polygon_object = kNewObject;
  bool have_view = false;
  CameraSpec cam;
  int width = 512, height = 512;
  double angle = 45.0;
  const DMat3 nxf = glm::transpose(glm::inverse(DMat3(xf)));
  auto point = [&](DVec3 p) { return DVec3(xf * glm::dvec4(p, 1.0)); };
  auto add_polygon = [&](const std::vector<DVec3>& pts, const std::vector<DVec3>& normals) {
    std::vector<glm::uvec3> tris = triangulate_polygon(pts);
    std::vector<DVec3> world(pts.size()), wn;
    for (size_t i = 0; i < pts.size(); ++i) world[i] = point(pts[i]);
    for (const DVec3& n : normals) wn.push_back(nxf * n);
    if (glm::determinant(DMat3(xf)) < 0)
      for (glm::uvec3& t : tris) std::swap(t.y, t.z);
    const uint32_t mats[1] = {material};
    if (polygon_object == kNewObject) polygon_object = b.new_object();
    MeshExtras extras;
    extras.object = polygon_object;
    b.add_mesh(world, tris, wn, {}, mats, extras);
  };
  while (!in.done()) {
    const std::string_view w = in.word();
    if (w == "v") {
      have_view = true;
      for (int seen = 0; seen < 6 && !in.done(); ++seen) {
        const std::string_view k = in.peek().text;
        if (k == "from")
          in.word(), cam.eye = in.vec3("the 'from' point");
        else if (k == "at")
          in.word(), cam.look_at = in.vec3("the 'at' point");
        else if (k == "up")
          in.word(), cam.up = in.vec3("the 'up' vector");
        else if (k == "angle") {
          in.word();
          angle = in.number("the 'angle' in degrees");
          if (!(angle > 0 && angle < 180)) in.fail("expected an angle in (0, 180) degrees");
        } else if (k == "hither")
          in.word(), in.number("the 'hither' distance");
        else if (k == "resolution") {
          in.word();
          const int most = static_cast<int>(b.limits().image_size);
          width = in.count("the x resolution", 1, most);
          height = in.count("the y resolution", 1, most);
          const std::string film = b.limits().check_film(width, height, false, false);
          if (!film.empty()) in.fail(film);
        } else
          break;
      }
    } else if (w == "b") {
      const DVec3 c = in.vec3("a background colour");
      if (top_level) b.scene().settings.background = Color(c);
    } else if (w == "l") {
      LightSpec l;
      l.position = point(in.vec3("a light position"));
      l.light.radiance = Color(1.f);
      if (in.next_is_number()) l.light.radiance = Color(in.vec3("a light colour"));
      lights.push_back(l);
    } else if (w == "f") {
      const DVec3 c = in.vec3("a colour");
      const double kd = in.number("Kd"), ks = in.number("Ks"), shine = in.number("Shine"),
                   t = in.number("T"), ior = in.number("ior");
      Material m = default_material();
      m.name = "nff line " + std::to_string(in.line());
      m.diffuse = Color(c * kd);
      m.ambient = Color(c);
      m.specular = Color(static_cast<float>(ks));
      m.reflective = Color(static_cast<float>(ks));
      m.shininess = static_cast<float>(std::max(0.0, shine));
      m.transmissive = Color(static_cast<float>(std::max(0.0, t)));
      m.ior = t > 0 && ior > 0 ? static_cast<float>(ior) : 1.f;
      material = b.add_material(m);
      polygon_object = kNewObject;
    } else if (w == "c") {
      polygon_object = kNewObject;
      const DVec3 base = in.vec3("the cylinder base");
      const double br = in.number("the base radius");
      const DVec3 apex = in.vec3("the cylinder apex");
      const double ar = in.number("the apex radius");
      if (!(glm::length(apex - base) > 0))
        in.fail("cylinder or cone with coincident base and apex");
      if (std::fabs(br) == 0 && std::fabs(ar) == 0) in.fail("cylinder or cone with zero radii");
      add_cone(b, xf, base, apex - base, std::fabs(br), std::fabs(ar), false, material);
    } else if (w == "s") {
      polygon_object = kNewObject;
      const DVec3 c = in.vec3("the sphere centre");
      const double r = std::fabs(in.number("the sphere radius"));
      if (!(r > 0)) in.fail("sphere with radius 0");
      double s;
      if (is_similarity(xf, s))
        b.add_sphere(point(c), r * s, material);
      else
        add_ellipsoid(b, xf, c, DVec3(r), material);
    } else if (w == "p" || w == "pp") {
      const bool patch = w == "pp";
      const int n = in.count("the vertex count", 3, 1 << 20);
      std::vector<DVec3> pts(static_cast<size_t>(n)), normals;
      for (int i = 0; i < n; ++i) {
        pts[static_cast<size_t>(i)] = in.vec3("a polygon vertex");
        if (patch) normals.push_back(in.vec3("a vertex normal"));
      }
      add_polygon(pts, normals);
    } else {
      in.fail("unknown NFF entity '" + std::string(w) + "' (expected v, b, l, f, c, s, p or pp)");
    }
  }
  // The SPD Readme's suggestion: each light and the ambient at sqrt(n) / (2 n).
  const double n = static_cast<double>(std::max<size_t>(1, lights.size()));
  const float share = static_cast<float>(std::sqrt(n) / (2 * n));
  for (LightSpec& l : lights) {
    l.light.radiance *= share;
    b.add_light(l);
  }
  if (!top_level) return;
  RenderSettings& rs = b.scene().settings;
  rs.max_depth = 5;
  rs.min_contribution = 0.f;
  rs.ambient = Color(share);
  b.scene().image = {width, height};
  if (have_view) {
    // `angle` spans the centres of the top and bottom pixel rows; the camera
    // wants the edge-to-edge field of view: tan(fov/2) = tan(angle/2) H / (H - 1).
    const double half = std::atan(std::tan(angle * kPi / 360.0) * height / std::max(1, height - 1));
    cam.fov_y_deg = 2 * half * 180.0 / kPi;
    cam.eye = point(cam.eye);
    cam.look_at = point(cam.look_at);
    b.set_camera(cam);
  } else {
    b.scene().warnings.add(path + ": no viewpoint ('v'); using the default framing");
  }
}

}  // namespace whitted
