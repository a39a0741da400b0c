#pragma once
// Image files through OpenImageIO (the only file that includes it). The format
// follows the extension: .exr is linear float RGB with metadata, .png is
// sRGB-encoded 8-bit. Writes go to a temporary file in the same folder that is
// renamed over the target, so an existing image is never replaced by a partial one.

#include "image/tonemap.h"
#include "render/film.h"

#include <map>
#include <string>
#include <vector>

namespace whitted {

struct ImageMetadata {
  std::string software;
  std::string command_line;
  std::string scene;
  std::string accelerator;
  std::string camera;
  int spp = 1;
  int max_depth = 0;
  int threads = 0;
  uint64_t seed = 0;
  double render_time_s = 0.0;
  double build_time_ms = 0.0;
  uint64_t rays_traced = 0;
  double exposure_ev = 0.0;           ///< already applied to the film (recorded only)
  Tonemap tonemap = Tonemap::kClamp;  ///< applied to PNG output before the sRGB curve
};

/// True for the extensions write_image understands (.exr, .png).
bool is_supported_output(const std::string& path);

/// An extra float channel per pixel (an AOV), written into EXR files after R, G, B.
struct NamedChannel {
  std::string name;
  const std::vector<float>* values;  ///< width x height, row-major
};

/// Writes `film` to `path` (with `extra` channels when it is an EXR). Throws
/// OutputError when the file cannot be written.
void write_image(const std::string& path, const Film& film, const ImageMetadata& meta,
                 const std::vector<NamedChannel>& extra = {});

/// Writes raw float channels (a difference image, a reference): EXR keeps
/// them as float (or half with `half`), PNG quantises them to 8 bits as they
/// are, with no transfer curve.
void write_raw_image(const std::string& path, int width, int height, int channels,
                     const std::vector<float>& pixels, const std::vector<std::string>& names,
                     bool half = false);

struct ImageData {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<std::string> channel_names;
  std::vector<float> pixels;                      ///< as stored (PNG values are sRGB-encoded)
  std::map<std::string, std::string> attributes;  ///< every header attribute, as text
};

/// What an image read may be: its header is checked against these before any
/// pixel buffer is allocated (an EXR header can declare 100000 x 100000).
struct ImageReadLimits {
  int64_t max_side = 65536;              ///< width and height, each (image-size)
  int64_t max_bytes = int64_t{4} << 30;  ///< float pixels of all channels
};

/// Reads any image OpenImageIO can, only from a regular file. Throws InputError
/// naming the file.
ImageData read_image(const std::string& path, const ImageReadLimits& limits = {});

/// Whether `path` is a regular file whose header says write_partial_image wrote it.
bool is_partial_image(const std::string& path);

/// An interrupted render's finished pixels, for --resume: float RGB (exact,
/// lossless) and a "done" channel, with the render's fingerprint and the image it
/// is for in the header. Unfinished pixels are written as 0.
struct PartialImage {
  Film film{0, 0};
  std::vector<uint8_t> done;  ///< per pixel, row-major
  std::string fingerprint;    ///< render_fingerprint() as hex
  std::string output;         ///< the image the render was writing
};

/// Writes it as an EXR (through a temporary file, like every image).
void write_partial_image(const std::string& path, const PartialImage& partial);

/// Reads one written by write_partial_image; throws InputError naming the
/// file when it is not one.
PartialImage read_partial_image(const std::string& path, const ImageReadLimits& limits = {});

/// sRGB transfer function (IEC 61966-2-1) of a linear value clamped to [0, 1].
float linear_to_srgb(float v);

}  // namespace whitted
