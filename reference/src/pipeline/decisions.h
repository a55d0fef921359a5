// The lighting equation's discrete decisions at a vertex, and whether GL's rounding can flip them.
//
// Three terms of GL 2.1 §2.14.1 switch on a comparison: the spot factor is 0 outside the cone
// (−VP ⊙ ŝ against cos(cutoff)), the specular term is 0 unless n ⊙ VP > 0 (f_i), and VP itself has
// no value where the vertex lies on a positional light (the spec divides by ‖P − V‖ = 0; softpipe
// gives NaN, which its clamp turns into 0). GL evaluates the comparison's inputs in float; where
// the exact value lies within GL's error bound of the threshold, the side GL lands on is its
// rounding's choice, not a conformance question, exactly as a pixel centre within the snapping
// error of an edge is (raster.h). Such a vertex gets an interval for its lit colour that covers
// both outcomes; the renderer draws the frame with every such vertex at the low end and at the high
// end of its interval, and the pixels where those frames differ may take any value between them
// (RefImage::ranges).
//
// Not covered: Phong shading, whose decisions are taken per fragment (its cone and gate sweep
// across pixels, and the fragment's own error decides them); a vertex whose distance to the light
// is not zero but so small that the attenuation overflows (a deviation, scenes/deviations/).
#pragma once

#include "glint/reference/lighting.h"
#include "glint/reference/policy.h"
#include "glint/reference/state.h"

#include <glm/glm.hpp>

#include <span>

namespace glint::pipeline {

// What the bounds need of one vertex, in eye coordinates, evaluated in double.
struct DecisionInputs {
    Vec3<double> eye{0.0};       // the vertex's eye position
    Vec3<double> eyeError{0.0};  // per component, a bound on GL's float error in it
    Vec3<double> normal{0.0};    // n_eye, rescaled and normalized as the scene asks
    double normalError = 0;      // per component, a bound on GL's error in n_eye (absolute)
};

// One face's lit colour, clamped (CLAMP_VERTEX_COLOR), at the two ends of its interval.
struct LitInterval {
    LitColor<double> low, high;
};

// What the bounds read of a light that is the same at every vertex: formed once per batch by the
// vertex stage (decisionLight()).
struct DecisionLight {
    const Light* light = nullptr;
    Vec3<double> p{0.0};       // P/w (P for a directional light)
    Vec3<double> pError{0.0};  // 16ε·|P/w|: the light's own transform into eye space
    Vec3<double> vp{0.0}, vpError{0.0};  // a directional light's VP and its bound
    bool spotted = false;                // the spot factor applies (Policy::spotOnDirectional)
    Vec3<double> spotDirection{0.0}, spotDirectionAbs{0.0};  // ŝ and |ŝ|, where spotted
    double cosCutoff = 0, cutoffError = 0;  // cos(cutoff) as the policy clamps it, and its bound
    SpotBoundary spotBoundary = SpotBoundary::inclusive;  // the policy's
};
[[nodiscard]] DecisionLight decisionLight(const Light& light, const Policy& policy);

// Whether decisionInterval() returns true for these inputs (`lights`: decisionLight() of each),
// without forming the interval: the vertex stage's test at every vertex (13 of the 262 k vertices
// of bench/sphere.toml at 512 × 512 segments flip).
[[nodiscard]] bool decisionsCanFlip(std::span<const DecisionLight> lights, const Material& material,
                                    const DecisionInputs& in);

// Whether some decision of `material`'s lighting at the vertex can flip within GL's error, and if
// so the interval of its lit colour over every combination of the flippable decisions (a vertex
// on a positional light: every channel in [0, 1]). `flips` false leaves `out` unset.
[[nodiscard]] bool decisionInterval(std::span<const Light> lights, const LightModel& model, const Policy& policy,
                                    const Material& material, const DecisionInputs& in, LitInterval& out);

}  // namespace glint::pipeline
