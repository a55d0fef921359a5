// The kinds of GL context (gl_context.h), created with the driver environment backends.cpp has
// already set. Neither checks which driver it got: backends.cpp does, for both.
#pragma once

#include "glint/suite/gl_context.h"

#include <memory>
#include <string>

namespace glint::suite {

// A fresh OSMesa context (0.06 s on llvmpipe), current on return.
[[nodiscard]] std::unique_ptr<GlContext> makeOsmesaContext(std::string name);
// A GlContext on the process's one EGL context (created by the first call, ~0.3 s, and kept
// until exit), with framebuffer objects of its own; current on return.
[[nodiscard]] std::unique_ptr<GlContext> makeEglContext(std::string name);

}  // namespace glint::suite
