#include "gl_error_injection.h"

#include "forwarding_context.h"
#include "glint/suite/gl_context.h"

namespace glint::test {
namespace {

using namespace glint::suite;

// The driver's entry points behind the wrapper (one context kind per process, so one of each),
// and whether the scene being drawn asked for the error.
decltype(GlApi::ColorMaterial) gDriverColorMaterial = nullptr;
decltype(GlApi::Enable) gDriverEnable = nullptr;
thread_local bool gInjectThisScene = false;

void APIENTRY colorMaterialThenInvalidEnable(GLenum face, GLenum mode) {
    gDriverColorMaterial(face, mode);
    if (gInjectThisScene) gDriverEnable(0x7FFF);  // not an enum value: GL_INVALID_ENUM
}

class InjectingContext final : public ForwardingContext {
public:
    explicit InjectingContext(std::unique_ptr<GlContext> inner) : ForwardingContext(std::move(inner)) {
        gDriverColorMaterial = api_.ColorMaterial;
        gDriverEnable = api_.Enable;
        api_.ColorMaterial = colorMaterialThenInvalidEnable;
    }
};

class InjectingBackend final : public Backend {
public:
    InjectingBackend(std::unique_ptr<Backend> inner, std::string part) : inner_(std::move(inner)), part_(std::move(part)) {}
    void render(const SceneDesc& scene, const ExpandedScene& expanded, GlImage& into) override {
        struct Arm {
            explicit Arm(bool on) { gInjectThisScene = on; }
            ~Arm() { gInjectThisScene = false; }
        } arm(part_.empty() || scene.path.find(part_) != std::string::npos);
        inner_->render(scene, expanded, into);
    }
    [[nodiscard]] std::string name() const override { return inner_->name(); }
    [[nodiscard]] std::string renderer() const override { return inner_->renderer(); }
    [[nodiscard]] std::string glVersion() const override { return inner_->glVersion(); }

private:
    std::unique_ptr<Backend> inner_;
    std::string part_;
};

}  // namespace

std::unique_ptr<Backend> makeGlErrorInjectingBackend(std::string_view backendName, std::string scenePathPart) {
    auto context = std::make_unique<InjectingContext>(makeContext(backendName));
    return std::make_unique<InjectingBackend>(makeGlBackend(std::move(context)), std::move(scenePathPart));
}

}  // namespace glint::test
