// Linked only into glint_fault_cli, a test build of the `glint` command line: the same objects as
// `glint`, linked with `-Wl,--wrap=<makeBackend>`, so that every makeBackend the CLI calls lands
// here. With GLINT_TEST_INJECT_GL_ERROR=<part of a scene path> set, the backend is the
// GL-error-injecting one (gl_error_injection.h); unset or empty, it is the real one. With
// GLINT_TEST_CRASH_SCENE=<part> the backend, drawing a scene whose path contains it, writes a line
// on stderr and aborts the process; with GLINT_TEST_HANG_SCENE=<part> it never returns (glint
// check's worker isolation: CRASH and TIMEOUT). The production `glint` contains neither this file
// nor the variables.
#include "gl_error_injection.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

using glint::suite::Backend;

namespace {

// Aborts on one scene, hangs on another, draws every other through the real backend.
class FaultingBackend final : public Backend {
public:
    FaultingBackend(std::unique_ptr<Backend> inner, std::string crash, std::string hang)
        : inner_(std::move(inner)), crash_(std::move(crash)), hang_(std::move(hang)) {}
    void render(const glint::SceneDesc& scene, const glint::ExpandedScene& expanded, glint::suite::GlImage& into) override {
        const auto names = [&](const std::string& part) { return !part.empty() && scene.path.find(part) != std::string::npos; };
        if (names(crash_)) {
            std::fprintf(stderr, "test backend: injected abort while drawing %s\n", scene.path.c_str());
            std::abort();
        }
        if (names(hang_))
            for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
        inner_->render(scene, expanded, into);
    }
    [[nodiscard]] std::string name() const override { return inner_->name(); }
    [[nodiscard]] std::string renderer() const override { return inner_->renderer(); }
    [[nodiscard]] std::string glVersion() const override { return inner_->glVersion(); }

private:
    std::unique_ptr<Backend> inner_;
    std::string crash_, hang_;
};

std::string env(const char* name) {
    const char* v = std::getenv(name);
    return v ? v : "";
}

}  // namespace

// The mangled name of glint::suite::makeBackend(std::string_view), which CMake passes to --wrap.
extern "C" std::unique_ptr<Backend> __real__ZN5glint5suite11makeBackendESt17basic_string_viewIcSt11char_traitsIcEE(
    std::string_view name);

extern "C" std::unique_ptr<Backend> __wrap__ZN5glint5suite11makeBackendESt17basic_string_viewIcSt11char_traitsIcEE(
    std::string_view name) {
    const std::string part = env("GLINT_TEST_INJECT_GL_ERROR"), crash = env("GLINT_TEST_CRASH_SCENE"),
                      hang = env("GLINT_TEST_HANG_SCENE");
    std::unique_ptr<Backend> backend =
        part.empty() ? __real__ZN5glint5suite11makeBackendESt17basic_string_viewIcSt11char_traitsIcEE(name)
                     : glint::test::makeGlErrorInjectingBackend(name, part);
    if (crash.empty() && hang.empty()) return backend;
    return std::make_unique<FaultingBackend>(std::move(backend), crash, hang);
}
