#include "scene/limits.h"

#include "core/error.h"

#include <unistd.h>

#include <charconv>
#include <cstdio>

namespace whitted {

namespace {

struct LimitInfo {
  const char* name;
  int64_t Limits::*field;
  int64_t ceiling;  ///< beyond it the program itself is at risk (stack, 32-bit ids)
  const char* what;
};

// Ceilings: depth and include depth recurse. A bounce is trace -> shade ->
// spawn, 5-8 KB of stack in the ASan build, whose 4 MB TBB worker stacks
// overflowed at depth 768 (a test renders the ceiling); primitive ids are 32-bit.
constexpr LimitInfo kLimits[] = {
    {"image-size", &Limits::image_size, int64_t{1} << 20, "width and height, each, in pixels"},
    {"film-mb", &Limits::film_mb, int64_t{1} << 24, "film and per-pixel buffers, in MiB"},
    {"spp", &Limits::spp, int64_t{1} << 24, "samples per pixel"},
    {"depth", &Limits::depth, 512, "maximum ray depth"},
    {"include-depth", &Limits::include_depth, 256, "JSON includes nested inside each other"},
    {"primitives", &Limits::primitives, (int64_t{1} << 31) - 1, "primitives in one scene"},
    {"accessor-numbers", &Limits::accessor_numbers, int64_t{1} << 31,
     "numbers in one glTF accessor"},
    {"file-mb", &Limits::file_mb, int64_t{1} << 20, "size of any one input file, in MiB"},
    {"instances", &Limits::instances, int64_t{1} << 31,
     "objects placed by expanding glTF node hierarchies and JSON includes"},
    {"vertices", &Limits::vertices, (int64_t{1} << 31) - 1, "vertices decoded in one scene"},
    {"texture-size", &Limits::texture_size, int64_t{1} << 20,
     "texture width and height, each, in pixels"},
    {"rays-per-sample", &Limits::rays_per_sample, int64_t{1} << 40,
     "reflection and refraction rays spawned for one camera sample"},
};

int64_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? int64_t{pages} * page : INT64_MAX;
}

std::string gib(double bytes) {
  char buf[32];
  if (bytes < double(1 << 30))
    std::snprintf(buf, sizeof buf, "%.0f MiB", bytes / double(1 << 20));
  else
    std::snprintf(buf, sizeof buf, "%.1f GiB", bytes / double(1 << 30));
  return buf;
}

}  // namespace

void Limits::set(const std::string& entry) {
  const size_t eq = entry.find('=');
  const std::string name = entry.substr(0, eq);
  for (const LimitInfo& l : kLimits) {
    if (name != l.name) continue;
    const std::string value = eq == std::string::npos ? "" : entry.substr(eq + 1);
    int64_t v = 0;
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
    if (ec != std::errc() || end != value.data() + value.size() || v < 1 || v > l.ceiling)
      throw InputError("--limit " + entry + ": expected " + name +
                       "=N with N an integer from 1 to " + std::to_string(l.ceiling));
    this->*l.field = v;
    return;
  }
  std::string names;
  for (const LimitInfo& l : kLimits) names += std::string(names.empty() ? "" : ", ") + l.name;
  throw InputError("--limit " + entry + ": unknown limit '" + name + "' (known: " + names + ")");
}

std::string Limits::describe() {
  const Limits defaults;
  std::string out;
  for (const LimitInfo& l : kLimits)
    out += std::string(out.empty() ? "" : "; ") + l.name + " (" + l.what + ", default " +
           std::to_string(defaults.*l.field) + ", at most " + std::to_string(l.ceiling) + ")";
  return out;
}

int64_t Limits::film_bytes(int64_t width, int64_t height, bool adaptive, bool cost) {
  // RGB float film, done mask, output buffer (8-bit RGB or float channels),
  // adaptive corner colours, and with cost AOVs three float planes more.
  const int64_t per_pixel = 12 + 1 + 16 + (adaptive ? 12 : 0) + (cost ? 24 : 0);
  return width * height * per_pixel;
}

std::string Limits::check_film(int64_t width, int64_t height, bool adaptive, bool cost) const {
  const int64_t bytes = film_bytes(width, height, adaptive, cost);
  const int64_t limit = film_mb << 20;
  const int64_t memory = physical_memory_bytes();
  const std::string size = std::to_string(width) + " x " + std::to_string(height);
  if (bytes > limit)
    return "a " + size + " film needs " + gib(double(bytes)) +
           ", more than the limit film-mb=" + std::to_string(film_mb) +
           " (raise it with --limit film-mb=N)";
  if (bytes > memory)
    return "a " + size + " film needs " + gib(double(bytes)) + ", more than this machine's " +
           gib(double(memory)) + " of memory";
  return {};
}

}  // namespace whitted
