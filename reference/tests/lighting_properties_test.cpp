// Properties of the lighting terms over seeded random inputs (the seed is the test's name): the
// geometric identities of r and ĥ, monotonicity of the spot and attenuation factors, bounds, and
// agreement between float and long double evaluations of the whole equation.
#include "glint/reference/lighting.h"
#include "lighting_test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

using namespace glint;
using namespace glint::test;

namespace {
constexpr int kSamples = 2000;

template <class T> Vec3<T> unitT(Rng& rng) { return glm::normalize(vec3Of<T>(rng.unitVector())); }
template <class T> constexpr double eps() { return double(std::numeric_limits<T>::epsilon()); }
}  // namespace

TEMPLATE_TEST_CASE("reference.lighting.property.reflection_is_unit_and_mirrors", "[unit]", float, double) {
    using T = TestType;
    // For unit n and l: ‖r‖ = 1 and r·n = l·n, with r = 2(n·l)n − l. Each is a few roundings of
    // unit-sized quantities: allow 16ε.
    Rng rng;
    const double tol = 16 * eps<T>();
    for (int i = 0; i < kSamples; ++i) {
        const Vec3<T> n = unitT<T>(rng), l = unitT<T>(rng);
        const Vec3<T> r = reflectionVector(n, l);
        CAPTURE(i, double(glm::length(r)), double(glm::dot(r, n)), double(glm::dot(l, n)));
        REQUIRE(std::abs(double(glm::length(r)) - 1.0) <= tol);
        REQUIRE(std::abs(double(glm::dot(r, n)) - double(glm::dot(l, n))) <= tol);
        // r lies in the plane of n and l: (n × l)·r = 0.
        REQUIRE(std::abs(double(glm::dot(glm::cross(n, l), r))) <= tol);
    }
}

TEMPLATE_TEST_CASE("reference.lighting.property.half_vector_bisects", "[unit]", float, double) {
    using T = TestType;
    // ĥ = normalize(l + v) is unit and makes equal angles with l and v: ĥ·l = ĥ·v (both equal
    // cos(θ/2) = √((1 + l·v)/2)). Pairs closer than 1e-2 to opposite are skipped: there l + v
    // loses its digits to cancellation (and is zero at exactly opposite, tested elsewhere).
    Rng rng;
    int checked = 0;
    for (int i = 0; i < kSamples; ++i) {
        const Vec3<T> l = unitT<T>(rng), v = unitT<T>(rng);
        const double lv = double(glm::dot(l, v));
        if (lv < -1.0 + 1e-2) continue;
        const Vec3<T> h = halfVector(l, v);
        const double expected = std::sqrt((1.0 + lv) / 2.0);
        CAPTURE(i, lv, double(glm::dot(h, l)), double(glm::dot(h, v)), expected);
        // Cancellation in l + v scales the error by 1/‖l + v‖ ≤ 1/√(2·1e-2) ≈ 7.
        const double tol = 128 * eps<T>();
        REQUIRE(std::abs(double(glm::length(h)) - 1.0) <= tol);
        REQUIRE(std::abs(double(glm::dot(h, l)) - double(glm::dot(h, v))) <= tol);
        REQUIRE(std::abs(double(glm::dot(h, l)) - expected) <= tol);
        ++checked;
    }
    CHECK(checked > kSamples * 9 / 10);
    // Exactly opposite: the sum vanishes and the guard gives ĥ = 0 (so n ⊙ ĥ = 0), not NaN.
    const Vec3<T> h0 = halfVector(v3<T>(0, 0, 1), v3<T>(0, 0, -1));
    CHECK(h0 == Vec3<T>(T(0)));
}

TEMPLATE_TEST_CASE("reference.lighting.property.spot_monotone_in_angle", "[unit]", float, double) {
    using T = TestType;
    // With ŝ = (0,0,−1) and VP = (sin α, 0, cos α), −VP·ŝ = cos α. For random cutoff and
    // exponent, spot(α) is non-increasing along increasing α ∈ [0, π], and zero past the cutoff.
    Rng rng;
    for (int trial = 0; trial < 200; ++trial) {
        Light l = positionalLight({0, 0, 0});
        const double cutoff = rng.uniform(0, 90);
        l.spotCutoff = SpotCutoff(cutoff);
        l.spotExponent = Exponent(rng.uniform(0, 128));
        std::vector<double> alphas(50);
        for (double& a : alphas) a = rng.uniform(0, std::numbers::pi);
        std::sort(alphas.begin(), alphas.end());
        double previous = std::numeric_limits<double>::infinity();
        for (double a : alphas) {
            const double f = double(spotFactor(l, v3<T>(std::sin(a), 0, std::cos(a)), Policy{}));
            CAPTURE(trial, cutoff, l.spotExponent.value(), a, f, previous);
            REQUIRE(f <= previous);
            REQUIRE(f >= 0.0);
            if (a * 180 / std::numbers::pi > cutoff + 1e-3) REQUIRE(f == 0.0);
            previous = f;
        }
    }
}

TEMPLATE_TEST_CASE("reference.lighting.property.attenuation_monotone_in_distance", "[unit]", float, double) {
    using T = TestType;
    // att(d) = 1/(k0 + k1·d + k2·d²) is strictly decreasing in d for k1 + k2 > 0. Distances are
    // sorted, at least 1e-3 apart relative, which is far above rounding.
    Rng rng;
    for (int trial = 0; trial < 200; ++trial) {
        Light l = positionalLight({0, 0, 0});
        l.attenuation = Attenuation(rng.uniform(0.1, 2), rng.uniform(0.01, 1), rng.uniform(0, 1));
        std::vector<double> distances(40);
        for (double& d : distances) d = rng.uniform(0.01, 100);
        std::sort(distances.begin(), distances.end());
        double previousD = -1, previous = std::numeric_limits<double>::infinity();
        for (double d : distances) {
            if (d < previousD * (1 + 1e-3)) continue;
            const glm::dvec3 dir = rng.unitVector();
            const double att = double(attenuation(l, vec3Of<T>(d * dir)));
            CAPTURE(trial, d, att, previous);
            REQUIRE(att < previous);
            previous = att;
            previousD = d;
        }
    }
}

TEMPLATE_TEST_CASE("reference.lighting.property.diffuse_is_cosine", "[unit]", float, double) {
    using T = TestType;
    // Build VP at a known angle θ from n: VP = cos θ·n + sin θ·t with t ⊥ n. Then
    // n ⊙ VP = max(cos θ, 0).
    Rng rng;
    for (int i = 0; i < kSamples; ++i) {
        const glm::dvec3 n = rng.unitVector();
        const glm::dvec3 t = glm::normalize(glm::cross(n, rng.unitVector()));
        const double theta = rng.uniform(0, std::numbers::pi);
        const glm::dvec3 vp = std::cos(theta) * n + std::sin(theta) * t;
        const double d = double(diffuseTerm(vec3Of<T>(n), vec3Of<T>(vp)));
        CAPTURE(i, theta, d);
        REQUIRE(std::abs(d - std::max(std::cos(theta), 0.0)) <= 8 * eps<T>());
    }
}

TEMPLATE_TEST_CASE("reference.lighting.property.specular_at_most_one", "[unit]", float, double) {
    using T = TestType;
    // For unit n, VP, VP_e the specular factor is a power of a cosine: ≤ 1, up to rounding of the
    // base (≤ 1 + 4ε) raised to s: (1 + 4ε)^s ≤ 1 + 4sε(1 + o(1)); allow 8·max(s,1)·ε. Both models.
    Rng rng;
    for (const SpecularModel model : {SpecularModel::blinnHalfway, SpecularModel::phongReflection}) {
        Policy policy;
        policy.specularModel = model;
        for (int i = 0; i < kSamples; ++i) {
            const Vec3<T> n = unitT<T>(rng), vp = unitT<T>(rng), vpe = unitT<T>(rng);
            const double s = rng.uniform() < 0.1 ? 128.0 : rng.uniform(0, 128);
            const double spec = double(specularTerm(n, vp, vpe, T(s), policy));
            CAPTURE(int(model), i, s, spec);
            REQUIRE(spec >= 0.0);
            REQUIRE(spec <= 1.0 + 8 * std::max(s, 1.0) * eps<T>());
        }
        // At the peak (n = ĥ = VP = VP_e) the factor is 1 for every s.
        for (double s : {0.0, 1.0, 64.0, 128.0})
            CHECK(double(specularTerm(v3<T>(0, 0, 1), v3<T>(0, 0, 1), v3<T>(0, 0, 1), T(s), policy)) == 1.0);
    }
}

namespace {
// A random but legal lighting state: 1–8 lights, a mix of directional, positional, attenuated
// and spot lights; random material and model; vertex and normal in a unit-ish box.
struct RandomScene {
    std::vector<Light> lights;
    Material material;
    LightModel model;
    glm::dvec3 vertex, normal;
};

Color randomColor(Rng& rng, double hi = 1.0) {
    return Color(rng.uniform(0, hi), rng.uniform(0, hi), rng.uniform(0, hi), rng.uniform());
}

RandomScene randomScene(Rng& rng) {
    RandomScene s;
    const int count = 1 + int(rng.uniform() * 8);
    for (int i = 0; i < count; ++i) {
        Light l = Light::defaults(i);
        l.ambient = randomColor(rng, 0.3);
        l.diffuse = randomColor(rng);
        l.specular = randomColor(rng);
        if (rng.uniform() < 0.5) {
            l.positionEye = glm::dvec4(rng.unitVector(), 0.0);
        } else {
            l.positionEye = glm::dvec4(rng.unitVector() * rng.uniform(0.5, 5), 1.0);
            l.attenuation = Attenuation(rng.uniform(0.5, 1.5), rng.uniform(0, 0.5), rng.uniform(0, 0.25));
        }
        if (rng.uniform() < 0.4) {
            l.spotDirectionEye = rng.unitVector();
            l.spotCutoff = SpotCutoff(rng.uniform(5, 90));
            l.spotExponent = Exponent(rng.uniform(0, 32));
        }
        s.lights.push_back(l);
    }
    s.material.ambient = randomColor(rng);
    s.material.diffuse = randomColor(rng);
    s.material.specular = randomColor(rng);
    s.material.emission = randomColor(rng, 0.3);
    s.material.shininess = Exponent(rng.uniform(0.5, 128));
    s.model.ambient = randomColor(rng, 0.4);
    s.model.localViewer = rng.uniform() < 0.5;
    s.model.colorControl = rng.uniform() < 0.5 ? ColorControl::single : ColorControl::separateSpecular;
    s.vertex = glm::dvec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-3, -1));
    s.normal = rng.unitVector();
    // A third of the samples sit near light 0's highlight peak (n ≈ ĥ), where x^s is most
    // sensitive to the rounding of x: the relative error of x is multiplied by s at x ≈ 1.
    if (rng.uniform() < 0.33) {
        const Light& l = s.lights.front();
        const glm::dvec3 vp = l.isPositional() ? glm::normalize(glm::dvec3(l.positionEye) - s.vertex)
                                               : glm::normalize(glm::dvec3(l.positionEye));
        const glm::dvec3 vpe = s.model.localViewer ? glm::normalize(-s.vertex) : glm::dvec3(0, 0, 1);
        s.normal = glm::normalize(glm::normalize(vp + vpe) + rng.uniform(0, 0.02) * rng.unitVector());
    }
    return s;
}
}  // namespace

TEMPLATE_TEST_CASE("reference.lighting.property.clamped_results_in_unit_interval", "[unit]", float, double) {
    using T = TestType;
    // lightVertex's primary and secondary, and their colour sum, are finite and in [0,1].
    Rng rng;
    for (int i = 0; i < kSamples; ++i) {
        const RandomScene s = randomScene(rng);
        const LitColor<T> c = lightVertex<T>(vec3Of<T>(s.vertex), vec3Of<T>(s.normal), s.material, s.model,
                                            std::span<const Light>(s.lights), Policy{});
        for (const Vec4<T>& v : {c.primary, c.secondary, colorSum(c)})
            for (int k = 0; k < 4; ++k) {
                CAPTURE(i, k, double(v[k]));
                REQUIRE(v[k] >= T(0));
                REQUIRE(v[k] <= T(1));
            }
    }
}

TEST_CASE("reference.lighting.property.float_agrees_with_long_double", "[unit]") {
    // The same scene in float and long double; per clamped channel
    //   |c_float − c_long_double| ≤ Σ_i (16 + 2·(s + e_i))·ε_f.
    // Why: each light's term is a product of colours (≤ 1) with att·spot·(n ⊙ VP or (n ⊙ ĥ)^s).
    // The inputs' rounding to float, the normalizations, the dots and the products put ~16ε_f of
    // absolute error on a term of size ≤ 1. A cosine x of float unit vectors carries ~2ε_f relative
    // error, and x^e multiplies a relative error by e, so the specular and spot powers add
    // 2·(s + e_i)·ε_f at most (at x ≈ 1, where x^e is largest: the highlight-peak samples reach it).
    // Samples within 1e-4 of a discontinuity — n·VP = 0 (f_i switches the highlight off) or
    // −VP·ŝ = cos(cutoff) (the cone's edge) — are skipped: there an ε change of input legitimately
    // flips the result. Observed: worst 58ε_f, about a fifth of the bound.
    Rng rng;
    double worstRatio = 0.0;
    int skipped = 0;
    for (int i = 0; i < kSamples; ++i) {
        const RandomScene s = randomScene(rng);
        bool nearEdge = false;
        double boundEps = 0.0;
        for (const Light& l : s.lights) {
            const Vec3<long double> vp = vpUnit(l, vec3Of<long double>(s.vertex));
            if (std::abs(double(glm::dot(vec3Of<long double>(s.normal), vp))) < 1e-4) nearEdge = true;
            if (!l.spotCutoff.isOmni()) {
                const double cosAngle = -double(glm::dot(vp, glm::normalize(vec3Of<long double>(l.spotDirectionEye))));
                if (std::abs(cosAngle - std::cos(l.spotCutoff.degrees() * std::numbers::pi / 180)) < 1e-4)
                    nearEdge = true;
            }
            boundEps += 16 + 2 * (s.material.shininess.value() + l.spotExponent.value());
        }
        if (nearEdge) {
            ++skipped;
            continue;
        }
        const auto f = lightVertex<float>(vec3Of<float>(s.vertex), vec3Of<float>(s.normal), s.material, s.model,
                                          std::span<const Light>(s.lights), Policy{});
        const auto q = lightVertex<long double>(vec3Of<long double>(s.vertex), vec3Of<long double>(s.normal),
                                                s.material, s.model, std::span<const Light>(s.lights), Policy{});
        const double bound = boundEps * eps<float>();
        for (int k = 0; k < 4; ++k) {
            const double dp = std::abs(double(f.primary[k]) - double(q.primary[k]));
            const double ds = std::abs(double(f.secondary[k]) - double(q.secondary[k]));
            CAPTURE(i, k, double(f.primary[k]), double(q.primary[k]), double(f.secondary[k]),
                    double(q.secondary[k]), bound);
            REQUIRE(dp <= bound);
            REQUIRE(ds <= bound);
            worstRatio = std::max({worstRatio, dp / bound, ds / bound});
        }
    }
    INFO("worst |float − long double| / bound = " << worstRatio << ", skipped " << skipped);
    CHECK(skipped < kSamples / 20);
}
