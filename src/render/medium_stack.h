#pragma once
// The media a ray is inside, in the order it entered them (Schmidt & Budge
// 2002, "Simple Nested Dielectrics"). Entering an object adds it, leaving
// removes that object's entry wherever it is, so overlapping or nested solids
// resolve to the right pair of indices. The medium the ray travels in is the
// entry of highest priority, ties going to the one entered last; a surface
// that does not change it is no interface (render/interfaces.h).

#include <cstdint>
#include <limits>

namespace whitted {

/// Object index of the medium outside every object.
inline constexpr uint32_t kAir = std::numeric_limits<uint32_t>::max();

class MediumStack {
 public:
  static constexpr int kCapacity = 8;

  int size() const { return size_; }
  /// Index of the medium the ray travels in, or -1 outside every object.
  int current() const {
    int best = -1;
    for (int i = 0; i < size_; ++i)
      if (best < 0 || priority_[i] >= priority_[best]) best = i;
    return best;
  }
  float current_ior() const {
    const int i = current();
    return i < 0 ? 1.f : ior_[i];
  }
  /// The material of the current medium (for absorption), or 0 (the default) outside.
  uint32_t current_material() const {
    const int i = current();
    return i < 0 ? 0 : material_[i];
  }
  uint32_t current_object() const {
    const int i = current();
    return i < 0 ? kAir : object_[i];
  }
  bool contains(uint32_t object) const {
    for (int i = 0; i < size_; ++i)
      if (object_[i] == object) return true;
    return false;
  }

  /// The index inside `object` if the ray is in it, else `fallback`.
  float ior_of(uint32_t object, float fallback) const {
    for (int i = size_ - 1; i >= 0; --i)
      if (object_[i] == object) return ior_[i];
    return fallback;
  }

  MediumStack entered(uint32_t object, float ior, uint32_t material = 0,
                      int32_t priority = 0) const {
    MediumStack s = *this;
    if (s.size_ == kCapacity) {  // deeper nesting than we track: forget the outermost
      for (int i = 1; i < kCapacity; ++i) s.move(i, i - 1);
      --s.size_;
    }
    s.object_[s.size_] = object;
    s.ior_[s.size_] = ior;
    s.material_[s.size_] = material;
    s.priority_[s.size_] = priority;
    ++s.size_;
    return s;
  }

  MediumStack left(uint32_t object) const {
    MediumStack s = *this;
    for (int i = s.size_ - 1; i >= 0; --i) {
      if (s.object_[i] != object) continue;
      for (int k = i + 1; k < s.size_; ++k) s.move(k, k - 1);
      --s.size_;
      break;
    }
    return s;
  }

 private:
  void move(int from, int to) {
    object_[to] = object_[from];
    ior_[to] = ior_[from];
    material_[to] = material_[from];
    priority_[to] = priority_[from];
  }

  uint32_t object_[kCapacity] = {};
  float ior_[kCapacity] = {};
  uint32_t material_[kCapacity] = {};
  int32_t priority_[kCapacity] = {};
  int size_ = 0;
};

}  // namespace whitted
