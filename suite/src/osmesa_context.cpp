// The OSMesa context: compatibility profile, RGBA with a 24-bit depth buffer, rendering straight
// into a client buffer (GL_FLOAT for float32 scenes, GL_UNSIGNED_BYTE for rgba8). OSMesa's rows
// are bottom-up (OSMESA_Y_UP defaults to true), the same order as Image, so the buffer is copied
// row for row. OSMesa was removed from Mesa in 25.1; the EGL context (egl_context.cpp) is its
// successor.
#include "contexts.h"
#include "gl_common.h"

#include <GL/osmesa.h>

#include <array>
#include <vector>

namespace glint::suite {
namespace {

class OsmesaContext final : public GlContext {
public:
    explicit OsmesaContext(std::string name) : name_(std::move(name)) {
        const std::array<int, 11> attribs{OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                                          OSMESA_PROFILE, OSMESA_COMPAT_PROFILE,
                                          OSMESA_CONTEXT_MAJOR_VERSION, 2, OSMESA_CONTEXT_MINOR_VERSION, 1, 0};
        ctx_ = OSMesaCreateContextAttribs(attribs.data(), nullptr);
        if (!ctx_)
            throw BackendUnavailable(fmt::format(
                "{}: OSMesaCreateContextAttribs (RGBA, depth 24, compatibility profile, GL ≥ 2.1) failed", name_));
        // A context answers glGetString only once current; the 1×1 parking buffer serves.
        if (!OSMesaMakeCurrent(ctx_, parking_.data(), GL_FLOAT, 1, 1)) {
            OSMesaDestroyContext(ctx_);
            throw BackendUnavailable(fmt::format("{}: OSMesaMakeCurrent with a GL_FLOAT buffer failed", name_));
        }
        try {
            gl_ = loadGlApi([](const char* f) { return OSMesaGetProcAddress(f); }, name_);
        } catch (...) {
            OSMesaDestroyContext(ctx_);
            throw;
        }
        renderer_ = glString(gl_, GL_RENDERER);
        version_ = glString(gl_, GL_VERSION);
    }
    ~OsmesaContext() override {
        park();
        OSMesaDestroyContext(ctx_);
    }
    OsmesaContext(const OsmesaContext&) = delete;
    OsmesaContext& operator=(const OsmesaContext&) = delete;

    [[nodiscard]] const GlApi& api() const override { return gl_; }
    [[nodiscard]] std::string name() const override { return name_; }
    [[nodiscard]] std::string renderer() const override { return renderer_; }
    [[nodiscard]] std::string version() const override { return version_; }

    void bindFramebuffer(int width, int height, bool rgba8) override {
        // The colour buffer lives with the context, as a window's would, and the context stays
        // bound to it while scenes keep its size and format. A fresh buffer per frame, or a
        // rebinding (OSMesaMakeCurrent to another size makes llvmpipe allocate and clear new
        // renderbuffers, depth included), cost more in page faults than llvmpipe spent drawing a
        // 512² frame.
        // Another context of this process may have been made current since.
        if (bound_.valid && bound_.rgba8 == rgba8 && bound_.width == width && bound_.height == height &&
            OSMesaGetCurrentContext() == ctx_)
            return;
        park();  // the context never points at storage about to move
        const std::size_t n = 4 * std::size_t(width) * std::size_t(height);
        if (rgba8) byteBuffer_.assign(n, 0);
        else floatBuffer_.assign(n, 0.0f);
        void* buffer = rgba8 ? static_cast<void*>(byteBuffer_.data()) : static_cast<void*>(floatBuffer_.data());
        if (!OSMesaMakeCurrent(ctx_, buffer, rgba8 ? GL_UNSIGNED_BYTE : GL_FLOAT, width, height))
            throw BackendError(fmt::format("{}: OSMesaMakeCurrent {}×{} ({}) failed", name_, width, height,
                                           rgba8 ? "GL_UNSIGNED_BYTE" : "GL_FLOAT"));
        bound_ = {true, rgba8, width, height};
    }

    void readColor(Image& out) override {
        const auto w = std::size_t(bound_.width), h = std::size_t(bound_.height);
        out.width = bound_.width;
        out.height = bound_.height;
        out.pixels.resize(w * h);
        // OSMesa's row 0 is the bottom row, as is Image's.
        for (std::size_t i = 0; i < w * h; ++i) {
            if (bound_.rgba8) {
                const GLubyte* p = &byteBuffer_[4 * i];
                out.pixels[i] = glm::vec4(float(p[0]) / 255.0f, float(p[1]) / 255.0f, float(p[2]) / 255.0f,
                                          float(p[3]) / 255.0f);
            } else {
                const GLfloat* p = &floatBuffer_[4 * i];
                out.pixels[i] = glm::vec4(p[0], p[1], p[2], p[3]);
            }
        }
    }

private:
    // Binds the context to the parking buffer (which lives as long as the context).
    void park() {
        OSMesaMakeCurrent(ctx_, parking_.data(), GL_FLOAT, 1, 1);
        bound_.valid = false;
    }

    std::string name_;
    OSMesaContext ctx_ = nullptr;
    GlApi gl_;
    std::string renderer_, version_;
    // Bound whenever no scene is being drawn, so the context never points at a freed buffer.
    std::array<GLfloat, 4> parking_{};
    std::vector<GLfloat> floatBuffer_;  // the colour buffer of the scene being drawn (float framebuffer)
    std::vector<GLubyte> byteBuffer_;   // … or of an rgba8 one
    struct Binding {
        bool valid = false;  // the context is current on floatBuffer_ or byteBuffer_ with these
        bool rgba8 = false;
        int width = 0, height = 0;
    } bound_;
};

}  // namespace

std::unique_ptr<GlContext> makeOsmesaContext(std::string name) {
    return std::make_unique<OsmesaContext>(std::move(name));
}

}  // namespace glint::suite
