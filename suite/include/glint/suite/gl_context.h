// A GL context that a scene is drawn in, apart from the drawing: where the context comes from
// (OSMesa, EGL) and which driver it runs is the context's business; the GL calls a scene makes
// are the same for every context and live in one place (gl_scene.cpp, through makeGlBackend).
//
// Every GL function is called through GlApi, a table filled from the context's own
// GetProcAddress: OSMesa exports its own copies of the GL entry points and libglvnd's libOpenGL
// exports others, so a direct call would reach whichever library the dynamic linker found first,
// which is only right for one of the two kinds of context.
//
// Not implemented: several contexts of different drivers in one process (gallium chooses its
// driver once per process, at the first screen; backends.cpp refuses a second driver).
#pragma once

#include "glint/reference/render.h"

#include <GL/gl.h>
#include <GL/glext.h>

#include <memory>
#include <string>
#include <string_view>

namespace glint::suite {

class Backend;

// The GL 1.1 functions a scene needs, vertex arrays included (their pointer types spelled by
// decltype: glext.h names only the later ones) and the texture calls (one 2-D texture), then the GL 2.0 program API (the Phong program),
// the framebuffer-object API (the EGL context's colour and depth buffers) and glDrawRangeElements
// and buffer objects (the elements and vbo draw paths). glProvokingVertex may be missing (GL 3.2 /
// ARB_provoking_vertex): then it stays null.
#define GLINT_GL11_FUNCTIONS(X)                                                                                 \
    X(GetError) X(GetString) X(GetIntegerv) X(Enable) X(Disable) X(Viewport) X(ClearColor) X(ClearDepth)       \
    X(Clear) X(ShadeModel) X(DepthFunc) X(FrontFace) X(CullFace) X(MatrixMode) X(LoadMatrixd) X(LoadIdentity) \
    X(LightModelfv) X(LightModeli) X(Lightfv) X(Lightf) X(ColorMaterial) X(PointSize) X(Materialfv)          \
    X(Materialf) X(Color4d) X(Normal3d) X(Vertex3d) X(Begin) X(End) X(Finish) X(ReadPixels) X(PixelStorei)   \
    X(EnableClientState) X(DisableClientState) X(VertexPointer) X(NormalPointer) X(ColorPointer) X(DrawArrays)     \
    X(DrawElements) X(ArrayElement) X(GenTextures) X(DeleteTextures) X(BindTexture) X(TexImage2D)                  \
    X(TexParameteri) X(TexEnvi) X(TexCoord2d) X(TexCoordPointer)
#define GLINT_GL_LATER_FUNCTIONS(X)                                                                             \
    X(CreateShader, PFNGLCREATESHADERPROC) X(ShaderSource, PFNGLSHADERSOURCEPROC)                             \
    X(CompileShader, PFNGLCOMPILESHADERPROC) X(GetShaderiv, PFNGLGETSHADERIVPROC)                             \
    X(GetShaderInfoLog, PFNGLGETSHADERINFOLOGPROC) X(DeleteShader, PFNGLDELETESHADERPROC)                     \
    X(CreateProgram, PFNGLCREATEPROGRAMPROC) X(AttachShader, PFNGLATTACHSHADERPROC)                           \
    X(LinkProgram, PFNGLLINKPROGRAMPROC) X(GetProgramiv, PFNGLGETPROGRAMIVPROC)                               \
    X(GetProgramInfoLog, PFNGLGETPROGRAMINFOLOGPROC) X(DeleteProgram, PFNGLDELETEPROGRAMPROC)                 \
    X(UseProgram, PFNGLUSEPROGRAMPROC) X(GetUniformLocation, PFNGLGETUNIFORMLOCATIONPROC)                     \
    X(Uniform1i, PFNGLUNIFORM1IPROC) X(GenFramebuffers, PFNGLGENFRAMEBUFFERSPROC)                             \
    X(BindFramebuffer, PFNGLBINDFRAMEBUFFERPROC) X(DeleteFramebuffers, PFNGLDELETEFRAMEBUFFERSPROC)           \
    X(FramebufferRenderbuffer, PFNGLFRAMEBUFFERRENDERBUFFERPROC)                                              \
    X(CheckFramebufferStatus, PFNGLCHECKFRAMEBUFFERSTATUSPROC) X(GenRenderbuffers, PFNGLGENRENDERBUFFERSPROC) \
    X(BindRenderbuffer, PFNGLBINDRENDERBUFFERPROC) X(DeleteRenderbuffers, PFNGLDELETERENDERBUFFERSPROC)       \
    X(RenderbufferStorage, PFNGLRENDERBUFFERSTORAGEPROC) X(DrawRangeElements, PFNGLDRAWRANGEELEMENTSPROC)      \
    X(GenBuffers, PFNGLGENBUFFERSPROC) X(BindBuffer, PFNGLBINDBUFFERPROC) X(BufferData, PFNGLBUFFERDATAPROC)      \
    X(BufferSubData, PFNGLBUFFERSUBDATAPROC) X(DeleteBuffers, PFNGLDELETEBUFFERSPROC)
#define GLINT_GL_OPTIONAL_FUNCTIONS(X) X(ProvokingVertex, PFNGLPROVOKINGVERTEXPROC)

struct GlApi {
#define GLINT_GL11_MEMBER(f) decltype(&::gl##f) f = nullptr;
#define GLINT_GL_MEMBER(f, type) type f = nullptr;
    GLINT_GL11_FUNCTIONS(GLINT_GL11_MEMBER)
    GLINT_GL_LATER_FUNCTIONS(GLINT_GL_MEMBER)
    GLINT_GL_OPTIONAL_FUNCTIONS(GLINT_GL_MEMBER)
#undef GLINT_GL11_MEMBER
#undef GLINT_GL_MEMBER
};

// A current context with a colour buffer and a 24-bit depth buffer of the size and format asked
// for. One GlContext draws one scene at a time.
class GlContext {
public:
    virtual ~GlContext() = default;
    [[nodiscard]] virtual const GlApi& api() const = 0;
    // Makes the context current and binds a width×height colour buffer (RGBA32F, or RGBA8 when
    // `rgba8`) and a 24-bit depth buffer for drawing. Keeps the buffers while size and format stay.
    virtual void bindFramebuffer(int width, int height, bool rgba8) = 0;
    // What the last draw left in the bound colour buffer, rows bottom-up; call after glFinish.
    virtual void readColor(Image& into) = 0;
    [[nodiscard]] virtual std::string name() const = 0;      // the backend's name, e.g. "egl-llvmpipe"
    [[nodiscard]] virtual std::string renderer() const = 0;  // GL_RENDERER, read at creation
    [[nodiscard]] virtual std::string version() const = 0;   // GL_VERSION
};

// The context of a backend of backendNames() (backend.h), with that backend's driver; the same
// errors as makeBackend.
[[nodiscard]] std::unique_ptr<GlContext> makeContext(std::string_view backendName);
// The backend that draws scenes in `context` (gl_scene.cpp): makeBackend(name) is
// makeGlBackend(makeContext(name)). A test may pass a context of its own, e.g. one whose GlApi
// wraps an entry point.
[[nodiscard]] std::unique_ptr<Backend> makeGlBackend(std::unique_ptr<GlContext> context);

}  // namespace glint::suite
