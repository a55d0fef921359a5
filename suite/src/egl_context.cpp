// The EGL context: desktop OpenGL (eglBindAPI(EGL_OPENGL_API)), a GL 2.1 compatibility context
// created without a config (EGL_KHR_no_config_context) and made current without a surface
// (EGL_KHR_surfaceless_context), drawing into a framebuffer object: an RGBA32F or RGBA8 colour
// renderbuffer and a 24-bit depth one, read back with glReadPixels (rows bottom-up, as Image's).
//
// The display: Mesa's surfaceless platform (EGL_MESA_platform_surfaceless), which needs no window
// system and no GPU; where it is missing or refuses (a vendor's EGL), the first device of
// EGL_EXT_platform_device that gives a context. Which driver that is depends on the environment
// backends.cpp set before this runs.
//
// Not implemented: a config-based fallback for an EGL without EGL_KHR_no_config_context goes no
// further than the first config with EGL_OPENGL_BIT; pbuffer surfaces.
#include "contexts.h"
#include "gl_common.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <array>
#include <cstdlib>
#include <mutex>
#include <vector>

namespace glint::suite {
namespace {

bool hasExtension(const char* list, std::string_view ext) {
    if (!list) return false;
    const std::string_view all(list);
    for (std::size_t at = all.find(ext); at != std::string_view::npos; at = all.find(ext, at + 1)) {
        const bool startOk = at == 0 || all[at - 1] == ' ';
        const bool endOk = at + ext.size() == all.size() || all[at + ext.size()] == ' ';
        if (startOk && endOk) return true;
    }
    return false;
}

std::string eglErrorText() { return fmt::format("EGL error 0x{:04X}", unsigned(eglGetError())); }

// The process's display and context: gallium chooses its driver once per process anyway, and a
// context costs ~0.3 s to create, so every GlContext shares this one.
struct EglProcessContext {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    std::string platform;  // how the display was found, for messages
    GlApi api;
    std::string renderer, version;

    ~EglProcessContext() {
        if (display == EGL_NO_DISPLAY) return;
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
        eglTerminate(display);
    }

    // Initializes `dpy` and creates a current context on it; on failure terminates it and
    // returns why.
    std::string tryDisplay(EGLDisplay dpy, std::string how) {
        EGLint major = 0, minor = 0;
        if (dpy == EGL_NO_DISPLAY) return how + ": no display (" + eglErrorText() + ")";
        if (!eglInitialize(dpy, &major, &minor)) return how + ": eglInitialize failed (" + eglErrorText() + ")";
        const auto fail = [&](std::string why) {
            eglTerminate(dpy);
            return how + ": " + why;
        };
        if (!eglBindAPI(EGL_OPENGL_API)) return fail("eglBindAPI(EGL_OPENGL_API) failed: no desktop OpenGL");
        const char* ext = eglQueryString(dpy, EGL_EXTENSIONS);
        if (!hasExtension(ext, "EGL_KHR_surfaceless_context"))
            return fail("no EGL_KHR_surfaceless_context");
        EGLConfig config = EGL_NO_CONFIG_KHR;
        if (!hasExtension(ext, "EGL_KHR_no_config_context") && !hasExtension(ext, "EGL_MESA_configless_context")) {
            const std::array<EGLint, 3> want{EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
            EGLint n = 0;
            if (!eglChooseConfig(dpy, want.data(), &config, 1, &n) || n < 1)
                return fail("no EGL_KHR_no_config_context and no config with EGL_OPENGL_BIT");
        }
        // GL 2.1 or later; below 3.2 a context is a compatibility one (EGL_KHR_create_context).
        const std::array<EGLint, 5> attribs{EGL_CONTEXT_MAJOR_VERSION, 2, EGL_CONTEXT_MINOR_VERSION, 1, EGL_NONE};
        const bool versioned = (major > 1 || minor >= 5) || hasExtension(ext, "EGL_KHR_create_context");
        EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, versioned ? attribs.data() : nullptr);
        if (ctx == EGL_NO_CONTEXT) return fail("eglCreateContext (OpenGL ≥ 2.1, compatibility) failed (" + eglErrorText() + ")");
        if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
            eglDestroyContext(dpy, ctx);
            return fail("eglMakeCurrent without a surface failed (" + eglErrorText() + ")");
        }
        display = dpy;
        context = ctx;
        platform = std::move(how);
        return {};
    }

    explicit EglProcessContext(const std::string& name) {
        const char* clientExt = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
        const auto getPlatformDisplay =
            reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
        std::vector<std::string> tried;
        if (!getPlatformDisplay || !hasExtension(clientExt, "EGL_EXT_platform_base"))
            tried.push_back("no EGL_EXT_platform_base");
        if (getPlatformDisplay && hasExtension(clientExt, "EGL_MESA_platform_surfaceless")) {
            auto why = tryDisplay(getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
                                  "surfaceless platform");
            if (!why.empty()) tried.push_back(std::move(why));
        } else {
            tried.push_back("no EGL_MESA_platform_surfaceless");
        }
        const auto queryDevices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
        if (display == EGL_NO_DISPLAY && getPlatformDisplay && queryDevices &&
            hasExtension(clientExt, "EGL_EXT_platform_device")) {
            std::array<EGLDeviceEXT, 16> devices{};
            EGLint n = 0;
            if (!queryDevices(EGLint(devices.size()), devices.data(), &n)) n = 0;
            for (EGLint i = 0; i < n && display == EGL_NO_DISPLAY; ++i) {
                auto why = tryDisplay(getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[std::size_t(i)], nullptr),
                                      fmt::format("device {} of {}", i, n));
                if (!why.empty()) tried.push_back(std::move(why));
            }
            if (n == 0) tried.push_back("EGL_EXT_platform_device: no device");
        }
        if (display == EGL_NO_DISPLAY)
            throw BackendUnavailable(fmt::format("{}: no EGL display gave an OpenGL context ({})", name,
                                                 fmt::join(tried, "; ")));
        api = loadGlApi([](const char* f) { return eglGetProcAddress(f); }, name);
        renderer = glString(api, GL_RENDERER);
        version = glString(api, GL_VERSION);
    }
};

std::mutex gEglMutex;
std::unique_ptr<EglProcessContext> gEgl;

// Destroyed by an exit handler registered once the context exists: handlers run in reverse order
// of registration, so the context goes before the statics of the driver libraries it loaded
// (SwiftShader's worker threads crash on exit when zink tears its device down after them).
void destroyProcessContext() { gEgl.reset(); }

EglProcessContext& processContext(const std::string& name) {
    const std::lock_guard lock(gEglMutex);
    if (!gEgl) {
        gEgl = std::make_unique<EglProcessContext>(name);
        std::atexit(destroyProcessContext);
    }
    return *gEgl;
}

class EglContext final : public GlContext {
public:
    explicit EglContext(std::string name) : name_(std::move(name)), egl_(processContext(name_)) {}
    ~EglContext() override {
        if (!framebuffer_) return;
        makeCurrent();
        release();
    }
    EglContext(const EglContext&) = delete;
    EglContext& operator=(const EglContext&) = delete;

    [[nodiscard]] const GlApi& api() const override { return egl_.api; }
    [[nodiscard]] std::string name() const override { return name_; }
    [[nodiscard]] std::string renderer() const override { return egl_.renderer; }
    [[nodiscard]] std::string version() const override { return egl_.version; }

    void bindFramebuffer(int width, int height, bool rgba8) override {
        makeCurrent();
        const GlApi& gl = egl_.api;
        if (!(framebuffer_ && rgba8_ == rgba8 && width_ == width && height_ == height)) {
            release();
            gl.GenFramebuffers(1, &framebuffer_);
            gl.GenRenderbuffers(1, &color_);
            gl.GenRenderbuffers(1, &depth_);
            gl.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
            gl.BindRenderbuffer(GL_RENDERBUFFER, color_);
            gl.RenderbufferStorage(GL_RENDERBUFFER, rgba8 ? GL_RGBA8 : GL_RGBA32F, width, height);
            gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
            gl.BindRenderbuffer(GL_RENDERBUFFER, depth_);
            gl.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
            gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
            rgba8_ = rgba8;
            width_ = width;
            height_ = height;
            checkGl(gl, fmt::format("creating the {}×{} {} + DEPTH_COMPONENT24 framebuffer", width, height,
                                    rgba8 ? "RGBA8" : "RGBA32F"));
            const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
            if (status != GL_FRAMEBUFFER_COMPLETE)
                throw BackendError(fmt::format("{}: the {} + DEPTH_COMPONENT24 framebuffer is incomplete (0x{:04X})",
                                               name_, rgba8 ? "RGBA8" : "RGBA32F", unsigned(status)));
        }
        gl.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    }

    void readColor(Image& out) override {
        const GlApi& gl = egl_.api;
        const auto n = std::size_t(width_) * std::size_t(height_);
        out.width = width_;
        out.height = height_;
        out.pixels.resize(n);
        gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
        if (!rgba8_) {
            static_assert(sizeof(glm::vec4) == 4 * sizeof(GLfloat));
            gl.ReadPixels(0, 0, width_, height_, GL_RGBA, GL_FLOAT, out.pixels.data());
            return;
        }
        bytes_.resize(4 * n);
        gl.ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, bytes_.data());
        for (std::size_t i = 0; i < n; ++i) {
            const GLubyte* p = &bytes_[4 * i];
            out.pixels[i] = glm::vec4(float(p[0]) / 255.0f, float(p[1]) / 255.0f, float(p[2]) / 255.0f,
                                      float(p[3]) / 255.0f);
        }
    }

private:
    void makeCurrent() const {
        if (eglGetCurrentContext() != egl_.context &&
            !eglMakeCurrent(egl_.display, EGL_NO_SURFACE, EGL_NO_SURFACE, egl_.context))
            throw BackendError(fmt::format("{}: eglMakeCurrent failed ({})", name_, eglErrorText()));
    }
    void release() {
        const GlApi& gl = egl_.api;
        if (!framebuffer_) return;
        gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
        gl.DeleteFramebuffers(1, &framebuffer_);
        gl.DeleteRenderbuffers(1, &color_);
        gl.DeleteRenderbuffers(1, &depth_);
        framebuffer_ = color_ = depth_ = 0;
    }

    std::string name_;
    EglProcessContext& egl_;
    GLuint framebuffer_ = 0, color_ = 0, depth_ = 0;
    bool rgba8_ = false;
    int width_ = 0, height_ = 0;
    std::vector<GLubyte> bytes_;  // the rgba8 read-back
};

}  // namespace

std::unique_ptr<GlContext> makeEglContext(std::string name) { return std::make_unique<EglContext>(std::move(name)); }

}  // namespace glint::suite
