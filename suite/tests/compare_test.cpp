// The comparator on hand-made image pairs: it must pass what is identical and FAIL every negative
// control (shifted, tinted, wrong spot exponent, swapped provoking vertex, alpha only, resized).
#include "glint/suite/compare.h"

#include "glint/reference/lighting.h"
#include "glint/reference/render.h"
#include "glint/suite/scene_loader.h"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>

using namespace glint;
using namespace glint::suite;

namespace {

Image solid(int w, int h, glm::vec4 c) { return Image{w, h, std::vector<glm::vec4>(std::size_t(w) * std::size_t(h), c)}; }

RefImage allInterior(const Image& color) {
    RefImage r;
    r.color = color;
    r.coverage.assign(color.pixels.size(), Coverage::interior);
    r.candidateBegin.assign(color.pixels.size() + 1, 0);
    return r;
}

const glm::vec4 kBackground{0.1f, 0.2f, 0.3f, 1.0f};

// A 16×16 disc of radius 6 around (8, 8), its colour a ramp of 1/16 per pixel in x and y (far
// above any τ, so a one-pixel shift moves every interior value by 1/16), on kBackground.
RefImage rampDisc() {
    RefImage r = allInterior(solid(16, 16, kBackground));
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            const float dx = float(x) + 0.5f - 8.0f, dy = float(y) + 0.5f - 8.0f;
            const std::size_t i = std::size_t(y) * 16 + std::size_t(x);
            if (dx * dx + dy * dy < 36.0f)
                r.color.at(x, y) = glm::vec4(float(x) / 16.0f, float(y) / 16.0f, 0.5f, 1.0f);
            else
                r.coverage[i] = Coverage::background;
        }
    return r;
}

// A lit, smooth, float32 scene of the size of a typical test: its τ is the one the controls face.
PixelTolerance typicalFloatTolerance(int size) {
    SceneDesc scene;
    scene.width = scene.height = size;
    scene.lights.push_back({.light = Light::defaults(0)});
    scene.frontMaterial.specular = Color(1, 1, 1, 1);
    scene.frontMaterial.shininess = Exponent(32);
    scene.objects.emplace_back();
    return deriveTolerance(scene, *Policy::profile("mesa-llvmpipe"));
}

}  // namespace

TEST_CASE("suite.compare.identical_images_pass", "[unit]") {
    const RefImage ref = rampDisc();
    const CompareResult r = compare(ref, ref.color, typicalFloatTolerance(16));
    INFO(describe(r));
    CHECK(r.verdict == Verdict::pass);
    CHECK(r.failing.total() == 0);
    CHECK(r.pixels.total() == 256);
    CHECK(r.pixels.interior > 0);
    CHECK(r.pixels.background > 0);
    REQUIRE(r.worst);
    CHECK(r.worst->error == 0.0f);
}

TEST_CASE("suite.compare.one_pixel_shift_fails", "[unit]") {
    const RefImage ref = rampDisc();
    Image shifted = solid(16, 16, kBackground);
    for (int y = 0; y < 16; ++y)
        for (int x = 1; x < 16; ++x) shifted.at(x, y) = ref.color.at(x - 1, y);
    const CompareResult r = compare(ref, shifted, typicalFloatTolerance(16));
    INFO(describe(r));
    CHECK(r.verdict == Verdict::fail);
    CHECK(r.failing.interior > 0);
    CHECK(r.failing.background > 0);  // the disc moved onto background on its right edge
    REQUIRE(r.worst);
    CHECK(r.worst->excess > 0.0f);
}

TEST_CASE("suite.compare.tint_of_1_over_255_fails_on_rgba8_and_2_over_255_on_float", "[unit]") {
    // Reference values on the 8-bit grid, as an rgba8 reference would hold them.
    Image levels = solid(8, 8, glm::vec4(0));
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x)
            levels.at(x, y) = glm::vec4(float(8 * y + x + 40) / 255.0f, 0.5f, 0.25f, 1.0f);
    const RefImage ref = allInterior(levels);
    const auto tinted = [&](int lsb) {
        Image g = levels;
        for (glm::vec4& p : g.pixels) p.r = std::round(p.r * 255.0f + float(lsb)) / 255.0f;
        return g;
    };

    SceneDesc rgba8Scene;
    rgba8Scene.framebuffer = FramebufferFormat::rgba8;
    const PixelTolerance rgba8 = deriveTolerance(rgba8Scene, *Policy::profile("mesa-llvmpipe"));
    REQUIRE(rgba8.framebuffer == FramebufferFormat::rgba8);
    REQUIRE(rgba8.abs < 1e-4f);  // GL's float error, not a level
    SECTION("rgba8: the reference's own level passes, +1 LSB fails") {
        const CompareResult one = compare(ref, tinted(1), rgba8);
        INFO(describe(one));
        CHECK(one.verdict == Verdict::fail);
        CHECK(one.failing.interior == 64);
        const CompareResult same = compare(ref, tinted(0), rgba8);
        INFO(describe(same));
        CHECK(same.verdict == Verdict::pass);
    }
    SECTION("rgba8: an unrounded reference within τ of a half level forgives either neighbour") {
        RefImage halfway = ref;
        halfway.unrounded = levels.pixels;
        for (glm::vec4& p : halfway.unrounded) p.r += 0.5f / 255.0f;  // k + ½: GL may store k or k + 1
        const CompareResult low = compare(halfway, tinted(0), rgba8), high = compare(halfway, tinted(1), rgba8);
        INFO(describe(low));
        INFO(describe(high));
        CHECK(low.verdict == Verdict::pass);
        CHECK(high.verdict == Verdict::pass);
        CHECK(compare(halfway, tinted(2), rgba8).verdict == Verdict::fail);
        CHECK(compare(halfway, tinted(-1), rgba8).verdict == Verdict::fail);
        // k + ½ − 4τ: now only k is GL's nearest level within its error.
        for (glm::vec4& p : halfway.unrounded) p.r -= 4 * rgba8.abs;
        CHECK(compare(halfway, tinted(0), rgba8).verdict == Verdict::pass);
        CHECK(compare(halfway, tinted(1), rgba8).verdict == Verdict::fail);
    }
    SECTION("float32: +2/255 fails against the derived τ") {
        const PixelTolerance f = typicalFloatTolerance(8);
        INFO(f.reason);
        const CompareResult two = compare(ref, tinted(2), f);
        INFO(describe(two));
        CHECK(two.verdict == Verdict::fail);
        CHECK(two.failing.interior == 64);
    }
}

TEST_CASE("suite.compare.wrong_spot_exponent_fails_inside_the_cone_only", "[unit]") {
    // A 32×32 plane z = 0 in eye space over [−1, 1]², lit by a spot at (0, 0, 2) looking down −z
    // with cutoff 30°: the cone meets the plane in a disc of radius 2·tan 30° = 1.15. Exponent 10
    // against 12 changes the lit colour by d_cm·d_cl·(s¹⁰ − s¹²)/(att) ≈ 0.05 near the axis, where
    // s ≈ 0.97..1; outside the cone both images are the ambient term alone, identical.
    const auto renderPlane = [](double exponent) {
        Image img = solid(32, 32, glm::vec4(0));
        Light light = Light::defaults(0);
        light.positionEye = glm::dvec4(0, 0, 2, 1);
        light.spotDirectionEye = glm::dvec3(0, 0, -1);
        light.spotCutoff = SpotCutoff(30);
        light.spotExponent = Exponent(exponent);
        const std::array<Light, 1> lights{light};
        const Material material;
        const LightModel model;
        const Policy policy = *Policy::profile("mesa-llvmpipe");
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 32; ++x) {
                const Vec3<float> v((float(x) + 0.5f) / 16.0f - 1.0f, (float(y) + 0.5f) / 16.0f - 1.0f, 0.0f);
                const LitColor<float> c = lightVertex(v, Vec3<float>(0, 0, 1), material, model, lights, policy);
                img.at(x, y) = colorSum(c);
            }
        return img;
    };
    SceneDesc scene;
    scene.width = scene.height = 32;
    LightDesc spot{.light = Light::defaults(0)};
    spot.light.spotCutoff = SpotCutoff(30);
    spot.light.spotExponent = Exponent(10);
    scene.lights.push_back(spot);
    scene.objects.emplace_back();
    const PixelTolerance tol = deriveTolerance(scene, *Policy::profile("mesa-llvmpipe"));
    const RefImage ref = allInterior(renderPlane(10));
    const CompareResult r = compare(ref, renderPlane(12), tol);
    INFO(describe(r));
    CHECK(r.verdict == Verdict::fail);
    CHECK(r.failing.interior > 0);
    CHECK(r.failing.interior < r.pixels.interior);  // the corners lie outside the cone
    REQUIRE(r.worst);
    CHECK(r.worst->error > 0.01f);
}

TEST_CASE("suite.compare.swapped_provoking_vertex_fails", "[unit]") {
    // Two flat triangles split the 16×16 square along y = x. Centres on the diagonal could belong
    // to either (ambiguous, both colours legal); the others belong to exactly one.
    const glm::vec4 lower{1, 0, 0, 1}, upper{0, 0, 1, 1};  // x > y: lower-right triangle
    RefImage ref = allInterior(solid(16, 16, glm::vec4(0)));
    ref.candidateBegin.clear();
    ref.candidates.clear();
    for (int i = 0; i < 256; ++i) {
        const int x = i % 16, y = i / 16;
        ref.candidateBegin.push_back(std::uint32_t(ref.candidates.size()));
        if (x == y) {
            ref.coverage[std::size_t(i)] = Coverage::ambiguous;
            ref.color.at(x, y) = lower;
            ref.candidates.push_back(lower);
            ref.candidates.push_back(upper);
        } else {
            ref.color.at(x, y) = x > y ? lower : upper;
        }
    }
    ref.candidateBegin.push_back(std::uint32_t(ref.candidates.size()));
    const PixelTolerance tol = typicalFloatTolerance(16);

    Image rightGl = ref.color;
    for (int k = 0; k < 16; ++k) rightGl.at(k, k) = upper;  // the other legal choice on the diagonal
    const CompareResult ok = compare(ref, rightGl, tol);
    INFO(describe(ok));
    CHECK(ok.verdict == Verdict::pass);
    CHECK(ok.pixels.ambiguous == 16);

    Image swapped = ref.color;
    for (glm::vec4& p : swapped.pixels) p = p == lower ? upper : lower;
    const CompareResult bad = compare(ref, swapped, tol);
    INFO(describe(bad));
    CHECK(bad.verdict == Verdict::fail);
    CHECK(bad.failing.interior == bad.pixels.interior);  // every one-triangle pixel
    CHECK(bad.failing.ambiguous == 0);                   // the diagonal is either colour
}

TEST_CASE("suite.compare.alpha_only_change_fails", "[unit]") {
    const RefImage ref = rampDisc();
    const PixelTolerance tol = typicalFloatTolerance(16);
    Image g = ref.color;
    g.at(8, 8).a -= 4.0f * tol.abs;  // one interior pixel, alpha only, 4τ
    const CompareResult r = compare(ref, g, tol);
    INFO(describe(r));
    CHECK(r.verdict == Verdict::fail);
    CHECK(r.failing.interior == 1);
    REQUIRE(r.worst);
    CHECK(r.worst->x == 8);
    CHECK(r.worst->y == 8);
    CHECK(r.worst->gl.a == g.at(8, 8).a);
    CHECK(r.worst->allowedLow.a == ref.color.at(8, 8).a - tol.abs);
}

TEST_CASE("suite.compare.size_mismatch_is_its_own_verdict", "[unit]") {
    const RefImage ref = allInterior(solid(16, 16, glm::vec4(0.5f)));
    const CompareResult r = compare(ref, solid(16, 15, glm::vec4(0.5f)), typicalFloatTolerance(16));
    INFO(describe(r));
    CHECK(r.verdict == Verdict::sizeMismatch);
    CHECK(r.glHeight == 15);
    CHECK(!r.worst);
    CHECK(compare(ref, solid(15, 16, glm::vec4(0.5f)), typicalFloatTolerance(16)).verdict == Verdict::sizeMismatch);
}

TEST_CASE("suite.compare.ambiguous_pixel_passes_on_any_candidate_and_fails_on_none", "[unit]") {
    // 2×1: pixel 0 interior, pixel 1 ambiguous between a primitive's value and the background.
    // candidateBegin indexed by ambiguous pixel (the other layout of render.h's CSR arrays).
    const glm::vec4 prim{0.6f, 0.4f, 0.2f, 1.0f}, bg{0, 0, 0, 1};
    RefImage ref;
    ref.color = Image{2, 1, {prim, prim}};
    ref.coverage = {Coverage::interior, Coverage::ambiguous};
    ref.candidateBegin = {0, 2};
    ref.candidates = {prim, bg};
    const PixelTolerance tol{1e-4f, "test τ", FramebufferFormat::float32};
    for (const glm::vec4& c : {prim, bg, prim + glm::vec4(0.5e-4f, 0, 0, 0)}) {
        const CompareResult r = compare(ref, Image{2, 1, {prim, c}}, tol);
        INFO(describe(r));
        CHECK(r.verdict == Verdict::pass);
    }
    const glm::vec4 between = 0.5f * (prim + bg);
    const CompareResult r = compare(ref, Image{2, 1, {prim, between}}, tol);
    INFO(describe(r));
    CHECK(r.verdict == Verdict::fail);
    CHECK(r.failing.ambiguous == 1);
    REQUIRE(r.worst);
    CHECK(r.worst->candidates.size() == 2);
}

TEST_CASE("suite.compare.each_candidate_is_judged_by_its_own_tolerance", "[unit]") {
    // One ambiguous pixel between a sliver's value, whose planes' rounding may be large, and the
    // value of the triangle beside it, whose may not. GL's value near the triangle's must be
    // within the triangle's τ, not the sliver's: with one τ per pixel (the largest, as before
    // RefImage::candidateSensitivity) a value 10 of the triangle's τ off passed.
    const glm::vec4 triangle{0.6f, 0.4f, 0.2f, 1.0f}, sliver{0.3f, 0.5f, 0.7f, 1.0f};
    RefImage ref;
    ref.color = Image{1, 1, {triangle}};
    ref.coverage = {Coverage::ambiguous};
    ref.candidateBegin = {0, 2};
    ref.candidates = {triangle, sliver};
    PixelSensitivity small, large;
    small.interpolation = 1;
    large.interpolation = 1e4;
    ref.sensitivity = {large};  // the pixel's: the largest of its candidates'
    ref.candidateSensitivity = {small, large};
    PixelTolerance tol{1.0f, "test τ", FramebufferFormat::float32};
    tol.perPixel = true;
    tol.base = 1e-7f;
    tol.interpolation = 1e-7f;  // τ: triangle 2e-7, sliver ≈ 1e-3
    const auto at = [&](const glm::vec4& gl) { return compare(ref, Image{1, 1, {gl}}, tol); };
    const glm::vec4 off(2e-6f, 0, 0, 0);
    {
        const CompareResult r = at(triangle + off);
        INFO(describe(r));
        CHECK(r.verdict == Verdict::fail);
    }
    {
        // The same offset from the sliver's value is within the sliver's τ; the pixel reports
        // the τ it was judged by.
        const CompareResult r = at(sliver + off);
        INFO(describe(r));
        CHECK(r.verdict == Verdict::pass);
        CHECK(r.tolerance == Approx(1e-7 + 1e-7 * 1e4).epsilon(1e-5));
    }
    {
        // GL at the triangle's value: explained by it, with its τ, not the sliver's.
        const CompareResult r = at(triangle);
        INFO(describe(r));
        CHECK(r.verdict == Verdict::pass);
        CHECK(r.tolerance == Approx(2e-7).epsilon(1e-5));
    }
    // The negative control: without per-candidate sensitivities each candidate takes the pixel's,
    // and the first value passes.
    ref.candidateSensitivity.clear();
    CHECK(at(triangle + off).verdict == Verdict::pass);
}

TEST_CASE("suite.compare.background_must_be_exact", "[unit]") {
    RefImage ref = allInterior(solid(4, 4, kBackground));
    std::fill(ref.coverage.begin(), ref.coverage.end(), Coverage::background);
    const PixelTolerance tol{1e-2f, "a large τ that must not apply to background", FramebufferFormat::float32};
    CHECK(compare(ref, ref.color, tol).verdict == Verdict::pass);
    Image g = ref.color;
    g.at(3, 2).g = std::nextafter(g.at(3, 2).g, 1.0f);  // one ulp
    const CompareResult r = compare(ref, g, tol);
    INFO(describe(r));
    CHECK(r.verdict == Verdict::fail);
    CHECK(r.failing.background == 1);

    // rgba8 stores the background rounded to nearest: 0.1·255 = 25.5 → 26, 0.2·255 = 51, 0.3·255 = 76.5 → 77.
    const PixelTolerance t8{1.0f / 255.0f, "rgba8", FramebufferFormat::rgba8};
    const Image stored = solid(4, 4, glm::vec4(26.0f / 255.0f, 51.0f / 255.0f, 77.0f / 255.0f, 1.0f));
    CHECK(compare(ref, stored, t8).verdict == Verdict::pass);
    const Image oneLevelOff = solid(4, 4, glm::vec4(25.0f / 255.0f, 51.0f / 255.0f, 77.0f / 255.0f, 1.0f));
    CHECK(compare(ref, oneLevelOff, t8).verdict == Verdict::fail);
}

TEST_CASE("suite.compare.nan_fails_every_class", "[unit]") {
    const RefImage ref = rampDisc();
    Image g = ref.color;
    g.at(8, 8).r = std::nanf("");
    g.at(0, 0).b = std::nanf("");
    const CompareResult r = compare(ref, g, typicalFloatTolerance(16));
    INFO(describe(r));
    CHECK(r.failing.interior == 1);
    CHECK(r.failing.background == 1);
}

TEST_CASE("suite.compare.tolerance_budget_follows_the_features", "[unit]") {
    const Policy llvmpipe = *Policy::profile("mesa-llvmpipe");
    SceneDesc scene;
    scene.lights.push_back({.light = Light::defaults(0)});
    scene.frontMaterial.specular = Color(1, 1, 1, 1);
    scene.objects.emplace_back();

    scene.frontMaterial.shininess = Exponent(1);
    const PixelTolerance low = deriveTolerance(scene, llvmpipe);
    scene.frontMaterial.shininess = Exponent(128);
    const PixelTolerance high = deriveTolerance(scene, llvmpipe);
    INFO(low.reason);
    INFO(high.reason);
    // GL-FACTS observed 1.3e-5 at shininess 128 on llvmpipe: the budget must cover it.
    CHECK(high.abs > low.abs);
    CHECK(high.abs >= 1.3e-5f);
    CHECK(high.abs < 1e-4f);  // and still far below 1/255, so an 8-bit error cannot hide
    CHECK_THAT(high.reason, Catch::Contains("lighting rounding") && Catch::Contains("pow") &&
                                Catch::Contains("interpolation"));
    // The spec policy has an exact pow: no pow term.
    CHECK_THAT(deriveTolerance(scene, *Policy::profile("spec")).reason, !Catch::Contains("pow"));
    // Flat shading interpolates nothing.
    scene.shadeModel = ShadeModel::flat;
    CHECK_THAT(deriveTolerance(scene, llvmpipe).reason, !Catch::Contains("interpolation"));

    scene.framebuffer = FramebufferFormat::rgba8;
    const PixelTolerance eight = deriveTolerance(scene, llvmpipe);
    scene.framebuffer = FramebufferFormat::float32;
    CHECK(eight.abs == deriveTolerance(scene, llvmpipe).abs);  // GL's float error in both
    scene.framebuffer = FramebufferFormat::rgba8;
    CHECK(eight.framebuffer == FramebufferFormat::rgba8);
    CHECK_THAT(eight.reason, Catch::Contains("unrounded reference") && Catch::Contains("§2.14.9"));

    scene.tolerance = Tolerance{3e-3, "grazing light: the rgba8 rounding boundary is crossed by design"};
    const PixelTolerance over = deriveTolerance(scene, llvmpipe);
    CHECK(over.abs == 3e-3f);
    CHECK_THAT(over.reason, Catch::Contains("grazing light"));
}

// The exp2/log2 pow budget is the Policy's powEvaluation, whatever the policy is called.
TEST_CASE("suite.compare.pow_budget_follows_policy_pow_evaluation_not_its_name", "[unit]") {
    SceneDesc scene;
    scene.lights.push_back({.light = Light::defaults(0)});
    scene.frontMaterial.specular = Color(1, 1, 1, 1);
    scene.frontMaterial.shininess = Exponent(64);
    scene.objects.emplace_back();

    Policy exactPow = *Policy::profile("mesa-llvmpipe");
    exactPow.powEvaluation = PowEvaluation::libm;
    Policy approximatePow = *Policy::profile("spec");
    approximatePow.name = "approximate";
    approximatePow.powEvaluation = PowEvaluation::exp2Log2;
    const PixelTolerance without = deriveTolerance(scene, exactPow);
    const PixelTolerance with = deriveTolerance(scene, approximatePow);
    INFO(without.reason);
    INFO(with.reason);
    CHECK_THAT(without.reason, !Catch::Contains("pow"));
    CHECK_THAT(with.reason, Catch::Contains("exp2/log2 pow"));
    // 2e-7 × shininess 64 for the one specular light.
    CHECK(double(with.abs) - double(without.abs) == Approx(2e-7 * 64).epsilon(1e-3));
    // The Mesa profiles and the conformant policies built from them carry it.
    CHECK(Policy::profile("mesa-softpipe")->powEvaluation == PowEvaluation::exp2Log2);
    CHECK(Policy::conformant(*Policy::profile("mesa-llvmpipe")).powEvaluation == PowEvaluation::exp2Log2);
    CHECK(Policy::profile("spec")->powEvaluation == PowEvaluation::libm);
}

// τ budgets the terms that can be non-zero (deriveEffects): a light whose colours are all zero
// adds no rounding, and a shininess no specular term is raised to adds no pow or Phong slope.
TEST_CASE("suite.compare.tolerance_counts_only_terms_that_can_be_non_zero", "[unit]") {
    const Policy llvmpipe = *Policy::profile("mesa-llvmpipe");
    SceneDesc scene;
    scene.shadeModel = ShadeModel::phong;
    scene.lights.push_back({.light = Light::defaults(0)});
    scene.frontMaterial.specular = Color(1, 1, 1, 1);
    scene.frontMaterial.shininess = Exponent(16);
    scene.objects.emplace_back();
    const PixelTolerance base = deriveTolerance(scene, llvmpipe);
    INFO(base.reason);

    SECTION("a dark light") {
        LightDesc dark{.light = Light::defaults(1)};
        dark.light.ambient = dark.light.diffuse = dark.light.specular = Color(0, 0, 0, 1);
        scene.lights.push_back(dark);
        const PixelTolerance t = deriveTolerance(scene, llvmpipe);
        INFO(t.reason);
        CHECK(t.abs == base.abs);
    }
    SECTION("the unused back material's shininess (no two-sided lighting)") {
        scene.backMaterial.specular = Color(1, 1, 1, 1);
        scene.backMaterial.shininess = Exponent(128);
        const PixelTolerance t = deriveTolerance(scene, llvmpipe);
        INFO(t.reason);
        CHECK(t.abs == base.abs);
        scene.lightModel.twoSide = true;  // now the back face is lit at shininess 128
        CHECK(deriveTolerance(scene, llvmpipe).abs > base.abs);
    }
    SECTION("a shininess without a specular term") {
        scene.frontMaterial.specular = Color(0, 0, 0, 1);
        const PixelTolerance s16 = deriveTolerance(scene, llvmpipe);
        scene.frontMaterial.shininess = Exponent(128);
        const PixelTolerance s128 = deriveTolerance(scene, llvmpipe);
        INFO(s16.reason);
        INFO(s128.reason);
        CHECK(s128.abs == s16.abs);
        CHECK(s16.abs < base.abs);
    }
}

namespace {

SceneDesc litRgba8Scene() {
    SceneDesc scene = loadScene(std::string(GLINT_SOURCE_DIR) + "/scenes/shading/gouraud_sphere.toml");
    scene.framebuffer = FramebufferFormat::rgba8;
    return scene;
}

}  // namespace

// A driver uniformly +1 LSB in red fails against the unrounded reference on the lit pixels it can
// move (red below 255), except where the reference's value lies within 255·τ of a half level (a
// rounding decision GL's budgeted error may flip: ~2·255·τ ≈ 1 % of them), while GL's exact
// levels (the reference's own rounding) pass.
TEST_CASE("suite.compare.rgba8_plus_one_lsb_in_red_fails", "[unit]") {
    const SceneDesc scene = litRgba8Scene();
    const Policy policy = Policy::conformant(*Policy::profile("mesa-llvmpipe"));
    const RefImage ref = render(scene, policy);
    const PixelTolerance tol = deriveTolerance(scene, policy);
    INFO(tol.reason);
    REQUIRE(ref.unrounded.size() == ref.color.pixels.size());
    CHECK(compare(ref, ref.color, tol).verdict == Verdict::pass);
    Image plusOne = ref.color;
    std::size_t movable = 0;
    for (std::size_t i = 0; i < plusOne.pixels.size(); ++i) {
        float& r = plusOne.pixels[i].r;
        if (ref.coverage[i] == Coverage::interior && r < 1.0f) ++movable;
        r = std::min(255.0f, std::round(r * 255.0f) + 1.0f) / 255.0f;
    }
    const CompareResult r = compare(ref, plusOne, tol);
    INFO(describe(r));
    CHECK(r.verdict == Verdict::fail);
    REQUIRE(movable > 100);
    CHECK(r.failing.interior <= movable);
    CHECK(r.failing.interior >= movable * 98 / 100);
}

// A driver whose diffuse is 1 − 1/256 of the spec's (a third of a level at most on this sphere)
// fails in rgba8; the reference rendered so stands in for the driver.
TEST_CASE("suite.compare.rgba8_diffuse_scaled_by_1_minus_1_over_256_fails", "[unit]") {
    const SceneDesc scene = litRgba8Scene();
    const Policy policy = Policy::conformant(*Policy::profile("mesa-llvmpipe"));
    SceneDesc dimmer = scene;
    for (LightDesc& l : dimmer.lights)
        for (int c = 0; c < 3; ++c) l.light.diffuse[c] *= 1.0 - 1.0 / 256.0;
    const RefImage ref = render(scene, policy);
    const CompareResult r = compare(ref, render(dimmer, policy).color, deriveTolerance(scene, policy));
    INFO(describe(r));
    CHECK(r.verdict == Verdict::fail);
    CHECK(r.failing.interior > 0);
}

// The per-pixel τ of a Phong highlight: GL at shininess 1.002·s against the reference at s moves
// the colour by up to 0.002/e·s_cm·s_cl (where x^s = 1/e), which the pixel's own slope s·x^(s−1)
// leaves outside τ; the global (1 + s) factor forgave it.
TEST_CASE("suite.compare.phong_shininess_changed_by_0_2_percent_fails", "[unit]") {
    const SceneDesc scene = loadScene(std::string(GLINT_SOURCE_DIR) + "/scenes/shading/phong_sphere.toml");
    for (const char* profile : {"mesa-llvmpipe", "mesa-softpipe"}) {
        const Policy policy = Policy::conformant(*Policy::profile(profile));
        SceneDesc sharper = scene;
        sharper.frontMaterial.shininess = Exponent(scene.frontMaterial.shininess.value() * 1.002);
        sharper.backMaterial.shininess = Exponent(scene.backMaterial.shininess.value() * 1.002);
        const RefImage ref = render(scene, policy);
        const Image gl = render(sharper, policy).color;
        const PixelTolerance tol = deriveTolerance(scene, policy);
        INFO(profile << ": " << tol.reason);
        REQUIRE(tol.perPixel);
        const CompareResult r = compare(ref, gl, tol);
        INFO(describe(r));
        CHECK(r.verdict == Verdict::fail);
        PixelTolerance global = tol;
        global.perPixel = false;
        const CompareResult before = compare(ref, gl, global);
        INFO("global τ: " << describe(before));
        CHECK(before.verdict == Verdict::pass);  // what the (1 + s) factor forgave
        CHECK(compare(ref, ref.color, tol).verdict == Verdict::pass);
    }
}

// hard/near_zero_w: a vertex at w = 1e-9 clipped at the near plane leaves an interior to compare,
// so a GL image of background only fails (the clipper's error is bounded in clip space).
TEST_CASE("suite.compare.near_zero_w_all_background_fails", "[unit]") {
    for (const char* name : {"near_zero_w", "near_zero_w_1e-30"}) {
        const SceneDesc scene = loadScene(std::string(GLINT_SOURCE_DIR) + "/scenes/hard/" + name + ".toml");
        const Policy policy = Policy::conformant(*Policy::profile("mesa-llvmpipe"));
        const RefImage ref = render(scene, policy);
        const Image background = solid(scene.width, scene.height, glm::vec4(scene.background));
        const CompareResult r = compare(ref, background, deriveTolerance(scene, policy));
        INFO(name << ": " << describe(r));
        CHECK(r.verdict == Verdict::fail);
        CHECK(r.failing.interior > 100);
    }
}
