// Ground truth for the accuracy study: the lighting equation on the *exact* surface.
//
// Each pixel centre casts a ray from the eye; it meets the analytic sphere (closed form) or torus
// (sphere tracing on the torus' exact distance function, then Newton on its quartic along the
// ray), and GL 2.1 §2.14.1 is evaluated there in long double with the exact normal (the gradient,
// normalized in long double). Why this is the truth for every knob of accuracy.h:
// - precision: long double carries 11 more bits than double and 40 more than float, so its own
//   rounding is far below one rgba8 LSB (2^-8) for every configuration measured;
// - normalization and pow: the normal, VP, VP_e and ĥ are normalized, and (n ⊙ ĥ)^s taken, with
//   the correctly rounded long double sqrt and pow — the functions the fast variants approximate;
// - shading frequency, tessellation and interpolation: all three approximate the surface's value
//   at the point seen through the pixel centre, which is what the ray finds; tessellation with
//   segments → ∞ and Phong shading converge to exactly this image;
// - viewer and interpolated vectors: the truth uses the local viewer (the eye is at the origin of
//   eye space) and VP, VP_e per pixel from the exact hit point; the infinite viewer and
//   vectors interpolated from the vertices are the approximations.
// Silhouette pixels that only one of the mesh and the exact surface covers are not compared
// (ErrorStats counts them separately): there the difference is coverage, not shading.
//
// Not implemented: surfaces other than sphere and torus, colour material, scenes with more than
// one object.
#pragma once

#include "glint/reference/scene.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <optional>
#include <vector>

namespace glint {

// Nearest positive t with o + t·d on the sphere ‖x‖ = r, in long double.
[[nodiscard]] std::optional<long double> raySphere(const glm::dvec3& o, const glm::dvec3& d, long double r);
// Nearest positive t on the torus about z with radii R > r (surface_math.h's Torus).
[[nodiscard]] std::optional<long double> rayTorus(const glm::dvec3& o, const glm::dvec3& d, long double R,
                                                  long double r);

struct LitImage {
    int width = 0, height = 0;
    std::vector<glm::dvec4> color;       // clamped colour sum, unquantized; rows bottom-up
    std::vector<std::uint8_t> covered;   // 1 where the surface covers the pixel centre
};

// The scene's single sphere or torus object, ray-cast and lit in long double. Throws
// std::invalid_argument for scenes outside the scope above.
[[nodiscard]] LitImage renderTruth(const SceneDesc& scene);

struct ErrorStats {
    double maxLsb = 0, meanLsb = 0;  // |image − truth| in rgba8 LSBs (×255), worst channel per pixel
    double fractionOver1Lsb = 0;     // of the compared pixels
    std::size_t compared = 0;        // pixels both cover
    std::size_t coverageMismatch = 0;
};

[[nodiscard]] ErrorStats compareToTruth(const LitImage& image, const LitImage& truth);

}  // namespace glint
