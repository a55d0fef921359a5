// The error bounds of the lighting equation's decisions at a vertex (decisions.h).
//
// The bounds, with ε = 2^-24 and every quantity first-order:
//   VP of a positional light, d = P/w − V: GL's d_i is off by δd_i = δV_i + 16ε·|P_i| + ε·|d_i|
//     (δV: the vertex's eye-position bound, the caller's; 16ε·|P_i| the light's own transform
//     into eye space, done in float when glLightfv was called). Normalizing (a dot product, rsqrt
//     and a product: 16ε relative, enough for an rsqrt refined by one Newton step) gives
//     δVP_i = δd_i/‖d‖ + |VP_i|·(‖δd‖/‖d‖ + 16ε). A directional light's VP: 16ε·|P_i|/‖P‖ + 16ε|VP_i|.
//     A vertex with ‖d‖ ≤ ‖δd‖ may lie on the light in GL: VP has no value there.
//   the spot cosine c = −VP·ŝ: δc = Σ|ŝ_i|·δVP_i + |VP_i|·32ε|ŝ_i| + 3ε·Σ|VP_i ŝ_i|, against
//     cos(cutoff), which GL computes in float from degrees (4ε), except at 90°, where Mesa clamps
//     cos to 0 and the reference's value is exact (spot/cutoff_90 is a deviation of the strict
//     comparison at exactly 0, which stays decidable).
//   the gate g = n·VP: δg = Σ|n_i|·δVP_i + |VP_i|·δn + 3ε·Σ|n_i VP_i|, δn the normal's bound.
// Componentwise, so that a decision GL evaluates exactly (a zero component times anything) keeps
// a zero bound. A decision flips when its exact value lies within its (non-zero) bound of the
// threshold.
#include "pipeline/decisions.h"

#include "pipeline/pipeline.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace glint::pipeline {
namespace {

Vec3<double> abs3(const Vec3<double>& v) { return {std::abs(v.x), std::abs(v.y), std::abs(v.z)}; }
double sum3(const Vec3<double>& v) { return v.x + v.y + v.z; }
Vec3<double> rgb(const Color& c) { return {c.r, c.g, c.b}; }

// One light's contribution at the vertex under a given pair of decisions.
struct Contribution {
    Vec3<double> lit{0.0};       // att·spot·(a_cm·a_cl + (n ⊙ VP)·d_cm·d_cl)
    Vec3<double> specular{0.0};  // att·spot·f·(n ⊙ ĥ)^s·s_cm·s_cl
};

// One light's decisions at the vertex and their bounds (the header comment), before any colour.
struct LightDecisions {
    bool degenerate = false;  // the vertex may lie on the positional light: VP has no value; nothing else set
    Vec3<double> vp{0.0};
    double nl = 0;                // n·VP
    Vec3<double> ks{0.0};         // s_cm·s_cl
    bool specular = false;        // ks ≠ 0
    bool spotted = false;         // the spot factor applies
    double c = 0, cosCutoff = 0;  // the clamped spot cosine and cos(cutoff), where spotted
    bool spotIn = true, gateOn = false;      // the decisions as exact arithmetic takes them
    bool spotFlips = false, gateFlips = false;
};

LightDecisions lightDecisions(const DecisionLight& dl, const Material& material, const DecisionInputs& in) {
    constexpr double eps = kFloatEps;
    const Light& l = *dl.light;
    LightDecisions out;
    Vec3<double> vp, dvp;
    if (l.isPositional()) {
        const Vec3<double> d = dl.p - in.eye;
        const Vec3<double> dd = in.eyeError + dl.pError + eps * abs3(d);
        const double len = glm::length(d), lenErr = glm::length(dd);
        if (len <= lenErr) {
            out.degenerate = true;
            return out;
        }
        vp = d / len;
        dvp = dd / len + abs3(vp) * (lenErr / len + 16 * eps);
    } else {
        vp = dl.vp;
        dvp = dl.vpError;
    }
    out.vp = vp;
    out.nl = glm::dot(in.normal, vp);
    out.ks = rgb(material.specular) * rgb(l.specular);
    out.specular = (out.ks.x != 0 || out.ks.y != 0 || out.ks.z != 0);
    const double gateBound =
        sum3(abs3(in.normal) * dvp) + sum3(abs3(vp)) * in.normalError + 3 * eps * sum3(abs3(in.normal * vp));
    // A zero bound: GL evaluates the decision exactly, and the policy's comparison decides it.
    out.gateFlips = out.specular && gateBound > 0 && std::abs(out.nl) <= gateBound;

    out.spotted = dl.spotted;
    if (out.spotted) {
        const Vec3<double>& sd = dl.spotDirection;
        // The flip is judged on the unclamped cosine: where it is below 0 by more than its
        // bound, GL's clamped value is 0 exactly (spot/cutoff_90's upper half, lit at 0^0 by
        // the spec's inclusive boundary and dark by Mesa's strict one: a deviation, no tie).
        const double raw = glm::dot(-vp, sd);
        out.c = std::max(raw, 0.0);
        out.cosCutoff = dl.cosCutoff;
        const double cBound = sum3(dl.spotDirectionAbs * dvp) + 32 * eps * sum3(abs3(vp) * dl.spotDirectionAbs) +
                              3 * eps * sum3(abs3(vp * sd)) + dl.cutoffError;
        out.spotFlips = cBound > 0 && std::abs(raw - out.cosCutoff) <= cBound;
    }
    out.spotIn = !out.spotted ||
                 (dl.spotBoundary == SpotBoundary::inclusive ? out.c >= out.cosCutoff : out.cosCutoff < out.c);
    out.gateOn = out.nl > 0;
    return out;
}

}  // namespace

DecisionLight decisionLight(const Light& l, const Policy& policy) {
    constexpr double eps = kFloatEps;
    DecisionLight out;
    out.light = &l;
    out.spotBoundary = policy.spotBoundary;
    out.p = vec3Of<double>(glm::dvec3(l.positionEye)) / (l.isPositional() ? l.positionEye.w : 1.0);
    out.pError = 16 * eps * abs3(out.p);
    if (!l.isPositional()) {
        out.vp = safeNormalize(out.p);
        out.vpError = 16 * eps * abs3(out.p) / glm::length(out.p) + 16 * eps * abs3(out.vp);
    }
    out.spotted = !l.spotCutoff.isOmni() && (l.isPositional() || policy.spotOnDirectional);
    if (out.spotted) {
        out.spotDirection = safeNormalize(vec3Of<double>(l.spotDirectionEye));
        out.spotDirectionAbs = abs3(out.spotDirection);
        out.cosCutoff = cosDegrees<double>(l.spotCutoff.degrees());
        if (policy.clampSpotCosToZero) out.cosCutoff = std::max(out.cosCutoff, 0.0);
        out.cutoffError = l.spotCutoff.degrees() == 90.0 ? 0.0 : 4 * eps;
    }
    return out;
}

bool decisionsCanFlip(std::span<const DecisionLight> lights, const Material& material, const DecisionInputs& in) {
    for (const DecisionLight& l : lights) {
        const LightDecisions d = lightDecisions(l, material, in);
        if (d.degenerate || d.spotFlips || d.gateFlips) return true;
    }
    return false;
}

bool decisionInterval(std::span<const Light> lights, const LightModel& model, const Policy& policy,
                      const Material& material, const DecisionInputs& in, LitInterval& out) {
    // The decisions first: the colour interval is formed only where one can flip (13 vertices in
    // 262 k on a lit sphere), and the lights' decisions are taken again there.
    bool flips = false, degenerate = false;
    for (const Light& l : lights) {
        const LightDecisions d = lightDecisions(decisionLight(l, policy), material, in);
        degenerate = degenerate || d.degenerate;
        flips = flips || d.spotFlips || d.gateFlips;
    }
    if (degenerate) {
        // VP undefined: every term of that light, and with NaN every channel, may be anything.
        out.low = {Vec4<double>(0.0), Vec4<double>(0.0)};
        const bool separate = model.colorControl == ColorControl::separateSpecular;
        out.high = {Vec4<double>(1.0), separate ? Vec4<double>(1.0) : Vec4<double>(0.0)};
        return true;
    }
    if (!flips) return false;

    const Vec3<double> base = rgb(material.emission) + rgb(material.ambient) * rgb(model.ambient);
    const Vec3<double> vpe = vpEye<double>(in.eye, model.localViewer);
    const double s = material.shininess.value();
    Vec3<double> litLow = base, litHigh = base, specLow(0.0), specHigh(0.0);
    for (const Light& l : lights) {
        const LightDecisions d = lightDecisions(decisionLight(l, policy), material, in);
        auto contribution = [&](bool inside, bool gate) {
            Contribution r;
            const double spot = !d.spotted ? 1.0 : inside ? lightingPow(d.c, l.spotExponent.value(), policy) : 0.0;
            const double scale = attenuation<double>(l, in.eye) * spot;
            if (scale == 0) return r;
            r.lit = scale * (rgb(material.ambient) * rgb(l.ambient) +
                             std::max(d.nl, 0.0) * rgb(material.diffuse) * rgb(l.diffuse));
            if (gate && d.specular) {
                const double x = policy.specularModel == SpecularModel::blinnHalfway
                                     ? clampedDot(in.normal, halfVector<double>(d.vp, vpe))
                                     : clampedDot(reflectionVector(in.normal, d.vp), vpe);
                r.specular = scale * lightingPow(x, s, policy) * d.ks;
            }
            return r;
        };
        Contribution lo = contribution(d.spotIn, d.gateOn), hi = lo;
        if (d.spotFlips || d.gateFlips) {
            for (int a = 0; a < 2; ++a)
                for (int b = 0; b < 2; ++b) {
                    const bool inside = d.spotFlips ? a == 1 : d.spotIn, gate = d.gateFlips ? b == 1 : d.gateOn;
                    const Contribution k = contribution(inside, gate);
                    lo.lit = glm::min(lo.lit, k.lit);
                    hi.lit = glm::max(hi.lit, k.lit);
                    lo.specular = glm::min(lo.specular, k.specular);
                    hi.specular = glm::max(hi.specular, k.specular);
                }
        }
        litLow += lo.lit;
        litHigh += hi.lit;
        specLow += lo.specular;
        specHigh += hi.specular;
    }
    const double alpha = material.diffuse.a;
    const LitColor<double> low = litColor(litLow, specLow, alpha, model.colorControl);
    const LitColor<double> high = litColor(litHigh, specHigh, alpha, model.colorControl);
    out.low = {clampColor(low.primary), clampColor(low.secondary)};
    out.high = {clampColor(high.primary), clampColor(high.secondary)};
    return true;
}

}  // namespace glint::pipeline
