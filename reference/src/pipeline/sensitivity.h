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
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>

namespace glint::pipeline {

struct LightingSensitivity {
    double rounding = 0;  // Σ of term magnitudes (per unit of relative rounding per term)
    double pow = 0;       // Σ att·spot·s_cm·s_cl·max(s, 1)·x^s (per unit error in exp2's exponent)
};

inline double maxChannelProduct(const Color& a, const Color& b) {
    return std::max({std::abs(a.r * b.r), std::abs(a.g * b.g), std::abs(a.b * b.b)});
}

// What lightingSensitivity() reads of a material with the lights (their largest channel
// products): the same at every point lit with it, so that the vertex stage forms it once per
// batch where colour material leaves the material as it is (four of these per vertex were a
// tenth of lightingSensitivity()).
struct SensitivityTerms {
    double global = 0;     // max |e_cm| + max a_cm·a_cs
    double shininess = 0;  // s_rm
    struct PerLight {
        double ambient = 0, diffuse = 0, specular = 0;  // max a_cm·a_cl, d_cm·d_cl, s_cm·s_cl
    };
    std::array<PerLight, kMaxLights> lights{};
};

inline SensitivityTerms sensitivityTerms(std::span<const Light> lights, const LightModel& model, const Material& m) {
    if (lights.size() > std::size_t(kMaxLights)) throw std::invalid_argument("sensitivity: more than 8 lights");
    SensitivityTerms out;
    out.global = std::max({std::abs(m.emission.r), std::abs(m.emission.g), std::abs(m.emission.b)}) +
                 maxChannelProduct(m.ambient, model.ambient);
    out.shininess = m.shininess.value();
    for (std::size_t i = 0; i < lights.size(); ++i)
        out.lights[i] = {maxChannelProduct(m.ambient, lights[i].ambient), maxChannelProduct(m.diffuse, lights[i].diffuse),
                         maxChannelProduct(m.specular, lights[i].specular)};
    return out;
}

// `eye`: the point's eye position; `n`: its eye normal as GL lights it (rescaled, normalized or
// not as the scene asks; the face's sign applied); `terms`: sensitivityTerms() of its material.
inline LightingSensitivity lightingSensitivity(std::span<const Light> lights, const LightModel& model,
                                               const Policy& policy, const SensitivityTerms& terms,
                                               const Vec3<double>& eye, const Vec3<double>& n) {
    LightingSensitivity out;
    out.rounding = terms.global;
    const double s = terms.shininess;
    const double nLength = glm::length(n);
    const Vec3<double> vpe = vpEye<double>(eye, model.localViewer);
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const Light& l = lights[i];
        const SensitivityTerms::PerLight& k = terms.lights[i];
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
        const double ks = k.specular;
        double x = 0;
        if (ks > 0) {
            x = policy.specularModel == SpecularModel::blinnHalfway ? clampedDot(n, halfVector<double>(vp, vpe))
                                                                   : clampedDot(reflectionVector(n, vp), vpe);
        }
        // x^s once for both terms, and no pow where std::pow's value is known exactly: 1^s = 1 for
        // every s, so max(x, 1)^s takes one only where x > 1 (or NaN), and then it is x^s; x is +0
        // (a clamped dot: the light behind the point) for half a sphere, and +0^s = +0 for s > 0.
        const double xMax = std::max(x, 1.0);
        const bool powTerm = ks > 0 && s > 0;
        const double xs = xMax != 1.0 || (powTerm && x != 0) ? std::pow(x, s) : 0.0;
        const double specular = ks > 0 ? ks * (xMax != 1.0 ? xs : 1.0) : 0.0;
        const double light = scale * (k.ambient + k.diffuse * std::max(nLength, 1.0) + specular);
        int factors = 1;
        if (l.isPositional() && !l.attenuation.isDefault()) ++factors;
        if (!l.spotCutoff.isOmni()) ++factors;
        out.rounding += factors * light;
        if (powTerm) out.pow += scale * ks * std::max(s, 1.0) * xs;
    }
    if (!std::isfinite(out.rounding)) out.rounding = std::numeric_limits<double>::max();
    if (!std::isfinite(out.pow)) out.pow = std::numeric_limits<double>::max();
    return out;
}

inline LightingSensitivity lightingSensitivity(std::span<const Light> lights, const LightModel& model,
                                               const Policy& policy, const Material& m, const Vec3<double>& eye,
                                               const Vec3<double>& n) {
    return lightingSensitivity(lights, model, policy, sensitivityTerms(lights, model, m), eye, n);
}

// --- Phong: how far the interpolation's error can move the colour -------------------------------
//
// GL interpolates the unnormalized normal n and the eye position p per fragment; let each
// component come out wrong by at most e_n,i and e_p,i (a box: |δn_i| ≤ e_n,i), so each vector by
// at most ρ = ‖e‖₂ in length. The bound below is not first-order: it holds for any errors inside
// the boxes, so it stays sound where the first-order slope vanishes (the highlight's peak,
// sin θ → 0) and where it is largest. Where a quantity is linear in a vector's error it is bounded
// through the box itself, Σ e_i·|v_i| for δ·v, instead of ρ·‖v‖ (up to √3 times larger).
//
// 1. A unit vector â = a/‖a‖, a moved by δ in its box (ρ < ‖a‖). Split a + δ = (‖a‖ + δ·â)·â + δ⊥:
//    â' = cos α·â + δ⊥/‖a + δ‖, α the angle it turns, so for any v, exactly,
//      (â' − â)·v = −(1 − cos α)·(â·v) + δ·v⊥/‖a + δ‖,    v⊥ = v − (v·â)·â,
//    and with ‖a + δ‖ ≥ ‖a‖ − ρ, sin α ≤ ρ/‖a‖ (the farthest direction in the ball), α ≤ π/2:
//      |(â' − â)·v| ≤ (Σ e_i·|v⊥,i|)/(‖a‖ − ρ) + |â·v|·(1 − cos α_max)                      (M)
//    and ‖â' − â‖ = 2 sin(α/2) ≤ sqrt(2(1 − cos α_max)), its chord. ρ ≥ ‖a‖ allows any direction:
//    |(â' − â)·v| ≤ 2‖v‖. n̂ moves so with n's box; a positional light's VP̂ (VP = P − p, δVP = −δp)
//    and the local viewer's VP̂_e (= −p/‖p‖) with p's; a directional light's and the infinite
//    viewer's not at all.
// 2. A cosine x = n̂·û of two moving unit vectors:
//      x' − x = (n̂' − n̂)·û + n̂·(û' − û) + (n̂' − n̂)·(û' − û),
//    the first by (M), the last by the product of the chords, the second by (M) for û = VP̂ (v = n̂),
//    and for ĥ = b/‖b‖, b = VP̂ + VP̂_e, by (M)'s identity with δb = δVP̂ + δVP̂_e, ‖δb‖ ≤ β the sum
//    of their chords: |n̂·(ĥ' − ĥ)| ≤ |δb·w|/(‖b‖ − β) + |x|·(1 − cos α_b), w = n̂ − x·ĥ,
//    |δb·w| ≤ |δVP̂·w| + |δVP̂_e·w| each by (M). The spot's c = −VP̂·ŝ moves by (M) (v = ŝ). The
//    classic model's r = 2(n̂·VP̂)n̂ − VP̂ (VP̂ mirrored in n̂, turning by at most 2φ_n + φ_l) keeps the
//    isotropic bound: x = cos θ with both ends turned by Δ in all, |δx| ≤ sqrt(1 − x²)·sin Δ +
//    |x|·(1 − cos Δ) (cos(θ + t) − cos θ = −sin θ·sin t − cos θ·(1 − cos t), |t| ≤ Δ ≤ π/2),
//    1 + |x| past π/2, φ = asin(ρ/‖a‖) each vector's turn.
// 3. Powers. x^s is monotone on [0, 1], so x' ∈ [x − δx, x + δx] ∩ [0, 1] moves it by at most
//    max(hi^s − x^s, x^s − lo^s): exact for the interval, every s ≥ 0 (0^0 as the Policy says).
//    The spot factor c^e the same way, 0 where the cone's test can go either way (c ± δc
//    straddles cos(cutoff)); the specular term 0 where the gate n̂ ⊙ VP̂ > 0 can.
// 4. Attenuation 1/(k0 + k1·d + k2·d²) is decreasing in d, d = ‖VP‖; ‖VP + δ‖ lies within
//    d ± (Σ e_i·|VP̂_i| + ρ²/(2(d − ρ))) (its component along VP̂ moves by δ·VP̂, the rest adds at
//    most ‖δ⊥‖²/(2(d − ρ))) and within d ± ρ: att stays within att(d ± that).
// 5. A light's colour att·spot·(a_cm·a_cl + d_cm·d_cl·D + s_cm·s_cl·S) (D = n̂ ⊙ VP̂, S the gated
//    power), per channel. Where att and spot cannot move (no attenuation, no positional spot) and
//    neither the clamp of D, nor S's gate nor its clamp at 0 can act, and s ≥ 1, each term is
//    its value's slope times x' − x plus a remainder: D' − D = x' − x, and S' − S =
//    S'(x)·(x' − x) + (S'(ξ) − S'(x))·(x' − x) for some ξ in [lo, hi] (the mean value theorem),
//    S' = s·x^(s−1) monotone there, so the remainder is at most max|S'(lo|hi) − S'(x)|·δx. The
//    part of x' − x linear in δn, δn·û⊥/‖n + δn‖ (1.), is the same denominator for every term: a
//    channel's sum of them is δn·G/‖n + δn‖, G = Σ k·slope·û⊥ over those terms and lights,
//    bounded by Σ e_n,i·|G_i|/(‖n‖ − ρ_n) once (the lights' and terms' pulls on the normal
//    cancel in part); the rest of each x' − x and the remainders add. Every other term is, per
//    channel, a product of non-negative factors each known to lie in an interval around the
//    reference's value; it moves by at most the larger distance from its value to the product of
//    the lower or of the upper ends, times the channel's coefficient. The channels' changes are
//    summed over lights separately and the largest taken; the emission and the scene's ambient do
//    not move.

// The angle a vector of length `length` can turn when moved by at most `error` (2. above).
inline double turnAngle(double error, double length) {
    if (!(error < length)) return std::numbers::pi;
    return std::asin(error / length);
}

// 2. above: how far x = cos θ can move when the angle moves by at most `turn`.
inline double cosineChange(double x, double turn) {
    const double ax = std::min(std::abs(x), 1.0);
    if (!(turn < std::numbers::pi / 2)) return 1 + ax;
    const double sinTheta = std::sqrt(std::max(0.0, (1 - ax) * (1 + ax)));
    const double halfTurn = std::sin(turn / 2);
    return std::min(1 + ax, sinTheta * std::sin(turn) + ax * 2 * halfTurn * halfTurn);
}

// Σ e_i·|v_i|: the most δ·v can be with |δ_i| ≤ e_i.
inline double boxDot(const Vec3<double>& e, const Vec3<double>& v) {
    return e.x * std::abs(v.x) + e.y * std::abs(v.y) + e.z * std::abs(v.z);
}

// How the unit vector a/‖a‖ can move when a moves within the box `e` (1. above).
struct UnitMove {
    Vec3<double> unit{0.0};  // â
    const Vec3<double>* error = nullptr;  // the box (the caller's, which outlives the move); read unless `still`
    double denominator = 0;  // ‖a‖ − ρ ≤ ‖a + δ‖
    double oneMinusCos = 0;  // ≥ 1 − cos α
    double chord = 0;        // ≥ ‖â' − â‖
    bool bounded = true;     // ρ < ‖a‖
    bool still = true;       // the box is empty: â does not move

    // ≥ |(â' − â)·v|, (M).
    [[nodiscard]] double along(const Vec3<double>& v) const {
        if (still) return 0;
        if (!bounded) return 2 * glm::length(v);
        const double va = glm::dot(v, unit);
        return boxDot(*error, v - va * unit) / denominator + std::abs(va) * oneMinusCos;
    }
};

// v split along â: v·â and v⊥ = v − (v·â)·â, which (M) and 5.'s pull on the normal both read.
struct Across {
    double along = 0;             // v·â
    Vec3<double> rest{0.0};       // v⊥
};

inline Across across(const UnitMove& m, const Vec3<double>& v) {
    const double va = glm::dot(v, m.unit);
    return {va, v - va * m.unit};
}

// along(v) from v's split (the same value, the split computed once).
inline double alongSplit(const UnitMove& m, const Vec3<double>& v, const Across& split) {
    if (m.still) return 0;
    if (!m.bounded) return 2 * glm::length(v);
    return boxDot(*m.error, split.rest) / m.denominator + std::abs(split.along) * m.oneMinusCos;
}

// a's move from its unit vector `unit` and `length` = ‖a‖, and `rho` = ‖e‖.
inline UnitMove unitMoveOf(const Vec3<double>& unit, double length, const Vec3<double>& error, double rho) {
    UnitMove m;
    m.unit = unit;
    m.error = &error;
    m.still = !(rho > 0);
    if (m.still) return m;
    m.bounded = rho < length;
    if (!m.bounded) {
        m.oneMinusCos = 2;
        m.chord = 2;
        return m;
    }
    const double sine = rho / length;
    m.denominator = length - rho;
    m.oneMinusCos = sine * sine / (1 + std::sqrt(std::max(0.0, (1 - sine) * (1 + sine))));  // 1 − cos, unrounded
    m.chord = std::min(2.0, std::sqrt(2 * m.oneMinusCos));
    return m;
}

// `length` = ‖a‖ and `rho` = ‖e‖ where the caller has them.
inline UnitMove unitMove(const Vec3<double>& a, double length, const Vec3<double>& error, double rho) {
    return unitMoveOf(length > 0 ? a / length : a, length, error, rho);
}

inline UnitMove unitMove(const Vec3<double>& a, const Vec3<double>& error) {
    return unitMove(a, glm::length(a), error, glm::length(error));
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

// An upper bound on |(1 + u)^k − 1|, k ≥ 0 (5.'s remainder: |S'(x(1 + u)) − S'(x)| = S'(x)·that,
// u = lo/x − 1 or hi/x − 1), without a pow where the step is small; a negative result where it is
// not and the caller takes the pows. With |u| ≤ 2^-12 and k·|u| ≤ 2^-12, Taylor's theorem with
// Lagrange's remainder to third order: (1 + u)^k − 1 = c1·u + c2·u² + c3·u³ + c4·(1 + ξ)^(k−4)·u⁴,
// c_j = k(k − 1)…(k − j + 1)/j!, ξ between 0 and u; (1 + ξ)^(k−4) ≤ (1 + |u|)^k ≤ e^(k·|u|) for
// k ≥ 4, ≤ (1 − |u|)^-4 for k < 4, both below 1.001. So |…| ≤ |c1·u + c2·u² + c3·u³| +
// 1.001·|c4|·u⁴: never below the exact value, above it by at most 2.002·|c4|·u⁴, relatively
// (k·|u|)³/12 ≤ 2^-39 of it; the two pows it replaces differed by their own rounding, 2^-53
// of x^k each, 2^-41 of their difference at k·|u| = 2^-12.
inline double powStepBound(double k, double u) {
    constexpr double kSmall = 0x1p-12;
    const double au = std::abs(u);
    if (!(au <= kSmall && k * au <= kSmall)) return -1;
    const double c1 = k, c2 = c1 * (k - 1) / 2, c3 = c2 * (k - 2) / 3, c4 = c3 * (k - 3) / 4;
    const double u2 = u * u;
    return std::abs(u * (c1 + u * (c2 + u * c3))) + 1.001 * std::abs(c4) * (u2 * u2);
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
// evaluation otherwise). A Phong fragment's normal and position components are each known to that
// times their planes' bound, which the bound above needs as absolute errors.
inline double interpolationRoundingPerUnit() { return kInterpolationRoundingPerUnit; }

// A Phong fragment's sensitivities in one pass over the lights, at its own point: `eye` its
// interpolated eye position, `n` its renormalized normal with the face's sign applied (`nLength`
// the interpolated normal's length before that), `material` the one it is lit with.
// `normalError` and `positionError` bound |δn_i| and |δp_i|, per component, of the interpolated
// (unnormalized) normal and the position. `change` bounds how far those errors can move any
// channel of the colour (the derivation above); `pow` and `rounding` are lightingSensitivity()'s,
// evaluated in the same pass.
struct PhongSensitivity {
    double change = 0;
    double pow = 0;
    double rounding = 0;
};

inline Vec3<double> channelProduct(const Color& a, const Color& b) {
    return {std::abs(a.r * b.r), std::abs(a.g * b.g), std::abs(a.b * b.b)};
}

// What the bound reads of a light that is the same at every fragment, computed once (per band of
// the frame) by the expressions the per-fragment path used, so that no value changes.
struct PhongLight {
    const Light* light = nullptr;
    bool positional = false;
    bool attenuated = false;          // positional, with an attenuation other than GL's default
    bool spotted = false;             // a spot factor other than 1 (a cone, and positional or the Policy's spot on directional)
    int factors = 1;                  // the rounding term's count of relative errors (lightingSensitivity())
    Vec3<double> position{0.0};       // P/w of a positional light
    Vec3<double> direction{0.0};      // vpUnit() of a directional light
    Vec3<double> halfway{0.0};        // a directional light's ĥ under the infinite viewer,
    double sumLength = 0;             // and ‖VP̂ + VP̂_e‖
    Vec3<double> spotDirection{0.0};  // ŝ of a spotted light
    double cosCutoff = 0, spotExponent = 0;
};

struct PhongLights {
    std::array<PhongLight, kMaxLights> lights{};
    std::size_t count = 0;
    const Policy* policy = nullptr;
    bool local = false;  // the local viewer
    bool blinn = true;
};

inline PhongLights phongLights(std::span<const Light> lights, const LightModel& model, const Policy& policy) {
    if (lights.size() > std::size_t(kMaxLights)) throw std::invalid_argument("phongSensitivity: more than 8 lights");
    PhongLights out;
    out.count = lights.size();
    out.policy = &policy;
    out.local = model.localViewer;
    out.blinn = policy.specularModel == SpecularModel::blinnHalfway;
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const Light& l = lights[i];
        PhongLight& p = out.lights[i];
        p.light = &l;
        p.positional = l.isPositional();
        p.attenuated = p.positional && !l.attenuation.isDefault();
        p.spotted = !l.spotCutoff.isOmni() && (p.positional || policy.spotOnDirectional);
        if (p.attenuated) ++p.factors;
        if (!l.spotCutoff.isOmni()) ++p.factors;
        if (p.positional) {
            p.position = Vec3<double>(l.positionEye) / l.positionEye.w;
        } else {
            p.direction = vpUnit<double>(l, Vec3<double>(0.0));
            if (!out.local) {
                const Vec3<double> sum = p.direction + vpEye<double>(Vec3<double>(0.0), false);
                p.sumLength = glm::length(sum);
                p.halfway = p.sumLength > 0 ? sum / p.sumLength : sum;
            }
        }
        if (p.spotted) {
            p.spotDirection = safeNormalize(vec3Of<double>(l.spotDirectionEye));
            p.cosCutoff = cosDegrees<double>(l.spotCutoff.degrees());
            if (policy.clampSpotCosToZero) p.cosCutoff = std::max(p.cosCutoff, 0.0);
            p.spotExponent = l.spotExponent.value();
        }
    }
    return out;
}

// A material's coefficients with each light (channelProduct()s and their largest channel), and
// the scene's two global terms of the rounding sum: per primitive where the material is the
// batch's, per fragment where colour material changes it.
struct PhongTerms {
    Vec3<double> ka{0.0}, kd{0.0}, ks{0.0};
    double kaMax = 0, kdMax = 0, ksMax = 0;
};

struct PhongMaterial {
    double shininess = 0;
    double rounding = 0;  // e_cm and a_cm·a_cs's share of PhongSensitivity::rounding
    std::array<PhongTerms, kMaxLights> terms{};
};

inline PhongMaterial phongMaterial(const PhongLights& lights, const LightModel& model, const Material& m) {
    PhongMaterial out;
    out.shininess = m.shininess.value();
    out.rounding = std::max({std::abs(m.emission.r), std::abs(m.emission.g), std::abs(m.emission.b)}) +
                   maxChannelProduct(m.ambient, model.ambient);
    for (std::size_t i = 0; i < lights.count; ++i) {
        const Light& l = *lights.lights[i].light;
        PhongTerms& k = out.terms[i];
        k.ka = channelProduct(m.ambient, l.ambient);
        k.kd = channelProduct(m.diffuse, l.diffuse);
        k.ks = channelProduct(m.specular, l.specular);
        k.kaMax = std::max({k.ka.x, k.ka.y, k.ka.z});
        k.kdMax = std::max({k.kd.x, k.kd.y, k.kd.z});
        k.ksMax = std::max({k.ks.x, k.ks.y, k.ks.z});
    }
    return out;
}

// The interpolation's error boxes and their lengths ρ: the same for every fragment of a primitive.
struct PhongErrors {
    Vec3<double> normal{0.0}, position{0.0};
    double rhoN = 0, rhoP = 0;
};

inline PhongErrors phongErrors(const Vec3<double>& normalError, const Vec3<double>& positionError) {
    return {normalError, positionError, glm::length(normalError), glm::length(positionError)};
}

// One instantiation per viewer and specular model (PhongLights::local, ::blinn), so that each
// leaves out the other's terms.
template <bool Local, bool Blinn>
PhongSensitivity phongSensitivityFor(const PhongLights& lights, const PhongMaterial& m, const PhongErrors& errors,
                                     const Vec3<double>& eye, const Vec3<double>& n, double nLength) {
    const Policy& policy = *lights.policy;
    PhongSensitivity out;
    out.rounding = m.rounding;
    const double s = m.shininess;
    // ‖n̂‖: 1 but for rounding; the rounding term bounds n̂ ⊙ VP̂ by max(‖n̂‖, 1).
    const double unitLength = glm::length(n);
    constexpr bool local = Local;
    const Vec3<double> vpe = vpEye<double>(eye, local);
    constexpr bool blinn = Blinn;
    const Vec3<double>& normalError = errors.normal;
    const Vec3<double>& positionError = errors.position;
    const double rhoN = errors.rhoN, rhoP = errors.rhoP;
    // n̂'s move: n itself is `n`·nLength (its sign aside, which the box does not see), whose
    // direction is n̂ and length nLength (up to a rounding, against n·nLength's own).
    const UnitMove moveN = std::isfinite(nLength) && nLength > 0 ? unitMoveOf(n, nLength, normalError, rhoN)
                                                                : unitMove(n * nLength, normalError);
    const UnitMove moveV = local ? unitMove(-eye, glm::length(-eye), positionError, rhoP) : UnitMove{};
    // The classic model's isotropic turns (2. above); the halfway model's bound reads none.
    const double phiN = blinn ? 0.0 : turnAngle(rhoN, nLength);
    const double phiV = !blinn && local ? turnAngle(rhoP, glm::length(eye)) : 0.0;
    // 5.: per channel, δn·G's vector and everything else.
    std::array<Vec3<double>, 3> pull{};
    Vec3<double> rest(0.0);
    const auto addLinear = [&](const Vec3<double>& k, double slope, const Vec3<double>& across) {
        for (int c = 0; c < 3; ++c) pull[std::size_t(c)] += (k[c] * slope) * across;
    };
    for (std::size_t i = 0; i < lights.count; ++i) {
        const PhongLight& pl = lights.lights[i];
        const Light& l = *pl.light;
        const PhongTerms& k = m.terms[i];
        const bool positional = pl.positional;
        Vec3<double> vp = pl.direction;
        double d = 0;
        UnitMove moveL{};
        double attValue = 1;
        if (positional) {
            const Vec3<double> toLight = pl.position - eye;
            d = glm::length(toLight);
            // VP/‖VP‖ as vpUnit() would give it up to a rounding, where ‖VP‖ neither overflows
            // nor loses bits to underflow; vpUnit()'s safeNormalize() otherwise.
            vp = d > 0x1p-500 && d < 0x1p500 ? toLight / d : safeNormalize(toLight);
            moveL = unitMove(toLight, d, positionError, rhoP);
            attValue = attenuationAt(l.attenuation, d);  // attenuation() at this d
        }
        Span att{attValue, attValue, attValue};
        if (pl.attenuated && rhoP > 0) {
            double deltaD = rhoP;
            if (rhoP < d) deltaD = std::min(deltaD, boxDot(positionError, vp) + rhoP * rhoP / (2 * (d - rhoP)));
            att.lo = std::min(attValue, attenuationAt(l.attenuation, d + deltaD));
            att.hi = std::max(attValue, attenuationAt(l.attenuation, std::max(d - deltaD, 0.0)));
        }
        // spotFactor(): c^e inside the cone, 0 outside; the rounding term takes c^e either way.
        const bool spotted = pl.spotted;
        const double e = pl.spotExponent;
        const double cAny = spotted ? clampedDot(-vp, pl.spotDirection) : 0.0;
        const double spotPow = spotted ? lightingPow(cAny, e, policy) : 1.0;
        double spotValue = 1;
        if (spotted) {
            const bool inside =
                policy.spotBoundary == SpotBoundary::inclusive ? cAny >= pl.cosCutoff : pl.cosCutoff < cAny;
            spotValue = inside ? spotPow : 0.0;
        }
        Span spot{spotValue, spotValue, spotValue};
        if (spotted && positional) {
            // A directional light's cone does not move with the position.
            const double deltaC = moveL.along(pl.spotDirection);
            const double cosCutoff = pl.cosCutoff;
            spot.lo = std::min(spotValue,
                               cAny - deltaC > cosCutoff ? lightingPow(std::max(cAny - deltaC, 0.0), e, policy) : 0.0);
            spot.hi = std::max(spotValue,
                               cAny + deltaC >= cosCutoff ? lightingPow(std::min(cAny + deltaC, 1.0), e, policy) : 0.0);
        }
        const Vec3<double>& ka = k.ka;
        const Vec3<double>& kd = k.kd;
        const Vec3<double>& ks = k.ks;
        const double ksMax = k.ksMax;
        // 2.: n̂ ⊙ VP̂ moves by its n̂ part (the linear one and the rest) and its VP̂ part.
        const double nl = glm::dot(n, vp);
        const Across vpAcross = across(moveN, vp);
        const double lightPart = moveL.along(n);
        const double chords = moveN.chord * moveL.chord;
        const double nlRest = std::abs(nl) * moveN.oneMinusCos + lightPart + chords;
        const double deltaNl = alongSplit(moveN, vp, vpAcross) + lightPart + chords;
        const double diffuseValue = std::max(nl, 0.0);
        const Span diffuse{std::max(diffuseValue - deltaNl, 0.0), diffuseValue, std::min(diffuseValue + deltaNl, 1.0)};
        const Span scale = productSpan(att, spot);
        const bool fixedScale = scale.lo == scale.value && scale.hi == scale.value;
        // n ⊙ ĥ (r ⊙ VP̂_e under the classic model), and how far the errors can move it.
        double x = 0, deltaX = 0, xRest = 0;
        Across halfAcross;
        if (ksMax > 0) {
            if (blinn) {
                Vec3<double> halfway = pl.halfway;
                double sumLength = pl.sumLength;
                if (positional || local) {
                    const Vec3<double> sum = vp + vpe;
                    sumLength = glm::length(sum);
                    halfway = sumLength > 0 ? sum / sumLength : sum;
                }
                x = glm::dot(n, halfway);
                const double beta = moveL.chord + moveV.chord;
                double hPart = 0, hChord = 0;  // ≥ |n̂·(ĥ' − ĥ)| and ‖ĥ' − ĥ‖
                if (beta > 0) {
                    if (beta < sumLength) {
                        const Vec3<double> w = n - x * halfway;
                        const double sine = beta / sumLength;
                        const double oneMinusCos = sine * sine / (1 + std::sqrt(std::max(0.0, (1 - sine) * (1 + sine))));
                        hPart = (moveL.along(w) + moveV.along(w)) / (sumLength - beta) + std::abs(x) * oneMinusCos;
                        hChord = std::min(2.0, std::sqrt(2 * oneMinusCos));
                    } else {
                        hPart = 2 * unitLength;
                        hChord = 2;
                    }
                }
                halfAcross = across(moveN, halfway);
                const double nPart = moveN.chord * hChord;
                xRest = std::abs(x) * moveN.oneMinusCos + hPart + nPart;
                deltaX = alongSplit(moveN, halfway, halfAcross) + hPart + nPart;
            } else {
                const double phiL = positional ? turnAngle(rhoP, d) : 0.0;
                x = glm::dot(reflectionVector(n, vp), vpe);
                deltaX = cosineChange(x, 2 * phiN + phiL + phiV);
            }
        }
        // 5.: the diffuse term through G where its clamp cannot act.
        if (fixedScale && moveN.bounded && nl - deltaNl > 0) {
            addLinear(kd, scale.value, vpAcross.rest);
            rest += kd * (scale.value * nlRest);
        } else {
            rest += kd * spanChange(productSpan(scale, diffuse));
        }
        rest += ka * spanChange(scale);
        // x^s at the point's own x (s > 0, or x > 1 for the rounding term), taken once for the
        // interval, the pow sensitivity and the rounding term.
        const double xAny = std::max(0.0, x);
        bool haveXs = false;
        double xs = 0;
        const auto xPow = [&] {
            if (!haveXs) xs = lightingPow(xAny, s, policy);
            haveXs = true;
            return xs;
        };
        if (ksMax > 0) {
            const bool gateOpen = nl - deltaNl > 0;
            if (blinn && fixedScale && moveN.bounded && gateOpen && s >= 1 && x - deltaX > 0) {
                const double lo = x - deltaX, hi = std::min(x + deltaX, 1.0);
                const double xk = std::pow(x, s - 1);
                const double slope = s * xk;
                // |S'(hi|lo) − S'(x)| = S'(x)·|(hi|lo / x)^(s−1) − 1| (powStepBound), the pows
                // where the step is not small.
                const double stepHi = powStepBound(s - 1, (hi - x) / x), stepLo = powStepBound(s - 1, (lo - x) / x);
                const double curvature = stepHi >= 0 && stepLo >= 0
                                             ? slope * std::max(stepHi, stepLo)
                                             : std::max(std::abs(s * std::pow(hi, s - 1) - slope),
                                                        std::abs(slope - s * std::pow(lo, s - 1)));
                // x^s from x^(s−1): the same up to a rounding (x > 0 here).
                xs = x * xk;
                haveXs = true;
                addLinear(ks, scale.value * slope, halfAcross.rest);
                rest += ks * (scale.value * (slope * xRest + curvature * deltaX));
            } else if (gateOpen || nl + deltaNl > 0) {  // else the gate stays shut: no specular at all
                // powSpan(x⁺, δx, s), its value shared.
                const Span power{lightingPow(std::max(xAny - deltaX, 0.0), s, policy), xPow(),
                                 lightingPow(std::min(xAny + deltaX, 1.0), s, policy)};
                Span specular;
                if (gateOpen) specular = power;                       // the gate is open for every error
                else specular = {0.0, nl > 0 ? power.value : 0.0, power.hi};  // either way
                rest += ks * spanChange(productSpan(scale, specular));
            }
        }
        // std::max(x, 0.0) as before: −0 and NaN, which x⁺ = std::max(0.0, x) turns into +0, stay.
        if (ksMax > 0 && s > 0 && nl > 0)
            out.pow += ksMax * attValue * spotValue * std::max(s, 1.0) * (x > 0 ? xPow() : std::pow(std::max(x, 0.0), s));
        // The rounding term, as lightingSensitivity() counts it: the spot factor without its cutoff
        // and the specular term whether or not the gate is open.
        const double scaleAny = attValue * spotPow;
        if (!(scaleAny > 0)) continue;  // 0 exactly: nothing of this light reaches the colour
        const double specularAny = ksMax > 0 ? ksMax * (xAny > 1 ? xPow() : 1.0) : 0.0;  // ks·max(x, 1)^s
        const double light = scaleAny * (k.kaMax + k.kdMax * std::max(unitLength, 1.0) + specularAny);
        out.rounding += pl.factors * light;
    }
    for (int c = 0; c < 3; ++c) {
        // Nothing joined G where n̂ could turn anywhere (and the denominator is then 0).
        const double linear =
            moveN.still || !moveN.bounded ? 0.0 : boxDot(normalError, pull[std::size_t(c)]) / moveN.denominator;
        const double total = linear + rest[c];
        // A NaN (0 × an unbounded span) or ∞ allows anything.
        out.change = std::isfinite(total) ? std::max(out.change, total) : std::numeric_limits<double>::max();
        if (!std::isfinite(total)) break;
    }
    if (!std::isfinite(out.change)) out.change = std::numeric_limits<double>::max();
    if (!std::isfinite(out.rounding)) out.rounding = std::numeric_limits<double>::max();
    return out;
}

inline PhongSensitivity phongSensitivity(const PhongLights& lights, const PhongMaterial& m, const PhongErrors& errors,
                                         const Vec3<double>& eye, const Vec3<double>& n, double nLength) {
    if (lights.local)
        return lights.blinn ? phongSensitivityFor<true, true>(lights, m, errors, eye, n, nLength)
                            : phongSensitivityFor<true, false>(lights, m, errors, eye, n, nLength);
    return lights.blinn ? phongSensitivityFor<false, true>(lights, m, errors, eye, n, nLength)
                        : phongSensitivityFor<false, false>(lights, m, errors, eye, n, nLength);
}

// The same from the scene's values, everything prepared at the call (the tests' entry).
inline PhongSensitivity phongSensitivity(std::span<const Light> lights, const LightModel& model,
                                         const Policy& policy, const Material& m, const Vec3<double>& eye,
                                         const Vec3<double>& n, double nLength, const Vec3<double>& normalError,
                                         const Vec3<double>& positionError) {
    const PhongLights prepared = phongLights(lights, model, policy);
    return phongSensitivity(prepared, phongMaterial(prepared, model, m), phongErrors(normalError, positionError), eye,
                            n, nLength);
}

}  // namespace glint::pipeline
