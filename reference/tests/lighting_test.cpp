// Each term of the GL 2.1 §2.14.1 lighting equation in isolation, against values derived by hand.
// Every scene starts black (lighting_test_support.h) and switches on only the term under test;
// colours differ per channel so that a wrong factor shows as a wrong channel.
#include "glint/reference/lighting.h"
#include "lighting_test_support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace glint;
using namespace glint::test;

// ---- emission and ambient ---------------------------------------------------------------------

TEMPLATE_TEST_CASE("reference.lighting.emission.alone", "[unit]", float, double) {
    using T = TestType;
    // Only e_cm is non-zero; light 0 keeps its white diffuse and specular, which a black material
    // turns into nothing. Expected: c = e_cm, alpha from d_cm (1), not e_cm's 0.4.
    Material m = blackMaterial();
    m.emission = Color(0.3, 0.6, 0.9, 0.4);
    const std::vector<Light> lights{Light::defaults(0)};
    const glm::dvec4 kExpected(0.3, 0.6, 0.9, 1.0);
    checkColor(lit<T>(v3<T>(0, 0, 0), v3<T>(0, 0, 1), m, darkModel(), lights).primary, kExpected, relTol<T>());
    checkColor(lit<T>(v3<T>(0, 0, 0), v3<T>(0, 0, 1), m, darkModel(), {}).primary, kExpected, relTol<T>());
}

TEMPLATE_TEST_CASE("reference.lighting.ambient.global_is_acm_times_acs", "[unit]", float, double) {
    using T = TestType;
    // a_cm·a_cs = (0.5, 0.25, 1)·(0.4, 0.8, 0.2) = (0.2, 0.2, 0.2). Either factor alone would give
    // an unequal triple, so the product is recognisable.
    Material m = blackMaterial();
    m.ambient = Color(0.5, 0.25, 1.0, 1.0);
    LightModel lm = darkModel();
    lm.ambient = Color(0.4, 0.8, 0.2, 1.0);
    const glm::dvec4 kExpected(0.2, 0.2, 0.2, 1.0);
    checkColor(lit<T>(v3<T>(1, 2, 3), v3<T>(0, 1, 0), m, lm, {}).primary, kExpected, relTol<T>());
}

TEMPLATE_TEST_CASE("reference.lighting.ambient.light_ambient_ignores_the_normal", "[unit]", float, double) {
    using T = TestType;
    // a_cm·a_cli = (0.5, 1, 0.25)·(0.6, 0.4, 0.2) = (0.3, 0.4, 0.05), whether the light is in
    // front of the surface or behind it: the ambient term has no n ⊙ VP factor.
    Material m = blackMaterial();
    m.ambient = Color(0.5, 1.0, 0.25, 1.0);
    const glm::dvec4 kExpected(0.3, 0.4, 0.05, 1.0);
    for (const glm::dvec3 towards : {glm::dvec3(0, 0, 1), glm::dvec3(0, 0, -1), glm::dvec3(1, 0, 0)}) {
        Light l = directionalLight(towards);
        l.ambient = Color(0.6, 0.4, 0.2, 1.0);
        CAPTURE(towards.x, towards.y, towards.z);
        checkColor(lit<T>(v3<T>(0, 0, 0), v3<T>(0, 0, 1), m, darkModel(), {l}).primary, kExpected, relTol<T>());
    }
}

TEMPLATE_TEST_CASE("reference.lighting.ambient.light_ambient_is_attenuated", "[unit]", float, double) {
    using T = TestType;
    // The att_i·spot_i bracket includes a_cm·a_cli. Light at (0,0,−2), vertex at the origin:
    // d = 2, k = (0, 1, 0) → att = 1/2; (0.3, 0.4, 0.05)/2 = (0.15, 0.2, 0.025).
    Material m = blackMaterial();
    m.ambient = Color(0.5, 1.0, 0.25, 1.0);
    Light l = positionalLight({0, 0, -2});
    l.ambient = Color(0.6, 0.4, 0.2, 1.0);
    l.attenuation = Attenuation(0, 1, 0);
    const glm::dvec4 kExpected(0.15, 0.2, 0.025, 1.0);
    checkColor(lit<T>(v3<T>(0, 0, 0), v3<T>(0, 0, 1), m, darkModel(), {l}).primary, kExpected, relTol<T>());
}

// ---- diffuse ----------------------------------------------------------------------------------

TEMPLATE_TEST_CASE("reference.lighting.diffuse.lambert_cosine", "[unit]", float, double) {
    using T = TestType;
    // n = (0,0,1); directional light towards (sin θ, 0, cos θ) given as a 3-4-5 triangle so the
    // cosines are exact decimals: (0,0,1) → 1, (3,0,4) → 4/5, (4,0,3) → 3/5, (1,0,0) → 0 (grazing),
    // and behind: (0,0,−1), (3,0,−4) → n·VP < 0 → 0. d_cm·d_cl = (1, 0.5, 0.25)·(0.5, 1, 1)
    // = (0.5, 0.5, 0.25), so the colour is cos θ·(0.5, 0.5, 0.25).
    Material m = blackMaterial();
    m.diffuse = Color(1.0, 0.5, 0.25, 1.0);
    const glm::dvec3 kDcmDcl(0.5, 0.5, 0.25);
    struct Case { glm::dvec3 towards; double cosTheta; };
    const Case cases[] = {{{0, 0, 1}, 1.0}, {{3, 0, 4}, 0.8}, {{4, 0, 3}, 0.6},
                          {{1, 0, 0}, 0.0}, {{0, 0, -1}, 0.0}, {{3, 0, -4}, 0.0}};
    for (const Case& c : cases) {
        Light l = directionalLight(c.towards);
        l.diffuse = Color(0.5, 1.0, 1.0, 1.0);
        CAPTURE(c.towards.x, c.towards.y, c.towards.z, c.cosTheta);
        checkNear(diffuseTerm(v3<T>(0, 0, 1), vpUnit(l, v3<T>(0, 0, 0))), c.cosTheta, relTol<T>(), 1e-7);
        checkColor(lit<T>(v3<T>(0, 0, 0), v3<T>(0, 0, 1), m, darkModel(), {l}).primary,
                   glm::dvec4(c.cosTheta * kDcmDcl, 1.0), relTol<T>(), 1e-7);
    }
    // A positional light sees VP from the vertex: light (0,4,3) over the origin → VP = (0, 0.8,
    // 0.6), cos θ = 0.6 (d = 5, attenuation default 1).
    Light p = positionalLight({0, 4, 3});
    p.diffuse = Color(0.5, 1.0, 1.0, 1.0);
    checkColor(lit<T>(v3<T>(0, 0, 0), v3<T>(0, 0, 1), m, darkModel(), {p}).primary,
               glm::dvec4(0.6 * kDcmDcl, 1.0), relTol<T>());
}

TEMPLATE_TEST_CASE("reference.lighting.diffuse.behind_is_dark_and_has_no_highlight", "[unit]", float, double) {
    using T = TestType;
    // Light towards (0.6, 0, −0.8): n·VP = −0.8 → diffuse 0, and f_i = 0 removes the specular
    // term although n·ĥ = n·normalize(0.6, 0, 0.2) = 0.2/√0.4 = 0.316 > 0 (infinite viewer).
    // Without f_i the colour would be 0.316·(1,1,1). Expected: black.
    Material m = blackMaterial();
    m.diffuse = Color(1, 1, 1, 1);
    m.specular = Color(1, 1, 1, 1);
    m.shininess = Exponent(1);
    Light l = directionalLight({0.6, 0, -0.8});
    l.diffuse = Color(1, 1, 1, 1);
    l.specular = Color(1, 1, 1, 1);
    const Vec3<T> n = v3<T>(0, 0, 1);
    const Vec3<T> vp = vpUnit(l, v3<T>(0, 0, 0));
    const T nDotH = glm::dot(n, halfVector(vp, vpEye(v3<T>(0, 0, 0), false)));
    CAPTURE(double(nDotH));
    REQUIRE(nDotH > T(0.3));  // the half vector alone would light this vertex
    checkNear(specularTerm(n, vp, vpEye(v3<T>(0, 0, 0), false), T(1), Policy{}), 0.0, 0.0);
    checkColor(lit<T>(v3<T>(0, 0, 0), n, m, darkModel(), {l}).primary, glm::dvec4(0, 0, 0, 1), 0.0);
}

// ---- specular ---------------------------------------------------------------------------------

namespace {
// n = (0,0,1), light overhead (directional (0,0,1)), s_cm = (1, 0.5, 0.25), s_cl white,
// shininess 2, nothing else lit. The vertex (3,0,−4) is off the eye's axis.
Material specularMaterial() {
    Material m = blackMaterial();
    m.specular = Color(1.0, 0.5, 0.25, 1.0);
    m.shininess = Exponent(2);
    return m;
}
Light whiteSpecular(glm::dvec3 towards) {
    Light l = directionalLight(towards);
    l.specular = Color(1, 1, 1, 1);
    return l;
}
}  // namespace

TEMPLATE_TEST_CASE("reference.lighting.specular.infinite_and_local_viewer_differ", "[unit]", float, double) {
    using T = TestType;
    // Vertex V = (3,0,−4), n = (0,0,1), VP = (0,0,1).
    // Infinite viewer: VP_e = (0,0,1), ĥ = (0,0,1), (n·ĥ)² = 1 → s_cm = (1, 0.5, 0.25).
    // Local viewer: VP_e = −V/‖V‖ = (−0.6, 0, 0.8); VP + VP_e = (−0.6, 0, 1.8), ‖·‖ = √3.6 = 0.6√10,
    // ĥ = (−1, 0, 3)/√10, n·ĥ = 3/√10, (n·ĥ)² = 9/10 → 0.9·(1, 0.5, 0.25) = (0.9, 0.45, 0.225).
    const glm::dvec4 kInfinite(1.0, 0.5, 0.25, 1.0);
    const glm::dvec4 kLocal(0.9, 0.45, 0.225, 1.0);
    const Vec3<T> vertex = v3<T>(3, 0, -4);
    const Vec3<T> h = halfVector(v3<T>(0, 0, 1), vpEye(vertex, true));
    checkNear(h.x, -1 / std::sqrt(10.0), relTol<T>());
    checkNear(h.y, 0.0, 0.0, 1e-7);
    checkNear(h.z, 3 / std::sqrt(10.0), relTol<T>());

    LightModel lm = darkModel();
    const std::vector<Light> lights{whiteSpecular({0, 0, 1})};
    checkColor(lit<T>(vertex, v3<T>(0, 0, 1), specularMaterial(), lm, lights).primary, kInfinite, relTol<T>());
    lm.localViewer = true;
    checkColor(lit<T>(vertex, v3<T>(0, 0, 1), specularMaterial(), lm, lights).primary, kLocal, relTol<T>());
}

TEMPLATE_TEST_CASE("reference.lighting.specular.phong_reflection_differs_from_blinn", "[unit]", float, double) {
    using T = TestType;
    // Same vertex and light, local viewer, VP_e = (−0.6, 0, 0.8).
    // Phong: r = 2(n·VP)n − VP = (0,0,2) − (0,0,1) = (0,0,1); (r·VP_e)² = 0.8² = 0.64.
    // Blinn (above): 0.9. The angle between r and VP_e is twice that between n and ĥ
    // (cos 36.87° = 0.8 vs cos 18.43° = 3/√10), hence the different values.
    Policy phong;
    phong.specularModel = SpecularModel::phongReflection;
    LightModel lm = darkModel();
    lm.localViewer = true;
    const std::vector<Light> overhead{whiteSpecular({0, 0, 1})};
    const Vec3<T> vertex = v3<T>(3, 0, -4);
    checkColor(lit<T>(vertex, v3<T>(0, 0, 1), specularMaterial(), lm, overhead, phong).primary,
               glm::dvec4(0.64, 0.32, 0.16, 1.0), relTol<T>());
    checkColor(lit<T>(vertex, v3<T>(0, 0, 1), specularMaterial(), lm, overhead).primary,
               glm::dvec4(0.9, 0.45, 0.225, 1.0), relTol<T>());

    // Mirror image, infinite viewer: light towards (3,0,4)/5 = (0.6, 0, 0.8), VP_e = (0,0,1).
    // Blinn: ĥ = normalize(0.6, 0, 1.8) = (1,0,3)/√10 → 0.9.  Phong: r = (0,0,1.6) − (0.6,0,0.8)
    // = (−0.6, 0, 0.8), r·VP_e = 0.8 → 0.64.
    const std::vector<Light> oblique{whiteSpecular({3, 0, 4})};
    checkColor(lit<T>(v3<T>(0, 0, 0), v3<T>(0, 0, 1), specularMaterial(), darkModel(), oblique, phong).primary,
               glm::dvec4(0.64, 0.32, 0.16, 1.0), relTol<T>());
    checkColor(lit<T>(v3<T>(0, 0, 0), v3<T>(0, 0, 1), specularMaterial(), darkModel(), oblique).primary,
               glm::dvec4(0.9, 0.45, 0.225, 1.0), relTol<T>());
}

TEMPLATE_TEST_CASE("reference.lighting.specular.non_unit_normal_follows_the_equation", "[unit]", float, double) {
    using T = TestType;
    // GL_NORMALIZE off under glScale(0.5) leaves ‖n‖ = 2. The spec's terms take n as it is:
    // n = (0,0,2), VP = ĥ = (0,0,1) (infinite viewer): n ⊙ VP = 2, (n ⊙ ĥ)³ = 8.
    // d_cm·d_cl = (0.25,0,0) → red 0.5; s_cm·s_cl = (0,0.1,0) → green 0.8 (a base clamped to 1
    // would give 0.1). Mesa's LIT computes the same unclamped power.
    Material m = blackMaterial();
    m.diffuse = Color(0.25, 0, 0, 1);
    m.specular = Color(0, 0.1, 0, 1);
    m.shininess = Exponent(3);
    Light l = directionalLight({0, 0, 1});
    l.diffuse = Color(1, 1, 1, 1);
    l.specular = Color(1, 1, 1, 1);
    checkColor(lit<T>(v3<T>(0, 0, 0), v3<T>(0, 0, 2), m, darkModel(), {l}).primary,
               glm::dvec4(0.5, 0.8, 0.0, 1.0), relTol<T>());
}

// ---- attenuation ------------------------------------------------------------------------------

TEMPLATE_TEST_CASE("reference.lighting.attenuation.uses_distance_not_its_square", "[unit]", float, double) {
    using T = TestType;
    // Vertex at the origin, light at (1,2,2): d = √(1+4+4) = 3. k = (1, 0.5, 0.25):
    //   1/(1 + 0.5·3 + 0.25·9) = 1/4.75 = 0.2105263…
    // With d² in place of d it would be 1/(1 + 0.5·9 + 0.25·81) = 1/25.75 = 0.0388…
    // The homogeneous position (2,4,4,2) is the same point.
    constexpr double kAtt = 1.0 / 4.75;
    constexpr double kAttIfSquared = 1.0 / 25.75;
    for (const glm::dvec4 position : {glm::dvec4(1, 2, 2, 1), glm::dvec4(2, 4, 4, 2)}) {
        Light l = blackLight();
        l.positionEye = position;
        l.attenuation = Attenuation(1, 0.5, 0.25);
        l.ambient = Color(1, 1, 1, 1);
        const T att = attenuation(l, v3<T>(0, 0, 0));
        CAPTURE(position.w, double(att), kAttIfSquared);
        checkNear(att, kAtt, relTol<T>());
        // Through the equation: an ambient-only light, a_cm = (1, 0.5, 0.25).
        Material m = blackMaterial();
        m.ambient = Color(1, 0.5, 0.25, 1);
        checkColor(lit<T>(v3<T>(0, 0, 0), v3<T>(0, 0, 1), m, darkModel(), {l}).primary,
                   glm::dvec4(kAtt, 0.5 * kAtt, 0.25 * kAtt, 1.0), relTol<T>());
    }
}

TEMPLATE_TEST_CASE("reference.lighting.attenuation.each_coefficient_alone", "[unit]", float, double) {
    using T = TestType;
    // d = 3 as above: k0 = 2 → 1/2; k1 = 1 → 1/3; k2 = 1 → 1/9.
    struct Case { double k0, k1, k2, expected; };
    const Case cases[] = {{2, 0, 0, 0.5}, {0, 1, 0, 1.0 / 3.0}, {0, 0, 1, 1.0 / 9.0}};
    for (const Case& c : cases) {
        Light l = positionalLight({1, 2, 2});
        l.attenuation = Attenuation(c.k0, c.k1, c.k2);
        CAPTURE(c.k0, c.k1, c.k2);
        checkNear(attenuation(l, v3<T>(0, 0, 0)), c.expected, relTol<T>());
    }
}

TEMPLATE_TEST_CASE("reference.lighting.attenuation.directional_light_is_not_attenuated", "[unit]", float, double) {
    using T = TestType;
    // w = 0: att = 1 whatever k and however far the "position" vector reaches.
    Light l = directionalLight({10, 20, 20});
    l.attenuation = Attenuation(0, 3, 4);
    checkNear(attenuation(l, v3<T>(5, -7, 9)), 1.0, 0.0);
    l.ambient = Color(0.5, 0.25, 0.125, 1);
    Material m = blackMaterial();
    m.ambient = Color(1, 1, 1, 1);
    checkColor(lit<T>(v3<T>(5, -7, 9), v3<T>(0, 0, 1), m, darkModel(), {l}).primary,
               glm::dvec4(0.5, 0.25, 0.125, 1.0), relTol<T>());
}

// ---- spotlights -------------------------------------------------------------------------------

namespace {
// A spotlight at the origin pointing down −z with white ambient only, on a white-ambient
// material: the colour is att·spot = spot (attenuation default).
Light ambientSpot(double cutoff, double exponent) {
    Light l = positionalLight({0, 0, 0});
    l.ambient = Color(1, 1, 1, 1);
    l.spotDirectionEye = {0, 0, -1};
    l.spotCutoff = SpotCutoff(cutoff);
    l.spotExponent = Exponent(exponent);
    return l;
}
Material whiteAmbient() {
    Material m = blackMaterial();
    m.ambient = Color(1, 1, 1, 1);
    return m;
}
template <class T> double spotColor(const Light& l, const Vec3<T>& vertex, const Policy& policy = Policy{}) {
    return double(lit<T>(vertex, v3<T>(0, 0, 1), whiteAmbient(), darkModel(), {l}, policy).primary.r);
}
}  // namespace

TEMPLATE_TEST_CASE("reference.lighting.spot.inside_and_outside_the_cone", "[unit]", float, double) {
    using T = TestType;
    // cutoff 45° (cos = 0.7071), exponent 1; −VP·ŝ is the cosine of the angle off the axis:
    //   (0,0,−2): 1 → spot 1;  (3,0,−4): 4/5 = 0.8 > 0.7071 → spot 0.8 (36.87° inside);
    //   (4,0,−3): 3/5 = 0.6 < 0.7071 → 0 (53.13° outside);  (0,0,2): behind the light → 0.
    const Light l = ambientSpot(45, 1);
    checkNear(spotColor<T>(l, v3<T>(0, 0, -2)), 1.0, relTol<T>());
    checkNear(spotColor<T>(l, v3<T>(3, 0, -4)), 0.8, relTol<T>());
    checkNear(spotColor<T>(l, v3<T>(4, 0, -3)), 0.0, 0.0);
    checkNear(spotColor<T>(l, v3<T>(0, 0, 2)), 0.0, 0.0);
}

TEMPLATE_TEST_CASE("reference.lighting.spot.exponent_powers_the_cosine", "[unit]", float, double) {
    using T = TestType;
    // At (3,0,−4), −VP·ŝ = 0.8: 0.8^0 = 1, 0.8^1 = 0.8, 0.8^2 = 0.64, 0.8^10 = 0.1073741824,
    // 0.8^128 = 3.9402006196394479e−13.
    struct Case { double exponent, expected; };
    const Case cases[] = {{0, 1.0}, {1, 0.8}, {2, 0.64}, {10, 0.1073741824}, {128, 3.9402006196394479e-13}};
    for (const Case& c : cases) {
        CAPTURE(c.exponent);
        checkNear(spotColor<T>(ambientSpot(45, c.exponent), v3<T>(3, 0, -4)), c.expected, powTol<T>(c.exponent));
    }
}

TEMPLATE_TEST_CASE("reference.lighting.spot.cutoff_180_is_omnidirectional", "[unit]", float, double) {
    using T = TestType;
    // cutoff 180 → spot = 1 everywhere, the exponent unused: behind the spot direction, beside it.
    const Light l = ambientSpot(180, 50);
    checkNear(spotColor<T>(l, v3<T>(0, 0, 2)), 1.0, 0.0);
    checkNear(spotColor<T>(l, v3<T>(4, 0, -3)), 1.0, 0.0);
}

TEMPLATE_TEST_CASE("reference.lighting.spot.applies_to_directional_light", "[unit]", float, double) {
    using T = TestType;
    // The spec's spot_i has no w = 0 exception: VP = (0,0,1) so −VP = (0,0,−1).
    //   ŝ = (0.6, 0, −0.8): −VP·ŝ = 0.8 > cos 45° → 0.8² = 0.64.
    //   ŝ = (0.8, 0, −0.6): 0.6 < cos 45° → 0.
    Light l = directionalLight({0, 0, 1});
    l.ambient = Color(1, 1, 1, 1);
    l.spotCutoff = SpotCutoff(45);
    l.spotExponent = Exponent(2);
    l.spotDirectionEye = {0.6, 0, -0.8};
    checkNear(spotColor<T>(l, v3<T>(5, 5, 5)), 0.64, relTol<T>());
    l.spotDirectionEye = {0.8, 0, -0.6};
    checkNear(spotColor<T>(l, v3<T>(5, 5, 5)), 0.0, 0.0);
}

// ---- several lights ---------------------------------------------------------------------------

TEMPLATE_TEST_CASE("reference.lighting.lights.contributions_sum", "[unit]", float, double) {
    using T = TestType;
    // a_cm = d_cm = (1,1,1), n = (0,0,1), vertex at the origin.
    //   A: directional (0,0,1), d_cl = (0.5,0,0)          → (0.5, 0, 0)
    //   B: directional (3,0,4)/5, d_cl = (0,0.5,0), cos 0.8 → (0, 0.4, 0)
    //   C: at (0,0,2), k2 = 1 → att 1/4; a_cl = (0,0,0.4), d_cl = (0,0,0.8), cos 1
    //      → (0.4 + 0.8)/4 = 0.3 in blue
    // Sum (0.5, 0.4, 0.3), in any order.
    Material m = blackMaterial();
    m.ambient = Color(1, 1, 1, 1);
    m.diffuse = Color(1, 1, 1, 1);
    Light a = directionalLight({0, 0, 1});
    a.diffuse = Color(0.5, 0, 0, 1);
    Light b = directionalLight({3, 0, 4});
    b.diffuse = Color(0, 0.5, 0, 1);
    Light c = positionalLight({0, 0, 2});
    c.ambient = Color(0, 0, 0.4, 1);
    c.diffuse = Color(0, 0, 0.8, 1);
    c.attenuation = Attenuation(0, 0, 1);
    const Vec3<T> o = v3<T>(0, 0, 0), n = v3<T>(0, 0, 1);
    const glm::dvec4 kSum(0.5, 0.4, 0.3, 1.0);
    checkColor(lit<T>(o, n, m, darkModel(), {a, b, c}).primary, kSum, relTol<T>());
    checkColor(lit<T>(o, n, m, darkModel(), {c, a, b}).primary, kSum, relTol<T>());
    checkColor(lit<T>(o, n, m, darkModel(), {c}).primary, glm::dvec4(0, 0, 0.3, 1), relTol<T>());
}

TEMPLATE_TEST_CASE("reference.lighting.lights.eight_lights_saturate_after_clamp", "[unit]", float, double) {
    using T = TestType;
    // Eight overhead lights, each d_cl = (0.25, 0.125, 0.0625), on d_cm = 1: unclamped sum
    // 8·(0.25, 0.125, 0.0625) = (2, 1, 0.5); CLAMP_VERTEX_COLOR gives (1, 1, 0.5).
    Material m = blackMaterial();
    m.diffuse = Color(1, 1, 1, 1);
    Light l = directionalLight({0, 0, 1});
    l.diffuse = Color(0.25, 0.125, 0.0625, 1);
    const std::vector<Light> lights(8, l);
    const Vec3<T> o = v3<T>(0, 0, 0), n = v3<T>(0, 0, 1);
    checkColor(lit<T>(o, n, m, darkModel(), lights).primary, glm::dvec4(2, 1, 0.5, 1), relTol<T>());
    const LitColor<T> c = lightVertex<T>(o, n, m, darkModel(), lights, Policy{});
    checkColor(c.primary, glm::dvec4(1, 1, 0.5, 1), relTol<T>());
    checkColor(c.secondary, glm::dvec4(0, 0, 0, 0), 0.0);
}

// ---- colour control, alpha --------------------------------------------------------------------

TEMPLATE_TEST_CASE("reference.lighting.separate_specular.splits_and_sums", "[unit]", float, double) {
    using T = TestType;
    // Overhead light, infinite viewer: n ⊙ VP = n ⊙ ĥ = 1, so diffuse = d_cm = (0.6, 0.3, 0.1) and
    // specular = s_cm = (0.7, 0.2, 0.1) (any shininess).
    //   SINGLE_COLOR:      primary (1.3, 0.5, 0.2, 1), secondary 0.
    //   SEPARATE_SPECULAR: primary (0.6, 0.3, 0.1, 1), secondary (0.7, 0.2, 0.1, 0) — alpha 0.
    //   colorSum = clamp(primary + secondary) = (1, 0.5, 0.2, 1).
    Material m = blackMaterial();
    m.diffuse = Color(0.6, 0.3, 0.1, 1);
    m.specular = Color(0.7, 0.2, 0.1, 1);
    m.shininess = Exponent(10);
    Light l = directionalLight({0, 0, 1});
    l.diffuse = Color(1, 1, 1, 1);
    l.specular = Color(1, 1, 1, 1);
    const Vec3<T> o = v3<T>(0, 0, 0), n = v3<T>(0, 0, 1);
    LightModel lm = darkModel();
    LitColor<T> single = lit<T>(o, n, m, lm, {l});
    checkColor(single.primary, glm::dvec4(1.3, 0.5, 0.2, 1), relTol<T>());
    checkColor(single.secondary, glm::dvec4(0, 0, 0, 0), 0.0);

    lm.colorControl = ColorControl::separateSpecular;
    const LitColor<T> separate = lit<T>(o, n, m, lm, {l});
    checkColor(separate.primary, glm::dvec4(0.6, 0.3, 0.1, 1), relTol<T>());
    checkColor(separate.secondary, glm::dvec4(0.7, 0.2, 0.1, 0), relTol<T>());
    const LitColor<T> clamped = lightVertex<T>(o, n, m, lm, std::span<const Light>(&l, 1), Policy{});
    checkColor(colorSum(clamped), glm::dvec4(1.0, 0.5, 0.2, 1), relTol<T>());
}

TEMPLATE_TEST_CASE("reference.lighting.alpha.is_the_diffuse_alpha", "[unit]", float, double) {
    using T = TestType;
    // Every alpha differs: a_cm 0.9, d_cm 0.3, s_cm 0.5, e_cm 0.7, lights 0.2, a_cs 0.6. The lit
    // alpha is d_cm's 0.3 (§2.14.1), in both colour-control modes; the secondary's is 0.
    Material m;
    m.ambient.a = 0.9;
    m.diffuse.a = 0.3;
    m.specular = Color(1, 1, 1, 0.5);
    m.emission.a = 0.7;
    Light l = Light::defaults(0);
    l.ambient.a = l.diffuse.a = l.specular.a = 0.2;
    LightModel lm;
    lm.ambient.a = 0.6;
    const Vec3<T> o = v3<T>(0, 0, 0), n = v3<T>(0, 0, 1);
    checkNear(lit<T>(o, n, m, lm, {l}).primary.a, 0.3, relTol<T>());
    checkNear(lit<T>(o, n, m, lm, {}).primary.a, 0.3, relTol<T>());
    lm.colorControl = ColorControl::separateSpecular;
    checkNear(lit<T>(o, n, m, lm, {l}).primary.a, 0.3, relTol<T>());
    checkNear(lit<T>(o, n, m, lm, {l}).secondary.a, 0.0, 0.0);
}

TEMPLATE_TEST_CASE("reference.lighting.color_material.each_mode_replaces_its_property", "[unit]", float, double) {
    using T = TestType;
    // GL's default material (a 0.2, d 0.8, s 0, e 0) under one overhead light with a_cl = 0.1,
    // d_cl = 0.5, s_cl = 0.25, global ambient 0.2, infinite viewer (n ⊙ VP = n ⊙ ĥ = 1):
    //   c = e + (0.2 + 0.1)·a + 0.5·d + 0.25·s
    // Disabled: 0.3·0.2 + 0.5·0.8 = 0.46 (grey), alpha 1. Current colour k = (0.4, 0.2, 0.1, 0.5):
    //   emission:   0.46 + k         = (0.86, 0.66, 0.56),   alpha 1
    //   ambient:    0.3·k + 0.4      = (0.52, 0.46, 0.43),   alpha 1
    //   diffuse:    0.06 + 0.5·k     = (0.26, 0.16, 0.11),   alpha 0.5 (d_cm's)
    //   specular:   0.46 + 0.25·k    = (0.56, 0.51, 0.485),  alpha 1
    //   amb+diff:   0.3·k + 0.5·k    = (0.32, 0.16, 0.08),   alpha 0.5
    Material m;
    m.shininess = Exponent(5);
    Light l = directionalLight({0, 0, 1});
    l.ambient = Color(0.1, 0.1, 0.1, 1);
    l.diffuse = Color(0.5, 0.5, 0.5, 1);
    l.specular = Color(0.25, 0.25, 0.25, 1);
    const LightModel lm;
    const Color k(0.4, 0.2, 0.1, 0.5);
    const Vec3<T> o = v3<T>(0, 0, 0), n = v3<T>(0, 0, 1);
    auto litWith = [&](const ColorMaterial& cm, Face face) {
        return lit<T>(o, n, applyColorMaterial(m, cm, face, k), lm, {l}).primary;
    };
    struct Case { ColorMaterialMode mode; glm::dvec4 expected; };
    const Case cases[] = {
        {ColorMaterialMode::emission, {0.86, 0.66, 0.56, 1.0}},
        {ColorMaterialMode::ambient, {0.52, 0.46, 0.43, 1.0}},
        {ColorMaterialMode::diffuse, {0.26, 0.16, 0.11, 0.5}},
        {ColorMaterialMode::specular, {0.56, 0.51, 0.485, 1.0}},
        {ColorMaterialMode::ambientAndDiffuse, {0.32, 0.16, 0.08, 0.5}},
    };
    const glm::dvec4 kUntracked(0.46, 0.46, 0.46, 1.0);
    for (const Case& c : cases) {
        CAPTURE(toString(c.mode));
        ColorMaterial cm;
        cm.mode = c.mode;
        checkColor(litWith(cm, Face::front), kUntracked, relTol<T>());  // disabled
        cm.enabled = true;
        checkColor(litWith(cm, Face::front), c.expected, relTol<T>());
        checkColor(litWith(cm, Face::back), c.expected, relTol<T>());  // FRONT_AND_BACK
        cm.face = Face::front;
        checkColor(litWith(cm, Face::back), kUntracked, relTol<T>());
        cm.face = Face::back;
        checkColor(litWith(cm, Face::back), c.expected, relTol<T>());
        checkColor(litWith(cm, Face::front), kUntracked, relTol<T>());
    }
}

TEMPLATE_TEST_CASE("reference.lighting.two_sided.back_uses_back_material_and_negated_normal", "[unit]", float, double) {
    using T = TestType;
    // A light behind the surface (towards (0,0,−1)), n = (0,0,1). Front: n·VP = −1 → black.
    // Back: material d = (0,0,1,0.5) with −n: (−n)·VP = 1 → (0,0,1), alpha 0.5 from the back d_cm.
    Material front = blackMaterial();
    front.diffuse = Color(1, 0, 0, 1);
    Material back = blackMaterial();
    back.diffuse = Color(0, 0, 1, 0.5);
    Light l = directionalLight({0, 0, -1});
    l.diffuse = Color(1, 1, 1, 1);
    LightModel lm = darkModel();
    lm.twoSide = true;
    const Vec3<T> o = v3<T>(0, 0, 0), n = v3<T>(0, 0, 1);
    checkColor(lit<T>(o, n, front, lm, {l}).primary, glm::dvec4(0, 0, 0, 1), 0.0);
    checkColor(lit<T>(o, -n, back, lm, {l}).primary, glm::dvec4(0, 0, 1, 0.5), relTol<T>());
}

// ---- the classic lecture example --------------------------------------------------------------
//
// Light 0: a = (1,0,0,1), d = (1,0,0,1), s = (1,1,1,1), position (1,2,1,1), no attenuation or
// spot. Material: a = d = (0.1,0.25,0,1), s = (1,0,1,1), e = (0,0.8,0,1), shininess 100. Global
// ambient (0.2,0.2,0.2,1). Constant part, the same at every vertex:
//   e + a_cm·a_cs + a_cm·a_cl = (0,0.8,0) + (0.02,0.05,0) + (0.1,0,0) = (0.12, 0.85, 0)
// Diffuse adds (n·VP)·(0.1,0,0) (only red: d_cl is red); specular adds spec·(1,0,1).

namespace {
Light lectureLight() {
    Light l = Light::defaults(0);
    l.ambient = Color(1, 0, 0, 1);
    l.diffuse = Color(1, 0, 0, 1);
    l.specular = Color(1, 1, 1, 1);
    l.positionEye = {1, 2, 1, 1};
    return l;
}
Material lectureMaterial() {
    Material m;
    m.ambient = m.diffuse = Color(0.1, 0.25, 0, 1);
    m.specular = Color(1, 0, 1, 1);
    m.emission = Color(0, 0.8, 0, 1);
    m.shininess = Exponent(100);
    return m;
}
}  // namespace

TEMPLATE_TEST_CASE("reference.lighting.lecture_example.origin_infinite_viewer", "[unit]", float, double) {
    using T = TestType;
    // V = 0, n = (0,0,1): VP = (1,2,1)/√6, n·VP = 1/√6 = 0.40824829046386302.
    // ĥ = normalize(VP + (0,0,1)); n·ĥ = cos(θ/2) with cos θ = 1/√6:
    //   n·ĥ = √((1 + 1/√6)/2) = 0.83912105517138080, (n·ĥ)^100 = 2.4124696126775788e−8.
    // red  = 0.12 + 0.1/√6 + 2.41e−8 = 0.16082485317108243
    // green = 0.85; blue = 2.4124696126775788e−8 (specular only, so it carries pow's 100× error).
    constexpr double kSpec = 2.4124696126775788e-8;
    constexpr double kRed = 0.16082485317108243;
    const LitColor<T> c = lit<T>(v3<T>(0, 0, 0), v3<T>(0, 0, 1), lectureMaterial(), LightModel{}, {lectureLight()});
    checkNear(c.primary.r, kRed, relTol<T>());
    checkNear(c.primary.g, 0.85, relTol<T>());
    checkNear(c.primary.b, kSpec, powTol<T>(100));
    checkNear(c.primary.a, 1.0, 0.0);
}

TEMPLATE_TEST_CASE("reference.lighting.lecture_example.highlight_peak", "[unit]", float, double) {
    using T = TestType;
    // V = 0 with n = ĥ = normalize(VP + (0,0,1)) = (1, 2, 1+√6)/√(12 + 2√6)
    //   = (0.24325947248486275, 0.48651894496972550, 0.83912105517138080):
    // n·ĥ = 1 → spec 1; n·VP = cos(θ/2) = 0.83912105517138080 (as n·ĥ above).
    // Unclamped: red 0.12 + 0.083912105517138080 + 1 = 1.2039121055171381, green 0.85, blue 1.
    // Clamped (1, 0.85, 1); SEPARATE_SPECULAR: primary (0.20391210551713808, 0.85, 0),
    // secondary (1, 0, 1, 0).
    const Vec3<T> n = v3<T>(0.24325947248486275, 0.48651894496972550, 0.83912105517138080);
    const Vec3<T> o = v3<T>(0, 0, 0);
    const std::vector<Light> lights{lectureLight()};
    // Near the peak pow's relative error is 100× that of n·ĥ, and it lands on every channel the
    // specular term reaches: an absolute allowance of powTol(100) there.
    LightModel lm;
    const LitColor<T> c = lit<T>(o, n, lectureMaterial(), lm, lights);
    checkColor(c.primary, glm::dvec4(1.2039121055171381, 0.85, 1.0, 1.0), relTol<T>(), powTol<T>(100));
    checkColor(lightVertex<T>(o, n, lectureMaterial(), lm, lights, Policy{}).primary,
               glm::dvec4(1.0, 0.85, 1.0, 1.0), relTol<T>(), powTol<T>(100));
    lm.colorControl = ColorControl::separateSpecular;
    const LitColor<T> s = lit<T>(o, n, lectureMaterial(), lm, lights);
    checkColor(s.primary, glm::dvec4(0.20391210551713808, 0.85, 0.0, 1.0), relTol<T>());
    checkColor(s.secondary, glm::dvec4(1.0, 0.0, 1.0, 0.0), powTol<T>(100));
}

TEMPLATE_TEST_CASE("reference.lighting.lecture_example.under_the_light_local_vs_infinite", "[unit]", float, double) {
    using T = TestType;
    // V = (1,2,0), right under the light: VP = (0,0,1), d = 1, n = (0,0,1), n·VP = 1.
    // Infinite viewer: ĥ = (0,0,1), spec 1 → (0.12 + 0.1 + 1, 0.85, 1) = (1.22, 0.85, 1).
    // Local viewer: VP_e = (−1,−2,0)/√5, VP + VP_e = (−1/√5, −2/√5, 1), ‖·‖ = √2, n·ĥ = 1/√2,
    //   (1/√2)^100 = 2^−50 = 8.8817841970012523e−16 → (0.22 + 2^−50, 0.85, 2^−50).
    constexpr double kTwoPowMinus50 = 8.8817841970012523e-16;
    const Vec3<T> v = v3<T>(1, 2, 0), n = v3<T>(0, 0, 1);
    const std::vector<Light> lights{lectureLight()};
    LightModel lm;
    checkColor(lit<T>(v, n, lectureMaterial(), lm, lights).primary, glm::dvec4(1.22, 0.85, 1.0, 1.0), relTol<T>());
    lm.localViewer = true;
    const LitColor<T> c = lit<T>(v, n, lectureMaterial(), lm, lights);
    checkNear(c.primary.r, 0.22 + kTwoPowMinus50, relTol<T>());
    checkNear(c.primary.g, 0.85, relTol<T>());
    checkNear(c.primary.b, kTwoPowMinus50, powTol<T>(100));
}

// ---- singular inputs --------------------------------------------------------------------------

TEMPLATE_TEST_CASE("reference.lighting.singular.vertex_on_the_light_is_finite", "[stability]", float, double) {
    using T = TestType;
    // V = P: no direction to the light (GL's VP is 0/0). The reference takes VP = 0: diffuse and
    // specular vanish and only a_cm·a_cl = (0.5,0,0)·0.5 = (0.25, 0, 0) remains.
    // With k = (0,1,0) the attenuation is GL's 1/0: the red term saturates to 1 after clamping,
    // green and blue stay 0 (not 0·∞ = NaN).
    Material m = blackMaterial();
    m.ambient = Color(0.5, 0, 0, 1);
    m.diffuse = Color(0, 1, 0, 1);
    m.specular = Color(0, 0, 1, 1);
    Light l = positionalLight({1, 1, 1});
    l.ambient = Color(0.5, 0.5, 0.5, 1);
    l.diffuse = l.specular = Color(1, 1, 1, 1);
    const Vec3<T> v = v3<T>(1, 1, 1), n = v3<T>(0, 0, 1);
    checkColor(lit<T>(v, n, m, darkModel(), {l}).primary, glm::dvec4(0.25, 0, 0, 1), relTol<T>());
    l.attenuation = Attenuation(0, 1, 0);
    const LitColor<T> c = lightVertex<T>(v, n, m, darkModel(), std::span<const Light>(&l, 1), Policy{});
    checkColor(c.primary, glm::dvec4(1, 0, 0, 1), 0.0);
}
