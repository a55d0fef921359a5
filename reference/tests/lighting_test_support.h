// Helpers shared by the lighting, policy and normal tests: scene builders that start from "all
// black" so each test switches on only the term it checks, tolerances with their reasons, and a
// random source seeded from the running test's name (STYLE.md §12).
#pragma once

#include "glint/reference/lighting.h"

#include <catch2/catch.hpp>

#include <cstdint>
#include <iomanip>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace glint::test {

template <class T> [[nodiscard]] Vec3<T> v3(double x, double y, double z) { return Vec3<T>(T(x), T(y), T(z)); }

// Relative tolerance for a colour that is a short sum of products of inputs: a handful of
// roundings of ε each; 1e-6 (float, ε = 6e-8) and 1e-12 (double, ε = 1.1e-16) leave room for
// ~16 of them. A term raised to the power s inherits s times its base's relative error, so
// powTol(s) scales with s.
template <class T> [[nodiscard]] constexpr double relTol() { return sizeof(T) == sizeof(float) ? 1e-6 : 1e-12; }
template <class T> [[nodiscard]] double powTol(double s) { return relTol<T>() * std::max(1.0, s); }

// |actual − expected| ≤ rel·|expected| + abs, both sides printed on failure.
inline void checkNear(long double actual, double expected, double rel, double abs = 0.0) {
    const double a = static_cast<double>(actual);
    const double allowed = rel * std::abs(expected) + abs;
    INFO(std::setprecision(17) << "actual " << a << ", expected " << expected << ", |difference| "
                               << std::abs(a - expected) << ", allowed " << allowed);
    CHECK(std::abs(a - expected) <= allowed);
}

template <class T> void checkColor(const Vec4<T>& c, const glm::dvec4& expected, double rel, double abs = 0.0) {
    INFO(std::setprecision(17) << "colour (" << double(c.r) << ", " << double(c.g) << ", " << double(c.b) << ", " << double(c.a)
                    << ") expected (" << expected.r << ", " << expected.g << ", " << expected.b << ", "
                    << expected.a << ")");
    for (int i = 0; i < 4; ++i) checkNear(c[i], expected[i], rel, abs);
}

// A light that contributes nothing until a test gives it a colour.
[[nodiscard]] inline Light blackLight() { return Light::defaults(1); }

[[nodiscard]] inline Light directionalLight(glm::dvec3 towardsLight) {
    Light l = blackLight();
    l.positionEye = glm::dvec4(towardsLight, 0.0);
    return l;
}

[[nodiscard]] inline Light positionalLight(glm::dvec3 position) {
    Light l = blackLight();
    l.positionEye = glm::dvec4(position, 1.0);
    return l;
}

// Every material colour zero (diffuse alpha 1, the lit alpha), shininess 0.
[[nodiscard]] inline Material blackMaterial() {
    Material m;
    m.ambient = Color(0, 0, 0, 1);
    m.diffuse = Color(0, 0, 0, 1);
    m.specular = Color(0, 0, 0, 1);
    m.emission = Color(0, 0, 0, 1);
    return m;
}

// No global ambient, infinite viewer, single colour.
[[nodiscard]] inline LightModel darkModel() {
    LightModel lm;
    lm.ambient = Color(0, 0, 0, 1);
    return lm;
}

template <class T>
[[nodiscard]] LitColor<T> lit(const Vec3<T>& vertex, const Vec3<T>& n, const Material& m, const LightModel& lm,
                              const std::vector<Light>& lights, const Policy& policy = Policy{}) {
    return evaluateLighting<T>(vertex, n, m, lm, std::span<const Light>(lights), policy);
}

// Deterministic across platforms: mt19937_64's sequence is fixed by the standard, and the
// conversion to [0,1) is done here rather than by uniform_real_distribution (whose algorithm is
// implementation-defined). The seed is FNV-1a of the running test's name.
class Rng {
public:
    Rng() : engine_(fnv1a(Catch::getResultCapture().getCurrentTestName())) {}
    [[nodiscard]] double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
    [[nodiscard]] double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    // Uniform on the unit sphere, by rejection from the cube.
    [[nodiscard]] glm::dvec3 unitVector() {
        for (;;) {
            const glm::dvec3 p(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
            const double len2 = glm::dot(p, p);
            if (len2 > 1e-4 && len2 <= 1.0) return p / std::sqrt(len2);
        }
    }

private:
    static std::uint64_t fnv1a(const std::string& s) {
        std::uint64_t h = 14695981039346656037ull;
        for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
        return h;
    }
    std::mt19937_64 engine_;
};

}  // namespace glint::test
