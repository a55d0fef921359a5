// Normals from geometry: the cross product of a triangle, Newell's area vector of a polygon, and
// smooth (area- or angle-weighted) vertex normals of an indexed triangle mesh. Pure, templated on
// the scalar, GLM only.
//
// Not implemented here: normals of parametric or implicit surfaces (surface_math.h); splitting
// smooth normals at creases (every face around a vertex contributes, whatever the dihedral
// angle); welding by position (smoothNormals welds by index only — the tessellator emits shared
// indices); weighting by the mean-value or Max (1999) weights; orientation repair of meshes whose
// triangles are not consistently wound.
#pragma once

#include "glint/reference/vecmath.h"

#include <glm/glm.hpp>

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

namespace glint {

// (b − a) × (c − a): normal of the triangle a, b, c wound counter-clockwise seen from the side it
// points to, with length 2 × area. Not normalized, so that area weighting can use it directly.
template <class T>
[[nodiscard]] Vec3<T> faceNormal(const Vec3<T>& a, const Vec3<T>& b, const Vec3<T>& c) {
    return glm::cross(b - a, c - a);
}

// The unit face normal; the zero vector for a degenerate (zero-area) triangle instead of NaN.
template <class T>
[[nodiscard]] Vec3<T> unitFaceNormal(const Vec3<T>& a, const Vec3<T>& b, const Vec3<T>& c) {
    return safeNormalize(faceNormal(a, b, c));
}

namespace detail {
// Newell's sums over the closed polygon p[0..n-1] after subtracting `origin` from every point:
//   n_x = Σ (y_i − y_j)(z_i + z_j),  n_y = Σ (z_i − z_j)(x_i + x_j),  n_z = Σ (x_i − x_j)(y_i + y_j)
// with j = i + 1 mod n. The result is Σ p_i × p_j = 2 × the polygon's vector area, which does not
// depend on the origin in exact arithmetic; in floating point it does (see newellNormal).
template <class T>
[[nodiscard]] Vec3<T> newellSums(std::span<const Vec3<T>> p, const Vec3<T>& origin) {
    Vec3<T> n(T(0));
    const std::size_t count = p.size();
    for (std::size_t i = 0; i < count; ++i) {
        const Vec3<T> pi = p[i] - origin;
        const Vec3<T> pj = p[(i + 1) % count] - origin;
        n.x += (pi.y - pj.y) * (pi.z + pj.z);
        n.y += (pi.z - pj.z) * (pi.x + pj.x);
        n.z += (pi.x - pj.x) * (pi.y + pj.y);
    }
    return n;
}
}  // namespace detail

// Newell's area method (Sutherland, Sproull & Schumacker 1974): 2 × the vector area of the closed
// polygon, i.e. 2·A·n̂ for a planar polygon wound counter-clockwise about n̂, and the normal of the
// least-squares plane's orientation for a non-planar one. Correct for concave polygons, where the
// cross product of three vertices can point the wrong way.
//
// The centroid is subtracted first: the sums (z_i + z_j) grow with the distance from the origin
// while the result only grows with the polygon's size, so far from the origin the unshifted sums
// cancel catastrophically (a triangle of size 4 at 1e7 in float: every sum is off by its ulp, 2).
// After the shift the differences p_i − c are exact (Sterbenz) when the points are close to each
// other relative to their distance from the origin. Fewer than three points: the zero vector.
template <class T> [[nodiscard]] Vec3<T> newellNormal(std::span<const Vec3<T>> points) {
    if (points.size() < 3) return Vec3<T>(T(0));
    Vec3<T> centroid(T(0));
    for (const Vec3<T>& p : points) centroid += p;
    centroid /= T(points.size());
    return detail::newellSums(points, centroid);
}

// The textbook formula with no centroid shift, kept so that a stability test can show what the
// shift buys. Do not use it for rendering.
template <class T> [[nodiscard]] Vec3<T> newellNormalUnshifted(std::span<const Vec3<T>> points) {
    if (points.size() < 3) return Vec3<T>(T(0));
    return detail::newellSums(points, Vec3<T>(T(0)));
}

enum class VertexWeighting {
    area,   // Σ (b − a) × (c − a): each face weighted by twice its area (Gouraud's average)
    angle,  // Σ α_v · n̂_f: each unit face normal weighted by the face's angle at the vertex
            // (Thürmer & Wüthrich 1998), independent of how the fan is split into triangles
};

// One unit normal per position: the weighted sum of the normals of the triangles that use it.
// `triangles` holds three indices per triangle, counter-clockwise seen from outside. Triangles
// with zero area contribute nothing (their normal is undefined); a position no valid triangle uses
// gets the zero vector, never NaN. Vertices are welded by index only: two equal positions with
// different indices are two vertices.
template <class T>
[[nodiscard]] std::vector<Vec3<T>> smoothNormals(std::span<const Vec3<T>> positions,
                                                 std::span<const std::uint32_t> triangles,
                                                 VertexWeighting weighting);

// Newell's normal of each vertex's link (the polygon of its one-ring neighbours), normalized.
// For a triangle (v, a, b) wound counter-clockwise the link contains the directed edge a → b;
// each edge contributes its Newell term with v as the origin (the shift that keeps the sums
// small, as in newellNormal). Summed round a closed link these terms equal Σ (a − v) × (b − v),
// so for an interior vertex the result is the area-weighted normal up to rounding — a property
// the tests check, not a different method; at a boundary vertex the open link differs.
template <class T>
[[nodiscard]] std::vector<Vec3<T>> linkNewellNormals(std::span<const Vec3<T>> positions,
                                                     std::span<const std::uint32_t> triangles);

// ---------------------------------------------------------------------------------------------

template <class T>
std::vector<Vec3<T>> smoothNormals(std::span<const Vec3<T>> positions,
                                   std::span<const std::uint32_t> triangles,
                                   VertexWeighting weighting) {
    std::vector<Vec3<T>> sums(positions.size(), Vec3<T>(T(0)));
    for (std::size_t t = 0; t + 2 < triangles.size(); t += 3) {
        const std::uint32_t index[3] = {triangles[t], triangles[t + 1], triangles[t + 2]};
        const Vec3<T> p[3] = {positions[index[0]], positions[index[1]], positions[index[2]]};
        const Vec3<T> n = faceNormal(p[0], p[1], p[2]);
        if (weighting == VertexWeighting::area) {
            for (std::uint32_t i : index) sums[i] += n;
            continue;
        }
        const Vec3<T> unit = safeNormalize(n);
        if (unit == Vec3<T>(T(0))) continue;
        for (int k = 0; k < 3; ++k) {
            const Vec3<T> e1 = p[(k + 1) % 3] - p[k];
            const Vec3<T> e2 = p[(k + 2) % 3] - p[k];
            // atan2(|e1 × e2|, e1 · e2) rather than acos of the normalized dot product: acos loses
            // half the digits near 0 and π, which is where the angles of thin pole triangles lie.
            const T alpha = std::atan2(glm::length(glm::cross(e1, e2)), glm::dot(e1, e2));
            sums[index[k]] += alpha * unit;
        }
    }
    for (Vec3<T>& n : sums) n = safeNormalize(n);
    return sums;
}

template <class T>
std::vector<Vec3<T>> linkNewellNormals(std::span<const Vec3<T>> positions,
                                       std::span<const std::uint32_t> triangles) {
    std::vector<Vec3<T>> sums(positions.size(), Vec3<T>(T(0)));
    for (std::size_t t = 0; t + 2 < triangles.size(); t += 3) {
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = triangles[t + std::size_t(k)];
            const Vec3<T> a = positions[triangles[t + std::size_t((k + 1) % 3)]] - positions[v];
            const Vec3<T> b = positions[triangles[t + std::size_t((k + 2) % 3)]] - positions[v];
            // The Newell term of the link edge a → b: (y_a − y_b)(z_a + z_b), … in v's frame.
            sums[v] += Vec3<T>((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x),
                               (a.x - b.x) * (a.y + b.y));
        }
    }
    for (Vec3<T>& n : sums) n = safeNormalize(n);
    return sums;
}

extern template std::vector<Vec3<float>> smoothNormals(std::span<const Vec3<float>>,
                                                       std::span<const std::uint32_t>,
                                                       VertexWeighting);
extern template std::vector<Vec3<double>> smoothNormals(std::span<const Vec3<double>>,
                                                        std::span<const std::uint32_t>,
                                                        VertexWeighting);
extern template std::vector<Vec3<long double>> smoothNormals(
    std::span<const Vec3<long double>>, std::span<const std::uint32_t>, VertexWeighting);
extern template std::vector<Vec3<double>> linkNewellNormals(std::span<const Vec3<double>>,
                                                            std::span<const std::uint32_t>);

}  // namespace glint
