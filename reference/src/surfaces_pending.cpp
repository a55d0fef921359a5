// TEMPORARY, branch `renderer` only: tessellate() is implemented on branch `normals`. This
// definition exists so that expandScene() links before that branch is merged; the integrator
// deletes this file at the merge.
#include "glint/reference/surfaces.h"

#include <stdexcept>

namespace glint {

Mesh tessellate(const SurfaceDesc&, NormalSource) {
    throw std::logic_error("tessellate: not merged yet");
}

}  // namespace glint
