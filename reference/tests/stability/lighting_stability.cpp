// Hard cases of the lighting equation (lighting.h): grazing light, a light on or next to the
// vertex, degenerate attenuation, exponents at their extremes, spot boundaries, saturation.
// Oracles are long double evaluations of the same inputs after they are rounded to T (so input
// rounding, which no formula can undo, is not counted against the formula), exact rationals, or
// limits derived in the comments.
#include "stability_support.h"

#include "glint/reference/lighting.h"
#include "glint/reference/policy.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace glint::stability {
namespace {

Light whiteDirectional(glm::dvec3 towardsLight) {
    Light l = Light::defaults(1);
    l.positionEye = glm::dvec4(towardsLight, 0.0);
    l.diffuse = Color(1, 1, 1, 1);
    l.specular = Color(1, 1, 1, 1);
    return l;
}

Material blackMaterial() {
    Material m;
    m.ambient = m.diffuse = m.specular = m.emission = Color(0, 0, 0, 1);
    return m;
}

LightModel darkModel() {
    LightModel lm;
    lm.ambient = Color(0, 0, 0, 1);
    return lm;
}

// A unit normal with no zero component, and a unit tangent orthogonal to it (long double).
const Vec3<long double> kNormal = exactUnit(Vec3<long double>(1, 2, 3));
const Vec3<long double> kTangent = exactUnit(glm::cross(kNormal, Vec3<long double>(0, 0, 1)));

// n ⊙ VP for a directional light at cos angle c from a generic normal. The dot product of two unit
// vectors cancels to c from terms of size ~1: its rounding is absolute, γ₃·Σ|n_k l_k| ≤ 3ε, plus
// the rounding of the light's direction to T (ε/2 per component, ≤ 0.9ε on the dot) and of its
// normalization (3ε relative of the dot). Bound: 8ε absolute. At |c| = 1e-7 < 8ε the float sign of
// n·l is not determined by the input: the float result may be lit slightly (≤ 8ε) at c = −1e-7.
template <class T> double grazingError(long double c) {
    const Vec3<long double> l = c * kNormal + std::sqrt(1 - c * c) * kTangent;
    const Light light = whiteDirectional(glm::dvec3(double(l.x), double(l.y), double(l.z)));
    const Vec3<T> n(T(kNormal.x), T(kNormal.y), T(kNormal.z));
    const Vec3<T> vp = vpUnit(light, Vec3<T>(T(0)));
    const T diffuse = diffuseTerm(n, vp);
    // Oracle: the stored light direction (double) normalized in long double, dotted with the T normal.
    const Vec3<long double> lExact = exactUnit(Vec3<long double>(light.positionEye.x, light.positionEye.y,
                                                                 light.positionEye.z));
    const long double oracle = std::max(glm::dot(wide(n), lExact), 0.0L);
    return double(std::abs(static_cast<long double>(diffuse) - oracle));
}

template <class T> Measure grazing() {
    const double bound = 8 * eps<T>;
    double worst = 0;
    for (long double c : {1e-7L, -1e-7L}) worst = std::max(worst, grazingError<T>(c));
    // Continuity: moving the light by δ = 1e-9 in cos changes n ⊙ VP by at most δ plus twice the
    // rounding bound (the clamp at 0 is 1-Lipschitz).
    for (long double c : {1e-7L, -1e-7L, 0.0L}) {
        const Vec3<long double> l0 = c * kNormal + std::sqrt(1 - c * c) * kTangent;
        const long double c1 = c + 1e-9L;
        const Vec3<long double> l1 = c1 * kNormal + std::sqrt(1 - c1 * c1) * kTangent;
        const Vec3<T> n(T(kNormal.x), T(kNormal.y), T(kNormal.z));
        const T d0 = diffuseTerm(n, vpUnit(whiteDirectional(glm::dvec3(double(l0.x), double(l0.y), double(l0.z))), Vec3<T>(T(0))));
        const T d1 = diffuseTerm(n, vpUnit(whiteDirectional(glm::dvec3(double(l1.x), double(l1.y), double(l1.z))), Vec3<T>(T(0))));
        CAPTURE(double(c), double(d0), double(d1));
        CHECK(std::abs(double(d1) - double(d0)) <= 1e-9 + 2 * bound);
    }
    return {worst, bound};
}

TEST_CASE("stability.lighting.grazing_light_1e-7", "[stability]") {
    record("stability.lighting.grazing_light_1e-7", grazing<float>(), grazing<double>());
}

// n = ẑ, light direction (1, 0, ±t) with t the smallest positive T (one ulp either side of 0).
// safeNormalize divides by the largest component (1, exact) and by √(1 + t²) = 1: VP = (1, 0, ±t)
// exactly, so n ⊙ VP = max(±t, 0) exactly (oracle: t/√(1+t²), which is t in every precision).
// f_i switches the specular on for +t and off for −t: that jump is the spec's own discontinuity.
template <class T> Measure grazingOneUlp() {
    const T t = std::numeric_limits<T>::denorm_min();
    const Vec3<T> n(T(0), T(0), T(1));
    const Vec3<T> vpe(T(0), T(0), T(1));
    double worst = 0;
    for (int sign : {1, -1}) {
        const Light light = whiteDirectional(glm::dvec3(1.0, 0.0, sign * double(t)));
        const Vec3<T> vp = vpUnit(light, Vec3<T>(T(0)));
        const long double oracle = sign > 0 ? static_cast<long double>(t) : 0.0L;
        worst = std::max(worst, double(std::abs(static_cast<long double>(diffuseTerm(n, vp)) - oracle)));
        const T spec = specularTerm(n, vp, vpe, T(1), Policy{});
        // +t: ĥ = normalize((1, 0, 1 + t)) → n·ĥ = 1/√2; −t: f_i = 0.
        CAPTURE(sign, double(spec));
        if (sign > 0) CHECK(std::abs(double(spec) - std::numbers::sqrt2 / 2) <= 4 * eps<T>);
        else CHECK(spec == T(0));
    }
    return {worst, double(t)};
}

TEST_CASE("stability.lighting.grazing_light_one_ulp", "[stability]") {
    record("stability.lighting.grazing_light_one_ulp", grazingOneUlp<float>(), grazingOneUlp<double>());
}

// A positional light exactly on the vertex: VP = (P − V)/‖P − V‖ = 0/0 in GL (Mesa has no guard,
// GL-FACTS item 7, so this case is kept out of scenes/hard: GL's image would be NaN there). The
// defined fallback: VP = 0, so diffuse, specular and spot vanish and only a_cm·a_cl remains; with
// a_cm = 0.25, a_cl = 1, d_cm = 0.5, k = (1,0,0): the colour is exactly 0.25 (oracle, exact).
template <class T> Measure lightAtVertex() {
    const glm::dvec3 v(0.3, -0.2, 0.5);
    Light light = whiteDirectional(glm::dvec3(0));
    light.positionEye = glm::dvec4(v, 1.0);
    light.ambient = Color(1, 1, 1, 1);
    Material m = blackMaterial();
    m.ambient = Color(0.25, 0.25, 0.25, 1);
    m.diffuse = Color(0.5, 0.5, 0.5, 1);
    m.specular = Color(1, 1, 1, 1);
    const std::vector<Light> lights{light};
    const Vec3<T> vEye = vec3Of<T>(v);
    const LitColor<T> c = lightVertex<T>(vEye, Vec3<T>(T(0), T(0), T(1)), m, darkModel(), lights, Policy{});
    // The naive direction is NaN: this is what the guard is for.
    const Vec3<T> naive = naiveNormalize(Vec3<T>(vec4Of<T>(light.positionEye)) - vEye);
    CHECK_FALSE(finite(naive));
    CHECK(finite(c.primary));
    const double err = maxAbsDiff(Vec3<T>(c.primary), Vec3<long double>(0.25L));
    return {err, 0.0};
}

TEST_CASE("stability.lighting.light_at_vertex", "[stability]") {
    record("stability.lighting.light_at_vertex", lightAtVertex<float>(), lightAtVertex<double>());
}

// The light 1e-30 from the vertex (V = 0, P = 1e-30·(1, 2, 2)): ‖P − V‖² = 9e-60 underflows to 0
// in float, so the naive v/√(v·v) is 0/0; safeNormalize scales by the largest component first and
// gets (1, 2, 2)/3. Oracle: the T-rounded P normalized in long double; n = ẑ: n ⊙ VP ≈ 2/3.
// Bound: division by the largest component (ε/2 per component), √ and division (ε each), the
// final product: 4ε absolute. Attenuation (1, 0, 0) stays exactly 1. Mesa normalizes VP as
// v·rsq(v·v) in float with denormals flushed (ffvertex_prog.c), so GL's VP is ∞ there and n·VP NaN
// or ∞: measured and recorded as a verified deviation, scenes/deviations/light_1e-30_from_vertex
// (Policy::normalization = rsqFlushToZero; the case below checks that model too).
template <class T> Measure lightNearVertex() {
    Light light = whiteDirectional(glm::dvec3(0));
    light.positionEye = glm::dvec4(1e-30, 2e-30, 2e-30, 1.0);
    const Vec3<T> vp = vpUnit(light, Vec3<T>(T(0)));
    const Vec3<T> p = Vec3<T>(vec4Of<T>(light.positionEye));
    const Vec3<long double> oracle = exactUnit(wide(p));
    const Vec3<T> naive = naiveNormalize(p);
    INFO("naive VP (" << double(naive.x) << ", " << double(naive.y) << ", " << double(naive.z) << ")");
    if constexpr (sizeof(T) == sizeof(float)) CHECK_FALSE(finite(naive));  // the stable form is needed
    CHECK(attenuation(light, Vec3<T>(T(0))) == T(1));
    const double err = std::max(maxAbsDiff(vp, oracle),
                                double(std::abs(static_cast<long double>(diffuseTerm(Vec3<T>(0, 0, 1), vp)) - oracle.z)));
    return {err, 4 * eps<T>};
}

TEST_CASE("stability.lighting.light_1e-30_from_vertex", "[stability]") {
    record("stability.lighting.light_1e-30_from_vertex", lightNearVertex<float>(), lightNearVertex<double>());
    // Mesa's VP (Policy::normalization = rsqFlushToZero): v·v = 9e-60 flushes, VP = +∞ per
    // component; with n = ẑ, n·VP = 0·∞ + 0·∞ + ∞ = NaN, which the diffuse term clamps to 0.
    Light light = whiteDirectional(glm::dvec3(0));
    light.positionEye = glm::dvec4(1e-30, 2e-30, 2e-30, 1.0);
    const Vec3<float> vp = vpUnitAs(light, Vec3<float>(0.0f), VectorNormalization::rsqFlushToZero);
    CAPTURE(vp.x, vp.y, vp.z);
    CHECK((std::isinf(vp.x) && vp.x > 0 && std::isinf(vp.y) && std::isinf(vp.z)));
    CHECK(diffuseTerm(Vec3<float>(0, 0, 1), vp) == 0.0f);
    CHECK(std::abs(diffuseTerm(Vec3<float>(0, 0, 1), vpUnit(light, Vec3<float>(0.0f))) - 2.0f / 3.0f) <= 4 * eps<float>);
}

// Policy::zeroPowZeroUnderLit: the 0^0 of a face with shininess 0 is the fast path's (zeroPowZero)
// only when every lit face has shininess 0 (front, and back under two-sided lighting) and none is
// given per vertex; otherwise it is LIT's. Hand-derived: the four cases below.
TEST_CASE("stability.lighting.shininess_0_fast_path_rule", "[stability]") {
    Policy p;
    p.zeroPowZeroUnderLit = ZeroPowZero::zero;
    CHECK(p.forShininess(0, 0, true, false).zeroPowZero == ZeroPowZero::one);    // fast path
    CHECK(p.forShininess(0, 10, false, false).zeroPowZero == ZeroPowZero::one);  // back unused
    CHECK(p.forShininess(0, 10, true, false).zeroPowZero == ZeroPowZero::zero);  // LIT on the front
    CHECK(p.forShininess(0, 0, true, true).zeroPowZero == ZeroPowZero::zero);    // per-vertex shininess
    CHECK(Policy::profile("mesa-llvmpipe")->zeroPowZeroUnderLit == ZeroPowZero::zero);
    CHECK(Policy::profile("mesa-softpipe")->zeroPowZeroUnderLit == ZeroPowZero::one);
    CHECK(Policy::conformant(*Policy::profile("mesa-llvmpipe")).forShininess(0, 10, true, false).zeroPowZero ==
          ZeroPowZero::one);
}

// k0 = k1 = k2 = 0: att = 1/0. The limit k → 0⁺ of the clamped colour: a channel with a positive
// lit term goes to +∞ and clamps to 1; a channel whose terms are all 0 stays 0 (0/k = 0 for every
// k > 0). Oracle (1, 0, 0.5·… → 1, 0): d_cm = (0.5, 0, 0.25) gives exactly (1, 0, 1). Bound 0. The
// naive (1/0)·0 is NaN.
template <class T> Measure attenuationAllZero() {
    Light light = whiteDirectional(glm::dvec3(0));
    light.positionEye = glm::dvec4(0, 0, 1, 1);
    light.attenuation = Attenuation(0, 0, 0);
    Material m = blackMaterial();
    m.diffuse = Color(0.5, 0, 0.25, 1);
    const std::vector<Light> lights{light};
    const LitColor<T> c = lightVertex<T>(Vec3<T>(T(0)), Vec3<T>(0, 0, 1), m, darkModel(), lights, Policy{});
    volatile T zero = T(0);  // volatile: the naive value must be computed at run time
    const T naive = (T(1) / zero) * zero;
    CHECK(std::isnan(naive));
    CHECK(finite(c.primary));
    return {maxAbsDiff(Vec3<T>(c.primary), Vec3<long double>(1, 0, 1)), 0.0};
}

TEST_CASE("stability.lighting.attenuation_all_zero", "[stability]") {
    record("stability.lighting.attenuation_all_zero", attenuationAllZero<float>(), attenuationAllZero<double>());
}

// k = (1, 0, 1e30) at d = 1 and d = 1e5: att = 1/(1 + 1e30 d²), ≈ 1e-30 and 1e-40. In float
// 1e30·d² overflows to ∞ at d = 1e5 and att becomes 1/∞ = 0, 1e-40 below the true value — below
// FLT_MIN, i.e. nothing a colour can show. Bound: 4ε relative (three roundings of the sum and one
// of the division) plus the smallest normal T, absolute.
template <class T> Measure attenuationHuge() {
    Light light = whiteDirectional(glm::dvec3(0));
    light.attenuation = Attenuation(1, 0, 1e30);
    double worst = 0, bound = 0;
    bool first = true;
    for (double d : {1.0, 1e5}) {
        light.positionEye = glm::dvec4(0, 0, d, 1);
        const T att = attenuation(light, Vec3<T>(T(0)));
        const long double dd = static_cast<long double>(T(d));
        const long double oracle = 1.0L / (1.0L + static_cast<long double>(T(1e30)) * dd * dd);
        CHECK(std::isfinite(att));
        CHECK(att >= T(0));
        CHECK(att <= T(1));
        const double err = double(std::abs(static_cast<long double>(att) - oracle));
        const double b = 4 * eps<T> * double(oracle) + double(std::numeric_limits<T>::min());
        // Report the sample closest to (or furthest past) its bound.
        if (first || err - b > worst - bound) { worst = err; bound = b; first = false; }
    }
    return {worst, bound};
}

TEST_CASE("stability.lighting.attenuation_k2_1e30", "[stability]") {
    record("stability.lighting.attenuation_k2_1e30", attenuationHuge<float>(), attenuationHuge<double>());
}

// Shininess 128 with n·ĥ = 1 − 1e-7: n = ẑ, infinite viewer, VP the mirror of ẑ about
// ĥ = (sin θ, 0, cos θ), cos θ = 1 − 1e-7: VP = (sin 2θ, 0, cos 2θ). Oracle: the T-rounded VP's
// half vector and (n·ĥ)^128 in long double (≈ e^−1.28e-5). Bound: ĥ = normalize(VP + ẑ) carries
// ~4ε relative error in n·ĥ (one addition, the normalization's √ and division), which the power
// multiplies by s = 128; pow adds 2ε: (4·128 + 2)ε relative, ≈ 6e-5 in float. That is intrinsic:
// float cannot hold 1 − 1e-7 closer than 3e-8, which alone moves the result by 128·3e-8 = 4e-6.
template <class T> Measure shininessPeak() {
    const long double cosTheta = 1 - 1e-7L;
    const long double theta = std::acos(cosTheta);
    const Vec3<T> vp(T(std::sin(2 * theta)), T(0), T(std::cos(2 * theta)));
    const Vec3<T> n(T(0), T(0), T(1)), vpe(T(0), T(0), T(1));
    const T spec = specularTerm(n, vp, vpe, T(128), Policy{});
    const Vec3<long double> h = exactUnit(wide(vp) + Vec3<long double>(0, 0, 1));
    const long double oracle = std::pow(h.z, 128.0L);
    const double relErr = double(std::abs(static_cast<long double>(spec) - oracle) / oracle);
    return {relErr, (4 * 128 + 2) * eps<T>};
}

TEST_CASE("stability.lighting.shininess_128_near_peak", "[stability]") {
    record("stability.lighting.shininess_128_near_peak", shininessPeak<float>(), shininessPeak<double>());
}

// Shininess 0 with n·ĥ ≤ 0 < n·VP: n = normalize(1, 0, −1.5), VP = x̂, infinite viewer. n·VP =
// 1/‖(1,0,−1.5)‖ > 0 and n·(VP + ẑ) = (1 − 1.5)/‖·‖ < 0, so n ⊙ ĥ = 0 and the term is 0^0: 1 for
// ZeroPowZero::one (the spec's C pow, Mesa's shininess-0 fast path — all three profiles), 0 for
// ZeroPowZero::zero (llvmpipe's LIT when only one face has shininess 0). With n·VP ≤ 0 (VP = −x̂)
// f_i = 0 under every policy. Oracle: these exact values; bound 0.
template <class T> Measure zeroPowZero() {
    const Vec3<T> n = safeNormalize(Vec3<T>(T(1), T(0), T(-1.5)));
    const Vec3<T> vpe(T(0), T(0), T(1));
    double worst = 0;
    std::vector<Policy> policies;
    for (const std::string& name : Policy::profileNames()) policies.push_back(*Policy::profile(name));
    Policy zero;
    zero.name = "spec with ZeroPowZero::zero";
    zero.zeroPowZero = ZeroPowZero::zero;
    policies.push_back(zero);
    for (const Policy& p : policies) {
        const T lit = specularTerm(n, Vec3<T>(1, 0, 0), vpe, T(0), p);
        const T behind = specularTerm(n, Vec3<T>(-1, 0, 0), vpe, T(0), p);
        const double expected = p.zeroPowZero == ZeroPowZero::one ? 1.0 : 0.0;
        std::cout << "  0^0 under " << p.name << ": " << double(lit) << " (n·VP ≤ 0: " << double(behind) << ")\n";
        worst = std::max({worst, std::abs(double(lit) - expected), std::abs(double(behind))});
    }
    return {worst, 0.0};
}

TEST_CASE("stability.lighting.shininess_0_zero_pow_zero", "[stability]") {
    record("stability.lighting.shininess_0_zero_pow_zero", zeroPowZero<float>(), zeroPowZero<double>());
}

// The number of wrong inside/outside decisions of spotFactor at a cone boundary. `cosines` are the
// values of −VP·ŝ tried (exact in T), `cosCutoff` the true cos(cutoff) (exact rational).
template <class T>
int spotDecisionErrors(double cutoffDeg, const std::vector<T>& cosines, long double cosCutoff, bool naive) {
    Light light = whiteDirectional(glm::dvec3(0));
    light.positionEye = glm::dvec4(0, 0, 0, 1);
    light.spotDirectionEye = glm::dvec3(0, 0, -1);
    light.spotCutoff = SpotCutoff(cutoffDeg);
    int wrong = 0;
    for (const Policy& p : {*Policy::profile("spec"), *Policy::profile("mesa-llvmpipe")}) {
        for (T s : cosines) {
            // VP with −VP·ŝ = VP.z = s exactly (the products with ŝ = −ẑ are exact).
            const Vec3<T> vp(std::sqrt(T(1) - s * s), T(0), s);
            const bool inclusive = p.spotBoundary == SpotBoundary::inclusive;
            // The spec compares the clamped −VP ⊙ ŝ = max(s, 0): at cutoff 90 a direction just
            // behind the cone's plane (s = −denorm_min) is on the boundary too.
            const long double clamped = std::max(static_cast<long double>(s), 0.0L);
            const bool shouldLight = inclusive ? clamped >= cosCutoff : cosCutoff < clamped;
            bool lit = false;
            if (naive) {
                // The textbook cos(cutoff·π/180) in T, compared the same way.
                const T c = std::cos(T(cutoffDeg) * std::numbers::pi_v<T> / T(180));
                lit = inclusive ? std::max(s, T(0)) >= c : c < std::max(s, T(0));
            } else {
                lit = spotFactor(light, vp, p) > T(0);
            }
            if (lit != shouldLight) ++wrong;
        }
    }
    return wrong;
}

// Cutoff 60 (cos = 1/2 exactly), exponent 0, −VP·ŝ = 1/2 and 1/2 ± 1 ulp, under the spec
// (inclusive: lit at 1/2) and Mesa (strict: dark at 1/2). Oracle: the comparison against the exact
// 1/2; error: the count of wrong decisions; bound 0. The naive cos(60·π/180) is 0.5 + 1.1e-16 in
// double, so the inclusive spec leaves the boundary dark: shown to fail.
template <class T> Measure spotBoundary() {
    const std::vector<T> s{std::nextafter(T(0.5), T(0)), T(0.5), std::nextafter(T(0.5), T(1))};
    const int wrong = spotDecisionErrors<T>(60, s, 0.5L, false);
    const int naiveWrong = spotDecisionErrors<T>(60, s, 0.5L, true);
    std::cout << "  cutoff 60 ± 1 ulp, " << (sizeof(T) == 4 ? "float" : "double") << ": naive cos wrong in "
              << naiveWrong << " of 6 decisions\n";
    if constexpr (sizeof(T) == sizeof(double)) CHECK(naiveWrong > 0);
    return {double(wrong), 0.0};
}

TEST_CASE("stability.lighting.spot_boundary_one_ulp", "[stability]") {
    record("stability.lighting.spot_boundary_one_ulp", spotBoundary<float>(), spotBoundary<double>());
}

// Cutoff 90 with s = −VP·ŝ = 0 (VP ⟂ ŝ), and ±1 ulp (s = ±denorm_min; −denorm_min clamps to 0 in
// ⊙). Spec: inside, spot = 0^0 = 1 with exponent 0; Mesa: strict, dark at s = 0. The naive
// cos(π/2) is +6e-17 in double and leaves s = 0 dark under the spec: shown to fail. The spot
// factor's value at exponent 0 and 1 is checked too: 1 and 0 on the boundary.
template <class T> Measure spotCutoff90() {
    const T tiny = std::numeric_limits<T>::denorm_min();
    const std::vector<T> s{-tiny, T(0), tiny};
    const int wrong = spotDecisionErrors<T>(90, s, 0.0L, false);
    const int naiveWrong = spotDecisionErrors<T>(90, s, 0.0L, true);
    std::cout << "  cutoff 90 at s = 0, " << (sizeof(T) == 4 ? "float" : "double") << ": naive cos wrong in "
              << naiveWrong << " of 6 decisions\n";
    if constexpr (sizeof(T) == sizeof(double)) CHECK(naiveWrong > 0);
    Light light = whiteDirectional(glm::dvec3(0));
    light.positionEye = glm::dvec4(0, 0, 0, 1);
    light.spotCutoff = SpotCutoff(90);
    const Vec3<T> vp(T(1), T(0), T(0));
    CHECK(spotFactor(light, vp, Policy{}) == T(1));
    light.spotExponent = Exponent(1);
    CHECK(spotFactor(light, vp, Policy{}) == T(0));
    return {double(wrong), 0.0};
}

TEST_CASE("stability.lighting.spot_cutoff_90_s_zero", "[stability]") {
    record("stability.lighting.spot_cutoff_90_s_zero", spotCutoff90<float>(), spotCutoff90<double>());
}

// Spot exponent 128, cutoff 90, s → 0 (1e-3, 1e-7, 1e-20, the smallest normal and denormal, 0):
// s^128 underflows; it must be 0 or the true tiny value, never NaN, and non-decreasing in s.
// Oracle: s^128 in long double (1e-896 is representable there). Bound: 130ε relative (128× the
// relative rounding of s plus pow's own) plus the smallest normal T, absolute.
template <class T> Measure spotExponentUnderflow() {
    Light light = whiteDirectional(glm::dvec3(0));
    light.positionEye = glm::dvec4(0, 0, 0, 1);
    light.spotCutoff = SpotCutoff(90);
    light.spotExponent = Exponent(128);
    const std::vector<T> s{T(0), std::numeric_limits<T>::denorm_min(), std::numeric_limits<T>::min(),
                           T(1e-20), T(1e-7), T(1e-3), T(0.5)};
    double worst = 0, bound = 0;
    bool first = true;
    T previous = T(0);
    for (T si : s) {
        const Vec3<T> vp(std::sqrt(T(1) - si * si), T(0), si);
        const T f = spotFactor(light, vp, Policy{});
        CHECK(std::isfinite(f));
        CHECK(f >= previous);
        previous = f;
        const long double oracle = std::pow(static_cast<long double>(si), 128.0L);
        const double err = double(std::abs(static_cast<long double>(f) - oracle));
        const double b = 130 * eps<T> * double(oracle) + double(std::numeric_limits<T>::min());
        // Report the sample closest to (or furthest past) its bound.
        if (first || err - b > worst - bound) { worst = err; bound = b; first = false; }
    }
    return {worst, bound};
}

TEST_CASE("stability.lighting.spot_exponent_128_s_to_zero", "[stability]") {
    record("stability.lighting.spot_exponent_128_s_to_zero", spotExponentUnderflow<float>(),
           spotExponentUnderflow<double>());
}

// Eight white directional lights along n, d_cm = (1, 0.5, 0.25): the unclamped sum is exactly
// (8, 4, 2) (every product and partial sum is a small binary fraction: exact), the clamped colour
// exactly (1, 1, 1). Error: the worse of the two; bound 0.
template <class T> Measure eightSaturating() {
    std::vector<Light> lights(8, whiteDirectional(glm::dvec3(0, 0, 1)));
    Material m = blackMaterial();
    m.diffuse = Color(1, 0.5, 0.25, 1);
    const Vec3<T> n(0, 0, 1);
    const LitColor<T> raw = evaluateLighting<T>(Vec3<T>(T(0)), n, m, darkModel(), lights, Policy{});
    const LitColor<T> c = lightVertex<T>(Vec3<T>(T(0)), n, m, darkModel(), lights, Policy{});
    const double err = std::max(maxAbsDiff(Vec3<T>(raw.primary), Vec3<long double>(8, 4, 2)),
                                maxAbsDiff(Vec3<T>(c.primary), Vec3<long double>(1, 1, 1)));
    return {err, 0.0};
}

TEST_CASE("stability.lighting.eight_lights_saturating", "[stability]") {
    record("stability.lighting.eight_lights_saturating", eightSaturating<float>(), eightSaturating<double>());
}

// SEPARATE_SPECULAR_COLOR with colours past 1 before clamping: e_cm = (0.6, 0, 0), d_cm = 0.7,
// s_cm = 0.9, shininess 0, one white light along n. Primary (1.3, 0.7, 0.7) clamps to (1, 0.7, 0.7);
// secondary 0.9. A fixed-point framebuffer clamps the sum: (1, 1, 1); a float one keeps it:
// (1.9, 1.6, 1.6). Single colour control clamps 2.2, 1.6, 1.6 to 1. Oracle: the same sums in long
// double from the T-rounded inputs; bound 4ε absolute (three roundings of sums ≤ 2).
template <class T> Measure separateSpecularPastOne() {
    Material m = blackMaterial();
    m.emission = Color(0.6, 0, 0, 1);
    m.diffuse = Color(0.7, 0.7, 0.7, 1);
    m.specular = Color(0.9, 0.9, 0.9, 1);
    const std::vector<Light> lights{whiteDirectional(glm::dvec3(0, 0, 1))};
    LightModel lm = darkModel();
    lm.colorControl = ColorControl::separateSpecular;
    const Vec3<T> n(0, 0, 1);
    const LitColor<T> c = lightVertex<T>(Vec3<T>(T(0)), n, m, lm, lights, Policy{});
    const long double e = static_cast<long double>(T(0.6)), d = static_cast<long double>(T(0.7)),
                      s = static_cast<long double>(T(0.9));
    const Vec3<long double> unclamped(std::min(e + d, 1.0L) + s, d + s, d + s);
    double err = maxAbsDiff(Vec3<T>(colorSum(c, false)), unclamped);
    err = std::max(err, maxAbsDiff(Vec3<T>(colorSum(c, true)), Vec3<long double>(1, 1, 1)));
    lm.colorControl = ColorControl::single;
    const LitColor<T> single = lightVertex<T>(Vec3<T>(T(0)), n, m, lm, lights, Policy{});
    err = std::max(err, maxAbsDiff(Vec3<T>(colorSum(single, false)), Vec3<long double>(1, 1, 1)));
    return {err, 4 * eps<T>};
}

TEST_CASE("stability.lighting.separate_specular_past_one", "[stability]") {
    record("stability.lighting.separate_specular_past_one", separateSpecularPastOne<float>(),
           separateSpecularPastOne<double>());
}

}  // namespace
}  // namespace glint::stability
