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

// A Phong fragment's three sensitivities in one pass over the lights (render.h: PixelSensitivity),
// at its own point: `eye` its interpolated eye position, `n` its renormalized normal with the
// face's sign applied, `material` the one it is lit with. `slope` is what an error of one unit in
// n̂ (or in the directions VP̂, ĥ) moves the colour by, per unit: the slope of each lit term, d_cm·d_cl
// for n̂ ⊙ VP̂, s·x^(s−1)·s_cm·s_cl for (n̂ ⊙ ĥ)^s at its own x (not the worst case x = 1),
// e·c^(e−1) for the spot factor c^e, each times the light's other factors; `pow` and `rounding`
// are lightingSensitivity()'s, evaluated together with it. `distance` is the nearest positional
// light's (or, for the local viewer, the eye's) distance from `eye`, what an error in the position
// turns the directions by.
struct PhongSensitivity {
    double slope = 0;
    double pow = 0;
    double rounding = 0;
    double distance = std::numeric_limits<double>::infinity();
};

inline PhongSensitivity phongSensitivity(std::span<const Light> lights, const LightModel& model,
                                         const Policy& policy, const Material& m, const Vec3<double>& eye,
                                         const Vec3<double>& n) {
    PhongSensitivity out;
    out.rounding = std::max({std::abs(m.emission.r), std::abs(m.emission.g), std::abs(m.emission.b)}) +
                   maxChannelProduct(m.ambient, model.ambient);
    const double s = m.shininess.value();
    // ‖n̂‖: 1 but for rounding; the rounding term bounds n̂ ⊙ VP̂ by max(‖n̂‖, 1).
    const double nLength = glm::length(n);
    const bool local = model.localViewer;
    const Vec3<double> vpe = vpEye<double>(eye, local);
    if (local) out.distance = glm::length(eye);
    const bool blinn = policy.specularModel == SpecularModel::blinnHalfway;
    for (const Light& l : lights) {
        const Vec3<double> vp = vpUnit<double>(l, eye);
        if (l.isPositional())
            out.distance = std::min(out.distance, glm::length(Vec3<double>(l.positionEye) / l.positionEye.w - eye));
        const double att = attenuation<double>(l, eye);
        const double spot = spotFactor<double>(l, vp, policy);
        const double ka = maxChannelProduct(m.ambient, l.ambient);
        const double kd = maxChannelProduct(m.diffuse, l.diffuse), ks = maxChannelProduct(m.specular, l.specular);
        const double nl = glm::dot(n, vp);
        // n·ĥ wherever a specular term can be lit; the rounding term takes r ⊙ VP̂_e instead
        // under the classic Phong model.
        const double nh = ks > 0 ? glm::dot(n, halfVector<double>(vp, vpe)) : 0.0;
        const double xAny = ks > 0 ? (blinn ? std::max(0.0, nh) : clampedDot(reflectionVector(n, vp), vpe)) : 0.0;
        // The slope and pow terms take the specular term where GL lights it (n ⊙ VP > 0).
        const double x = nl > 0 && ks > 0 && s > 0 ? std::max(nh, 0.0) : 0.0;
        const double xs = std::pow(x, s);
        if (nl > 0) {
            out.slope += kd * att * spot;
            if (ks > 0 && s > 0) {
                // s < 1: x^(s−1) grows without bound as x → 0; GL's x is known to ~2^-10 there.
                out.slope += ks * att * spot * s * std::pow(s < 1 ? std::max(x, 0x1p-10) : x, s - 1);
                out.pow += ks * att * spot * std::max(s, 1.0) * xs;
            }
        }
        const double e = l.spotExponent.value();
        if (!l.spotCutoff.isOmni() && spot > 0 && e > 0) {
            const double c = std::clamp(-glm::dot(vp, glm::normalize(Vec3<double>(l.spotDirectionEye))), 0.0, 1.0);
            out.slope += (kd * std::max(nl, 0.0) + ks * xs + ka) * att * e * std::pow(c, e - 1);
        }
        // The rounding term, as lightingSensitivity() counts it: the spot factor without its cutoff
        // and the specular term whether or not the gate is open.
        const bool spotted = !l.spotCutoff.isOmni() && (l.isPositional() || policy.spotOnDirectional);
        double spotAny = 1;
        if (spotted) spotAny = lightingPow(clampedDot(-vp, safeNormalize(vec3Of<double>(l.spotDirectionEye))), e, policy);
        const double scale = att * spotAny;
        if (!(scale > 0)) continue;  // 0 exactly: nothing of this light reaches the colour
        const double specular = ks > 0 ? ks * (xAny > 1 ? std::pow(xAny, s) : 1.0) : 0.0;  // ks·max(x, 1)^s
        const double light = scale * (ka + kd * std::max(nLength, 1.0) + specular);
        int factors = 1;
        if (l.isPositional() && !l.attenuation.isDefault()) ++factors;
        if (!l.spotCutoff.isOmni()) ++factors;
        out.rounding += factors * light;
    }
    if (!std::isfinite(out.rounding)) out.rounding = std::numeric_limits<double>::max();
    return out;
}

}  // namespace glint::pipeline
