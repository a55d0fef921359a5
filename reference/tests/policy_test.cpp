// Every Policy field that lighting.h reads, at an input where its two settings give different
// answers that are each right for the implementation they model; and the named profiles.
// (The raster fields — quadSplit, polygonMode, colorInterpolation,
// fillConvention, subpixelBits — are exercised by the renderer's tests.)
#include "glint/reference/lighting.h"
#include "glint/reference/policy.h"
#include "lighting_test_support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

using namespace glint;
using namespace glint::test;

namespace {
Policy with(ZeroPowZero z) { Policy p; p.zeroPowZero = z; return p; }
Policy with(SpotBoundary b) { Policy p; p.spotBoundary = b; return p; }
Policy with(SpecularModel m) { Policy p; p.specularModel = m; return p; }

// A spotlight at the origin pointing down −z.
Light spotAtOrigin(double cutoff, double exponent) {
    Light l = positionalLight({0, 0, 0});
    l.ambient = Color(1, 1, 1, 1);
    l.spotDirectionEye = {0, 0, -1};
    l.spotCutoff = SpotCutoff(cutoff);
    l.spotExponent = Exponent(exponent);
    return l;
}
template <class T> double spotAt(const Light& l, const Vec3<T>& vertex, const Policy& p) {
    return double(spotFactor(l, vpUnit(l, vertex), p));
}
}  // namespace

// ---- zeroPowZero ------------------------------------------------------------------------------

TEMPLATE_TEST_CASE("reference.policy.zero_pow_zero.shininess_zero_with_n_dot_h_nonpositive", "[unit]", float, double) {
    using T = TestType;
    // n = (0,0,1); light towards (0.6,0,0.8): n·VP = 0.8 > 0. Local viewer, vertex (0,0,1): the eye
    // is behind the surface, VP_e = (0,0,−1), ĥ = normalize(0.6,0,−0.2), n·ĥ = −0.2/√0.4 < 0, so
    // n ⊙ ĥ = 0 and s = 0 gives 0^0:
    //   ZeroPowZero::one  (C pow, Mesa's shininess-0 fast path): specular 1 → blue 1
    //   ZeroPowZero::zero (llvmpipe's exp2(log2(0)·0) under LIT): specular 0 → blue 0
    // Diffuse d_cm = (0.5,0,0)·0.8 = 0.4 in red either way.
    Material m = blackMaterial();
    m.diffuse = Color(0.5, 0, 0, 1);
    m.specular = Color(0, 0, 1, 1);
    m.shininess = Exponent(0);
    Light l = directionalLight({0.6, 0, 0.8});
    l.diffuse = l.specular = Color(1, 1, 1, 1);
    LightModel lm = darkModel();
    lm.localViewer = true;
    const Vec3<T> v = v3<T>(0, 0, 1), n = v3<T>(0, 0, 1);
    REQUIRE(glm::dot(n, halfVector(vpUnit(l, v), vpEye(v, true))) < T(0));
    checkColor(lit<T>(v, n, m, lm, {l}, with(ZeroPowZero::one)).primary, glm::dvec4(0.4, 0, 1, 1), relTol<T>());
    checkColor(lit<T>(v, n, m, lm, {l}, with(ZeroPowZero::zero)).primary, glm::dvec4(0.4, 0, 0, 1), relTol<T>());
    // Controls: with n·ĥ > 0 (infinite viewer) 0^0 does not arise and both give 1; with the light
    // behind (n·VP < 0) f_i = 0 and both give 0.
    lm.localViewer = false;
    checkColor(lit<T>(v, n, m, lm, {l}, with(ZeroPowZero::zero)).primary, glm::dvec4(0.4, 0, 1, 1), relTol<T>());
    l.positionEye = {0.6, 0, -0.8, 0};
    checkColor(lit<T>(v, n, m, lm, {l}, with(ZeroPowZero::one)).primary, glm::dvec4(0, 0, 0, 1), 0.0);
}

TEMPLATE_TEST_CASE("reference.policy.zero_pow_zero.spot_exponent_zero_on_a_90_degree_cone", "[unit]", float, double) {
    using T = TestType;
    // Cutoff 90, exponent 0, vertex (1,0,0) beside the light: −VP·ŝ = (1,0,0)·(0,0,−1) = 0 =
    // cos 90°, inside with the spec's ≥, so spot = 0^0: one → 1, zero → 0.
    const Light l = spotAtOrigin(90, 0);
    checkNear(spotAt<T>(l, v3<T>(1, 0, 0), with(ZeroPowZero::one)), 1.0, 0.0);
    checkNear(spotAt<T>(l, v3<T>(1, 0, 0), with(ZeroPowZero::zero)), 0.0, 0.0);
    // Strictly inside, the base is > 0 and 0^0 does not arise: 1 for both.
    checkNear(spotAt<T>(l, v3<T>(1, 0, -1), with(ZeroPowZero::zero)), 1.0, 0.0);
}

// ---- spotBoundary -----------------------------------------------------------------------------

TEMPLATE_TEST_CASE("reference.policy.spot_boundary.on_axis_with_cutoff_zero", "[unit]", float, double) {
    using T = TestType;
    // Cutoff 0: cos = 1 exactly. Vertex (0,0,−2) on the axis: VP = (0,0,1) exactly, −VP·ŝ = 1.
    //   inclusive (spec, 1 ≥ 1): lit, spot = 1^e = 1
    //   strict (Mesa, 1 < 1 false): dark
    const Light l = spotAtOrigin(0, 3);
    CHECK(spotAt<T>(l, v3<T>(0, 0, -2), with(SpotBoundary::inclusive)) == 1.0);
    CHECK(spotAt<T>(l, v3<T>(0, 0, -2), with(SpotBoundary::strict)) == 0.0);
    // Anywhere off the axis both are dark.
    CHECK(spotAt<T>(l, v3<T>(1e-3, 0, -2), with(SpotBoundary::inclusive)) == 0.0);
}

TEMPLATE_TEST_CASE("reference.policy.spot_boundary.cutoff_90_at_s_zero", "[unit]", float, double) {
    using T = TestType;
    // Cutoff 90: cos = 0 (exact, see cosDegrees). Vertex (1,0,0): s = −VP·ŝ = 0.
    //   inclusive: inside, spot = 0^0 = 1 (zeroPowZero one) → the light's ambient shows
    //   strict:    outside → dark
    // Through the whole equation: white ambient light on a white-ambient material.
    const Light l = spotAtOrigin(90, 0);
    Material m = blackMaterial();
    m.ambient = Color(1, 1, 1, 1);
    const Vec3<T> v = v3<T>(1, 0, 0), n = v3<T>(0, 0, 1);
    checkColor(lit<T>(v, n, m, darkModel(), {l}, with(SpotBoundary::inclusive)).primary, glm::dvec4(1, 1, 1, 1), 0.0);
    checkColor(lit<T>(v, n, m, darkModel(), {l}, with(SpotBoundary::strict)).primary, glm::dvec4(0, 0, 0, 1), 0.0);
}

TEMPLATE_TEST_CASE("reference.policy.spot_boundary.cutoff_60_at_exactly_one_half", "[unit]", float, double) {
    using T = TestType;
    // cos 60° = 1/2 is representable. With ŝ = (0,0,−1) and VP = (√3/2, 0, 1/2) in T,
    // −VP·ŝ = VP.z = 0.5 exactly (the x term is multiplied by 0). Exponent 1:
    //   inclusive → 0.5;  strict → 0.
    // (Before cosDegrees special-cased 60°, double's cos(π/3) = 0.5 + 2^−53 put this vertex outside
    // under both rules.)
    const Light l = spotAtOrigin(60, 1);
    const Vec3<T> vp = v3<T>(std::sqrt(0.75), 0, 0.5);
    CHECK(double(spotFactor(l, vp, with(SpotBoundary::inclusive))) == 0.5);
    CHECK(double(spotFactor(l, vp, with(SpotBoundary::strict))) == 0.0);

    // The same through vpUnit: a vertex (x, 0, −1) below the light has VP = normalize(−x, 0, 1),
    // whose z is 1/2 when x = √3. Search the T values around √3 for one where the computed VP.z is
    // exactly 0.5, and check the rules there.
    T x = T(std::sqrt(3.0));
    for (int i = 0; i < 64; ++i) x = std::nextafter(x, T(0));
    bool found = false;
    for (int i = 0; i < 128 && !found; ++i, x = std::nextafter(x, T(2))) {
        const Vec3<T> vertex(x, T(0), T(-1));
        if (vpUnit(l, vertex).z != T(0.5)) continue;
        found = true;
        CAPTURE(double(x));
        CHECK(spotAt<T>(l, vertex, with(SpotBoundary::inclusive)) == 0.5);
        CHECK(spotAt<T>(l, vertex, with(SpotBoundary::strict)) == 0.0);
    }
    CHECK(found);
}

// ---- clampSpotCosToZero -----------------------------------------------------------------------

TEMPLATE_TEST_CASE("reference.policy.clamp_spot_cos.no_legal_cutoff_has_a_negative_cosine", "[unit]", float, double,
                   long double) {
    using T = TestType;
    // Mesa clamps cos(cutoff) to ≥ 0 because float's cos(90°) is −4.4e−8. The reference's
    // cosDegrees is exact where the true value is representable (0°, 60°, 90°: Niven's theorem)
    // and ≥ 0 on all of [0, 90], so the clamp can never act. This test pins that down; it fails if
    // cosDegrees ever rounds cos(90°) below zero, at which point the clamp starts to matter.
    CHECK(cosDegrees<T>(0.0) == T(1));
    CHECK(cosDegrees<T>(60.0) == T(0.5));
    CHECK(cosDegrees<T>(90.0) == T(0));
    const double justBelow90 = std::nextafter(90.0, 0.0);
    CHECK(cosDegrees<T>(justBelow90) > T(0));
    for (int i = 0; i <= 9000; ++i) {
        const double cutoff = i / 100.0;
        CAPTURE(cutoff);
        REQUIRE(cosDegrees<T>(cutoff) >= T(0));
        // and correct: |cos − true| within one rounding of T plus double's rounding of the angle
        REQUIRE(std::abs(double(cosDegrees<T>(cutoff)) - std::cos(cutoff * std::numbers::pi / 180)) <=
                2 * double(std::numeric_limits<T>::epsilon()) + 4e-16);
    }
}

TEMPLATE_TEST_CASE("reference.policy.clamp_spot_cos.same_answer_either_way", "[unit]", float, double) {
    using T = TestType;
    // Consequence of the test above: over random directions and legal cutoffs, including the
    // 90° cone at s = 0 that motivates Mesa's clamp, both settings give identical spot factors
    // under either boundary rule. (At 90°/s = 0 the boundary rule decides, not the clamp:
    // see spot_boundary.cutoff_90_at_s_zero.)
    Rng rng;
    for (const SpotBoundary boundary : {SpotBoundary::inclusive, SpotBoundary::strict}) {
        Policy off;
        off.spotBoundary = boundary;
        Policy on = off;
        on.clampSpotCosToZero = true;
        for (int i = 0; i < 2000; ++i) {
            const double cutoff = rng.uniform() < 0.2 ? 90.0 : rng.uniform(0, 90);
            Light l = spotAtOrigin(cutoff, rng.uniform(0, 8));
            const Vec3<T> vp = rng.uniform() < 0.1 ? v3<T>(-1, 0, 0) : vec3Of<T>(rng.unitVector());
            CAPTURE(int(boundary), cutoff, double(vp.x), double(vp.y), double(vp.z));
            REQUIRE(spotFactor(l, vp, on) == spotFactor(l, vp, off));
        }
    }
}

// ---- spotOnDirectional ------------------------------------------------------------------------

TEMPLATE_TEST_CASE("reference.policy.spot_on_directional.flag_decides_for_w_zero_only", "[unit]", float, double) {
    using T = TestType;
    // Directional light towards (0,0,1): −VP = (0,0,−1). Cutoff 45, exponent 2.
    //   ŝ = (0.8,0,−0.6): −VP·ŝ = 0.6 < cos 45° → true (spec, Mesa): 0;  false (ANGLE GLES1): 1
    //   ŝ = (0.6,0,−0.8): −VP·ŝ = 0.8 → true: 0.8² = 0.64;               false: 1
    Light l = directionalLight({0, 0, 1});
    l.spotCutoff = SpotCutoff(45);
    l.spotExponent = Exponent(2);
    Policy on, off;
    off.spotOnDirectional = false;
    const Vec3<T> vertex = v3<T>(0, 0, -3);
    l.spotDirectionEye = {0.8, 0, -0.6};
    checkNear(spotAt<T>(l, vertex, on), 0.0, 0.0);
    checkNear(spotAt<T>(l, vertex, off), 1.0, 0.0);
    l.spotDirectionEye = {0.6, 0, -0.8};
    checkNear(spotAt<T>(l, vertex, on), 0.64, relTol<T>());
    checkNear(spotAt<T>(l, vertex, off), 1.0, 0.0);
    // A positional light is spotted whatever the flag: vertex (4,0,−3) is 53° off the axis.
    const Light p = spotAtOrigin(45, 2);
    checkNear(spotAt<T>(p, v3<T>(4, 0, -3), off), 0.0, 0.0);
}

// ---- specularModel ----------------------------------------------------------------------------

TEMPLATE_TEST_CASE("reference.policy.specular_model.blinn_and_phong_at_an_oblique_light", "[unit]", float, double) {
    using T = TestType;
    // n = (0,0,1), light towards (4,0,3)/5 = (0.8,0,0.6), infinite viewer VP_e = (0,0,1), s = 2.
    //   Blinn: ĥ = normalize(0.8, 0, 1.6) = (1,0,2)/√5, n·ĥ = 2/√5, (n·ĥ)² = 0.8
    //   Phong: r = 2·0.6·(0,0,1) − (0.8,0,0.6) = (−0.8,0,0.6), r·VP_e = 0.6, 0.6² = 0.36
    const Vec3<T> n = v3<T>(0, 0, 1), vp = v3<T>(0.8, 0, 0.6), vpe = v3<T>(0, 0, 1);
    checkNear(specularTerm(n, vp, vpe, T(2), with(SpecularModel::blinnHalfway)), 0.8, relTol<T>());
    checkNear(specularTerm(n, vp, vpe, T(2), with(SpecularModel::phongReflection)), 0.36, relTol<T>());
    // Both agree (= 1) when light, normal and eye line up.
    checkNear(specularTerm(n, vpe, vpe, T(2), with(SpecularModel::phongReflection)), 1.0, relTol<T>());
}

// ---- profiles ---------------------------------------------------------------------------------

TEST_CASE("reference.policy.profiles.every_listed_name_exists", "[unit]") {
    const std::vector<std::string> kNames{"spec", "mesa-llvmpipe", "mesa-softpipe", "mesa-softpipe-fbo",
                                          "zink-lavapipe", "zink-swiftshader"};
    CHECK(Policy::profileNames() == kNames);
    for (const std::string& name : kNames) {
        CAPTURE(name);
        const std::optional<Policy> p = Policy::profile(name);
        REQUIRE(p.has_value());
        CHECK(p->name == name);
    }
}

TEST_CASE("reference.policy.profiles.unknown_name_is_nullopt", "[unit]") {
    for (const char* name : {"", "mesa", "llvmpipe", "Spec", "mesa-llvmpipe ", "mesa_softpipe", "angle"}) {
        CAPTURE(name);
        CHECK_FALSE(Policy::profile(name).has_value());
    }
}

TEST_CASE("reference.policy.profiles.differ_where_gl_facts_says", "[unit]") {
    const Policy spec = *Policy::profile("spec");
    const Policy llvm = *Policy::profile("mesa-llvmpipe");
    const Policy soft = *Policy::profile("mesa-softpipe");
    // The spec profile is the default Policy: the spec's ≥ boundary, no clamp.
    CHECK(spec.spotBoundary == SpotBoundary::inclusive);
    CHECK_FALSE(spec.clampSpotCosToZero);
    for (const Policy* mesa : {&llvm, &soft}) {
        CAPTURE(mesa->name);
        // GL-FACTS, Mesa lighting item 1: strict boundary, cos(cutoff) clamped to ≥ 0.
        CHECK(mesa->spotBoundary == SpotBoundary::strict);
        CHECK(mesa->clampSpotCosToZero);
        // Item 2: spot applies to directional lights, as in the spec.
        CHECK(mesa->spotOnDirectional);
        // Item 5: shininess 0 on both faces takes the fast path, specular = 1 where n·VP > 0.
        CHECK(mesa->zeroPowZero == ZeroPowZero::one);
        CHECK(mesa->specularModel == SpecularModel::blinnHalfway);
        // Draw module pipeline: quads (v0,v1,v3),(v1,v2,v3) whenever clipping is in play;
        // polygons a fan from v0.
        CHECK(mesa->quadSplitWhenClipping == QuadSplit::mesa);
        CHECK(mesa->polygonMode == PolygonMode::fanFromV0);
    }
    // Measured against the running drivers (conformance scenes shading/quads_smooth,
    // shading/gouraud_perspective; GL_SUBPIXEL_BITS; the fill-convention probe): llvmpipe's fast
    // path splits unclipped quads as a fan and snaps to 8 bits; softpipe always takes the draw
    // pipeline's split, snaps to 4 bits, and — unlike GL-FACTS.md's reading of the source —
    // interpolates colours perspective-correctly.
    CHECK(llvm.quadSplit == QuadSplit::fan);
    CHECK(soft.quadSplit == QuadSplit::mesa);
    CHECK(llvm.subpixelBits == 8);
    CHECK(soft.subpixelBits == 4);
    CHECK(llvm.fillConvention == FillConvention::bottomLeft);
    CHECK(soft.fillConvention == FillConvention::topRight);
    CHECK(llvm.colorInterpolation == Interpolation::perspective);
    CHECK(soft.colorInterpolation == Interpolation::perspective);
}

TEST_CASE("reference.policy.profiles.spec_lights_the_cone_edge_mesa_does_not", "[unit]") {
    // The profiles drive the equation: a vertex exactly on a cutoff-0 cone's axis (−VP·ŝ = 1 =
    // cos 0) is lit under "spec" and dark under both Mesa profiles.
    const Light l = spotAtOrigin(0, 1);
    const glm::dvec3 onAxis(0, 0, -2);
    CHECK(spotAt<double>(l, onAxis, *Policy::profile("spec")) == 1.0);
    CHECK(spotAt<double>(l, onAxis, *Policy::profile("mesa-llvmpipe")) == 0.0);
    CHECK(spotAt<double>(l, onAxis, *Policy::profile("mesa-softpipe")) == 0.0);
}
