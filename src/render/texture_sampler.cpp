#include "render/texture_sampler.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagecache.h>
#include <OpenImageIO/texture.h>

#include <algorithm>
#include <cmath>

namespace whitted {

namespace {

OIIO::TextureOpt::Wrap to_oiio(TextureWrap w) {
  switch (w) {
    case TextureWrap::kClamp:
      return OIIO::TextureOpt::WrapClamp;
    case TextureWrap::kMirror:
      return OIIO::TextureOpt::WrapMirror;
    case TextureWrap::kRepeat:
      break;
  }
  return OIIO::TextureOpt::WrapPeriodic;
}

float srgb_to_linear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

/// The parity of the cell index along one axis; 0 where the quotient leaves
/// long long's range (converting an infinity or NaN would be undefined).
int cell(double coordinate, double size) {
  const double f = std::floor(coordinate / size);
  return std::isfinite(f) && std::abs(f) < 9e18 ? static_cast<int>(static_cast<long long>(f) & 1)
                                                : 0;
}

Color checker(const Texture& t, Vec2 uv, const DVec3& world) {
  const double size = t.checker_size;
  int parity;
  if (t.checker_space == CheckerSpace::kWorld)
    parity = cell(world.x, size) + cell(world.y, size) + cell(world.z, size);
  else
    parity = cell(uv.x, size) + cell(uv.y, size);
  return (parity & 1) ? t.checker_b : t.checker_a;
}

/// OIIO's ImageInput for an embedded image: a plain function, as add_file wants.
OIIO::ImageInput* create_png_input() {
  return OIIO::ImageInput::create("png").release();
}
OIIO::ImageInput* create_jpeg_input() {
  return OIIO::ImageInput::create("jpeg").release();
}

}  // namespace

namespace {

std::string one_line_of(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s.size() > 300 ? s.substr(0, 300) + "..." : s;
}

/// The header's size against the limit, then every pixel decoded once through
/// the cache (whose tiles rendering then reuses): a file with a valid header but
/// corrupt or truncated pixel data is an error naming it before the first tile,
/// instead of magenta pixels later.
void check_and_decode(OIIO::TextureSystem* system, OIIO::ustring name, const OIIO::ImageSpec& spec,
                      const Texture& t, int64_t max_size) {
  const int64_t w = spec.width, h = spec.height;
  if (w > max_size || h > max_size || w < 1 || h < 1)
    throw InputError(t.file + ": a " + std::to_string(w) + " x " + std::to_string(h) +
                     " texture, beyond the limit texture-size=" + std::to_string(max_size) +
                     " (raise it with --limit texture-size=N), referenced by " + t.referenced_by);
  const int channels = std::clamp(spec.nchannels, 1, 4);
  constexpr int64_t kBandBytes = int64_t{8} << 20;
  const int64_t rows = std::clamp<int64_t>(kBandBytes / (w * channels), 1, h);
  std::vector<uint8_t> band(static_cast<size_t>(rows * w * channels));
  OIIO::ImageCache* cache = system->imagecache();
  for (int64_t y = 0; y < h; y += rows) {
    const int y1 = static_cast<int>(std::min(h, y + rows));
    if (!cache->get_pixels(name, 0, 0, spec.x, spec.x + spec.width, spec.y + static_cast<int>(y),
                           spec.y + y1, spec.z, spec.z + 1, 0, channels, OIIO::TypeDesc::UINT8,
                           band.data())) {
      std::string err = cache->geterror();
      system->geterror();
      while (!err.empty() && err.back() == '\n') err.pop_back();
      throw InputError(t.file + ": cannot decode texture" +
                       (err.empty() ? "" : " (" + one_line_of(err) + ")") + " referenced by " +
                       t.referenced_by);
    }
  }
}

}  // namespace

struct TextureSampler::Impl {
  OIIO::TextureSystem* system = nullptr;
  std::vector<OIIO::TextureSystem::TextureHandle*> handles;
  std::vector<OIIO::TextureOpt> options;
  std::vector<int> channels;  ///< read from the image: 1 (grey), 2 (grey, alpha), 3 or 4
  std::vector<char> srgb;     ///< integer images the loader calls colour are sRGB-encoded
  std::vector<std::unique_ptr<OIIO::Filesystem::IOMemReader>> proxies;
  ~Impl() {
    if (system) OIIO::TextureSystem::destroy(system);
  }
};

TextureSampler::TextureSampler(const Scene& scene)
    : impl_(std::make_unique<Impl>()), scene_(scene) {
  Impl& im = *impl_;
  // Checkers need no image machinery (and OIIO's cache is not free to create).
  const bool any_image =
      std::any_of(scene.textures.begin(), scene.textures.end(),
                  [](const Texture& t) { return t.kind == TextureKind::kImage; });
  if (!any_image) return;
  im.system = OIIO::TextureSystem::create(/*shared=*/false);
  // Untiled PNG/JPEG get their MIP levels built in the cache; the cache bounds memory.
  im.system->attribute("automip", 1);
  im.system->attribute("max_memory_MB", 512.0f);
  im.system->attribute("max_open_files", 64);
  im.handles.resize(scene.textures.size(), nullptr);
  im.options.resize(scene.textures.size());
  im.channels.resize(scene.textures.size(), 3);
  im.srgb.resize(scene.textures.size(), 0);
  for (size_t i = 0; i < scene.textures.size(); ++i) {
    const Texture& t = scene.textures[i];
    if (t.kind != TextureKind::kImage) continue;
    const OIIO::ustring name(t.file);
    if (t.embedded) {
      auto proxy = std::make_unique<OIIO::Filesystem::IOMemReader>(
          const_cast<unsigned char*>(t.embedded->data()), t.embedded->size());
      OIIO::ImageSpec config;
      OIIO::Filesystem::IOProxy* raw = proxy.get();
      config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &raw);
      im.system->imagecache()->add_file(
          name, t.embedded_format == "jpeg" ? create_jpeg_input : create_png_input, &config);
      im.proxies.push_back(std::move(proxy));
    }
    const OIIO::ImageSpec* spec = im.system->imagespec(name);
    if (!spec) {
      std::string err = im.system->geterror();
      throw InputError(t.file + ": cannot read texture" + (err.empty() ? "" : " (" + err + ")") +
                       " referenced by " + t.referenced_by);
    }
    check_and_decode(im.system, name, *spec, t, scene.settings.max_texture_size);
    im.channels[i] = std::clamp(spec->nchannels, 1, 4);
    const OIIO::TypeDesc::BASETYPE base = OIIO::TypeDesc::BASETYPE(spec->format.basetype);
    im.srgb[i] = t.srgb && (base == OIIO::TypeDesc::UINT8 || base == OIIO::TypeDesc::UINT16);
    im.handles[i] = im.system->get_texture_handle(name);
    OIIO::TextureOpt& o = im.options[i];
    o.swrap = to_oiio(t.wrap_s);
    o.twrap = to_oiio(t.wrap_t);
    o.mipmode = t.mipmap ? OIIO::TextureOpt::MipModeTrilinear : OIIO::TextureOpt::MipModeNoMIP;
    o.interpmode = t.filter == TextureFilter::kNearest ? OIIO::TextureOpt::InterpClosest
                   : t.filter == TextureFilter::kCubic ? OIIO::TextureOpt::InterpBicubic
                                                       : OIIO::TextureOpt::InterpBilinear;
  }
}

TextureSampler::~TextureSampler() = default;

glm::vec4 TextureSampler::lookup_rgba(uint32_t index, Vec2 uv, float width,
                                      const DVec3& world) const {
  const Texture& t = scene_.textures[index];
  const glm::vec3 m = t.uv_matrix * glm::vec3(uv, 1.f);
  if (t.kind == TextureKind::kChecker) return glm::vec4(checker(t, Vec2(m), world), 1.f);
  const Impl& im = *impl_;
  const float s = m.x, tt = t.flip_v ? 1.f - m.y : m.y;
  // An isotropic footprint: the filter width of a ray cone (RTG ch. 20).
  const float d = std::isfinite(width) ? width : 0.f;
  OIIO::TextureOpt opt = im.options[index];
  const int nc = im.channels[index];
  float v[4] = {0.f, 0.f, 0.f, 1.f};
  if (!im.system->texture(im.handles[index], im.system->get_perthread_info(), opt, s, tt, d, 0.f,
                          0.f, d, nc, v))
    return glm::vec4(1.f, 0.f, 1.f, 1.f);  // opened at start, so this is a cache failure: show it
  glm::vec4 c;
  if (nc <= 2)
    c = glm::vec4(v[0], v[0], v[0], nc == 2 ? v[1] : 1.f);
  else
    c = glm::vec4(v[0], v[1], v[2], nc == 4 ? v[3] : 1.f);
  // Decoded after filtering: cheaper, and the difference is below 8-bit steps
  // except across sharp high-contrast edges. Alpha is linear in every format.
  if (im.srgb[index])
    c = glm::vec4(srgb_to_linear(c.r), srgb_to_linear(c.g), srgb_to_linear(c.b), c.a);
  return c;
}

}  // namespace whitted
