// How far GL's rounding can move the lit colour at one vertex (Gouraud) or fragment (Phong), as
// the tolerance model of suite/compare.cpp budgets it, evaluated at that point's own values
// instead of the scene-wide worst case (render.h: PixelSensitivity, pipeline.h: VertexSensitivity).
//
// The budget charges each term of GL 2.1 §2.14.1 a relative rounding error (1e-6 per term in
// compare.cpp); a term's error is then at most 1e-6 times a bound on its magnitude. The scene-wide
// model bounds every magnitude by 1; here each is bounded by its own coefficients:
//   e_cm, a_cm·a_cs                          the scene's two global terms;
//   att·spot·a_cm·a_cl, ·d_cm·d_cl·max(‖n‖, 1), ·s_cm·s_cl·max(x, 1)^s
//                                            each light's ambient, diffuse and specular term
//                                            (n ⊙ VP ≤ ‖n‖, x = n ⊙ ĥ);
//   att·spot·(the light's three)             once more for the attenuation and once more for the
//                                            spot factor where the scene has them, whose relative
//                                            error scales the whole light.
// The pow term (exp2(s·log2 x), error ε·s in the exponent) moves the specular term by
// ε·s·x^s·ln 2 per unit, charged 2e-7·max(s, 1) relative (compare.cpp), so its sensitivity is
// Σ att·spot·s_cm·s_cl·max(s, 1)·x^s at the point's own x.
//
// Every light is counted with the decisions that could go either way taken on: the spot factor
// is c^e without the cutoff (c = −VP ⊙ ŝ clamped at 0), and the specular term is counted whether
// or not n ⊙ VP > 0, so that a vertex whose cone or gate GL's rounding can flip (decisions.h) is
// covered on both sides. Colours and attenuations above 1 enter as they are (where the scene-wide
// bound of 1 per term understates them, the comparator's min with it keeps that bound).
#pragma once

#include "glint/reference/lighting.h"
#include "glint/reference/policy.h"
#include "glint/reference/state.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

namespace glint::pipeline {

struct LightingSensitivity {
    double rounding = 0;  // Σ of term magnitudes (per unit of relative rounding per term)
    double pow = 0;       // Σ att·spot·s_cm·s_cl·max(s, 1)·x^s (per unit error in exp2's exponent)
};

inline double maxChannelProduct(const Color& a, const Color& b) {
    return std::max({std::abs(a.r * b.r), std::abs(a.g * b.g), std::abs(a.b * b.b)});
}

// `eye`: the point's eye position; `n`: its eye normal as GL lights it (rescaled, normalized or
// not as the scene asks; the face's sign applied).
inline LightingSensitivity lightingSensitivity(std::span<const Light> lights, const LightModel& model,
                                               const Policy& policy, const Material& m, const Vec3<double>& eye,
                                               const Vec3<double>& n) {
    LightingSensitivity out;
    out.rounding = std::max({std::abs(m.emission.r), std::abs(m.emission.g), std::abs(m.emission.b)}) +
                   maxChannelProduct(m.ambient, model.ambient);
    const double s = m.shininess.value();
    const double nLength = glm::length(n);
    const Vec3<double> vpe = vpEye<double>(eye, model.localViewer);
    for (const Light& l : lights) {
        const Vec3<double> vp = vpUnit<double>(l, eye);
        const double att = attenuation<double>(l, eye);
        const bool spotted = !l.spotCutoff.isOmni() && (l.isPositional() || policy.spotOnDirectional);
        double spot = 1;
        if (spotted) {
            const double c = clampedDot(-vp, safeNormalize(vec3Of<double>(l.spotDirectionEye)));
            spot = lightingPow(c, l.spotExponent.value(), policy);
        }
        const double scale = att * spot;
        if (!(scale > 0)) continue;  // 0 exactly: nothing of this light reaches the colour
        const double ks = maxChannelProduct(m.specular, l.specular);
        double x = 0;
        if (ks > 0) {
            x = policy.specularModel == SpecularModel::blinnHalfway ? clampedDot(n, halfVector<double>(vp, vpe))
                                                                   : clampedDot(reflectionVector(n, vp), vpe);
        }
        const double specular = ks > 0 ? ks * std::pow(std::max(x, 1.0), s) : 0.0;
        const double light = scale * (maxChannelProduct(m.ambient, l.ambient) +
                                      maxChannelProduct(m.diffuse, l.diffuse) * std::max(nLength, 1.0) + specular);
        int factors = 1;
        if (l.isPositional() && !l.attenuation.isDefault()) ++factors;
        if (!l.spotCutoff.isOmni()) ++factors;
        out.rounding += factors * light;
        if (ks > 0 && s > 0) out.pow += scale * ks * std::max(s, 1.0) * std::pow(x, s);
    }
    if (!std::isfinite(out.rounding)) out.rounding = std::numeric_limits<double>::max();
    if (!std::isfinite(out.pow)) out.pow = std::numeric_limits<double>::max();
    return out;
}

}  // namespace glint::pipeline
