// Built-in surfaces and their tessellation (the formulas are in surface_math.h).
//
// Parametric surfaces (sphere, ellipsoid, superquadric, torus) are sampled on a (u, v) grid with
// segments[0] cells along u (longitude, u ∈ [0, 2π)) and segments[1] along v (sphere-like:
// latitude v ∈ [−π/2, π/2], row 0 the south pole; torus: v ∈ [0, 2π) round the tube). Each cell
// (i, j)…(i+1, j+1) becomes the triangles (i,j)(i+1,j)(i+1,j+1) and (i,j)(i+1,j+1)(i,j+1),
// counter-clockwise seen from outside. The seam u = 2π and, for the torus, v = 2π reuse the
// vertices of u = 0 and v = 0, and each pole is one vertex, so the indexed mesh is closed.
//
// Poles (sphere, ellipsoid, superquadric): the pole is placed exactly at (0, 0, ±a_z). In the
// cells touching a pole one triangle of the two has two corners at the pole and zero area; it is
// not emitted (by construction, not by an area test), so the pole rows are fans of one triangle
// per cell. At the pole ∂φ/∂u = 0 and the parametric cross product vanishes (analytically and,
// up to rounding noise of cos(π/2) ≈ 6e-17, numerically): the parametric and parametricNumeric
// methods give the pole vertex its limit normal ±ẑ, which is the limit of the normalized
// ∂φ/∂u × ∂φ/∂v as v → ±π/2 for all three (each is symmetric under (x, y) → (−x, −y)) and equals
// the direction of ∇f there. No method outputs NaN.
//
// Metaballs are implicit only: f(x) = τ − Σ_i r_i² / ‖x − c_i‖², τ = `threshold`, f < 0 inside; a
// lone ball of radius r is the sphere of radius r/√τ. Every surface point lies within
// D = √(Σ r_i² / τ) of some centre (if all ‖x − c_i‖ > D then Σ r_i²/‖x − c_i‖² < τ), so the grid
// spans the union of the cubes c_i ± 1.1·D, with `gridResolution` cells per axis. Each cell is
// split into the six Kuhn tetrahedra about its main diagonal (the split is the same in every
// cell, so neighbouring cells agree on their shared faces and the surface is closed); each edge
// whose ends have f < 0 and f ≥ 0 gets one vertex, placed by linear interpolation of f, shared by
// every tetrahedron using that edge. A triangle is wound so that its normal has a positive dot
// product with (mean outside corner − mean inside corner), which is the gradient's side of the
// tetrahedron's linear interpolant. Triangles of zero area (possible only where f = 0 exactly on
// a grid vertex) are dropped.
//
// Normals (NormalSource): parametric = normalized ∂φ/∂u × ∂φ/∂v (Barr's normal vector for the
// superquadric, see surface_math.h); parametricNumeric = the same from central differences with
// steps equal to the grid spacing (Δu, Δv), i.e. the parameters of the neighbouring vertices;
// implicit = ∇f/‖∇f‖; implicitNumeric = central differences with h = ε^(1/3)·L (L the surface's
// size: r, max a_k, R + r, or D); face and newell = per triangle, (b − a) × (c − a) and Newell's
// centroid-shifted sum (equal for triangles up to rounding), the same normal at its three
// corners; smooth and smoothAngle = smoothNormals() over the indexed mesh, welded by index.
//
// Texture coordinates (Mesh::texcoords) are the parameters (u, v) of each corner, scaled to
// [0, 1]; see Mesh for the seam and the poles.
//
// Not implemented: adaptive tessellation; marching cubes; the given normal source (a surface has
// no normals array); self-intersecting (horn, spindle) tori, R ≤ r; superquadric exponents
// outside (0, 2).
#pragma once

#include "glint/reference/scene.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace glint {

// A tessellated surface in object space: `primitive` is triangles, one normal per position,
// computed by the requested NormalSource.
struct Mesh {
    Primitive primitive = Primitive::triangles;
    std::vector<glm::dvec3> positions;
    std::vector<glm::dvec3> normals;
    // Parametric surfaces: each corner's texture coordinate (s, t) = (u / 2π, (v + π/2) / π) for
    // the sphere-like surfaces, (u / 2π, v / 2π) for the torus. The seam's shared vertices take
    // s = 1 (t = 1 round the tube) in the cells that close it, and a pole corner takes the mean s of
    // its triangle's other two corners (the middle of its cell), so that no triangle interpolates
    // across the whole texture. Empty for metaballs, which have no parametrization.
    std::vector<glm::dvec2> texcoords;
};

// Throws std::invalid_argument when the method does not exist for the surface (parametric
// normals of metaballs, which are implicit only).
[[nodiscard]] Mesh tessellate(const SurfaceDesc& surface, NormalSource normals);

// The tessellation before normals and before the indices are expanded: shared vertices, three
// indices per triangle in `triangles`, counter-clockwise seen from outside.
struct IndexedMesh {
    std::vector<glm::dvec3> positions;
    std::vector<std::uint32_t> triangles;
};

// Throws std::invalid_argument for out-of-range parameters (non-positive radii, R ≤ r, exponents
// outside (0, 2), fewer than 3 segments round u or the torus tube, fewer than 2 along a sphere's
// v, no balls, τ ≤ 0, a grid of fewer than 2 cells).
[[nodiscard]] IndexedMesh tessellateIndexed(const SurfaceDesc& surface);

}  // namespace glint
