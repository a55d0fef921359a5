// The EGL backends against hand-computed values and against what their reference profiles
// declare. Gallium picks one driver per process, so each backend's cases are hidden from the
// all-tests run and registered by CMake as entries of their own (TEST_SPEC "[egl-llvmpipe]", …),
// each a fresh process. The drivers are installed wherever `tools/run test` ran (libegl-mesa0,
// mesa-vulkan-drivers, chromium-common), so a context that cannot be created is a FAILURE with
// its reason.
#include "subprocess.h"

#include "glint/suite/backend.h"
#include "glint/suite/check.h"
#include "glint/suite/fill_convention.h"
#include "support/lit_point.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <regex>

using namespace glint;
using namespace glint::suite;
using namespace glint::test;
namespace fs = std::filesystem;

namespace {

std::unique_ptr<Backend> backend(const std::string& name) {
    try {
        return makeBackend(name);
    } catch (const BackendUnavailable& e) {
        FAIL("run [" << name << "] tests in their own process (ctest does), with the driver installed: " << e.what());
    }
    return nullptr;
}

// What each backend must report, and what the lit point tolerates: SwiftShader's pow and its
// vertex pipeline are not llvmpipe's (the README's SwiftShader section), 2e-5 is ~100 float ulps.
void checkContextAndLitPoint(const std::string& name, std::string_view rendererPart) {
    auto gl = backend(name);
    for (ShadeModel shade : {ShadeModel::smooth, ShadeModel::phong}) {
        const PointScene p = litPoint(shade);
        const GlImage out = gl->render(p.scene, p.expanded);
        WARN("GL_RENDERER: " << out.renderer << " | GL_VERSION: " << out.version
                             << " | GL_SUBPIXEL_BITS: " << out.subpixelBits);
        CHECK_THAT(out.renderer, Catch::Contains(std::string(rendererPart)));
        CHECK(gl->renderer() == out.renderer);
        CHECK(gl->glVersion() == out.version);
        // The reference profile rasterizes on the grid the driver reports.
        CHECK(out.subpixelBits == implementationPolicy(name).subpixelBits);
        requireOnlyPixel(out.color, 1, 1, kLitPoint, 2e-5f, glm::vec4(0, 0, 0, 1));
    }
    // rgba8 through the framebuffer object: round(255·c).
    PointScene p = litPoint(ShadeModel::smooth);
    p.scene.framebuffer = FramebufferFormat::rgba8;
    const GlImage out = gl->render(p.scene, p.expanded);
    glm::vec4 want = kLitPoint * 255.0f;
    want = glm::vec4(std::round(want.r), std::round(want.g), std::round(want.b), std::round(want.a)) / 255.0f;
    requireOnlyPixel(out.color, 1, 1, want, 1.0f / 255.0f + 1e-6f, glm::vec4(0, 0, 0, 1));
}

// The profile that implementationPolicy(name) picks declares the fill convention that the driver
// shows.
void checkFillConvention(const std::string& name) {
    auto gl = backend(name);
    const FillConventionProbe p = detectFillConvention(*gl);
    WARN(p.describe());
    CHECK(p.windingIndependent);
    CHECK(p.left != p.right);
    CHECK(p.top != p.bottom);
    REQUIRE(p.convention.has_value());
    CHECK(*p.convention == implementationPolicy(name).fillConvention);
}

}  // namespace

TEST_CASE("suite.egl_llvmpipe.context_is_llvmpipe_and_lights_the_point", "[.][egl-llvmpipe][unit]") {
    checkContextAndLitPoint("egl-llvmpipe", "llvmpipe");
}
TEST_CASE("suite.egl_llvmpipe.fill_convention_is_the_profiles", "[.][egl-llvmpipe][unit]") {
    checkFillConvention("egl-llvmpipe");
}
TEST_CASE("suite.egl_llvmpipe.one_context_serves_every_backend_object", "[.][egl-llvmpipe][unit]") {
    auto a = backend("egl-llvmpipe");
    const PointScene p = litPoint(ShadeModel::smooth);
    const GlImage first = a->render(p.scene, p.expanded);
    auto b = backend("egl-llvmpipe");  // the same EGL context, a framebuffer of its own
    const GlImage second = b->render(p.scene, p.expanded);
    CHECK(first.color.pixels == second.color.pixels);
    a.reset();  // b keeps drawing after a's framebuffer is gone
    CHECK(b->render(p.scene, p.expanded).color.pixels == first.color.pixels);
    // Another driver in this process is refused, not silently given llvmpipe.
    CHECK_THROWS_WITH(makeBackend("egl-softpipe"), Catch::Contains("one driver per process"));
}

TEST_CASE("suite.egl_softpipe.context_is_softpipe_and_lights_the_point", "[.][egl-softpipe][unit]") {
    checkContextAndLitPoint("egl-softpipe", "softpipe");
}
TEST_CASE("suite.egl_softpipe.fill_convention_is_the_profiles", "[.][egl-softpipe][unit]") {
    checkFillConvention("egl-softpipe");
}

TEST_CASE("suite.zink_swiftshader.context_is_swiftshader_and_lights_the_point", "[.][zink-swiftshader][unit]") {
    checkContextAndLitPoint("zink-swiftshader", "SwiftShader");
}
TEST_CASE("suite.zink_swiftshader.fill_convention_is_the_profiles", "[.][zink-swiftshader][unit]") {
    checkFillConvention("zink-swiftshader");
}

// Asking for a driver that is not the one the system gives fails with exit 3 and names the
// renderer it got: zink-swiftshader pointed at lavapipe's Vulkan driver gets "zink (llvmpipe …)".
TEST_CASE("cli.check.wrong_driver_is_refused_with_the_renderer_it_got", "[unit]") {
    std::string lavapipe;
    for (const char* dir : {"/usr/share/vulkan/icd.d", "/etc/vulkan/icd.d"})
        if (fs::is_directory(dir))
            for (const auto& f : fs::directory_iterator(dir))
                if (f.path().filename().string().rfind("lvp_icd", 0) == 0) lavapipe = f.path().string();
    INFO("lavapipe's ICD comes with mesa-vulkan-drivers, which tools/run test installs");
    REQUIRE_FALSE(lavapipe.empty());
    const std::string scene = std::string(GLINT_SOURCE_DIR) + "/scenes/lighting/diffuse.toml";
    const ProcessResult r = runGlint({"check", scene, "--backend", "zink-swiftshader"}, {"GLINT_SWIFTSHADER_ICD=" + lavapipe});
    CAPTURE(r.out, r.err);
    CHECK(r.exitCode == 3);
    CHECK_THAT(r.out, Catch::Contains("backend unavailable") && Catch::Contains("GL_RENDERER is \"zink (llvmpipe") &&
                          Catch::Contains("expected zink on SwiftShader"));
    // A driver that is not installed at all: the same exit, with what was looked for.
    const ProcessResult missing =
        runGlint({"check", scene, "--backend", "zink-swiftshader"}, {"GLINT_SWIFTSHADER_ICD=/nonexistent/icd.json"});
    CAPTURE(missing.out);
    CHECK(missing.exitCode == 3);
    CHECK_THAT(missing.out, Catch::Contains("/nonexistent/icd.json"));
}

// GLINT_EXPECT_GL_VERSION (tools/mesa_next.sh's guard against library paths that miss the unpacked
// Mesa): a release that is not the one loaded is refused with exit 3 and the GL_VERSION it got, on
// OSMesa and on EGL; the loaded release itself is accepted; a shorter prefix of it ("Mesa 22.3" of
// "Mesa 22.3.6") is not a release and is refused.
TEST_CASE("cli.check.wrong_gl_version_is_refused_with_the_version_it_got", "[unit]") {
    const std::string scene = std::string(GLINT_SOURCE_DIR) + "/scenes/lighting/diffuse.toml";
    for (const char* name : {"osmesa", "egl-llvmpipe"}) {
        CAPTURE(name);
        const ProcessResult wrong =
            runGlint({"check", scene, "--backend", name}, {"GLINT_EXPECT_GL_VERSION=Mesa 0.0.0"});
        CAPTURE(wrong.out, wrong.err);
        CHECK(wrong.exitCode == 3);
        CHECK_THAT(wrong.out, Catch::Contains("GL_VERSION is \"") && Catch::Contains("expected Mesa 0.0.0"));
        std::smatch m;
        const std::string text = wrong.out;
        REQUIRE(std::regex_search(text, m, std::regex(R"(Mesa (\d+)\.(\d+)\.(\d+))")));
        const std::string release = m.str(0), prefix = "Mesa " + m.str(1) + "." + m.str(2);
        CAPTURE(release);
        const ProcessResult right = runGlint({"check", scene, "--backend", name}, {"GLINT_EXPECT_GL_VERSION=" + release});
        CAPTURE(right.out, right.err);
        CHECK(right.exitCode == 0);
        const ProcessResult partial = runGlint({"check", scene, "--backend", name}, {"GLINT_EXPECT_GL_VERSION=" + prefix});
        CAPTURE(partial.out);
        CHECK(partial.exitCode == 3);
    }
}
