// Hard cases of the normals (normals.h, surface_math.h, normalEye in lighting.h): zero, denormal
// and huge normals, degenerate and far-away triangles, concave and non-planar polygons, poles,
// the apex of a cone, implicit surfaces at extreme scales, and interpolated normals that cancel.
// Unit-vector errors are max-norm distances to the oracle's unit vector (absolute; components ≤ 1).
#include "stability_support.h"

#include "../render_helpers.h"
#include "glint/reference/lighting.h"
#include "glint/reference/normals.h"
#include "glint/reference/render.h"
#include "glint/reference/surface_math.h"
#include "glint/reference/surfaces.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace glint::stability {
namespace {

// safeNormalize's rounding: division by the largest component (ε/2 per component), the squared
// length of the scaled vector (γ₃ ≤ 3ε relative, halved by √), √ (ε/2) and the division (ε/2):
// under 4ε absolute on each unit component.
template <class T> constexpr double kUnitBound = 4 * eps<T>;

// Lighting with the normal n normalized (GL_NORMALIZE) under the identity modelview, one white
// directional light along ẑ, d_cm = 0.5, a_cm·a_cs = 0.25·0.2 = 0.05: 0.05 + 0.5·(n̂·ẑ)⁺.
template <class T> Vec4<T> litNormalized(const Vec3<T>& nObject) {
    const Vec3<T> n = normalEye(Mat3<T>(T(1)), T(1), nObject, NormalOptions{false, true});
    Light light = Light::defaults(0);
    Material m;
    m.ambient = Color(0.25, 0.25, 0.25, 1);
    m.diffuse = Color(0.5, 0.5, 0.5, 1);
    const std::vector<Light> lights{light};
    return lightVertex<T>(Vec3<T>(T(0)), n, m, LightModel{}, lights, Policy{}).primary;
}

// GL_NORMALIZE of the zero normal: 0/0 in GL and in the naive formula. Defined fallback: the zero
// normal, i.e. no diffuse or specular: the colour is the ambient 0.05 exactly (0.25·0.2 in T, whose
// rounding is the only error: ε/2·0.05). Bound: ε·0.05 absolute.
template <class T> Measure zeroNormal() {
    const Vec3<T> zero(T(0));
    CHECK_FALSE(finite(naiveNormalize(zero)));
    const Vec3<T> n = normalEye(Mat3<T>(T(1)), T(1), zero, NormalOptions{false, true});
    CHECK(n == zero);
    const Vec4<T> c = litNormalized(zero);
    CHECK(finite(c));
    return {maxAbsDiff(Vec3<T>(c), Vec3<long double>(0.05L)), eps<T> * 0.05};
}

TEST_CASE("stability.normals.zero_normal_normalize", "[stability]") {
    record("stability.normals.zero_normal_normalize", zeroNormal<float>(), zeroNormal<double>());
}

// A normal L·(1, 2, 2) normalized: the direction (1, 2, 2)/3 whatever L. Oracle: the T-rounded
// input normalized in long double (a denormal input keeps fewer digits; the oracle sees the same
// digits). Bound kUnitBound. The naive v/√(v·v) fails where v·v leaves T's normal range: for
// float below ~1e-19 (denormal or zero squares) and above ~1e19 (∞): 1e-40, 1e20, 1e30 give NaN
// or 0; at 1e-20 the squares are denormal and lose digits. Checked where it must fail.
//
// GL on this stack does what the naive formula does, with denormals flushed: Mesa normalizes as
// n·rsq(n·n) in float. Policy::normalization = rsqFlushToZero models it (the Mesa profiles), and
// scenes/deviations/normalize_tiny_huge.toml records it as a verified deviation on every backend
// (L = 1e-19: the normal is 6 % too long; 1e-20: +∞, saturated; 1e-40: NaN, ambient only; 1e19, 1e30: 0,
// ambient only); stability.normals.mesa_rsq_flush_to_zero below checks the model by hand. The
// zero normal, where GL's ambient-only result equals the defined fallback, is
// scenes/hard/zero_normals.toml.
template <class T> Measure scaledNormal(double length, bool naiveMustFail) {
    const Vec3<T> n(T(length), T(2 * length), T(2 * length));
    const Vec3<long double> oracle = exactUnit(wide(n));
    const Vec3<T> stable = normalEye(Mat3<T>(T(1)), T(1), n, NormalOptions{false, true});
    const double naiveErr = maxAbsDiff(naiveNormalize(n), oracle);
    const double err = maxAbsDiff(stable, oracle);
    std::cout << "  length " << length << (sizeof(T) == 4 ? " float" : " double") << ": naive error " << naiveErr
              << ", stable " << err << "\n";
    if (naiveMustFail) CHECK_FALSE(naiveErr <= kUnitBound<T>);
    // The lit colour is the one of the unit normal: 0.05 + 0.5·(2/3).
    const Vec4<T> c = litNormalized(n);
    CHECK(std::abs(double(c.r) - (0.05 + 0.5 * double(oracle.z))) <= 4 * eps<T>);
    return {err, kUnitBound<T>};
}

TEST_CASE("stability.normals.denormal_length_1e-40", "[stability]") {
    // 1e-40 is a float denormal (FLT_MIN = 1.2e-38); in double it is normal and the naive form
    // works, so the double run also probes 1e-160 (squares 1e-320, a double denormal).
    record("stability.normals.denormal_length_1e-40", scaledNormal<float>(1e-40, true),
           scaledNormal<double>(1e-40, false));
    CHECK(scaledNormal<double>(1e-160, true).error <= kUnitBound<double>);
}

TEST_CASE("stability.normals.length_1e-20", "[stability]") {
    record("stability.normals.length_1e-20", scaledNormal<float>(1e-20, false), scaledNormal<double>(1e-20, false));
}

TEST_CASE("stability.normals.length_1e20", "[stability]") {
    record("stability.normals.length_1e20", scaledNormal<float>(1e20, true), scaledNormal<double>(1e20, false));
}

// Policy::normalization = rsqFlushToZero against hand-derived float results for n = L·(1, 2, 2):
// L = 1e-19: x² = 1e-38 < 2^-126 flushes, n·n = 8e-38, n = (1, 2, 2)/√8 (to 4ε); L = 1e-20: every
// square flushes, rsq(0) = +∞, n = (+∞, +∞, +∞); L = 1e-40: the components flush, n = 0·∞ = NaN;
// L = 1e20: n·n = ∞, n = 0. Under VectorNormalization::safe every L gives (1, 2, 2)/3.
TEST_CASE("stability.normals.mesa_rsq_flush_to_zero", "[stability]") {
    const auto mesa = [](double length) {
        return normalEye(Mat3<float>(1.0f), 1.0f, Vec3<float>(float(length), float(2 * length), float(2 * length)),
                         NormalOptions{false, true, VectorNormalization::rsqFlushToZero});
    };
    // 1e-19: n/√(0 + 4e-38 + 4e-38) = (1, 2, 2)/√8, too long by 3/√8 ≈ 1.061.
    const float r = float(1 / std::sqrt(8.0));
    const Vec3<float> turned = mesa(1e-19);
    CAPTURE(turned.x, turned.y, turned.z);
    CHECK(std::abs(turned.x - r) <= 2 * eps<float>);
    CHECK(std::abs(turned.y - 2 * r) <= 4 * eps<float>);
    CHECK(std::abs(turned.z - 2 * r) <= 4 * eps<float>);
    const Vec3<float> infinite = mesa(1e-20);
    CHECK((std::isinf(infinite.x) && infinite.x > 0 && std::isinf(infinite.y) && std::isinf(infinite.z)));
    const Vec3<float> nan = mesa(1e-40);
    CHECK((std::isnan(nan.x) && std::isnan(nan.y) && std::isnan(nan.z)));
    CHECK(mesa(1e20) == Vec3<float>(0.0f));
    CHECK(mesa(1.0).z == normalEye(Mat3<float>(1.0f), 1.0f, Vec3<float>(1, 2, 2), NormalOptions{false, true}).z);
    // The negative side: the spec's normalization (VectorNormalization::safe) keeps (1, 2, 2)/3.
    // (A denormal input keeps fewer digits: the oracle is the float input's own direction.)
    for (double length : {1e-19, 1e-20, 1e-40, 1e20}) {
        const Vec3<float> in(float(length), float(2 * length), float(2 * length));
        const Vec3<float> safe = normalEye(Mat3<float>(1.0f), 1.0f, in, NormalOptions{false, true});
        CAPTURE(length, safe.x, safe.y, safe.z);
        CHECK(maxAbsDiff(safe, exactUnit(wide(in))) <= kUnitBound<float>);
    }
}

TEST_CASE("stability.normals.length_1e30", "[stability]") {
    // 1e30² overflows float; double overflows at 1e160² and is probed there.
    record("stability.normals.length_1e30", scaledNormal<float>(1e30, true), scaledNormal<double>(1e30, false));
    CHECK(scaledNormal<double>(1e160, true).error <= kUnitBound<double>);
}

// Nearly collinear: a = 0, b = (1, 1, 1), c = (0.5, 0.5 + δ, 0.5), δ = 2e-12: (b − a) × (c − a) =
// (−δ, 0, δ), area δ/√2 ≈ 1.4e-12 against a unit bounding box. In float 0.5 + 2e-12 rounds to 0.5:
// the triangle is exactly degenerate and the defined result is the zero vector (not NaN); in
// double the products are exact and 0.5 − (0.5 + δ) is exact (Sterbenz), so the direction
// (−1, 0, 1)/√2 comes out within kUnitBound. Oracle: the cross product of the T-rounded points in
// long double (exact: products of T values fit its 64-bit significand).
template <class T> Measure nearlyCollinear() {
    const Vec3<T> a(T(0)), b(T(1)), c(T(0.5), T(0.5 + 2e-12), T(0.5));
    const Vec3<long double> exact = glm::cross(wide(b) - wide(a), wide(c) - wide(a));
    const Vec3<long double> oracle = exactUnit(exact);
    const Vec3<T> n = unitFaceNormal(a, b, c);
    const std::vector<Vec3<T>> poly{a, b, c};
    const Vec3<T> newell = safeNormalize(newellNormal<T>(poly));
    CHECK(finite(n));
    CHECK(finite(newell));
    return {std::max(maxAbsDiff(n, oracle), maxAbsDiff(newell, oracle)), kUnitBound<T>};
}

TEST_CASE("stability.normals.nearly_collinear_triangle", "[stability]") {
    record("stability.normals.nearly_collinear_triangle", nearlyCollinear<float>(), nearlyCollinear<double>());
}

// A triangle of size ~4 at distance ~D from the origin: O + (0,0,0), O + (4.1, 0.3, 1.7),
// O + (0.6, 3.9, 2.2), O = D·(1, 1.1, 0.9), each point rounded to T (D = 1e6 and 1e7). Oracle:
// the cross product of the T-rounded points' differences in long double (the differences are
// exact there; the products of 53-bit values round at 2^−64). The unshifted Newell sums
// (z_i + z_j) ~ 2D round by ulp(2D) each, and the products (~4·2D) by ulp(8D); the sum cancels to
// a result of ~16, so the relative error is about ulp(8D)/16 — 3e-2 in float at 1e6, 1e-9 in
// double at 1e7. After the centroid shift every difference p_i − c is exact (Sterbenz) and the
// terms are of the size of the result. Bound for the shifted form: 2·kUnitBound (the small
// products and sums round, then the normalization). The plain cross product of edge vectors
// (b − a) × (c − a) is as good: b − a is exact by the same argument.
template <class T> Measure newellFar(double distance) {
    const glm::dvec3 o = distance * glm::dvec3(1, 1.1, 0.9);
    const std::vector<Vec3<T>> p{vec3Of<T>(o), vec3Of<T>(o + glm::dvec3(4.1, 0.3, 1.7)),
                                 vec3Of<T>(o + glm::dvec3(0.6, 3.9, 2.2))};
    const Vec3<long double> oracle = exactUnit(glm::cross(wide(p[1]) - wide(p[0]), wide(p[2]) - wide(p[0])));
    const double stable = maxAbsDiff(safeNormalize(newellNormal<T>(p)), oracle);
    const double naive = maxAbsDiff(safeNormalize(newellNormalUnshifted<T>(p)), oracle);
    const double cross = maxAbsDiff(unitFaceNormal(p[0], p[1], p[2]), oracle);
    std::cout << "  D = " << distance << (sizeof(T) == 4 ? " float" : " double") << ": unshifted Newell error "
              << naive << ", centroid-shifted " << stable << ", edge cross product " << cross << "\n";
    CHECK(naive > 2 * kUnitBound<T>);  // the shift is needed
    CHECK(cross <= 2 * kUnitBound<T>);
    return {stable, 2 * kUnitBound<T>};
}

TEST_CASE("stability.normals.newell_far_from_origin_1e6", "[stability]") {
    record("stability.normals.newell_far_from_origin_1e6", newellFar<float>(1e6), newellFar<double>(1e6));
}

TEST_CASE("stability.normals.newell_far_from_origin", "[stability]") {
    record("stability.normals.newell_far_from_origin", newellFar<float>(1e7), newellFar<double>(1e7));
}

// The vector area Σ p_i × p_{i+1} / 2 in long double: the oracle of Newell's method for any closed
// polygon, planar or not (origin-independent, so no shift is needed at this precision).
template <class T> Vec3<long double> vectorArea(const std::vector<Vec3<T>>& p) {
    Vec3<long double> a(0);
    for (std::size_t i = 0; i < p.size(); ++i) a += glm::cross(wide(p[i]), wide(p[(i + 1) % p.size()]));
    return a / 2.0L;
}

// A rotation taking ẑ to normalize(1, 2, 3), applied in long double, so that the polygons below do
// not lie in a coordinate plane.
Vec3<long double> tilt(Vec3<long double> q) {
    const Vec3<long double> z = exactUnit(Vec3<long double>(1, 2, 3));
    const Vec3<long double> x = exactUnit(glm::cross(Vec3<long double>(0, 1, 0), z));
    const Vec3<long double> y = glm::cross(z, x);
    return q.x * x + q.y * y + q.z * z;
}

template <class T> std::vector<Vec3<T>> tilted(std::initializer_list<Vec3<long double>> points) {
    std::vector<Vec3<T>> out;
    for (const Vec3<long double>& q : points) {
        const Vec3<long double> r = tilt(q);
        out.emplace_back(T(r.x), T(r.y), T(r.z));
    }
    return out;
}

// Concave arrowhead (0,0), (2,1), (4,0), (2,3), counter-clockwise (shoelace area 4), tilted: the
// first three points turn clockwise, so their cross product points exactly the wrong way (error ≈
// 2 in the max norm); Newell's sum is the vector area. Bound 2·kUnitBound.
template <class T> Measure newellConcave() {
    const std::vector<Vec3<T>> p = tilted<T>({{0, 0, 0}, {2, 1, 0}, {4, 0, 0}, {2, 3, 0}});
    const Vec3<long double> oracle = exactUnit(vectorArea(p));
    const double stable = maxAbsDiff(safeNormalize(newellNormal<T>(p)), oracle);
    const double naive = maxAbsDiff(unitFaceNormal(p[0], p[1], p[2]), oracle);
    std::cout << "  concave: first-three cross product error " << naive << ", Newell " << stable << "\n";
    CHECK(naive > 1.0);
    return {stable, 2 * kUnitBound<T>};
}

TEST_CASE("stability.normals.newell_concave", "[stability]") {
    record("stability.normals.newell_concave", newellConcave<float>(), newellConcave<double>());
}

// Non-planar quad (0,0,0), (1,0,0.3), (1,1,−0.2), (0,1,0.4), tilted. Its vector area is the
// orientation of the least-squares plane; the first three points give another plane (error ~0.2).
// Bound 2·kUnitBound.
template <class T> Measure newellNonPlanar() {
    const std::vector<Vec3<T>> p = tilted<T>({{0, 0, 0}, {1, 0, 0.3L}, {1, 1, -0.2L}, {0, 1, 0.4L}});
    const Vec3<long double> oracle = exactUnit(vectorArea(p));
    const double stable = maxAbsDiff(safeNormalize(newellNormal<T>(p)), oracle);
    const double naive = maxAbsDiff(unitFaceNormal(p[0], p[1], p[2]), oracle);
    std::cout << "  non-planar: first-three cross product error " << naive << ", Newell " << stable << "\n";
    CHECK(naive > 0.05);
    return {stable, 2 * kUnitBound<T>};
}

TEST_CASE("stability.normals.newell_non_planar", "[stability]") {
    record("stability.normals.newell_non_planar", newellNonPlanar<float>(), newellNonPlanar<double>());
}

// Repeated vertices: the polygon (a, a, b, c, c). The first three points (a, a, b) have no area:
// the defined face normal is the zero vector; Newell's terms for the zero-length edges vanish, so it
// gives the triangle (a, b, c)'s normal. smoothNormals over a mesh with a repeated-index triangle
// (0, 0, 1) ignores it (atan2(0, 0) = 0 weights it 0 under angle weighting; its area is 0).
// Oracle: the triangle's exact normal. Bound 2·kUnitBound.
template <class T> Measure repeatedVertices() {
    const Vec3<T> a(T(0.1), T(0.2), T(0.3)), b(T(1.3), T(0.1), T(0.2)), c(T(0.4), T(1.5), T(0.6));
    const std::vector<Vec3<T>> p{a, a, b, c, c};
    const Vec3<long double> oracle = exactUnit(glm::cross(wide(b) - wide(a), wide(c) - wide(a)));
    CHECK(unitFaceNormal(a, a, b) == Vec3<T>(T(0)));
    double err = maxAbsDiff(safeNormalize(newellNormal<T>(p)), oracle);
    const std::vector<Vec3<T>> positions{a, b, c};
    const std::vector<std::uint32_t> triangles{0, 1, 2, 0, 0, 1};
    for (VertexWeighting w : {VertexWeighting::area, VertexWeighting::angle}) {
        for (const Vec3<T>& n : smoothNormals<T>(positions, triangles, w)) {
            CHECK(finite(n));
            err = std::max(err, maxAbsDiff(n, oracle));
        }
    }
    return {err, 2 * kUnitBound<T>};
}

TEST_CASE("stability.normals.repeated_vertices", "[stability]") {
    record("stability.normals.repeated_vertices", repeatedVertices<float>(), repeatedVertices<double>());
}

// Sphere poles: ∂φ/∂u = r cos v (−sin u, cos u, 0) vanishes at v = ±π/2 and the parametric normal
// ∂φ/∂u × ∂φ/∂v = r² cos v · φ/r goes to 0 with it; its direction is still φ/r arbitrarily close to
// the pole (no cancellation: each component is a product, and cross.z = r² cos v sin v (sin²u +
// cos²u) adds two like-signed terms). Measured at v = π/2 − 10^−k, k = 1…7 (float stops at 1e-7:
// π/2 − 1e-8 rounds to π/2 there, where cos(float(π/2)) = −4.4e-8 < 0 flips the direction —
// the reason tessellate() does not evaluate the formula at the pole but substitutes ±ẑ, checked
// below in double on the mesh). Oracle: φ(u, v)/r in long double at the T-rounded (u, v).
// Bound: the rounding of cos and sin (1 ulp each) and of the products: 2·kUnitBound.
template <class T> Measure spherePole() {
    const Sphere<T> sphere{T(1)};
    const T u = T(0.7);
    double err = 0;
    for (int k = 1; k <= 7; ++k) {
        for (int sign : {1, -1}) {
            const T v = T(sign * (std::numbers::pi / 2 - std::pow(10.0, -k)));
            const long double lv = v, lu = u;
            const Vec3<long double> oracle(std::cos(lv) * std::cos(lu), std::cos(lv) * std::sin(lu), std::sin(lv));
            err = std::max(err, maxAbsDiff(safeNormalize(sphere.normalDirection(u, v)), oracle));
        }
    }
    return {err, 2 * kUnitBound<T>};
}

TEST_CASE("stability.normals.sphere_pole", "[stability]") {
    record("stability.normals.sphere_pole", spherePole<float>(), spherePole<double>());
    // The tessellated sphere: every normal finite and equal to the position over the radius (within
    // the double bound), the pole vertices exactly ±ẑ.
    SurfaceDesc s;
    s.kind = SurfaceKind::sphere;
    s.radius = 0.8;
    s.segments = {16, 8};
    for (NormalSource src : {NormalSource::parametric, NormalSource::parametricNumeric, NormalSource::implicit}) {
        const Mesh mesh = tessellate(s, src);
        int poles = 0;
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
            const glm::dvec3 p = mesh.positions[i] / 0.8, n = mesh.normals[i];
            CAPTURE(int(src), i, p.x, p.y, p.z, n.x, n.y, n.z);
            CHECK(std::isfinite(n.x + n.y + n.z));
            if (p.x == 0 && p.y == 0) {
                ++poles;
                CHECK(n == glm::dvec3(0, 0, p.z > 0 ? 1 : -1));
            }
            CHECK(glm::length(n - p) <= 1e-6);  // numeric partials: h²-truncation ≈ 1e-11, rounding ε^(2/3)
        }
        CHECK(poles > 0);
    }
}

// The double cone f = x² + y² − z², ∇f = 2(x, y, −z), which vanishes at the apex. (No built-in
// surface has a point with ∇f = 0, so the cone is defined here.)
template <class T> struct DoubleCone {
    [[nodiscard]] T value(const Vec3<T>& x) const { return x.x * x.x + x.y * x.y - x.z * x.z; }
    [[nodiscard]] Vec3<T> gradient(const Vec3<T>& x) const { return T(2) * Vec3<T>(x.x, x.y, -x.z); }
};

// On the cone at t·(0.6, 0.8, 1), t = 1e-1 … 1e-30, both nappes: ∇f/‖∇f‖ = (0.6, 0.8, −1)/√2·sgn
// whatever t — a limit that exists along every ray to the apex but differs between rays. At the
// apex itself ∇f = 0 and the central difference is 0 too: the defined fallback is the zero normal
// (ambient only), never NaN. Oracle: the T-rounded gradient normalized in long double (×2 is exact,
// also for denormals). Bound kUnitBound. The naive normalization fails from t ≈ 1e-20 in float.
template <class T> Measure coneApex() {
    const DoubleCone<T> cone;
    double err = 0;
    for (double t : {1e-1, 1e-7, 1e-20, 1e-30, -1e-30, -1e-7}) {
        const Vec3<T> x(T(0.6 * t), T(0.8 * t), T(t));
        const Vec3<T> g = cone.gradient(x);
        err = std::max(err, maxAbsDiff(safeNormalize(g), exactUnit(wide(g))));
    }
    const Vec3<T> g30 = cone.gradient(Vec3<T>(T(0.6e-30), T(0.8e-30), T(1e-30)));
    if constexpr (sizeof(T) == sizeof(float)) CHECK_FALSE(maxAbsDiff(naiveNormalize(g30), exactUnit(wide(g30))) <= kUnitBound<T>);
    const Vec3<T> apex(T(0));
    CHECK(safeNormalize(cone.gradient(apex)) == apex);
    CHECK(safeNormalize(numericGradient(cone, apex, balancedStep(T(1)))) == apex);
    return {err, kUnitBound<T>};
}

TEST_CASE("stability.normals.cone_apex", "[stability]") {
    record("stability.normals.cone_apex", coneApex<float>(), coneApex<double>());
}

// A sphere of radius R = 1e-6 or 1e6 at x = R·(0.36, 0.48, 0.8). The analytic ∇f = 2x scales with
// R but its direction does not (bound kUnitBound). The central difference with the step scaled to
// the surface, h = ε^(1/3)·R (balancedStep(R)), is exact for a quadratic but for rounding: each
// f(x ± h e_k) = ‖·‖² − R² is off by ≤ 4ε·2R², so the difference quotient by 8εR²/h and its
// direction by √3·4εR/h ≈ 7ε^(2/3): bound 8ε^(2/3). With the unit-scale step h = ε^(1/3) the
// rounding term 4ε(R² + h²)/(h·R) is ~ε^(2/3)/R at R = 1e6 (≫ 1: garbage), shown past the bound;
// at R = 1e-6 it is ~4ε·h/R (float: 2e-3 by this estimate, 9e-5 measured — within the stable bound,
// since the sphere's quadratic has no truncation error: printed, not asserted).
template <class T> Measure implicitScaled(double scale) {
    const Sphere<T> sphere{T(scale)};
    const Vec3<T> x(T(0.36 * scale), T(0.48 * scale), T(0.8 * scale));
    const Vec3<long double> oracle = exactUnit(wide(x));
    const double analytic = maxAbsDiff(safeNormalize(sphere.gradient(x)), oracle);
    CHECK(analytic <= kUnitBound<T>);
    const double numeric = maxAbsDiff(safeNormalize(numericGradient(sphere, x, balancedStep(T(scale)))), oracle);
    const double naive = maxAbsDiff(safeNormalize(numericGradient(sphere, x, balancedStep(T(1)))), oracle);
    const double bound = 8 * std::pow(eps<T>, 2.0 / 3.0);
    std::cout << "  R = " << scale << (sizeof(T) == 4 ? " float" : " double") << ": analytic " << analytic
              << ", central differences with h = ε^(1/3)R " << numeric << ", with h = ε^(1/3) " << naive << "\n";
    if (scale > 1) CHECK(naive > bound);
    return {std::max(analytic, numeric), bound};
}

TEST_CASE("stability.normals.implicit_scaled_1e-6", "[stability]") {
    record("stability.normals.implicit_scaled_1e-6", implicitScaled<float>(1e-6), implicitScaled<double>(1e-6));
}

TEST_CASE("stability.normals.implicit_scaled_1e6", "[stability]") {
    record("stability.normals.implicit_scaled_1e6", implicitScaled<float>(1e6), implicitScaled<double>(1e6));
}

// Interpolated normals that cancel: Phong shading between vertex normals ẑ and −ẑ. Halfway the
// interpolated normal is exactly 0 (0.5·1 + 0.5·(−1)); the naive renormalization is 0/0, the
// defined one the zero normal: ambient only, the same 0.05 as the dark side, so the colour is
// continuous there. Oracle 0.05 (bound ε·0.05, the rounding of 0.25·0.2).
template <class T> Measure cancellingNormals() {
    const Vec3<T> n0(T(0), T(0), T(1)), n1(T(0), T(0), T(-1));
    const Vec3<T> mid = T(0.5) * n0 + T(0.5) * n1;
    CHECK_FALSE(finite(naiveNormalize(mid)));
    const Vec4<T> c = litNormalized(mid);
    return {maxAbsDiff(Vec3<T>(c), Vec3<long double>(0.05L)), eps<T> * 0.05};
}

TEST_CASE("stability.normals.phong_cancelling_normals", "[stability]") {
    record("stability.normals.phong_cancelling_normals", cancellingNormals<float>(), cancellingNormals<double>());
    // Through the renderer: a window-aligned 8×4 rectangle, left edge x = 0.5 with normal ẑ, right
    // edge x = 6.5 with −ẑ, Phong shading, white light along ẑ. Column 3 (centre 3.5) is halfway:
    // n = 0. Every pixel must be finite and one of the two legal colours: lit 0.05 + 0.5·n̂·ẑ with
    // n̂ = ẑ (0.55), or 0.05 (n̂ = −ẑ, or the zero normal); left of the middle lit, right dark.
    SceneDesc s = test::windowScene(8, 4);
    s.lighting = true;
    s.shadeModel = ShadeModel::phong;
    s.lightModel.ambient = Color(0.2, 0.2, 0.2, 1);
    s.lights.push_back({.light = Light::defaults(0)});
    s.frontMaterial.ambient = s.backMaterial.ambient = Color(0.25, 0.25, 0.25, 1);
    s.frontMaterial.diffuse = s.backMaterial.diffuse = Color(0.5, 0.5, 0.5, 1);
    ObjectDesc o = test::object(Primitive::triangles, {{0.5, 0, 0}, {6.5, 0, 0}, {6.5, 4, 0},
                                                       {0.5, 0, 0}, {6.5, 4, 0}, {0.5, 4, 0}});
    o.normals = {{0, 0, 1}, {0, 0, -1}, {0, 0, -1}, {0, 0, 1}, {0, 0, -1}, {0, 0, 1}};
    s.objects.push_back(o);
    const RefImage img = render(s, Policy{});
    double err = 0;
    for (const glm::vec4& c : img.color.pixels) REQUIRE(std::isfinite(c.r + c.g + c.b + c.a));
    // Columns 0 and 6 have their centres on the rectangle's vertical edges (fill rule): skipped.
    for (int y = 0; y < 4; ++y)
        for (int x = 1; x <= 5; ++x) {
            const glm::vec4 c = img.color.at(x, y);
            CAPTURE(x, y, c.r, c.g, c.b, c.a);
            const double lit = std::abs(double(c.r) - 0.55), dark = std::abs(double(c.r) - 0.05);
            const double e = x < 3 ? lit : x > 3 ? dark : std::min(lit, dark);
            err = std::max(err, e);
        }
    std::cout << "  rendered: worst distance to the legal colour " << err << " (bound " << 4 * eps<float> << ")\n";
    CHECK(err <= 4 * eps<float>);
}

}  // namespace
}  // namespace glint::stability
