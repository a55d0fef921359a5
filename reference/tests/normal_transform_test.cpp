// Normal transformation, GL 2.1 §2.11.3: n' = n·M⁻¹ (the inverse transpose of the modelview's
// upper 3×3), GL_RESCALE_NORMAL's f = 1/√(m31² + m32² + m33²) of M⁻¹, and GL_NORMALIZE, including
// normals too large or too small for a naive ‖n‖.
#include "glint/reference/lighting.h"
#include "lighting_test_support.h"

#include <catch2/catch.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <limits>

using namespace glint;
using namespace glint::test;

namespace {
template <class T> constexpr double eps() { return double(std::numeric_limits<T>::epsilon()); }

// A modelview with rotation, non-uniform scale, shear and translation (the translation must not
// matter to normals).
glm::dmat4 randomModelview(Rng& rng) {
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), rng.unitVector() * rng.uniform(0, 10));
    m = glm::rotate(m, rng.uniform(0, 2 * std::numbers::pi), rng.unitVector());
    glm::dmat4 shear(1.0);
    shear[1][0] = rng.uniform(-1, 1);  // x += k·y
    shear[2][1] = rng.uniform(-1, 1);  // y += k·z
    m = m * shear;
    return glm::scale(m, glm::dvec3(rng.uniform(0.25, 4), rng.uniform(0.25, 4), rng.uniform(0.25, 4)));
}

// Frobenius-norm condition number of the upper 3×3, an upper bound on the 2-norm one.
double conditionNumber(const glm::dmat4& m) {
    const glm::dmat3 a(m), inv = glm::inverse(a);
    double fa = 0, fi = 0;
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) {
            fa += a[c][r] * a[c][r];
            fi += inv[c][r] * inv[c][r];
        }
    return std::sqrt(fa * fi);
}
}  // namespace

TEMPLATE_TEST_CASE("reference.normals.normal_matrix.hand_example_nonuniform_scale", "[unit]", float, double) {
    using T = TestType;
    // M = scale(2,1,1). Surface tangent t = (1,−1,0), normal n = (1,1,0)/√2.
    // M·t = (2,−1,0). Transforming n by M would give (2,1,0)/√2, with (M·n)·(M·t) = 3/√2 ≠ 0.
    // M⁻ᵀ = diag(0.5,1,1): n' = (0.5,1,0)/√2 and n'·(M·t) = (1 − 1)/√2 = 0.
    const glm::dmat4 m = glm::scale(glm::dmat4(1.0), glm::dvec3(2, 1, 1));
    const Mat3<T> nm = normalMatrix<T>(m);
    const Vec3<T> n = normalEye(nm, T(1), v3<T>(1, 1, 0) / T(std::sqrt(2.0)), NormalOptions{});
    const double r = 1 / std::sqrt(2.0);
    checkNear(n.x, 0.5 * r, relTol<T>());
    checkNear(n.y, r, relTol<T>());
    checkNear(n.z, 0.0, 0.0);
    const Vec3<T> mt = Mat3<T>(glm::dmat3(m)) * v3<T>(1, -1, 0);
    checkNear(glm::dot(n, mt), 0.0, 0.0, 4 * eps<T>());
}

TEMPLATE_TEST_CASE("reference.normals.normal_matrix.keeps_normals_perpendicular_to_tangents", "[unit]", float, double) {
    using T = TestType;
    // For any invertible M and t ⊥ n: (M⁻ᵀn)·(Mt) = nᵀM⁻¹Mt = n·t = 0. In floating point the cosine
    // of the angle between them is bounded by ~κ(M)·ε, κ the condition number; allow 16κε.
    Rng rng;
    for (int i = 0; i < 1000; ++i) {
        const glm::dmat4 m = randomModelview(rng);
        const glm::dvec3 n = rng.unitVector();
        const glm::dvec3 t = glm::normalize(glm::cross(n, rng.unitVector()));
        const Vec3<T> nEye = normalEye(normalMatrix<T>(m), T(1), vec3Of<T>(n), NormalOptions{});
        const Vec3<T> tEye = Mat3<T>(glm::dmat3(m)) * vec3Of<T>(t);
        const double cosAngle = double(glm::dot(nEye, tEye)) / double(glm::length(nEye) * glm::length(tEye));
        const double kappa = conditionNumber(m);
        CAPTURE(i, cosAngle, kappa);
        REQUIRE(std::abs(cosAngle) <= 16 * kappa * eps<T>());
    }
}

TEMPLATE_TEST_CASE("reference.normals.normal_matrix.rotation_is_its_own_normal_matrix", "[unit]", float, double) {
    using T = TestType;
    // R orthogonal → R⁻ᵀ = R; translation is ignored. glm::inverse goes through cofactors and the
    // determinant: ~3ε per cofactor, ~4ε in the determinant, then a rounding to T — allow 16ε.
    Rng rng;
    for (int i = 0; i < 100; ++i) {
        glm::dmat4 m = glm::translate(glm::dmat4(1.0), rng.unitVector() * 5.0);
        m = glm::rotate(m, rng.uniform(0, 2 * std::numbers::pi), rng.unitVector());
        const Mat3<T> nm = normalMatrix<T>(m);
        for (int c = 0; c < 3; ++c)
            for (int r = 0; r < 3; ++r) {
                CAPTURE(i, c, r);
                checkNear(nm[c][r], m[c][r], 0.0, 16 * eps<T>());
            }
    }
}

TEMPLATE_TEST_CASE("reference.normals.rescale.uniform_scale_gives_factor_s_and_a_unit_normal", "[unit]", float, double) {
    using T = TestType;
    // M = R·s·I (rotation by 37° about (1,2,3), s = 4 or 1/4). M⁻¹ = Rᵀ/s, whose rows have length
    // 1/s, so f = 1/(1/s) = s; the normal matrix shrinks unit normals to 1/s and f restores them.
    for (const double s : {4.0, 0.25}) {
        glm::dmat4 m = glm::rotate(glm::dmat4(1.0), 37.0 * std::numbers::pi / 180, glm::dvec3(1, 2, 3));
        m = glm::scale(m, glm::dvec3(s));
        const T f = rescaleFactor<T>(m);
        CAPTURE(s, double(f));
        checkNear(f, s, relTol<T>());
        const Mat3<T> nm = normalMatrix<T>(m);
        const Vec3<T> nObject = glm::normalize(v3<T>(-2, 1, 0.5));
        checkNear(glm::length(normalEye(nm, f, nObject, NormalOptions{})), 1 / s, relTol<T>());
        checkNear(glm::length(normalEye(nm, f, nObject, NormalOptions{.rescale = true})), 1.0, relTol<T>());
    }
}

TEMPLATE_TEST_CASE("reference.normals.rescale.differs_from_normalize_under_nonuniform_scale", "[unit]", float, double) {
    using T = TestType;
    // M = scale(1,1,2): M⁻¹ = diag(1,1,1/2), third row (0,0,1/2) → f = 2.
    //   n = (0,0,1): M⁻ᵀn = (0,0,1/2), rescaled (0,0,1) — unit, as RESCALE_NORMAL intends.
    //   n = (1,0,0): M⁻ᵀn = (1,0,0), rescaled (2,0,0) — not unit; NORMALIZE gives (1,0,0).
    const glm::dmat4 m = glm::scale(glm::dmat4(1.0), glm::dvec3(1, 1, 2));
    const T f = rescaleFactor<T>(m);
    CHECK(double(f) == 2.0);
    const Mat3<T> nm = normalMatrix<T>(m);
    CHECK(normalEye(nm, f, v3<T>(0, 0, 1), NormalOptions{.rescale = true}) == v3<T>(0, 0, 1));
    CHECK(normalEye(nm, f, v3<T>(1, 0, 0), NormalOptions{.rescale = true}) == v3<T>(2, 0, 0));
    CHECK(normalEye(nm, f, v3<T>(1, 0, 0), NormalOptions{.rescale = true, .normalize = true}) == v3<T>(1, 0, 0));
    CHECK(normalEye(nm, f, v3<T>(1, 0, 0), NormalOptions{.normalize = true}) == v3<T>(1, 0, 0));
}

TEMPLATE_TEST_CASE("reference.normals.normalize.gives_the_unit_vector_along_n_prime", "[unit]", float, double) {
    using T = TestType;
    // NORMALIZE: n'/‖n'‖ — unit length, parallel to n' (zero cross product), same sense.
    Rng rng;
    for (int i = 0; i < 1000; ++i) {
        const glm::dmat4 m = randomModelview(rng);
        const Mat3<T> nm = normalMatrix<T>(m);
        const Vec3<T> nObject = vec3Of<T>(rng.unitVector() * rng.uniform(0.1, 10));
        const Vec3<T> raw = normalEye(nm, T(1), nObject, NormalOptions{});
        const Vec3<T> unit = normalEye(nm, T(1), nObject, NormalOptions{.normalize = true});
        CAPTURE(i, double(glm::length(unit)));
        REQUIRE(std::abs(double(glm::length(unit)) - 1.0) <= 8 * eps<T>());
        REQUIRE(double(glm::length(glm::cross(unit, raw / glm::length(raw)))) <= 8 * eps<T>());
        REQUIRE(glm::dot(unit, raw) > T(0));
    }
}

TEMPLATE_TEST_CASE("reference.normals.zero_normal_stays_zero", "[stability]", float, double) {
    using T = TestType;
    // GL_NORMALIZE of (0,0,0) is 0/0; the reference keeps the zero vector, which lights nothing
    // diffuse or specular, instead of NaN.
    const glm::dmat4 m = glm::scale(glm::dmat4(1.0), glm::dvec3(3, 1, 0.5));
    const Vec3<T> n = normalEye(normalMatrix<T>(m), rescaleFactor<T>(m), Vec3<T>(T(0)),
                                NormalOptions{.rescale = true, .normalize = true});
    CHECK(n == Vec3<T>(T(0)));
    Light l = Light::defaults(0);
    Material mat;
    mat.specular = Color(1, 1, 1, 1);
    const LitColor<T> c = lit<T>(v3<T>(0, 0, -1), n, mat, LightModel{}, {l});
    // Only the ambient part: a_cm·a_cs = 0.2·0.2 = 0.04 (light 0's ambient is black).
    checkColor(c.primary, glm::dvec4(0.04, 0.04, 0.04, 1), relTol<T>());
}

TEST_CASE("reference.normals.normalize.huge_and_denormal_float_normals", "[stability]") {
    // (1, 2, 2)·k with k = 1e30 and k = 1e-40 (a float denormal): the unit vector is
    // (1/3, 2/3, 2/3). A naive n/‖n‖ fails on both: ‖n‖² = 9e60 overflows float to ∞ (→ 0),
    // and 9e-80 underflows to 0 (→ ∞/NaN). The modelview is a 90° turn about z, written with exact
    // entries, times 2: its inverse transpose is exact and the denormals stay exact (×1/2).
    glm::dmat4 m(0.0);
    m[0] = {0, 2, 0, 0};
    m[1] = {-2, 0, 0, 0};
    m[2] = {0, 0, 2, 0};
    m[3] = {0, 0, 0, 1};
    const Mat3<float> nm = normalMatrix<float>(m);
    // n·(turn about z)/2: (1,2,2) → (−2, 1, 2)/2; the unit result is (−2, 1, 2)/3.
    const glm::dvec3 kExpected(-2.0 / 3, 1.0 / 3, 2.0 / 3);
    for (const float k : {1e30f, 1e-40f}) {
        const Vec3<float> nObject = Vec3<float>(1, 2, 2) * k;
        CAPTURE(double(k));
        const float naiveLength = glm::length(nm * nObject);
        CHECK((!std::isfinite(naiveLength) || naiveLength == 0.0f));  // the hard case it is meant to be
        const Vec3<float> n = normalEye(nm, 1.0f, nObject, NormalOptions{.normalize = true});
        for (int i = 0; i < 3; ++i) checkNear(n[i], kExpected[i], 4 * eps<float>());
        checkNear(glm::length(n), 1.0, 4 * eps<float>());
    }
}

TEMPLATE_TEST_CASE("reference.normals.normalize.non_finite_components_give_zero", "[stability]", float, double) {
    using T = TestType;
    // A NaN or ∞ anywhere in the vector gives the zero vector, never NaN. (1, NaN, 0) used to get
    // through: std::max({1, NaN, 0}) is 1, so a check on the largest component alone missed it.
    const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
    for (const Vec3<T> v : {Vec3<T>(nan, 1, 0), Vec3<T>(1, nan, 0), Vec3<T>(1, 0, nan), Vec3<T>(inf, 1, 0),
                            Vec3<T>(1, -inf, 0)}) {
        CAPTURE(double(v.x), double(v.y), double(v.z));
        CHECK(safeNormalize(v) == Vec3<T>(T(0)));
    }
}
