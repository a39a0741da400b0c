#include "accel/accelerator.h"

#include "accel/default_accelerator.h"
#include "core/error.h"

#include <set>
#include <sstream>

namespace whitted {

namespace {

template <class A>
bool runs_here() {
  if constexpr (requires { A::supported(); })
    return A::supported();
  else
    return true;
}

/// The structures this CPU can run (bvh8 needs AVX2).
template <class... Ts>
std::vector<std::string> names_of(std::variant<Ts...>*) {
  std::vector<std::string> names;
  ((runs_here<Ts>() ? names.push_back(Ts::kName) : void()), ...);
  return names;
}

template <class A>
bool try_build(const std::string& name, const Geometry& g, std::span<const Aabb> boxes,
               std::span<const Vec3> centres, const AccelOptions& options, Accelerator& out) {
  static_assert(AcceleratorType<A>);
  if (name != A::kName) return false;
  out.emplace<A>(A::Config::from(options));
  std::get<A>(out).build(g, boxes, centres);
  return true;
}

template <class... Ts>
bool build_any(std::variant<Ts...>*, const std::string& name, const Geometry& g,
               std::span<const Aabb> boxes, std::span<const Vec3> centres,
               const AccelOptions& options, Accelerator& out) {
  return (try_build<Ts>(name, g, boxes, centres, options, out) || ...);
}

std::string name_list() {
  std::string list;
  for (const std::string& n : accelerator_names()) list += (list.empty() ? "" : ", ") + n;
  return list;
}

}  // namespace

std::string default_accelerator() {
  return Bvh8::supported() ? Bvh8::kName : Bvh4::kName;
}

std::vector<std::string> accelerator_names() {
  return names_of(static_cast<Accelerator*>(nullptr));
}

bool is_in_house(const std::string& name) {
  return name != EmbreeAccel::kName;
}

std::vector<std::string> parse_accelerator_list(const std::string& spec) {
  if (spec == "all") return accelerator_names();
  std::vector<std::string> out;
  std::stringstream ss(spec);
  std::string item;
  const std::vector<std::string> known = accelerator_names();
  while (std::getline(ss, item, ',')) {
    if (std::find(known.begin(), known.end(), item) == known.end())
      throw InputError("--accel: unknown accelerator '" + item +
                       "' (expected all or a list of: " + name_list() + ")");
    if (std::find(out.begin(), out.end(), item) == out.end()) out.push_back(item);
  }
  if (out.empty()) throw InputError("--accel: empty accelerator list");
  return out;
}

Accelerator build_accelerator(const std::string& name, const Geometry& geometry,
                              const AccelOptions& options) {
  const std::vector<std::string> known = accelerator_names();
  options.reject_unknown_structures(std::set<std::string>(known.begin(), known.end()));
  std::vector<Aabb> boxes;
  std::vector<Vec3> centres;
  geometry.bounds(boxes, centres);
  Accelerator out;
  if (!build_any(static_cast<Accelerator*>(nullptr), name, geometry, boxes, centres, options, out))
    throw InputError("--accel: unknown accelerator '" + name +
                     "' (expected one of: " + name_list() + ")");
  return out;
}

}  // namespace whitted
