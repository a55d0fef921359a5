// The OSMesa backend against hand-computed values. OSMesa is installed on every machine this
// project builds on, so a context that cannot be created is a FAILURE with its reason, not a skip.
#include "glint/suite/backend.h"
#include "glint/suite/fill_convention.h"
#include "support/gl_error_injection.h"
#include "support/lit_point.h"

#include <catch2/catch.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <cmath>

using namespace glint;
using namespace glint::suite;
using namespace glint::test;

namespace {

std::unique_ptr<Backend> llvmpipe() {
    try {
        return makeBackend("osmesa");
    } catch (const BackendUnavailable& e) {
        FAIL("OSMesa is installed here, so its context must be created: " << e.what());
    }
    return nullptr;
}

}  // namespace

TEST_CASE("suite.osmesa.context_is_llvmpipe_and_reports_subpixel_bits", "[unit]") {
    auto gl = llvmpipe();
    const PointScene p = litPoint(ShadeModel::smooth);
    const GlImage out = gl->render(p.scene, p.expanded);
    WARN("GL_RENDERER: " << out.renderer << " | GL_VERSION: " << out.version
                         << " | GL_SUBPIXEL_BITS: " << out.subpixelBits);
    CHECK_THAT(out.renderer, Catch::Contains("llvmpipe"));
    CHECK_THAT(out.version, Catch::Contains("Mesa"));
    CHECK(out.subpixelBits > 0);
    CHECK(gl->name() == "osmesa");
}

TEST_CASE("suite.osmesa.lit_point_matches_the_hand_computed_equation", "[unit]") {
    auto gl = llvmpipe();
    const PointScene p = litPoint(ShadeModel::smooth);
    const GlImage out = gl->render(p.scene, p.expanded);
    requireOnlyPixel(out.color, 1, 1, kLitPoint, 2e-5f, glm::vec4(0, 0, 0, 1));
}

TEST_CASE("suite.osmesa.phong_program_matches_the_hand_computed_equation_on_a_point", "[unit]") {
    // A point's fragment sees the vertex's own eye position and normal, so the per-fragment
    // program must give the per-vertex value.
    auto gl = llvmpipe();
    const PointScene p = litPoint(ShadeModel::phong);
    const GlImage out = gl->render(p.scene, p.expanded);
    requireOnlyPixel(out.color, 1, 1, kLitPoint, 2e-5f, glm::vec4(0, 0, 0, 1));
}

TEST_CASE("suite.osmesa.phong_quad_with_constant_normal_is_uniform", "[unit]") {
    // Directional default light 0 along +z, normal +z, infinite viewer, default material:
    //   c = a_cm·a_cs + d_cm·d_cl·(n ⊙ VP) = 0.2·0.2 + 0.8·1·1 = 0.84 (light 0 ambient is black,
    //   material specular black), alpha = d_cm alpha = 1 — the same at every fragment.
    auto gl = llvmpipe();
    SceneDesc s;
    s.width = s.height = 8;
    s.shadeModel = ShadeModel::phong;
    s.lights.push_back({.light = Light::defaults(0)});
    ExpandedScene e;
    e.projection = glm::ortho(-1.0, 1.0, -1.0, 1.0, -10.0, 10.0);
    e.lightsEye = {Light::defaults(0)};
    e.lightModelviews = {glm::dmat4(1.0)};  // the light is set in eye space
    DrawBatch b;
    b.primitive = Primitive::quads;
    for (glm::dvec3 v : {glm::dvec3(-1, -1, 0), {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}})
        b.vertices.push_back(Vertex{v, {0, 0, 1}, Color(1, 1, 1, 1)});
    e.batches.push_back(b);
    const GlImage out = gl->render(s, e);
    for (const glm::vec4& c : out.color.pixels) {
        INFO("got (" << c.r << ", " << c.g << ", " << c.b << ", " << c.a << ")");
        CHECK(std::abs(c.r - 0.84f) <= 2e-5f);
        CHECK(std::abs(c.g - 0.84f) <= 2e-5f);
        CHECK(std::abs(c.b - 0.84f) <= 2e-5f);
        CHECK(c.a == 1.0f);
    }
}

TEST_CASE("suite.osmesa.unlit_full_viewport_quad_is_its_colour_everywhere", "[unit]") {
    auto gl = llvmpipe();
    SceneDesc s;
    s.width = 16;
    s.height = 12;  // not square: a swapped width and height would show
    s.lighting = false;
    s.background = Color(1, 0, 1, 1);
    ExpandedScene e;
    e.projection = glm::ortho(-1.0, 1.0, -1.0, 1.0, -10.0, 10.0);
    DrawBatch b;
    b.primitive = Primitive::quads;
    const Color colour(0.2, 0.4, 0.6, 0.8);
    for (glm::dvec3 v : {glm::dvec3(-1, -1, 0), {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}})
        b.vertices.push_back(Vertex{v, {0, 0, 1}, colour});
    e.batches.push_back(b);

    SECTION("float32 holds the colour as float") {
        const GlImage out = gl->render(s, e);
        REQUIRE(out.color.width == 16);
        REQUIRE(out.color.height == 12);
        const glm::vec4 want(colour);
        for (const glm::vec4& c : out.color.pixels) {
            INFO("got (" << c.r << ", " << c.g << ", " << c.b << ", " << c.a << ")");
            CHECK(c == want);
        }
    }
    SECTION("rgba8 holds round(255·c): 0.2, 0.4, 0.6, 0.8 → 51, 102, 153, 204") {
        s.framebuffer = FramebufferFormat::rgba8;
        const GlImage out = gl->render(s, e);
        const glm::vec4 want(51.0f / 255.0f, 102.0f / 255.0f, 153.0f / 255.0f, 204.0f / 255.0f);
        for (const glm::vec4& c : out.color.pixels) {
            INFO("got (" << c.r * 255 << ", " << c.g * 255 << ", " << c.b * 255 << ", " << c.a * 255 << ")/255");
            CHECK(c == want);
        }
    }
}

namespace {

// The level GL stores for an unlit full-viewport quad of grey c, in an rgba8 framebuffer.
int storedLevel(Backend& gl, double c) {
    SceneDesc s;
    s.width = s.height = 4;
    s.lighting = false;
    s.framebuffer = FramebufferFormat::rgba8;
    ExpandedScene e;
    e.projection = glm::ortho(-1.0, 1.0, -1.0, 1.0, -10.0, 10.0);
    DrawBatch b;
    b.primitive = Primitive::quads;
    for (glm::dvec3 v : {glm::dvec3(-1, -1, 0), {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}})
        b.vertices.push_back(Vertex{v, {0, 0, 1}, Color(c, c, c, 1)});
    e.batches.push_back(b);
    return int(std::lround(gl.render(s, e).color.pixels[5].r * 255.0f));
}

// GL 2.1 §2.14.9: the conversion to fixed point rounds to nearest. suite/compare.cpp allows GL's
// level ½ + 2^-16 levels from 255·c (the drivers' float arithmetic before rounding); a colour
// 2^-12 levels either side of a half level must then land on its own side.
void checkConversionRoundsToNearest(Backend& gl) {
    for (int k : {0, 1, 51, 100, 127, 128, 200, 253}) {
        for (double d : {-0x1p-12, 0x1p-12}) {
            const double c = (double(k) + 0.5 + d) / 255.0;
            const int want = d < 0 ? k : k + 1;
            INFO("c = (" << k << " + 0.5 + " << d << ")/255");
            CHECK(storedLevel(gl, c) == want);
        }
    }
}

}  // namespace

TEST_CASE("suite.osmesa.rgba8_conversion_rounds_to_nearest", "[unit]") {
    auto gl = llvmpipe();
    checkConversionRoundsToNearest(*gl);
}

TEST_CASE("suite.osmesa.gl_error_raises_backend_error_naming_code_and_site", "[unit]") {
    // A real GL_INVALID_ENUM from the driver, raised during state setup (support/gl_error_injection.h).
    auto gl = test::makeGlErrorInjectingBackend("osmesa", "");
    const PointScene p = litPoint(ShadeModel::smooth);
    CHECK_THROWS_MATCHES(gl->render(p.scene, p.expanded), BackendError,
                         Catch::Matchers::Predicate<BackendError>(
                             [](const BackendError& e) {
                                 const std::string m = e.what();
                                 return m.find("GL_INVALID_ENUM") != std::string::npos &&
                                        m.find("state setup") != std::string::npos;
                             },
                             "names GL_INVALID_ENUM and the state-setup call site"));
    // The context survives the error: the next scene renders and is right.
    auto clean = llvmpipe();
    requireOnlyPixel(clean->render(p.scene, p.expanded).color, 1, 1, kLitPoint, 2e-5f, glm::vec4(0, 0, 0, 1));
}

TEST_CASE("suite.osmesa.second_driver_in_one_process_is_unavailable", "[unit]") {
    auto gl = llvmpipe();
    CHECK_THROWS_AS(makeBackend("osmesa-softpipe"), BackendUnavailable);
    CHECK_THROWS_WITH(makeBackend("osmesa-softpipe"), Catch::Contains("one driver per process"));
    CHECK_THROWS_AS(makeBackend("vulkan"), std::invalid_argument);
}

TEST_CASE("suite.osmesa.fill_convention_of_llvmpipe", "[unit]") {
    auto gl = llvmpipe();
    const FillConventionProbe p = detectFillConvention(*gl);
    WARN(p.describe());
    CHECK(p.windingIndependent);
    // Two triangles sharing an edge through a centre produce that fragment exactly once.
    CHECK(p.left != p.right);
    CHECK(p.top != p.bottom);
    REQUIRE(p.convention.has_value());
    // What the mesa-llvmpipe profile must declare: measured on Mesa 22.3.6, the rule GL-FACTS
    // derives from st_atom_rasterizer.c (top-left flipped into the y-up window frame).
    CHECK(*p.convention == FillConvention::bottomLeft);
}

// softpipe needs a process of its own (gallium's one driver per process): hidden from the
// all-tests run, registered by CMake as separate ctest entries (TEST_SPEC "[softpipe]"), each of
// which runs in a fresh process.
namespace {

std::unique_ptr<Backend> softpipe() {
    try {
        return makeBackend("osmesa-softpipe");
    } catch (const BackendUnavailable& e) {
        FAIL("run [softpipe] tests in their own process (ctest does): " << e.what());
    }
    return nullptr;
}

}  // namespace

TEST_CASE("suite.osmesa_softpipe.context_is_softpipe_and_lights_the_point", "[.][softpipe][unit]") {
    auto gl = softpipe();
    const PointScene p = litPoint(ShadeModel::smooth);
    const GlImage out = gl->render(p.scene, p.expanded);
    WARN("GL_RENDERER: " << out.renderer << " | GL_VERSION: " << out.version
                         << " | GL_SUBPIXEL_BITS: " << out.subpixelBits);
    CHECK_THAT(out.renderer, Catch::Contains("softpipe"));
    CHECK(out.subpixelBits > 0);
    requireOnlyPixel(out.color, 1, 1, kLitPoint, 2e-5f, glm::vec4(0, 0, 0, 1));
    const PointScene phong = litPoint(ShadeModel::phong);
    requireOnlyPixel(gl->render(phong.scene, phong.expanded).color, 1, 1, kLitPoint, 2e-5f, glm::vec4(0, 0, 0, 1));
}

TEST_CASE("suite.osmesa_softpipe.rgba8_conversion_rounds_to_nearest", "[.][softpipe][unit]") {
    auto gl = softpipe();
    checkConversionRoundsToNearest(*gl);
}

TEST_CASE("suite.osmesa_softpipe.fill_convention_of_softpipe", "[.][softpipe][unit]") {
    auto gl = softpipe();
    const FillConventionProbe p = detectFillConvention(*gl);
    WARN(p.describe());
    CHECK(p.windingIndependent);
    CHECK(p.left != p.right);
    CHECK(p.top != p.bottom);
    CHECK(p.convention.has_value());  // measured on Mesa 22.3.6: topRight
}
