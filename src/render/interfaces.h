#pragma once
// Where a ray crosses from one medium into another. A surface of a refracting
// solid is an interface only when it changes the medium the ray travels in
// (MediumStack::current: highest priority, ties to the medium entered last);
// otherwise it is a false hit, passed like a miss (Schmidt & Budge 2002). Two
// media surfaces at the same place (a glass and the water it holds sharing a
// face) are one interface between the two media: after a hit on a medium
// surface, a second query over the hit's error bound along the ray looks for
// another surface there, whichever the structure returned first, so the answer
// does not depend on the objects' order in the file.

#include "accel/accelerator.h"
#include "render/medium_stack.h"
#include "scene/material.h"

#include <span>
#include <vector>

namespace whitted {

struct Crossing {
  /// The medium changes here: the integrator refracts and reflects. False:
  /// the ray goes straight on past t_far with `after`.
  bool real = true;
  /// The surface that stands for the interface (the one shaded): the surface of
  /// the medium the ray is in when that medium is one of the two, else of the
  /// medium it enters, so both orders of the objects shade the same surface.
  /// An opaque surface coincident with a medium surface wins outright.
  Hit hit;
  SurfaceInfo surface{};
  MediumStack after;         ///< the media past the interface
  float n1 = 1.f, n2 = 1.f;  ///< indices of the medium before and after
  float t_far = 0.f;         ///< the farther of the coincident surfaces, along the ray
  bool coincident = false;   ///< two surfaces were resolved as one
};

class InterfaceResolver {
 public:
  /// `coincident_queries`: look for a second surface at each medium hit
  /// (RenderPlan::interfaces: needed only where two media can meet).
  /// Queries run only at medium objects whose bounds touch another medium's:
  /// elsewhere no second medium surface can be at the same place.
  InterfaceResolver(const SceneIntersector& intersector, std::span<const Material> materials,
                    bool coincident_queries);

  bool is_medium(uint32_t material) const { return materials_[material].is_medium(); }

  /// The crossing at `hit` (s = geometry().surface(ray, hit), a medium
  /// surface's) for a ray inside `media`. `queries`, if given, counts the
  /// coincident-surface queries traced.
  Crossing resolve(const Ray& ray, const Hit& hit, const SurfaceInfo& s, const MediumStack& media,
                   uint64_t* queries = nullptr) const;

  /// How far past a hit a second surface still counts as the same place, in
  /// units of t: twice the spawn offset of the hit's error bound (the offset
  /// moves a spawned ray past anything closer), measured along the ray.
  static float coincidence_window(const Ray& ray, const SurfaceInfo& s, float t);

  /// Whether a medium object's volume may overlap another medium's, so that a
  /// hit on it may be a false hit or a shared face (without coincident
  /// queries, every medium object). A medium that overlaps none is an
  /// interface at every hit, whatever the stack holds: the integrator may
  /// take its plain path.
  bool overlaps(uint32_t object) const {
    return !queries_ || object >= overlaps_.size() || overlaps_[object] != 0;
  }
  /// Some medium may overlap another (with coincident queries on).
  bool any_overlap() const {
    for (uint8_t o : overlaps_)
      if (o) return true;
    return false;
  }

 private:
  bool may_meet(uint32_t object) const {
    return object < may_meet_.size() ? may_meet_[object] != 0 : true;
  }

  const SceneIntersector& intersector_;
  std::span<const Material> materials_;
  bool queries_;
  std::vector<uint8_t> may_meet_;  ///< per object: may share a surface with another medium
  std::vector<uint8_t> overlaps_;  ///< per object: may overlap another medium's volume
};

/// The media `point` is inside (a camera's eye), found by a probe ray from it
/// to the end of the scene: each medium object whose first surface along the
/// probe is one the ray leaves holds the point. Pushed outermost first, so
/// nested media of equal priority stack as a ray from outside would stack them.
MediumStack media_at(const SceneIntersector& intersector, std::span<const Material> materials,
                     Vec3 point);

}  // namespace whitted
