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

}  // namespace

bool decisionInterval(std::span<const Light> lights, const LightModel& model, const Policy& policy,
                      const Material& material, const DecisionInputs& in, LitInterval& out) {
    constexpr double eps = kFloatEps;
    const Vec3<double> base = rgb(material.emission) + rgb(material.ambient) * rgb(model.ambient);
    const Vec3<double> vpe = vpEye<double>(in.eye, model.localViewer);
    const double s = material.shininess.value();
    Vec3<double> litLow = base, litHigh = base, specLow(0.0), specHigh(0.0);
    bool flips = false, degenerate = false;
    for (const Light& l : lights) {
        const Vec3<double> p = vec3Of<double>(glm::dvec3(l.positionEye)) / (l.isPositional() ? l.positionEye.w : 1.0);
        Vec3<double> vp, dvp;
        if (l.isPositional()) {
            const Vec3<double> d = p - in.eye;
            const Vec3<double> dd = in.eyeError + 16 * eps * abs3(p) + eps * abs3(d);
            const double len = glm::length(d), lenErr = glm::length(dd);
            if (len <= lenErr) {
                degenerate = true;
                continue;
            }
            vp = d / len;
            dvp = dd / len + abs3(vp) * (lenErr / len + 16 * eps);
        } else {
            vp = safeNormalize(p);
            dvp = 16 * eps * abs3(p) / glm::length(p) + 16 * eps * abs3(vp);
        }
        const double nl = glm::dot(in.normal, vp);
        const Vec3<double> ks = rgb(material.specular) * rgb(l.specular);
        const bool specular = (ks.x != 0 || ks.y != 0 || ks.z != 0);
        const double gateBound = sum3(abs3(in.normal) * dvp) + sum3(abs3(vp)) * in.normalError +
                                 3 * eps * sum3(abs3(in.normal * vp));
        // A zero bound: GL evaluates the decision exactly, and the policy's comparison decides it.
        const bool gateFlips = specular && gateBound > 0 && std::abs(nl) <= gateBound;

        const bool spotted = !l.spotCutoff.isOmni() && (l.isPositional() || policy.spotOnDirectional);
        double c = 0, cosCutoff = 0;
        bool spotFlips = false;
        if (spotted) {
            const Vec3<double> sd = safeNormalize(vec3Of<double>(l.spotDirectionEye));
            // The flip is judged on the unclamped cosine: where it is below 0 by more than its
            // bound, GL's clamped value is 0 exactly (spot/cutoff_90's upper half, lit at 0^0 by
            // the spec's inclusive boundary and dark by Mesa's strict one: a deviation, no tie).
            const double raw = glm::dot(-vp, sd);
            c = std::max(raw, 0.0);
            cosCutoff = cosDegrees<double>(l.spotCutoff.degrees());
            if (policy.clampSpotCosToZero) cosCutoff = std::max(cosCutoff, 0.0);
            const double cBound = sum3(abs3(sd) * dvp) + 32 * eps * sum3(abs3(vp) * abs3(sd)) +
                                  3 * eps * sum3(abs3(vp * sd)) + (l.spotCutoff.degrees() == 90.0 ? 0.0 : 4 * eps);
            spotFlips = cBound > 0 && std::abs(raw - cosCutoff) <= cBound;
        }
        // The decisions as exact arithmetic takes them (GL's, where they cannot flip).
        const bool spotIn = !spotted || (policy.spotBoundary == SpotBoundary::inclusive ? c >= cosCutoff : cosCutoff < c);
        const bool gateOn = nl > 0;
        auto contribution = [&](bool inside, bool gate) {
            Contribution r;
            const double spot = !spotted ? 1.0 : inside ? lightingPow(c, l.spotExponent.value(), policy) : 0.0;
            const double scale = attenuation<double>(l, in.eye) * spot;
            if (scale == 0) return r;
            r.lit = scale * (rgb(material.ambient) * rgb(l.ambient) +
                             std::max(nl, 0.0) * rgb(material.diffuse) * rgb(l.diffuse));
            if (gate && specular) {
                const double x = policy.specularModel == SpecularModel::blinnHalfway
                                     ? clampedDot(in.normal, halfVector<double>(vp, vpe))
                                     : clampedDot(reflectionVector(in.normal, vp), vpe);
                r.specular = scale * lightingPow(x, s, policy) * ks;
            }
            return r;
        };
        Contribution lo = contribution(spotIn, gateOn), hi = lo;
        if (spotFlips || gateFlips) {
            flips = true;
            for (int a = 0; a < 2; ++a)
                for (int b = 0; b < 2; ++b) {
                    const bool inside = spotFlips ? a == 1 : spotIn, gate = gateFlips ? b == 1 : gateOn;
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
    if (degenerate) {
        // VP undefined: every term of that light, and with NaN every channel, may be anything.
        out.low = {Vec4<double>(0.0), Vec4<double>(0.0)};
        const bool separate = model.colorControl == ColorControl::separateSpecular;
        out.high = {Vec4<double>(1.0), separate ? Vec4<double>(1.0) : Vec4<double>(0.0)};
        return true;
    }
    if (!flips) return false;
    const double alpha = material.diffuse.a;
    const LitColor<double> low = litColor(litLow, specLow, alpha, model.colorControl);
    const LitColor<double> high = litColor(litHigh, specHigh, alpha, model.colorControl);
    out.low = {clampColor(low.primary), clampColor(low.secondary)};
    out.high = {clampColor(high.primary), clampColor(high.secondary)};
    return true;
}

}  // namespace glint::pipeline
