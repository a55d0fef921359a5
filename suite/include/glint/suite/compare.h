// Comparing a GL image with the reference, and the tolerance that comparison uses.
//
// compare() is pure: it reads the two images and the tolerance and returns a CompareResult;
// reporting (text, JSON, HTML) is built from that result elsewhere. The rules, one per coverage
// class of the reference (render.h):
//   interior    |gl − ref| ≤ τ in each of the four channels;
//   ambiguous   within τ (each channel) of at least one of the pixel's candidates;
//   ranged      a pixel that RefImage::ranges names (a lighting decision at a vertex that GL's
//               rounding can flip): what its class allows, or within τ of one of its ranges
//               [low, high]; counted and reported as ambiguous;
// (evaluated in double, with one ulp of the reference value added to τ: the reference is known to
// its float precision only, and a 1-LSB rgba8 difference must not fail on the rounding of k/255);
//   background  exactly the reference's background, as the framebuffer stores it.
// There is no allowance of N bad pixels: one failing pixel fails the image. Images of different
// sizes are a verdict of their own, not a failure count.
#pragma once

#include "glint/reference/effects.h"
#include "glint/reference/policy.h"
#include "glint/reference/render.h"
#include "glint/reference/scene.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace glint::suite {

// τ and the sentence that explains it (printed in every report). Not glint::Tolerance (scene.h),
// which is a scene's override as written in its file.
struct PixelTolerance {
    float abs = 0;  // τ for every pixel when the reference has no per-pixel sensitivity
    std::string reason;
    // The format GL stored into. Background is compared with the reference background as this
    // format stores it: rgba8 holds round(255·c)/255, float32 holds c.
    FramebufferFormat framebuffer = FramebufferFormat::float32;
    // Per pixel, from the reference's RefImage::sensitivity where it has one:
    //   τ_i = base + interpolation · sensitivity_i.interpolation + pow · sensitivity_i.pow
    //         + lighting · sensitivity_i.lighting, never above `abs`;
    // and the same per candidate of an ambiguous pixel from RefImage::candidateSensitivity where
    // the reference gives it (GL's value is judged against each candidate by that candidate's τ).
    bool perPixel = false;
    float base = 0, interpolation = 0, pow = 0, lighting = 0;
};

enum class Verdict { pass, fail, sizeMismatch };
[[nodiscard]] const char* toString(Verdict v);
[[nodiscard]] const char* toString(Coverage c);

struct CoverageCounts {
    std::size_t interior = 0, ambiguous = 0, background = 0;
    [[nodiscard]] std::size_t total() const { return interior + ambiguous + background; }
};

// On a failure the pixel furthest outside what it is allowed to be; on a pass the pixel with the
// largest error.
struct WorstPixel {
    int x = 0, y = 0;
    Coverage coverage = Coverage::interior;
    glm::vec4 ref{0.0f};  // the reference's own value
    glm::vec4 gl{0.0f};
    // interior and background: the allowed interval per channel ([ref − τ, ref + τ], or the
    // stored background twice). Ambiguous: the interval around the nearest candidate.
    glm::vec4 allowedLow{0.0f}, allowedHigh{0.0f};
    std::vector<glm::vec4> candidates;  // ambiguous only: every value the pixel may take (±τ)
    float tau = 0;     // the pixel's own τ
    float error = 0;   // max over channels of |gl − ref| (ambiguous: − the nearest candidate)
    float excess = 0;  // beyond the allowance (τ + ulp(ref), or 0 for background): > 0 fails
};

struct CompareResult {
    Verdict verdict = Verdict::pass;
    int refWidth = 0, refHeight = 0, glWidth = 0, glHeight = 0;
    CoverageCounts pixels;   // per class, over the whole image
    CoverageCounts failing;  // per class, the pixels that broke their rule
    std::optional<WorstPixel> worst;  // absent only for a size mismatch or an empty image
    float maxError = 0;  // the largest per-pixel error (to the nearest candidate when ambiguous)
    float tolerance = 0;  // the largest τ any pixel was given
    std::string reason;   // the tolerance's sentence
};

// Throws std::invalid_argument when `ref` is malformed (coverage or candidate arrays of the wrong
// size). candidateBegin may be indexed by pixel (width·height + 1 entries) or by ambiguous pixel
// in row order (one entry per ambiguous pixel + 1); both layouts are accepted.
[[nodiscard]] CompareResult compare(const RefImage& ref, const Image& gl, const PixelTolerance& tol);

// One line: verdict, counts, worst pixel with both values and the allowed interval, tolerance.
[[nodiscard]] std::string describe(const CompareResult& result);

// τ for a scene, from an error budget of the effects it uses (`effects`: deriveEffects(scene);
// see compare.cpp for the derivation), or the scene's own override with its reason.
[[nodiscard]] PixelTolerance deriveTolerance(const SceneDesc& scene, const EffectSet& effects, const Policy& policy);
// The same, deriving the effect set.
[[nodiscard]] PixelTolerance deriveTolerance(const SceneDesc& scene, const Policy& policy);

}  // namespace glint::suite
