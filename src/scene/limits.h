#pragma once
// Sanity limits on user-controlled sizes: beyond them a scene or option is
// rejected with a clear error instead of exhausting memory or the stack.

#include <cstdint>

namespace whitted {

inline constexpr int64_t kMaxImageDimension = 1 << 16;
/// 2^28 pixels = 3 GiB of float RGB film, far beyond any sensible Whitted render here.
inline constexpr int64_t kMaxImagePixels = int64_t{1} << 28;
inline constexpr int kMaxSpp = 1 << 16;
inline constexpr int kMaxDepth = 256;
inline constexpr int kMaxIncludeDepth = 32;
/// Numbers in one glTF accessor (count x components): 2^26 bounds what an accessor
/// without a buffer view (zeros plus sparse values) allocates to 512 MB.
inline constexpr int64_t kMaxGltfElements = int64_t{1} << 26;

}  // namespace whitted
