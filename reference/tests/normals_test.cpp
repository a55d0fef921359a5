// Normals from geometry (normals.h): cross products, Newell's area vector and smooth vertex
// normals, each against hand-derived values or closed forms (shoelace areas).
#include "glint/reference/normals.h"
#include "glint/reference/surfaces.h"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

using namespace glint;

namespace {

double angleBetween(const glm::dvec3& a, const glm::dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// Seeded from the test's name, so a failure reproduces (STYLE.md 12).
std::mt19937_64 rngFor(const char* name) { return std::mt19937_64(std::hash<std::string>{}(name)); }

}  // namespace

TEST_CASE("reference.normals.face_normal_hand_values", "[unit]") {
    // Right triangle in z = 0 with legs 2 and 3: (2,0,0) × (0,3,0) = (0, 0, 6) = 2·area·ẑ.
    CHECK(faceNormal(glm::dvec3(0, 0, 0), glm::dvec3(2, 0, 0), glm::dvec3(0, 3, 0)) == glm::dvec3(0, 0, 6));
    // The triangle through the unit points: (b − a) = (−1, 1, 0), (c − a) = (−1, 0, 1);
    // × = (1·1 − 0·0, 0·(−1) − (−1)·1, (−1)·0 − 1·(−1)) = (1, 1, 1).
    const glm::dvec3 a(1, 0, 0), b(0, 1, 0), c(0, 0, 1);
    CHECK(faceNormal(a, b, c) == glm::dvec3(1, 1, 1));
    // Clockwise winding flips it.
    CHECK(faceNormal(a, c, b) == glm::dvec3(-1, -1, -1));
    const glm::dvec3 unit = unitFaceNormal(a, b, c);
    CAPTURE(unit.x, unit.y, unit.z);
    CHECK(glm::length(unit - glm::dvec3(1 / std::sqrt(3.0))) < 1e-15);
    // Float path: the same exact integers.
    CHECK(faceNormal(glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1)) == glm::vec3(1, 1, 1));
}

TEST_CASE("reference.normals.degenerate_triangle_has_zero_normal_not_nan", "[unit][stability]") {
    // Collinear points: the cross product is exactly 0 and normalizing it must not give NaN.
    const glm::dvec3 n = unitFaceNormal(glm::dvec3(0, 0, 0), glm::dvec3(1, 1, 1), glm::dvec3(2, 2, 2));
    CHECK(n == glm::dvec3(0.0));
    const glm::dvec3 m = unitFaceNormal(glm::dvec3(1, 2, 3), glm::dvec3(1, 2, 3), glm::dvec3(1, 2, 3));
    CHECK(m == glm::dvec3(0.0));
    const std::array<glm::dvec3, 2> two{glm::dvec3(0), glm::dvec3(1)};
    CHECK(newellNormal<double>(two) == glm::dvec3(0.0));
}

TEST_CASE("reference.normals.newell_equals_cross_product_for_triangles", "[unit]") {
    // Σ p_i × p_{i+1} over a triangle is a×b + b×c + c×a = (b − a) × (c − a) identically.
    std::mt19937_64 rng = rngFor("reference.normals.newell_equals_cross_product_for_triangles");
    std::uniform_real_distribution<double> coord(-3, 3);
    for (int trial = 0; trial < 200; ++trial) {
        const std::array<glm::dvec3, 3> p{glm::dvec3(coord(rng), coord(rng), coord(rng)),
                                          glm::dvec3(coord(rng), coord(rng), coord(rng)),
                                          glm::dvec3(coord(rng), coord(rng), coord(rng))};
        const glm::dvec3 cross = faceNormal(p[0], p[1], p[2]);
        const glm::dvec3 newell = newellNormal<double>(p);
        CAPTURE(trial, cross.x, cross.y, cross.z, newell.x, newell.y, newell.z);
        // Both are sums of a few products of coordinates ≤ 6 in size: a few ulps of 36.
        CHECK(glm::length(newell - cross) < 1e-13);
    }
}

TEST_CASE("reference.normals.newell_of_planar_ngon_is_twice_area_times_normal", "[unit]") {
    // An irregular convex heptagon in the plane, counter-clockwise, its area by the shoelace
    // formula A = ½ Σ (x_i y_{i+1} − x_{i+1} y_i), then rotated and moved into 3D: Newell must
    // give 2·A times the rotated ẑ.
    const std::vector<glm::dvec2> flat{{3, 0}, {2, 2}, {0, 3}, {-2, 2.5}, {-3, 0}, {-1, -2}, {2, -2}};
    double shoelace = 0;
    for (std::size_t i = 0; i < flat.size(); ++i) {
        const glm::dvec2 p = flat[i], q = flat[(i + 1) % flat.size()];
        shoelace += p.x * q.y - q.x * p.y;
    }
    const double area = shoelace / 2;
    // Rotation about the axis (1, 2, 2)/3 by 40°, built by Rodrigues' formula.
    const glm::dvec3 k = glm::dvec3(1, 2, 2) / 3.0;
    const double theta = 40 * std::numbers::pi / 180;
    const auto rotate = [&](const glm::dvec3& v) {
        return v * std::cos(theta) + glm::cross(k, v) * std::sin(theta) +
               k * glm::dot(k, v) * (1 - std::cos(theta));
    };
    const glm::dvec3 offset(5, -7, 11);
    std::vector<glm::dvec3> polygon;
    for (const glm::dvec2& p : flat) polygon.push_back(rotate(glm::dvec3(p, 0)) + offset);
    const glm::dvec3 expected = 2 * area * rotate(glm::dvec3(0, 0, 1));
    const glm::dvec3 newell = newellNormal<double>(polygon);
    CAPTURE(area, expected.x, expected.y, expected.z, newell.x, newell.y, newell.z);
    // Hand: the seven terms x_i y_{i+1} − x_{i+1} y_i are 6, 6, 6, 7.5, 6, 6, 6 → A = 43.5 / 2.
    CHECK(area == 21.75);
    CHECK(glm::length(newell - expected) < 1e-12 * area);
}

TEST_CASE("reference.normals.newell_nonplanar_quad_hand_value", "[unit]") {
    // Quad (0,0,0) (1,0,0) (1,1,1) (0,1,0), one corner lifted. Newell's sums edge by edge
    // (p0→p1, p1→p2, p2→p3, p3→p0):
    //   n_x = Σ (y_i − y_j)(z_i + z_j) = 0 + (0−1)(0+1) + (1−1)(1+0) + (1−0)(0+0) = −1
    //   n_y = Σ (z_i − z_j)(x_i + x_j) = 0 + (0−1)(1+1) + (1−0)(1+0) + 0            = −1
    //   n_z = Σ (x_i − x_j)(y_i + y_j) = (0−1)·0 + 0 + (1−0)(1+1) + 0               =  2
    // which is also the cross product of the diagonals (1,1,1) × (−1,1,0).
    const std::array<glm::dvec3, 4> quad{glm::dvec3(0, 0, 0), glm::dvec3(1, 0, 0), glm::dvec3(1, 1, 1),
                                         glm::dvec3(0, 1, 0)};
    const glm::dvec3 n = newellNormal<double>(quad);
    CAPTURE(n.x, n.y, n.z);
    CHECK(glm::length(n - glm::dvec3(-1, -1, 2)) < 1e-15);
    CHECK(newellNormalUnshifted<double>(quad) == glm::dvec3(-1, -1, 2));
    // The cross product of the first three corners, (1,0,0) × (1,1,1) = (0, −1, 1), is a
    // different answer, so a Newell that fell back to it would fail here.
    CHECK(faceNormal(quad[0], quad[1], quad[2]) == glm::dvec3(0, -1, 1));
}

TEST_CASE("reference.normals.newell_orients_concave_polygon", "[unit]") {
    // The L-shaped hexagon (2,0) (2,1) (1,1) (1,2) (0,2) (0,0), counter-clockwise, area 3,
    // listed from (2,1) so that the first three corners turn at the reflex corner (1,1): their
    // cross product is (−1,0,0) × (−1,1,0) = (0, 0, −1), pointing the wrong way.
    const std::array<glm::dvec3, 6> lShape{glm::dvec3(2, 1, 0), glm::dvec3(1, 1, 0), glm::dvec3(1, 2, 0),
                                           glm::dvec3(0, 2, 0), glm::dvec3(0, 0, 0), glm::dvec3(2, 0, 0)};
    const glm::dvec3 cross = faceNormal(lShape[0], lShape[1], lShape[2]);
    const glm::dvec3 newell = newellNormal<double>(lShape);
    CAPTURE(cross.z, newell.x, newell.y, newell.z);
    CHECK(cross == glm::dvec3(0, 0, -1));
    CHECK(glm::length(newell - glm::dvec3(0, 0, 6)) < 1e-14);  // 2 × area 3, +ẑ
}

TEST_CASE("reference.normals.newell_centroid_shift_far_from_origin", "[unit][stability]") {
    // A triangle of size 4 at 1e7 in float, corners at integer offsets (exact in float, whose ulp
    // at 1e7 is 1): the true normal is (4,0,1) × (0,4,2) = (0·2 − 1·4, 1·0 − 4·2, 4·4 − 0·0)
    // = (−4, −8, 16). Unshifted, every sum z_i + z_j ≈ 2e7 is rounded to a multiple of 2, and the
    // products, ~8e7, to multiples of 8 — errors the size of the answer. Shifted, p_i − c is
    // exact (Sterbenz) and the sums are of numbers ≤ 4.
    const float big = 1e7f;
    const std::array<glm::vec3, 3> tri{glm::vec3(big, big, big), glm::vec3(big + 4, big, big + 1),
                                       glm::vec3(big, big + 4, big + 2)};
    const glm::dvec3 exact(-4, -8, 16);
    const glm::dvec3 shifted(newellNormal<float>(tri));
    const glm::dvec3 unshifted(newellNormalUnshifted<float>(tri));
    const double shiftedError = glm::length(shifted - exact) / glm::length(exact);
    const double unshiftedError = glm::length(unshifted - exact) / glm::length(exact);
    CAPTURE(shifted.x, shifted.y, shifted.z, unshifted.x, unshifted.y, unshifted.z, shiftedError,
            unshiftedError);
    // The centroid (3e7 + 6)/3 itself rounds, but Newell is translation-invariant, and the shifted
    // coordinates are within 4 of 0 with ulp ≤ 2^-21: a relative error ~1e-6 at most.
    CHECK(shiftedError < 1e-5);
    CHECK(unshiftedError > 0.1);  // the demonstration: the textbook formula loses the answer
    // The same in double at 6e15 ∈ [2^52, 2^53), where the ulp is 1 as it is for float at 1e7.
    const double bigD = 6e15;
    const std::array<glm::dvec3, 3> triD{glm::dvec3(bigD, bigD, bigD), glm::dvec3(bigD + 4, bigD, bigD + 1),
                                         glm::dvec3(bigD, bigD + 4, bigD + 2)};
    CHECK(glm::length(newellNormal<double>(triD) - exact) < 1e-6);
    CHECK(glm::length(newellNormalUnshifted<double>(triD) - exact) > 1.0);
}

TEST_CASE("reference.normals.smooth_weightings_hand_values", "[unit]") {
    // Two triangles share vertex 0 at the origin: T1 = (0, e_x, e_y) in z = 0 with
    // (b−a)×(c−a) = e_x × e_y = (0,0,1) (area ½), and T2 = (0, e_y, 2e_z) in x = 0 with
    // e_y × 2e_z = (2,0,0) (area 1). Area-weighted: (2,0,1)/√5. Both angles at the origin are
    // 90°, so angle-weighted: (π/2)(0,0,1) + (π/2)(1,0,0) → (1,0,1)/√2.
    const std::vector<glm::dvec3> positions{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 2}};
    const std::vector<std::uint32_t> triangles{0, 1, 2, 0, 2, 3};
    const auto area = smoothNormals<double>(positions, triangles, VertexWeighting::area);
    const auto angle = smoothNormals<double>(positions, triangles, VertexWeighting::angle);
    CAPTURE(area[0].x, area[0].y, area[0].z, angle[0].x, angle[0].y, angle[0].z);
    CHECK(glm::length(area[0] - glm::dvec3(2, 0, 1) / std::sqrt(5.0)) < 1e-15);
    CHECK(glm::length(angle[0] - glm::dvec3(1, 0, 1) / std::sqrt(2.0)) < 1e-15);
    // Vertex 1 is in T1 only, vertex 3 in T2 only: their own face normals.
    CHECK(glm::length(area[1] - glm::dvec3(0, 0, 1)) < 1e-15);
    CHECK(glm::length(angle[3] - glm::dvec3(1, 0, 0)) < 1e-15);
}

TEST_CASE("reference.normals.angle_weighting_ignores_how_a_face_is_split", "[unit]") {
    // Vertex v = origin with two faces: a triangle in the plane x = 0, and the unit square in
    // z = 0, (v, e_x, e_x + e_y, e_y). The square split through v gives v two triangles of area
    // ½ each; split along the other diagonal it gives v one triangle (v, e_x, e_y) of area ½ —
    // the area weight of the square halves, but v's angle in it stays 90° either way.
    const std::vector<glm::dvec3> positions{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}};
    const std::vector<std::uint32_t> throughV{0, 1, 2, 0, 2, 3, 0, 3, 4};
    const std::vector<std::uint32_t> otherDiagonal{0, 1, 3, 1, 2, 3, 0, 3, 4};
    const auto angleA = smoothNormals<double>(positions, throughV, VertexWeighting::angle);
    const auto angleB = smoothNormals<double>(positions, otherDiagonal, VertexWeighting::angle);
    const auto areaA = smoothNormals<double>(positions, throughV, VertexWeighting::area);
    const auto areaB = smoothNormals<double>(positions, otherDiagonal, VertexWeighting::area);
    CAPTURE(angleA[0].x, angleA[0].z, angleB[0].x, angleB[0].z, areaA[0].x, areaA[0].z, areaB[0].x, areaB[0].z);
    // Angle weights: 90°·ẑ (square) + 90°·x̂ (the triangle (0, e_y, e_z) has normal e_y × e_z = x̂).
    CHECK(glm::length(angleA[0] - glm::dvec3(1, 0, 1) / std::sqrt(2.0)) < 1e-15);
    CHECK(glm::length(angleB[0] - angleA[0]) < 1e-15);
    // Area weights (cross products, 2·area each): through v, ẑ + ẑ + x̂ = (1, 0, 2) → /√5;
    // the other diagonal, ẑ + x̂ = (1, 0, 1) → /√2.
    CHECK(glm::length(areaA[0] - glm::dvec3(1, 0, 2) / std::sqrt(5.0)) < 1e-15);
    CHECK(glm::length(areaB[0] - glm::dvec3(1, 0, 1) / std::sqrt(2.0)) < 1e-15);
}

TEST_CASE("reference.normals.smooth_skips_zero_area_triangles", "[unit][stability]") {
    // A zero-area triangle (0, 1, 1) must neither contribute nor poison the sum with NaN; a
    // position used by no triangle gets the zero vector.
    const std::vector<glm::dvec3> positions{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}};
    const std::vector<std::uint32_t> triangles{0, 1, 2, 0, 1, 1};
    for (VertexWeighting w : {VertexWeighting::area, VertexWeighting::angle}) {
        const auto n = smoothNormals<double>(positions, triangles, w);
        CHECK(n[0] == glm::dvec3(0, 0, 1));
        CHECK(n[1] == glm::dvec3(0, 0, 1));
        CHECK(n[3] == glm::dvec3(0.0));
    }
}

TEST_CASE("reference.normals.link_newell_equals_area_weighted_on_closed_meshes", "[unit]") {
    // Round a closed fan the Newell terms of the link edges sum to Σ (a − v) × (b − v), the
    // area-weighted sum: the two methods agree to rounding on a closed mesh.
    SurfaceDesc torus;
    torus.kind = SurfaceKind::torus;
    torus.segments = {24, 12};
    for (const SurfaceDesc& s : {torus, SurfaceDesc{}}) {
        const IndexedMesh mesh = tessellateIndexed(s);
        const auto link = linkNewellNormals<double>(mesh.positions, mesh.triangles);
        const auto area = smoothNormals<double>(mesh.positions, mesh.triangles, VertexWeighting::area);
        double worst = 0;
        for (std::size_t i = 0; i < link.size(); ++i) worst = std::max(worst, angleBetween(link[i], area[i]));
        CAPTURE(worst);
        CHECK(worst < 1e-13);
    }
}

TEST_CASE("reference.normals.smooth_normals_in_float_and_long_double", "[unit]") {
    // The templates agree with the double path to each type's precision on the hand example.
    const std::vector<glm::vec3> pf{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 2}};
    const std::vector<Vec3<long double>> pl{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 2}};
    const std::vector<std::uint32_t> triangles{0, 1, 2, 0, 2, 3};
    const glm::vec3 nf = smoothNormals<float>(pf, triangles, VertexWeighting::area)[0];
    const Vec3<long double> nl = smoothNormals<long double>(pl, triangles, VertexWeighting::area)[0];
    CHECK(glm::length(nf - glm::vec3(2, 0, 1) / std::sqrt(5.0f)) < 2e-7f);
    CHECK(std::abs(nl.x - 2 / std::sqrt(5.0L)) < 1e-18L);
    CHECK(std::abs(nl.z - 1 / std::sqrt(5.0L)) < 1e-18L);
}
