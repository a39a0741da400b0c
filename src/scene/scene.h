#pragma once
// A loaded scene: geometry, materials, lights, camera and render settings, in
// float coordinates relative to a floating origin (DESIGN.md 1).

#include "core/error.h"
#include "scene/camera.h"
#include "scene/geometry.h"
#include "scene/material.h"
#include "scene/texture.h"

#include <string>
#include <vector>

namespace whitted {

struct RenderSettings {
  /// Largest texture width or height (the limit texture-size), checked from the
  /// image's header before it is decoded.
  int64_t max_texture_size = 32768;
  /// Reflection and refraction rays one camera sample may spawn (the limit
  /// rays-per-sample): nested glass doubles the ray tree at every interface.
  int64_t max_rays_per_sample = 4096;
  int max_depth = 5;
  float min_contribution = 0.f;
  int spp = 1;
  Color background{0.f};
  Color ambient{0.f};
  /// Shadow rays pass transmissive objects, filtered by each interface's kt
  /// (Whitted's filtered shadows: no caustics), absorbed inside media.
  bool transmissive_shadows = false;
  /// Fog (render.fog) on every ray segment outside the media: a segment of
  /// length z keeps f of its radiance and gains (1 - f) x color, with OpenGL's
  /// f = (end - z) / (end - start) clamped to [0, 1] (linear), e^(-d z) (exp),
  /// e^(-(d z)^2) (exp2), or POV-Ray's ground fog (height): density d up to
  /// `base` and d e^(-(y - base) / falloff) above it, integrated along the segment.
  struct Fog {
    enum class Mode : uint8_t { kNone, kLinear, kExp, kExp2, kHeight } mode = Mode::kNone;
    float start = 0.f, end = 1.f;  ///< linear, in world units along the segment
    float density = 0.f;           ///< exp, exp2, height: per world unit
    float base = 0.f;              ///< height: world y below which the density is constant
    float falloff = 1.f;           ///< height: the density falls by e over this height
    Color color{0.5f};
  } fog;
  /// Written instead of a pixel whose radiance came out NaN or infinite (counted
  /// and reported, never silent): magenta, which no lit scene produces by accident.
  Color error_color{1.f, 0.f, 1.f};
  /// The SPD's ray tree (../shared/scenes/spd/README.md): a transmitting surface
  /// also spawns a reflection ray, even of zero weight. Set by --spd-sampling so
  /// ray counts compare with the SPD table; it changes no pixel.
  bool spd_ray_tree = false;
  /// Exposure in stops: the film is scaled by 2^exposure before it is written.
  double exposure = 0.0;
  /// The PNG's display transform by name (image/tonemap.h); empty: clamp.
  std::string tonemap;
  /// The file brought no lights and the default ones were added (scene/builder.h).
  bool default_lights = false;
  /// An equirectangular image around the scene, seen by every ray that leaves
  /// it (camera, reflection, refraction); it lights no diffuse surface (not
  /// Whitted). The image's centre column lies along -z, its top row along +y;
  /// rotation_deg turns it about +y.
  struct Environment {
    int32_t texture = -1;  ///< index into Scene::textures, or -1: the background colour
    float rotation_deg = 0.f;
    float intensity = 1.f;
  } environment;
};

struct ImageSize {
  int width = 640;
  int height = 480;
};

/// What a file offers beyond what was loaded (glTF: its scenes and cameras),
/// for `whitted info`.
struct SceneCatalogue {
  std::vector<std::string> scenes;   ///< "name" per glTF scene ("" unnamed)
  int scene = -1;                    ///< the one loaded
  std::vector<std::string> cameras;  ///< "node name / camera name (type)", depth-first order
  int camera = -1;                   ///< the one chosen, -1: default framing
};

struct Scene {
  std::string path;
  Geometry geometry;
  std::vector<Material> materials;  ///< index 0 is the default grey
  std::vector<Texture> textures;
  std::vector<Light> lights;
  Camera camera;
  RenderSettings settings;
  ImageSize image;
  DVec3 origin{
      0.0};  ///< world position of the floating origin (float coordinates are relative to it)
  uint32_t object_count = 0;
  Warnings warnings;
  SceneCatalogue catalogue;
  /// Every file read for this scene (the scene, includes, meshes, material
  /// libraries, buffers, textures): outputs must not name any of them.
  std::vector<std::string> inputs;
};

/// The grey diffuse material every object gets without a `material`.
Material default_material();

}  // namespace whitted
