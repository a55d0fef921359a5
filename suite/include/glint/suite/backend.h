// GL backends: render a scene through a real OpenGL implementation.
//
// A backend issues, for one SceneDesc and its ExpandedScene (geometry.h), the GL calls the scene
// describes, in scene order, and returns what GL wrote. It draws only what ExpandedScene holds:
// the matrices, the eye-space lights and the batches are computed once, on the reference side, so
// both renderers see the same vertices. State that ExpandedScene does not carry (shade model,
// enables, light model, colour material, framebuffer) is read from the SceneDesc.
//
// Backends: "osmesa" (Mesa's OSMesa on llvmpipe) and "osmesa-softpipe". Gallium creates one
// screen per process, so one driver per process: see makeBackend.
//
// Not implemented: EGL (the successor of OSMesa after Mesa 25.1), textures, fog, lines.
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
};

struct BackendOptions {
    // Test hook: once the scene's state is set, issue glEnable with a value that is no GL enum,
    // so that the GL_INVALID_ENUM path (BackendError) can be exercised on a working context.
    bool injectInvalidEnum = false;
    // The same from outside the process, per scene (osmesa backends): when the environment
    // variable GLINT_TEST_INJECT_GL_ERROR is set to a non-empty string, every scene whose
    // SceneDesc::path contains it gets the invalid glEnable. A test hook, for `glint check` runs
    // in which one scene must fail with a GL error; never set it otherwise.
};

// "osmesa" or "osmesa-softpipe". The driver is chosen with GALLIUM_DRIVER before the process's
// first context is created (this function sets it), and checked against GL_RENDERER afterwards.
// Throws BackendUnavailable when the context cannot be created, when GL_RENDERER does not name the
// driver, or when this process already created a context with the other driver;
// std::invalid_argument for an unknown name.
[[nodiscard]] std::unique_ptr<Backend> makeBackend(std::string_view name, BackendOptions options = {});
[[nodiscard]] std::vector<std::string> backendNames();

}  // namespace glint::suite
