#include "scene/scene.h"

namespace whitted {

Material default_material() {
  Material m;
  m.name = "default";
  return m;
}

}  // namespace whitted
