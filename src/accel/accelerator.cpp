#include "accel/accelerator.h"

#include "core/error.h"

namespace whitted {

namespace {

template <class... Ts>
std::vector<std::string> names_of(std::variant<Ts...>*) {
  return {Ts::kName...};
}

template <class A>
bool try_build(const std::string& name, const Geometry& g, std::span<const Aabb> boxes,
               std::span<const Vec3> centres, Accelerator& out) {
  static_assert(AcceleratorType<A>);
  if (name != A::kName) return false;
  A a;
  a.build(g, boxes, centres);
  out = std::move(a);
  return true;
}

template <class... Ts>
bool build_any(std::variant<Ts...>*, const std::string& name, const Geometry& g,
               std::span<const Aabb> boxes, std::span<const Vec3> centres, Accelerator& out) {
  return (try_build<Ts>(name, g, boxes, centres, out) || ...);
}

}  // namespace

std::vector<std::string> accelerator_names() {
  return names_of(static_cast<Accelerator*>(nullptr));
}

Accelerator build_accelerator(const std::string& name, const Geometry& geometry) {
  std::vector<Aabb> boxes;
  std::vector<Vec3> centres;
  geometry.bounds(boxes, centres);
  Accelerator out;
  if (!build_any(static_cast<Accelerator*>(nullptr), name, geometry, boxes, centres, out)) {
    std::string list;
    for (const std::string& n : accelerator_names()) list += (list.empty() ? "" : ", ") + n;
    throw InputError("--accel: unknown accelerator '" + name + "' (expected one of: " + list + ")");
  }
  return out;
}

}  // namespace whitted
