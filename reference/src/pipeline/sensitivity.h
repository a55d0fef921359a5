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
#include "glint/reference/render.h"
#include "glint/reference/state.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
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

// --- Phong: how far the interpolation's error can move the colour -------------------------------
//
// GL interpolates the unnormalized normal n and the eye position p per fragment; let each come
// out wrong by at most ρ_n = max‖δn‖ and ρ_p = max‖δp‖. The bound below is not first-order: it
// holds for any errors of those sizes, so it stays sound where the first-order slope vanishes
// (the highlight's peak, sin θ → 0) and where it is largest.
//
// 1. Directions. A vector u moved by at most ρ < ‖u‖ turns by at most turn(ρ, ‖u‖) = asin(ρ/‖u‖)
//    (the largest angle between u and a point of the ball of radius ρ around it); ρ ≥ ‖u‖ allows
//    any direction (π). So n̂ turns by φ_n = turn(ρ_n, ‖n‖); a positional light's VP̂ by
//    φ_l = turn(ρ_p, d), d its distance; the local viewer's VP̂_e by φ_v = turn(ρ_p, ‖p‖);
//    directional lights and the infinite viewer not at all. A unit vector turned by φ moves by
//    its chord 2 sin(φ/2), so VP̂ + VP̂_e moves by at most c_l + c_v and ĥ turns by
//    φ_h = turn(c_l + c_v, ‖VP̂ + VP̂_e‖). The classic model's r = 2(n̂·VP̂)n̂ − VP̂ is VP̂ mirrored
//    in n̂: it turns by at most 2φ_n + φ_l.
// 2. Cosines. Two unit vectors at angle θ, x = cos θ, each turned by angles summing to Δ, end at an
//    angle θ' with |θ' − θ| ≤ Δ (the triangle inequality on the sphere), and
//      cos(θ + t) − cos θ = −sin θ·sin t − cos θ·(1 − cos t)
//    gives, for |t| ≤ Δ ≤ π/2,
//      |δx| ≤ sqrt(1 − x²)·sin Δ + |x|·(1 − cos Δ)                                         (*)
//    whose first term is the first-order one, (δn·(ĥ − x n̂))/‖n‖ at its largest, |δn|·sin θ/‖n‖,
//    and whose second, ≤ Δ²/2, is the whole change at the peak (sin θ = 0: x = 1 can only
//    fall, by 1 − cos Δ). Past π/2, |δx| ≤ 1 + |x|. This bounds n̂ ⊙ VP̂ (Δ = φ_n + φ_l), n̂ ⊙ ĥ
//    (Δ = φ_n + φ_h; r ⊙ VP̂_e: Δ = 2φ_n + φ_l + φ_v) and the spot's −VP̂ ⊙ ŝ (Δ = φ_l); the
//    clamp at 0 is 1-Lipschitz and, both vectors being unit, the true value stays ≤ 1.
// 3. Powers. x^s is monotone on [0, 1], so x' ∈ [x − δx, x + δx] ∩ [0, 1] moves it by at most
//    max(hi^s − x^s, x^s − lo^s): exact for the interval, every s ≥ 0 (0^0 as the Policy says),
//    the slope s·x^(s−1) at x's own value to first order and nothing assumed about s ≥ 1.
//    The spot factor c^e the same way, 0 where the cone's test can go either way (c ± δc
//    straddles cos(cutoff)); the specular term 0 where the gate n̂ ⊙ VP̂ > 0 can.
// 4. Attenuation 1/(k0 + k1·d + k2·d²) is decreasing in d and d moves by at most ρ_p: it stays
//    within [att(d + ρ_p), att(max(d − ρ_p, 0))].
// 5. A light's colour att·spot·(a_cm·a_cl + d_cm·d_cl·D + s_cm·s_cl·S) (D = n̂ ⊙ VP̂, S the gated
//    power) is, per channel, a sum of products of non-negative factors each known to lie in an
//    interval around the reference's value; each product moves by at most the larger distance
//    from its value to the product of the lower or of the upper ends, times the channel's
//    coefficient (its largest over channels here). The lights' changes add; the emission and
//    the scene's ambient do not move.

// The angle a vector of length `length` can turn when moved by at most `error` (1. above).
inline double turnAngle(double error, double length) {
    if (!(error < length)) return std::numbers::pi;
    return std::asin(error / length);
}

// (*) above: how far x = cos θ can move when the angle moves by at most `turn`.
inline double cosineChange(double x, double turn) {
    const double ax = std::min(std::abs(x), 1.0);
    if (!(turn < std::numbers::pi / 2)) return 1 + ax;
    const double sinTheta = std::sqrt(std::max(0.0, (1 - ax) * (1 + ax)));
    const double halfTurn = std::sin(turn / 2);
    return std::min(1 + ax, sinTheta * std::sin(turn) + ax * 2 * halfTurn * halfTurn);
}

// A factor known to lie in [lo, hi] around the reference's value.
struct Span {
    double lo = 0, value = 0, hi = 0;
};

// [max(x − δ, 0), min(x + δ, 1)] raised to s (3. above), monotone in x.
inline Span powSpan(double x, double delta, double s, const Policy& policy) {
    return {lightingPow(std::max(x - delta, 0.0), s, policy), lightingPow(x, s, policy),
            lightingPow(std::min(x + delta, 1.0), s, policy)};
}

inline Span productSpan(const Span& a, const Span& b) {
    return {a.lo * b.lo, a.value * b.value, a.hi * b.hi};
}

inline double spanChange(const Span& a) {
    return std::max(a.hi - a.value, a.value - a.lo);
}

// 1/(k0 + k1·d + k2·d²) as attenuation() computes it, at distance d.
inline double attenuationAt(const Attenuation& k, double d) {
    const double denom = k.constant() + k.linear() * d + k.quadratic() * d * d;
    if (!(denom > 0)) return std::numeric_limits<double>::max();
    const double att = 1 / denom;
    return std::isfinite(att) ? att : std::numeric_limits<double>::max();
}

// The comparator's τ per unit of interpolation sensitivity (render.h: kInterpolationRoundingPerUnit,
// which suite/compare.cpp's deriveTolerance uses): 3u, u = 2^-24, the unit planeMagnitudes()
// counts each plane's rounding bound in (fragment.cpp, planeError: the plane's magnitude itself
// where the implementation evaluates it fused at the pixel, softpipe's derived setup and quad
// evaluation otherwise). A Phong fragment's
// normal and position components are each known to that times their planes' bound, which the
// bound above needs as absolute errors.
inline double interpolationRoundingPerUnit() { return kInterpolationRoundingPerUnit; }

// A Phong fragment's sensitivities in one pass over the lights, at its own point: `eye` its
// interpolated eye position, `n` its renormalized normal with the face's sign applied (`nLength`
// the interpolated normal's length before that), `material` the one it is lit with.
// `normalError` and `positionError` bound ‖δn‖ and ‖δp‖ of the interpolated (unnormalized) normal
// and the position. `change` bounds how far those errors can move any channel of the colour (the
// derivation above); `pow` and `rounding` are lightingSensitivity()'s, evaluated in the same pass.
struct PhongSensitivity {
    double change = 0;
    double pow = 0;
    double rounding = 0;
};

inline PhongSensitivity phongSensitivity(std::span<const Light> lights, const LightModel& model,
                                         const Policy& policy, const Material& m, const Vec3<double>& eye,
                                         const Vec3<double>& n, double nLength, double normalError,
                                         double positionError) {
    PhongSensitivity out;
    out.rounding = std::max({std::abs(m.emission.r), std::abs(m.emission.g), std::abs(m.emission.b)}) +
                   maxChannelProduct(m.ambient, model.ambient);
    const double s = m.shininess.value();
    // ‖n̂‖: 1 but for rounding; the rounding term bounds n̂ ⊙ VP̂ by max(‖n̂‖, 1).
    const double unitLength = glm::length(n);
    const bool local = model.localViewer;
    const Vec3<double> vpe = vpEye<double>(eye, local);
    const bool blinn = policy.specularModel == SpecularModel::blinnHalfway;
    const double phiN = turnAngle(normalError, nLength);
    const double phiV = local ? turnAngle(positionError, glm::length(eye)) : 0.0;
    const auto chord = [](double phi) { return 2 * std::sin(std::min(phi, std::numbers::pi) / 2); };
    for (const Light& l : lights) {
        const Vec3<double> vp = vpUnit<double>(l, eye);
        const bool positional = l.isPositional();
        const double d = positional ? glm::length(Vec3<double>(l.positionEye) / l.positionEye.w - eye) : 0.0;
        const double phiL = positional ? turnAngle(positionError, d) : 0.0;
        const double attValue = attenuation<double>(l, eye);
        Span att{attValue, attValue, attValue};
        if (positional && !l.attenuation.isDefault() && positionError > 0) {
            att.lo = std::min(attValue, attenuationAt(l.attenuation, d + positionError));
            att.hi = std::max(attValue, attenuationAt(l.attenuation, std::max(d - positionError, 0.0)));
        }
        const double spotValue = spotFactor<double>(l, vp, policy);
        const bool spotted = !l.spotCutoff.isOmni() && (positional || policy.spotOnDirectional);
        const double e = l.spotExponent.value();
        const double cAny =
            spotted ? clampedDot(-vp, safeNormalize(vec3Of<double>(l.spotDirectionEye))) : 0.0;
        Span spot{spotValue, spotValue, spotValue};
        if (spotted && positional) {
            // A directional light's cone does not move with the position.
            const double deltaC = cosineChange(cAny, phiL);
            double cosCutoff = cosDegrees<double>(l.spotCutoff.degrees());
            if (policy.clampSpotCosToZero) cosCutoff = std::max(cosCutoff, 0.0);
            const Span c = powSpan(cAny, deltaC, e, policy);
            spot.lo = std::min(spotValue, cAny - deltaC > cosCutoff ? c.lo : 0.0);
            spot.hi = std::max(spotValue, cAny + deltaC >= cosCutoff ? c.hi : 0.0);
        }
        const double ka = maxChannelProduct(m.ambient, l.ambient);
        const double kd = maxChannelProduct(m.diffuse, l.diffuse), ks = maxChannelProduct(m.specular, l.specular);
        const double nl = glm::dot(n, vp);
        const double deltaNl = cosineChange(nl, phiN + phiL);
        const double diffuseValue = std::max(nl, 0.0);
        const Span diffuse{std::max(diffuseValue - deltaNl, 0.0), diffuseValue, std::min(diffuseValue + deltaNl, 1.0)};
        // n ⊙ ĥ (r ⊙ VP̂_e under the classic model), and how far the errors can move it: only
        // where the gate can open (or nl > 0 takes x^s for `pow`); x itself the rounding term reads.
        const bool gateMayOpen = nl + deltaNl > 0 || nl > 0;
        double x = 0, deltaX = 0;
        if (ks > 0) {
            if (blinn) {
                const Vec3<double> sum = vp + vpe;
                x = glm::dot(n, safeNormalize(sum));
                if (gateMayOpen) {
                    const double phiH = turnAngle(chord(phiL) + chord(phiV), glm::length(sum));
                    deltaX = cosineChange(x, phiN + phiH);
                }
            } else {
                x = glm::dot(reflectionVector(n, vp), vpe);
                if (gateMayOpen) deltaX = cosineChange(x, 2 * phiN + phiL + phiV);
            }
        }
        Span specular, power;
        if (ks > 0 && gateMayOpen) {
            power = powSpan(std::max(0.0, x), deltaX, s, policy);
            if (nl - deltaNl > 0) specular = power;              // the gate is open for every error
            else if (nl + deltaNl > 0) specular = {0.0, nl > 0 ? power.value : 0.0, power.hi};  // either way
        }
        const Span scale = productSpan(att, spot);
        out.change += ka * spanChange(scale) + kd * spanChange(productSpan(scale, diffuse)) +
                      ks * spanChange(productSpan(scale, specular));
        // power.value is std::pow(max(x, 0), s) here (s ≠ 0; x finite where nl > 0): not taken twice.
        if (ks > 0 && s > 0 && nl > 0) out.pow += ks * attValue * spotValue * std::max(s, 1.0) * power.value;
        // The rounding term, as lightingSensitivity() counts it: the spot factor without its cutoff
        // and the specular term whether or not the gate is open.
        const double scaleAny = attValue * (spotted ? lightingPow(cAny, e, policy) : 1.0);
        if (!(scaleAny > 0)) continue;  // 0 exactly: nothing of this light reaches the colour
        const double xAny = std::max(0.0, x);
        const double specularAny = ks > 0 ? ks * (xAny > 1 ? std::pow(xAny, s) : 1.0) : 0.0;  // ks·max(x, 1)^s
        const double light = scaleAny * (ka + kd * std::max(unitLength, 1.0) + specularAny);
        int factors = 1;
        if (positional && !l.attenuation.isDefault()) ++factors;
        if (!l.spotCutoff.isOmni()) ++factors;
        out.rounding += factors * light;
    }
    if (!std::isfinite(out.change)) out.change = std::numeric_limits<double>::max();
    if (!std::isfinite(out.rounding)) out.rounding = std::numeric_limits<double>::max();
    return out;
}

}  // namespace glint::pipeline
