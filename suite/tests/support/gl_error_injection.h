// Test support: a real GL error on a real context, without a hook in the production backend.
//
// The backend is built from a context whose GlApi (gl_context.h) is the driver's with one entry
// point wrapped: glColorMaterial, which every scene's state setup calls, is followed by
// glEnable(0x7FFF), a value that is no GL enum, so the driver raises GL_INVALID_ENUM and the
// backend's own error check after state setup reports it (BackendError), exactly as for an error
// of the driver's own. Only the scenes whose SceneDesc::path contains `scenePathPart` get the error
// ("" for every scene).
#pragma once

#include "glint/suite/backend.h"

#include <memory>
#include <string>
#include <string_view>

namespace glint::test {

[[nodiscard]] std::unique_ptr<suite::Backend> makeGlErrorInjectingBackend(std::string_view backendName,
                                                                          std::string scenePathPart);

}  // namespace glint::test
