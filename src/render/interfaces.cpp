#include "render/interfaces.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace whitted {

namespace {

struct Side {
  uint32_t object;
  uint32_t material;
  bool entering;
};

/// Entering an object the ray is already inside changes nothing: a ray that
/// meets a mesh where two of its triangles share an edge crosses it once.
MediumStack enter(const MediumStack& m, const Material& mat, const Side& side) {
  if (m.contains(side.object)) return m;
  return m.entered(side.object, mat.ior, side.material, mat.priority);
}

/// Leaving a solid the ray never entered changes nothing: the ray tunnelled
/// in through a gap below the float resolution, or the surface belongs to a
/// medium of lower priority that was never the medium (N9, N19).
MediumStack leave(const MediumStack& m, const Side& side) {
  return m.contains(side.object) ? m.left(side.object) : m;
}

/// Both surfaces entered at once: the lower priority first, so the higher one
/// is the medium; at equal priority the lower index first (the denser medium is
/// taken as the inner one), then the object order, so that the file's order
/// decides only between two media that are alike.
bool enters_first(const Material& a, uint32_t object_a, const Material& b, uint32_t object_b) {
  if (a.priority != b.priority) return a.priority < b.priority;
  if (a.ior != b.ior) return a.ior < b.ior;
  return object_a < object_b;
}

Vec3 merged_error(const SurfaceInfo& a, const SurfaceInfo& b) {
  return glm::max(a.p_error, b.p_error) + glm::abs(a.p - b.p);
}

}  // namespace

InterfaceResolver::InterfaceResolver(const SceneIntersector& intersector,
                                     std::span<const Material> materials, bool coincident_queries)
    : intersector_(intersector), materials_(materials), queries_(coincident_queries) {
  if (!queries_) return;
  const Geometry& g = intersector.geometry();
  // Every medium object: its box, and for a sphere (its own object) its centre
  // and radius; unbounded media may meet anything.
  struct Medium {
    Aabb box;
    bool unbounded = false;
    int spheres = 0, others = 0;
    Vec3 centre{0.f};
    float radius = 0.f;
  };
  std::vector<Medium> objects;
  for (uint32_t p = 0; p < g.primitive_count(); ++p) {
    if (!materials[g.material_of(p)].is_medium()) continue;
    const uint32_t o = g.object_of(p);
    if (o >= objects.size()) objects.resize(o + 1);
    Medium& m = objects[o];
    switch (g.kind(p)) {
      case PrimKind::kTriangle: {
        const glm::uvec3 v = g.tri_indices[p];
        m.box.extend(g.positions[v.x]);
        m.box.extend(g.positions[v.y]);
        m.box.extend(g.positions[v.z]);
        ++m.others;
        break;
      }
      case PrimKind::kSphere: {
        const uint32_t i = p - g.sphere_begin();
        m.centre = g.sphere_centre[i];
        m.radius = g.sphere_radius[i];
        m.box.extend(m.centre - Vec3(m.radius));
        m.box.extend(m.centre + Vec3(m.radius));
        ++m.spheres;
        break;
      }
      case PrimKind::kQuadric:
        m.box.extend(g.quadric_box[p - g.quadric_begin()]);
        ++m.others;
        break;
      case PrimKind::kPlane:
      case PrimKind::kUnboundedQuadric:
        m.unbounded = true;
        ++m.others;
        break;
    }
  }
  std::vector<uint32_t> media;
  for (uint32_t o = 0; o < objects.size(); ++o)
    if (objects[o].spheres + objects[o].others > 0) media.push_back(o);
  may_meet_.assign(objects.size(), 0);
  overlaps_.assign(objects.size(), 0);
  for (uint32_t o : media)
    if (objects[o].unbounded && media.size() > 1) {
      may_meet_.assign(objects.size(), 1);
      overlaps_.assign(objects.size(), 1);
      return;
    }
  // Grown by far more than any hit's error bound (1e-5 of the coordinates'
  // size), then swept along x. Two different spheres never share a surface
  // (they cross along a circle at most), nor does a sphere with a flat face:
  // a sphere pair must be the same sphere; anything else, overlapping boxes.
  auto tolerance = [](const Aabb& b) {
    return 1e-5f * std::max(max_component(glm::abs(b.lo)), max_component(glm::abs(b.hi))) + 1e-30f;
  };
  for (uint32_t o : media) {
    const float grow = tolerance(objects[o].box);
    objects[o].box.lo -= Vec3(grow);
    objects[o].box.hi += Vec3(grow);
  }
  std::sort(media.begin(), media.end(),
            [&](uint32_t a, uint32_t b) { return objects[a].box.lo.x < objects[b].box.lo.x; });
  for (size_t i = 0; i < media.size(); ++i) {
    const Medium& a = objects[media[i]];
    for (size_t j = i + 1; j < media.size() && objects[media[j]].box.lo.x <= a.box.hi.x; ++j) {
      const Medium& b = objects[media[j]];
      if (!(a.box.lo.y <= b.box.hi.y && b.box.lo.y <= a.box.hi.y && a.box.lo.z <= b.box.hi.z &&
            b.box.lo.z <= a.box.hi.z))
        continue;
      if (a.others == 0 && b.others == 0) {
        // Two spheres: their volumes overlap unless they are apart or only
        // touch; they share a surface only if they are the same sphere.
        const float tol = std::max(tolerance(a.box), tolerance(b.box));
        const float d = glm::length(a.centre - b.centre);
        if (d < a.radius + b.radius - tol) overlaps_[media[i]] = overlaps_[media[j]] = 1;
        if (d <= tol && std::abs(a.radius - b.radius) <= tol)
          may_meet_[media[i]] = may_meet_[media[j]] = 1;
        continue;
      }
      overlaps_[media[i]] = overlaps_[media[j]] = 1;
      may_meet_[media[i]] = may_meet_[media[j]] = 1;
    }
  }
}

float InterfaceResolver::coincidence_window(const Ray& ray, const SurfaceInfo& s, float t) {
  const float len = glm::length(ray.dir);
  const float offset = glm::dot(glm::abs(s.n_outward), s.p_error);
  const float cos_theta = std::abs(glm::dot(ray.dir, s.n_outward)) / len;
  const float along = 2.f * offset / std::max(cos_theta, 1e-2f);
  // Plus a few ulps of t, so that two surfaces computed with no error bound
  // (textbook numerics) are still found when they coincide exactly.
  return along / len + 4.f * (next_float_up(t) - t);
}

Crossing InterfaceResolver::resolve(const Ray& ray, const Hit& hit, const SurfaceInfo& s,
                                    const MediumStack& media, uint64_t* queries) const {
  Crossing c;
  c.hit = hit;
  c.surface = s;
  c.t_far = hit.t;
  const Side first{s.object, s.material, glm::dot(ray.dir, s.n_outward) < 0.f};
  bool has_second = false;
  Side second{};
  Hit h2{0.f};
  SurfaceInfo s2{};
  if (queries_ && may_meet(s.object)) {
    if (queries) ++*queries;
    // Over the window on both sides of the hit, but not behind the ray's own
    // start (the surface it left): a structure that computes t in its own
    // arithmetic (Embree) may put the second surface a few ulps before the first.
    const float window = coincidence_window(ray, s, hit.t);
    const float from = std::min(next_float_down(hit.t), std::max(ray.tmin, hit.t - window));
    const Ray q{ray.org, ray.dir, from, hit.t + window};
    h2 = Hit{q.tmax};
    h2.skip_object = s.object;
    if (q.tmax > hit.t && intersector_.intersect(q, h2)) {
      s2 = intersector_.geometry().surface(q, h2);
      const Material& m2 = materials_[s2.material];
      if (!m2.is_transmissive() && !m2.has_cutout()) {
        // An opaque surface at the same place is what the ray meets, whichever
        // of the two the structure returned. (A cut-out or thin-walled one is
        // left to the walk, as a layer the ray may pass.)
        c.hit = h2;
        c.surface = s2;
        c.surface.p_error = merged_error(s, s2);
        c.after = media;
        c.n1 = c.n2 = media.current_ior();
        c.t_far = std::max(hit.t, h2.t);
        c.coincident = true;
        return c;
      }
      if (m2.is_medium() && s2.object != s.object) {
        has_second = true;
        second = {s2.object, s2.material, glm::dot(ray.dir, s2.n_outward) < 0.f};
      }
    }
  }

  // The camera may start inside a solid: with no medium recorded, leaving one
  // means the ray was in it.
  MediumStack before = media;
  if (media.size() == 0) {
    const bool first_out = !first.entering, second_out = has_second && !second.entering;
    if (first_out && second_out) {
      const Material &a = materials_[first.material], &b = materials_[second.material];
      const bool a_first = enters_first(a, first.object, b, second.object);
      before = enter(before, a_first ? a : b, a_first ? first : second);
      before = enter(before, a_first ? b : a, a_first ? second : first);
    } else if (first_out) {
      before = enter(before, materials_[first.material], first);
    } else if (second_out) {
      before = enter(before, materials_[second.material], second);
    }
  }

  MediumStack after = before;
  if (!has_second) {
    after = first.entering ? enter(after, materials_[first.material], first) : leave(after, first);
  } else {
    // Leaving first, then entering in the canonical order: the same stack for
    // either order of the two surfaces.
    if (!first.entering) after = leave(after, first);
    if (!second.entering) after = leave(after, second);
    const Material &a = materials_[first.material], &b = materials_[second.material];
    if (first.entering && second.entering) {
      const bool a_first = enters_first(a, first.object, b, second.object);
      after = enter(after, a_first ? a : b, a_first ? first : second);
      after = enter(after, a_first ? b : a, a_first ? second : first);
    } else if (first.entering) {
      after = enter(after, a, first);
    } else if (second.entering) {
      after = enter(after, b, second);
    }
    c.coincident = true;
    c.t_far = std::max(hit.t, h2.t);
    const uint32_t in = before.current_object();
    const bool shade_second =
        in == second.object || (in != first.object && after.current_object() == second.object);
    if (shade_second) {
      c.hit = h2;
      c.surface = s2;
    }
    c.surface.p_error = merged_error(s, s2);
  }
  c.after = after;
  c.n1 = before.current_ior();
  c.n2 = after.current_ior();
  c.real = before.current_object() != after.current_object();
  return c;
}

MediumStack media_at(const SceneIntersector& intersector, std::span<const Material> materials,
                     Vec3 point) {
  // A fixed direction that no axis-aligned scene grazes.
  const Vec3 probe = glm::normalize(Vec3(0.2357f, 0.9121f, 0.3347f));
  struct First {
    uint32_t object, material;
    bool leaving;
  };
  std::vector<First> seen;
  Ray r{point, probe, 0.f, kInfinity};
  for (int k = 0; k < 256; ++k) {
    Hit hit{r.tmax};
    if (!intersector.intersect(r, hit)) break;
    const SurfaceInfo s = intersector.geometry().surface(r, hit);
    r.tmin = hit.t;
    if (!materials[s.material].is_medium()) continue;
    bool known = false;
    for (const First& f : seen) known = known || f.object == s.object;
    if (!known) seen.push_back({s.object, s.material, glm::dot(probe, s.n_outward) > 0.f});
  }
  MediumStack media;
  for (size_t i = seen.size(); i-- > 0;) {
    const First& f = seen[i];
    if (!f.leaving) continue;
    const Material& m = materials[f.material];
    media = media.entered(f.object, m.ior, f.material, m.priority);
  }
  return media;
}

}  // namespace whitted
