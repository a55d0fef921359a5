// GL backends: render a scene through a real OpenGL implementation.
//
// A backend issues, for one SceneDesc and its ExpandedScene (geometry.h), the GL calls the scene
// describes, in scene order, and returns what GL wrote. It draws only what ExpandedScene holds:
// the matrices, the eye-space lights and the batches are computed once, on the reference side, so
// both renderers see the same vertices. State that ExpandedScene does not carry (shade model,
// enables, light model, colour material, framebuffer) is read from the SceneDesc.
//
// Backends (backendNames()): "osmesa" and "osmesa-softpipe" (Mesa's OSMesa on llvmpipe and on
// softpipe); "egl", whatever driver the system's EGL gives (a GPU's, on a machine with one: how a
// user tests their own driver); "egl-llvmpipe", "egl-softpipe"; "zink-lavapipe" and
// "zink-swiftshader" (Mesa's GL on Vulkan, on Mesa's lavapipe and on Google's SwiftShader). Gallium
// chooses its driver once per process, at the first context, so one backend per process: see
// makeBackend. The GL calls a scene makes are the same on every backend (gl_context.h).
//
// Not implemented: textures, fog, lines.
#pragma once

#include "glint/reference/geometry.h"
#include "glint/reference/render.h"
#include "glint/reference/scene.h"

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace glint::suite {

struct GlImage {
    Image color;           // rows bottom-up, like the reference's Image
    std::string renderer;  // GL_RENDERER
    std::string version;   // GL_VERSION
    int subpixelBits = 0;  // GL_SUBPIXEL_BITS
};

// The backend cannot run here: no context could be created, or not with the driver asked for.
class BackendUnavailable : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// GL reported an error while a scene was drawn; the message names the glGetError code and the
// call site after which it was found.
class BackendError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class Backend {
public:
    virtual ~Backend() = default;
    // Draws the scene into `into`, reusing its storage (a caller drawing frame after frame, like
    // glint_render_bench, then allocates nothing per frame).
    virtual void render(const SceneDesc& scene, const ExpandedScene& expanded, GlImage& into) = 0;
    [[nodiscard]] GlImage render(const SceneDesc& scene, const ExpandedScene& expanded) {
        GlImage out;
        render(scene, expanded, out);
        return out;
    }
    [[nodiscard]] virtual std::string name() const = 0;
    // GL_RENDERER and GL_VERSION of the context, read when it was created (what GlImage carries
    // too); empty for a backend that is no GL context (a test double).
    [[nodiscard]] virtual std::string renderer() const { return {}; }
    [[nodiscard]] virtual std::string glVersion() const { return {}; }
};

// A backend of backendNames(). Each sets its driver's environment (GALLIUM_DRIVER,
// LIBGL_ALWAYS_SOFTWARE, VK_ICD_FILENAMES) before the process's first context, and after creating
// the context reads GL_RENDERER and refuses one that is not the driver asked for, and, where
// $GLINT_EXPECT_GL_VERSION is set ("Mesa 25.0.7"), a GL_VERSION that does not name that release.
// Throws BackendUnavailable when the context cannot be created, when GL_RENDERER does not name the
// driver or GL_VERSION the release (the message quotes both), or when this process already
// created a context of another backend;
// std::invalid_argument for an unknown name.
[[nodiscard]] std::unique_ptr<Backend> makeBackend(std::string_view name);
// The names makeBackend knows, in the order the CLI lists them.
[[nodiscard]] std::vector<std::string> backendNames();

}  // namespace glint::suite
