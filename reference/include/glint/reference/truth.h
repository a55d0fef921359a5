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
// The knobs in isolation (accuracy.h's KnobStudy) need a second truth: long double is itself one
// of the precisions measured, so against renderTruth() it would have no error at all. The
// extended truth shades the same per-pixel inputs (castSurface(): the ray-cast hit point and
// normal, as long double values) in __float128 (113-bit significand, 49 bits more than long
// double): sqrt by a Newton step from the long double root, the specular power by repeated
// squaring, so every rounding is ≤ ~2^-110 relative and the truth's own error is ~1e-31 of full
// scale, below every knob measured by 12 orders of magnitude.
//
// Not implemented: surfaces other than sphere and torus, colour material, scenes with more than
// one object; in the extended truth also spotlights and non-integer shininess (study scenes have
// neither; renderTruthExtended() throws std::invalid_argument for them).
#pragma once

#include "glint/reference/scene.h"
#include "glint/reference/state.h"
#include "glint/reference/vecmath.h"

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

// The exact inputs of the lighting per pixel: where the pixel centre's ray meets the surface, in
// eye coordinates, and the surface's unit normal there (normalized in long double), with the
// lights (in eye coordinates), material and light model the scene lights them with.
struct SurfaceSamples {
    int width = 0, height = 0;
    std::vector<std::uint8_t> covered;        // 1 where the ray hits the surface
    std::vector<Vec3<long double>> position;  // eye space; zero where not covered
    std::vector<Vec3<long double>> normal;
    std::vector<Light> lights;
    Material material;
    LightModel model;
    glm::dvec4 background{0.0};
};

// The ray cast of renderTruth(), without the lighting. Throws std::invalid_argument for scenes
// outside the scope above.
[[nodiscard]] SurfaceSamples castSurface(const SceneDesc& scene);

// The scene's single sphere or torus object, ray-cast and lit in long double (lighting.h's
// lightVertex() on castSurface()'s inputs). Throws std::invalid_argument for scenes outside the
// scope above.
[[nodiscard]] LitImage renderTruth(const SceneDesc& scene);
[[nodiscard]] LitImage shadeTruth(const SurfaceSamples& samples);

// The same inputs lit in __float128 by an independent evaluation of §2.14.1 (Blinn's half vector,
// the spec's Policy), rounded to double at the end (the colour's double rounding, ~1e-16
// relative, is the truth's largest error; the study's long double errors, ~1e-19 relative, are
// measured before that rounding: see extendedDifference()).
struct ExtendedImage {
    int width = 0, height = 0;
    std::vector<glm::dvec4> color;   // rounded to double
    std::vector<glm::dvec4> residual;  // the __float128 colour minus `color`, rounded to double
    std::vector<std::uint8_t> covered;
};
[[nodiscard]] ExtendedImage renderTruthExtended(const SurfaceSamples& samples);

struct ErrorStats {
    double maxLsb = 0, meanLsb = 0;  // |image − truth| in rgba8 LSBs (×255), worst channel per pixel
    double maxRelative = 0, meanRelative = 0;  // |image − truth| / truth, worst channel per pixel
    double fractionOver1Lsb = 0;     // of the compared pixels
    std::size_t compared = 0;        // pixels both cover
    std::size_t coverageMismatch = 0;
};

[[nodiscard]] ErrorStats compareToTruth(const LitImage& image, const LitImage& truth);
// The same against the extended truth; `image` in long double keeps its own low bits, so that an
// error below double's rounding is still resolved (the difference is taken as (image − color) −
// residual in long double).
struct LongImage {
    int width = 0, height = 0;
    std::vector<Vec4<long double>> color;
    std::vector<std::uint8_t> covered;
};
[[nodiscard]] ErrorStats compareToTruth(const LongImage& image, const ExtendedImage& truth);

}  // namespace glint
