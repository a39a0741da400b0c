#include "image/image_io.h"

#include "core/error.h"
#include "core/input_file.h"
#include "core/output_file.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace whitted {

namespace fs = std::filesystem;

namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::string checked_extension(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".exr" && ext != ".png")
    throw OutputError(path + ": unsupported output format '" + ext + "' (expected .exr or .png)");
  return ext;
}

/// Encodes the image in memory, then hands the bytes to write_output_file: so
/// every byte written and the close are checked (OIIO's PNG writer does not
/// report a full disk) and an existing image is never replaced by a partial one.
template <class Write>
void write_through_temporary(const std::string& path, const OIIO::ImageSpec& spec_in,
                             Write&& write) {
  const std::string ext = lower_extension(path);
  auto out = OIIO::ImageOutput::create(ext.substr(1));
  if (!out) throw OutputError(path + ": no image writer for '" + ext + "': " + OIIO::geterror());
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput memory(bytes);
  OIIO::ImageSpec spec = spec_in;
  void* proxy = &memory;
  spec.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  bool ok = out->open(path, spec);
  if (ok) {
    ok = write(*out);
    ok = out->close() && ok;
  }
  if (!ok) {
    const std::string err = out->geterror();
    throw OutputError(path + ": cannot write image: " + (err.empty() ? "unknown error" : err));
  }
  write_output_file(
      path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), false);
}

}  // namespace

float linear_to_srgb(float v) {
  if (!(v > 0.f)) return 0.f;  // also maps NaN to 0
  if (v >= 1.f) return 1.f;
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.f / 2.4f) - 0.055f;
}

bool is_supported_output(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == ".exr" || ext == ".png";
}

void write_image(const std::string& path, const Film& film, const ImageMetadata& meta,
                 const std::vector<NamedChannel>& extra) {
  const bool exr = checked_extension(path) == ".exr";
  const int channels = 3 + (exr ? static_cast<int>(extra.size()) : 0);
  OIIO::ImageSpec spec(film.width, film.height, channels,
                       exr ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  if (exr)
    for (size_t e = 0; e < extra.size(); ++e) spec.channelnames[3 + e] = extra[e].name;
  spec.attribute("Software", meta.software);
  spec.attribute("ImageDescription", meta.command_line);
  if (exr) {
    spec.attribute("compression", "zip");
    spec.attribute("renderTimeSeconds", static_cast<float>(meta.render_time_s));
    spec.attribute("samplesPerPixel", meta.spp);
    spec.attribute("whitted:scene", meta.scene);
    spec.attribute("whitted:accelerator", meta.accelerator);
    spec.attribute("whitted:camera", meta.camera);
    spec.attribute("whitted:maxDepth", meta.max_depth);
    spec.attribute("whitted:spp", meta.spp);
    spec.attribute("whitted:seed", std::to_string(meta.seed));
    spec.attribute("whitted:threads", meta.threads);
    spec.attribute("whitted:buildTimeMs", static_cast<float>(meta.build_time_ms));
    spec.attribute("whitted:raysTraced", std::to_string(meta.rays_traced));
    if (meta.exposure_ev != 0.0)
      spec.attribute("whitted:exposure", static_cast<float>(meta.exposure_ev));
  } else {
    spec.attribute("oiio:ColorSpace", "sRGB");
  }

  write_through_temporary(path, spec, [&](OIIO::ImageOutput& out) {
    if (exr && !extra.empty()) {
      const size_t n = static_cast<size_t>(film.width) * film.height;
      std::vector<float> interleaved(n * channels);
      for (size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c) interleaved[i * channels + c] = film.rgb[i * 3 + c];
        for (size_t e = 0; e < extra.size(); ++e)
          interleaved[i * channels + 3 + e] = (*extra[e].values)[i];
      }
      return out.write_image(OIIO::TypeDesc::FLOAT, interleaved.data());
    }
    if (exr) return out.write_image(OIIO::TypeDesc::FLOAT, film.rgb.data());
    std::vector<uint8_t> bytes(film.rgb.size());
    if (meta.tonemap == Tonemap::kClamp) {
      for (size_t i = 0; i < bytes.size(); ++i)
        bytes[i] = static_cast<uint8_t>(std::lround(linear_to_srgb(film.rgb[i]) * 255.f));
    } else {
      for (size_t i = 0; i + 2 < bytes.size(); i += 3) {
        const Color c = tonemap(Color(film.rgb[i], film.rgb[i + 1], film.rgb[i + 2]), meta.tonemap);
        for (int k = 0; k < 3; ++k)
          bytes[i + k] = static_cast<uint8_t>(std::lround(linear_to_srgb(c[k]) * 255.f));
      }
    }
    return out.write_image(OIIO::TypeDesc::UINT8, bytes.data());
  });
}

void write_raw_image(const std::string& path, int width, int height, int channels,
                     const std::vector<float>& pixels, const std::vector<std::string>& names,
                     bool half) {
  const bool exr = checked_extension(path) == ".exr";
  OIIO::ImageSpec spec(
      width, height, channels,
      exr ? (half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT) : OIIO::TypeDesc::UINT8);
  for (int c = 0; c < channels && c < static_cast<int>(names.size()); ++c)
    spec.channelnames[static_cast<size_t>(c)] = names[static_cast<size_t>(c)];
  if (exr) spec.attribute("compression", "zip");
  write_through_temporary(path, spec, [&](OIIO::ImageOutput& out) {
    if (exr) return out.write_image(OIIO::TypeDesc::FLOAT, pixels.data());
    std::vector<uint8_t> bytes(pixels.size());
    for (size_t i = 0; i < bytes.size(); ++i) {
      const float v = std::isnan(pixels[i]) ? 0.f : std::clamp(pixels[i], 0.f, 1.f);
      bytes[i] = static_cast<uint8_t>(std::lround(v * 255.f));
    }
    return out.write_image(OIIO::TypeDesc::UINT8, bytes.data());
  });
}

void write_partial_image(const std::string& path, const PartialImage& partial) {
  if (lower_extension(path) != ".exr") throw OutputError(path + ": a partial image is an EXR file");
  const Film& film = partial.film;
  OIIO::ImageSpec spec(film.width, film.height, 4, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"R", "G", "B", "whitted.done"};
  spec.attribute("compression", "zip");
  spec.attribute("whitted:partial", 1);
  spec.attribute("whitted:fingerprint", partial.fingerprint);
  spec.attribute("whitted:output", partial.output);
  const size_t n = static_cast<size_t>(film.width) * film.height;
  std::vector<float> pixels(n * 4, 0.f);
  for (size_t i = 0; i < n; ++i) {
    if (!partial.done[i]) continue;
    for (int c = 0; c < 3; ++c) pixels[i * 4 + c] = film.rgb[i * 3 + c];
    pixels[i * 4 + 3] = 1.f;
  }
  write_through_temporary(path, spec, [&](OIIO::ImageOutput& out) {
    return out.write_image(OIIO::TypeDesc::FLOAT, pixels.data());
  });
}

namespace {

/// Opens `path` for reading after checking that it is a regular file and that
/// its header's size fits `limits`.
std::unique_ptr<OIIO::ImageInput> open_checked(const std::string& path,
                                               const ImageReadLimits& limits, const char* what) {
  check_input_file(path);
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    std::string err = OIIO::geterror();
    throw InputError(path + ": cannot read " + what + ": " + (err.empty() ? "unknown error" : err));
  }
  const OIIO::ImageSpec& spec = in->spec();
  const int64_t w = spec.width, h = spec.height, c = spec.nchannels;
  if (w < 1 || h < 1 || c < 1 || spec.depth > 1)
    throw InputError(path + ": " + what + " of " + std::to_string(w) + " x " + std::to_string(h) +
                     " pixels and " + std::to_string(c) +
                     " channels (expected at least 1 of each)");
  if (w > limits.max_side || h > limits.max_side)
    throw InputError(path + ": declares a " + std::to_string(w) + " x " + std::to_string(h) +
                     " image, beyond the limit image-size=" + std::to_string(limits.max_side));
  if (w * h * c * 4 > limits.max_bytes)
    throw InputError(path + ": declares a " + std::to_string(w) + " x " + std::to_string(h) +
                     " image of " + std::to_string(c) + " channels, more than " +
                     std::to_string(limits.max_bytes >> 20) + " MiB as floats");
  return in;
}

}  // namespace

bool is_partial_image(const std::string& path) {
  try {
    check_input_file(path);
  } catch (const InputError&) {
    return false;
  }
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    OIIO::geterror();  // clear it
    return false;
  }
  return in->spec().get_int_attribute("whitted:partial") == 1;
}

PartialImage read_partial_image(const std::string& path, const ImageReadLimits& limits) {
  auto in = open_checked(path, limits, "the partial image");
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.get_int_attribute("whitted:partial") != 1 || spec.nchannels != 4 ||
      spec.channelnames[3] != "whitted.done")
    throw InputError(path + ": not a partial image written by whitted render --partial");
  PartialImage p;
  p.fingerprint = spec.get_string_attribute("whitted:fingerprint");
  p.output = spec.get_string_attribute("whitted:output");
  p.film = Film(spec.width, spec.height);
  const size_t n = static_cast<size_t>(spec.width) * spec.height;
  std::vector<float> pixels(n * 4);
  if (!in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, pixels.data()))
    throw InputError(path + ": cannot read the partial image: " + in->geterror());
  p.done.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const float d = pixels[i * 4 + 3];
    const bool bad_done = d != 0.f && d != 1.f;
    const bool bad_pixel =
        d == 1.f && !(pixels[i * 4] >= 0.f && pixels[i * 4 + 1] >= 0.f &&
                      pixels[i * 4 + 2] >= 0.f && std::isfinite(pixels[i * 4]) &&
                      std::isfinite(pixels[i * 4 + 1]) && std::isfinite(pixels[i * 4 + 2]));
    if (bad_done || bad_pixel)
      throw InputError(path + ": pixel (" + std::to_string(i % static_cast<size_t>(spec.width)) +
                       ", " + std::to_string(i / static_cast<size_t>(spec.width)) + ") " +
                       (bad_done ? "has a done flag that is neither 0 nor 1"
                                 : "is finished but not a finite non-negative colour") +
                       ": the partial image was not written by whitted render --partial "
                       "(render without --resume)");
    p.done[i] = d == 1.f;
    for (int c = 0; c < 3; ++c) p.film.rgb[i * 3 + c] = p.done[i] ? pixels[i * 4 + c] : 0.f;
  }
  return p;
}

ImageData read_image(const std::string& path, const ImageReadLimits& limits) {
  auto in = open_checked(path, limits, "image");
  const OIIO::ImageSpec& spec = in->spec();
  ImageData img;
  img.width = spec.width;
  img.height = spec.height;
  img.channels = spec.nchannels;
  img.channel_names = spec.channelnames;
  img.pixels.resize(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.pixels.data()))
    throw InputError(path + ": cannot read image: " + in->geterror());
  for (const OIIO::ParamValue& p : spec.extra_attribs)
    img.attributes[p.name().string()] = p.get_string();
  in->close();
  return img;
}

}  // namespace whitted
