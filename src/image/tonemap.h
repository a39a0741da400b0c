#pragma once
// Display transforms for 8-bit output: linear radiance (already scaled by the
// exposure) to linear display values in [0, 1], which the PNG writer then
// encodes with the sRGB curve. EXR files never pass through here.

#include "core/math.h"

#include <optional>
#include <string>

namespace whitted {

enum class Tonemap : uint8_t {
  kClamp,       ///< values above 1 clip (the default outside glTF)
  kReinhard,    ///< x / (1 + x) per channel
  kAces,        ///< Narkowicz's fit of the ACES filmic curve
  kAgx,         ///< Troy Sobotka's AgX, as Blender 4 ships it (polynomial fit of the base look)
  kPbrNeutral,  ///< Khronos PBR Neutral, glTF viewers' default (glTF files default to it)
};

std::optional<Tonemap> parse_tonemap(const std::string& name);
const char* tonemap_name(Tonemap t);
/// "clamp, reinhard, aces, agx, pbr-neutral".
std::string tonemap_names();

/// The operator applied to one linear RGB value; the result lies in [0, 1].
Color tonemap(Color linear, Tonemap op);

}  // namespace whitted
