#pragma once
// The media a ray is inside, innermost last (Schmidt & Budge 2002, "Simple
// Nested Dielectrics"): entering an object pushes its index of refraction,
// leaving removes that object's entry, wherever it is, so overlapping or
// nested solids resolve to the right pair of indices.

#include <cstdint>

namespace whitted {

class MediumStack {
 public:
  static constexpr int kCapacity = 8;

  float current_ior() const { return size_ ? ior_[size_ - 1] : 1.f; }
  /// The material of the innermost medium (for absorption), or 0 (the default) outside.
  uint32_t current_material() const { return size_ ? material_[size_ - 1] : 0; }
  int size() const { return size_; }

  /// The index inside `object` if the ray is in it, else `fallback`.
  float ior_of(uint32_t object, float fallback) const {
    for (int i = size_ - 1; i >= 0; --i)
      if (object_[i] == object) return ior_[i];
    return fallback;
  }

  MediumStack entered(uint32_t object, float ior, uint32_t material = 0) const {
    MediumStack s = *this;
    if (s.size_ == kCapacity) {  // deeper nesting than we track: forget the outermost
      for (int i = 1; i < kCapacity; ++i) {
        s.object_[i - 1] = s.object_[i];
        s.ior_[i - 1] = s.ior_[i];
        s.material_[i - 1] = s.material_[i];
      }
      --s.size_;
    }
    s.object_[s.size_] = object;
    s.ior_[s.size_] = ior;
    s.material_[s.size_] = material;
    ++s.size_;
    return s;
  }

  MediumStack left(uint32_t object) const {
    MediumStack s = *this;
    for (int i = s.size_ - 1; i >= 0; --i) {
      if (s.object_[i] != object) continue;
      for (int k = i + 1; k < s.size_; ++k) {
        s.object_[k - 1] = s.object_[k];
        s.ior_[k - 1] = s.ior_[k];
        s.material_[k - 1] = s.material_[k];
      }
      --s.size_;
      break;
    }
    return s;
  }

 private:
  uint32_t object_[kCapacity] = {};
  float ior_[kCapacity] = {};
  uint32_t material_[kCapacity] = {};
  int size_ = 0;
};

}  // namespace whitted
