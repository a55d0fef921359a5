#include "glint/suite/compare.h"

#include "glint/suite/format.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace glint::suite {
namespace {

// GL's value as the framebuffer holds it, in double: an rgba8 value is a level k/255 (recovered
// from whatever float the reader produced), a float32 value is itself.
double stored(float v, FramebufferFormat format) {
    if (format == FramebufferFormat::float32) return double(v);
    return std::round(double(v) * 255.0) / 255.0;
}

// --- The conversion to fixed point ---------------------------------------------------------------
//
// GL 2.1 §2.14.9 (final colour processing): each component, clamped to [0, 1], "is converted (by
// rounding to nearest) to a fixed-point value with m bits", the value k standing for k/(2^m − 1)
// (§2.14.9, eq. 2.3's representation). So GL stores the level k nearest to 255·c_GL, and with GL's
// c_GL within τ of the exact c: |k − 255·c| ≤ ½ + 255·τ. What the drivers run:
//   softpipe: util_format's float_to_ubyte (util/u_math.h): f·(255/256) + 32768 in float, the level
//     the low 8 mantissa bits: the add rounds 255·f to nearest-even at 2^-8 of 1 (2^15's ulp),
//     after the product's own rounding, ≤ ½ ulp of a value < 1: 2^-25, i.e. 2^-17 levels;
//   llvmpipe: gallivm's lp_build_clamped_float_to_unsigned_norm (lp_bld_conv.c) emits the same
//     scale-and-bias sequence for 8-bit unorm, or a product by 255 rounded by cvtps2dq (nearest
//     even), whose product rounds by ≤ ½ ulp of 255·f < 256: 2^-16 levels.
// Either way the decision is taken on 255·c_GL + δ with |δ| ≤ 2^-16 levels, so GL's level obeys
//   |k − 255·c| ≤ ½ + 2^-16 + 255·τ,
// and the comparison is made against the reference's unrounded value (RefImage::unrounded): only a
// rounding decision that the budgeted error can flip is forgiven, never a whole level. Measured
// on both drivers (suite.osmesa.rgba8_conversion_rounds_to_nearest): levels k + ½ ± 2^-12 land on
// the near side.
constexpr double kHalfLevel = 0.5 / 255.0;
constexpr double kConversionSlack = 0x1p-16 / 255.0;

// How far `gl` is from `ref`, and how far beyond the allowance: each channel may differ by τ plus
// `rounding` (rgba8: the conversion's half level and slack, above; float: 0) plus one ulp of the
// reference value, which is known to its float precision only.
// NaN anywhere gives +∞ for both, so it fails every rule.
struct Distance {
    double error = 0;   // max over channels of |gl − ref|
    double excess = 0;  // max over channels of |gl − ref| − (τ + rounding + ulp(ref))
};
Distance distance(const glm::vec4& gl, const glm::vec4& ref, double tau, double rounding, FramebufferFormat format) {
    Distance d{0, -std::numeric_limits<double>::infinity()};
    for (int c = 0; c < 4; ++c) {
        const double e = std::abs(stored(gl[c], format) - double(ref[c]));
        if (std::isnan(e)) return {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
        const float r = std::abs(ref[c]);
        const double ulp = double(std::nextafter(r, std::numeric_limits<float>::infinity()) - r);
        d.error = std::max(d.error, e);
        d.excess = std::max(d.excess, e - (tau + rounding + ulp));
    }
    return d;
}

// The same against a range of values (RefImage::ranges): each channel may lie anywhere in
// [low, high], then τ + rounding + ulp beyond either end.
Distance rangeDistance(const glm::vec4& gl, const CandidateRange& range, double tau, double rounding,
                       FramebufferFormat format) {
    Distance d{0, -std::numeric_limits<double>::infinity()};
    for (int c = 0; c < 4; ++c) {
        const double v = stored(gl[c], format);
        if (std::isnan(v)) return {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
        const double e = std::max({0.0, double(range.low[c]) - v, v - double(range.high[c])});
        const float r = std::max(std::abs(range.low[c]), std::abs(range.high[c]));
        const double ulp = double(std::nextafter(r, std::numeric_limits<float>::infinity()) - r);
        d.error = std::max(d.error, e);
        d.excess = std::max(d.excess, e - (tau + rounding + ulp));
    }
    return d;
}

// Background is exact: float32 bit for bit (up to the sign of zero), rgba8 level for level, the
// reference's background rounded to nearest as GL stores it (GL-FACTS: float → unorm rounds to
// nearest).
glm::vec4 storedBackground(const glm::vec4& c, FramebufferFormat format) {
    if (format == FramebufferFormat::float32) return c;
    glm::vec4 q;
    for (int i = 0; i < 4; ++i) q[i] = float(std::round(std::clamp(double(c[i]), 0.0, 1.0) * 255.0) / 255.0);
    return q;
}
double backgroundError(const glm::vec4& gl, const glm::vec4& bg, FramebufferFormat format) {
    double e = 0;
    for (int c = 0; c < 4; ++c) {
        const double d = format == FramebufferFormat::float32
                             ? std::abs(double(gl[c]) - double(bg[c]))
                             : std::abs(std::round(double(gl[c]) * 255.0) - std::round(double(bg[c]) * 255.0)) / 255.0;
        if (std::isnan(d)) return std::numeric_limits<double>::infinity();
        e = std::max(e, d);
    }
    return e;
}

// Whether a value GL's pixel is at `excess` from, allowed τ `tau`, explains it better than the best
// so far: it explains it (excess ≤ 0) and the best does not or needs a larger τ (the verdict is the
// same for any that explains it; the smallest τ is what the pixel needed), or neither does and it
// is missed by less.
bool explainsBetter(double excess, double tau, double bestExcess, double bestTau) {
    const bool explains = excess <= 0, explained = bestExcess <= 0;
    return explains ? !explained || tau < bestTau : excess < bestExcess;
}

}  // namespace

const char* toString(Verdict v) {
    switch (v) {
        case Verdict::pass: return "PASS";
        case Verdict::fail: return "FAIL";
        case Verdict::sizeMismatch: return "SIZE MISMATCH";
    }
    return "?";
}

const char* toString(Coverage c) {
    switch (c) {
        case Coverage::background: return "background";
        case Coverage::interior: return "interior";
        case Coverage::ambiguous: return "ambiguous";
    }
    return "?";
}

CompareResult compare(const RefImage& ref, const Image& gl, const PixelTolerance& tol) {
    CompareResult r;
    r.refWidth = ref.color.width;
    r.refHeight = ref.color.height;
    r.glWidth = gl.width;
    r.glHeight = gl.height;
    r.tolerance = tol.abs;
    r.reason = tol.reason;
    if (ref.color.width != gl.width || ref.color.height != gl.height) {
        r.verdict = Verdict::sizeMismatch;
        return r;
    }
    const std::size_t n = std::size_t(gl.width) * std::size_t(gl.height);
    if (ref.color.pixels.size() != n || gl.pixels.size() != n || ref.coverage.size() != n)
        throw std::invalid_argument(fmt::format(
            "compare: {}×{} image with {} reference pixels, {} GL pixels and {} coverage entries", gl.width,
            gl.height, ref.color.pixels.size(), gl.pixels.size(), ref.coverage.size()));
    const std::size_t ambiguousCount =
        std::size_t(std::count(ref.coverage.begin(), ref.coverage.end(), Coverage::ambiguous));
    const bool byPixel = ref.candidateBegin.size() == n + 1;
    if (ambiguousCount > 0 && !byPixel && ref.candidateBegin.size() != ambiguousCount + 1)
        throw std::invalid_argument(fmt::format(
            "compare: candidateBegin has {} entries; expected {} (per pixel) or {} (per ambiguous pixel)",
            ref.candidateBegin.size(), n + 1, ambiguousCount + 1));
    if (!ref.candidateBegin.empty() && ref.candidateBegin.back() > ref.candidates.size())
        throw std::invalid_argument("compare: candidateBegin points past the candidate list");

    // rgba8: GL's level against the reference's unrounded value where the reference has it (a
    // hand-made RefImage without it is taken as unrounded itself).
    const bool fixedPoint = tol.framebuffer != FramebufferFormat::float32;
    const bool unrounded = fixedPoint && !ref.unrounded.empty();
    if (unrounded && (ref.unrounded.size() != n || ref.unroundedCandidates.size() != ref.candidates.size()))
        throw std::invalid_argument(fmt::format(
            "compare: {} unrounded pixels and {} unrounded candidates for {} pixels and {} candidates",
            ref.unrounded.size(), ref.unroundedCandidates.size(), n, ref.candidates.size()));
    for (std::size_t k = 0; k < ref.ranges.size(); ++k)
        if (ref.ranges[k].pixel >= n || (k > 0 && ref.ranges[k].pixel < ref.ranges[k - 1].pixel))
            throw std::invalid_argument("compare: ranges are not sorted by pixel, or name a pixel outside the image");
    std::size_t nextRange = 0;
    const double rounding = fixedPoint ? kHalfLevel + kConversionSlack : 0.0;
    const bool perPixel = tol.perPixel && ref.sensitivity.size() == n;
    // Each candidate by its own fragments' tolerance where the reference gives it.
    const bool perCandidate = perPixel && ref.candidateSensitivity.size() == ref.candidates.size();
    r.tolerance = perPixel ? 0.0f : tol.abs;
    // τ from a sensitivity, never above the global bound (which assumes the worst slope everywhere).
    const auto tauOf = [&](const PixelSensitivity& s) {
        return std::min(double(tol.abs), double(tol.base) + double(tol.interpolation) * s.interpolation +
                                             double(tol.pow) * s.pow + double(tol.lighting) * s.lighting);
    };
    std::size_t ambiguousOrdinal = 0;
    std::optional<WorstPixel> worstByExcess, worstByError;
    for (std::size_t i = 0; i < n; ++i) {
        const int x = int(i % std::size_t(gl.width)), y = int(i / std::size_t(gl.width));
        const glm::vec4& g = gl.pixels[i];
        const glm::vec4& f = unrounded ? ref.unrounded[i] : ref.color.pixels[i];
        // The pixel's: the largest of the fragments GL may leave there.
        const double tau = perPixel ? tauOf(ref.sensitivity[i]) : double(tol.abs);
        const float allowed = float(tau + rounding);
        WorstPixel p;
        p.tau = float(tau);
        p.x = x;
        p.y = y;
        p.coverage = ref.coverage[i];
        p.ref = f;
        p.gl = g;
        switch (p.coverage) {
            case Coverage::interior: {
                ++r.pixels.interior;
                const Distance d = distance(g, f, tau, rounding, tol.framebuffer);
                p.error = float(d.error);
                p.excess = float(d.excess);
                p.allowedLow = f - glm::vec4(allowed);
                p.allowedHigh = f + glm::vec4(allowed);
                if (!(d.excess <= 0)) ++r.failing.interior;
                break;
            }
            case Coverage::background: {
                ++r.pixels.background;
                const double e = backgroundError(g, ref.color.pixels[i], tol.framebuffer);
                p.error = float(e);
                p.excess = float(e);
                p.allowedLow = p.allowedHigh = storedBackground(ref.color.pixels[i], tol.framebuffer);
                if (!(e == 0)) ++r.failing.background;
                break;
            }
            case Coverage::ambiguous: {
                ++r.pixels.ambiguous;
                const std::size_t slot = byPixel ? i : ambiguousOrdinal;
                ++ambiguousOrdinal;
                std::uint32_t b = 0;
                if (!ref.candidateBegin.empty()) {
                    const std::uint32_t e = ref.candidateBegin[slot + 1];
                    b = ref.candidateBegin[slot];
                    if (b > e) throw std::invalid_argument("compare: candidateBegin is not non-decreasing");
                    const std::vector<glm::vec4>& list = unrounded ? ref.unroundedCandidates : ref.candidates;
                    p.candidates.assign(list.begin() + b, list.begin() + e);
                }
                const std::size_t listed = p.candidates.size();
                // render.h: the pixel's own colour is always a candidate.
                if (std::find(p.candidates.begin(), p.candidates.end(), f) == p.candidates.end())
                    p.candidates.push_back(f);
                // The candidate that explains GL's value best (explainsBetter; a candidate's τ is
                // what its fragments' error may be).
                Distance best{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
                glm::vec4 nearest = f;
                double nearestTau = tau;
                double nearestError = std::numeric_limits<double>::infinity();
                for (std::size_t k = 0; k < p.candidates.size(); ++k) {
                    const double t = perCandidate && k < listed ? tauOf(ref.candidateSensitivity[b + k]) : tau;
                    const Distance d = distance(g, p.candidates[k], t, rounding, tol.framebuffer);
                    nearestError = std::min(nearestError, d.error);
                    if (explainsBetter(d.excess, t, best.excess, nearestTau)) {
                        best = d;
                        nearest = p.candidates[k];
                        nearestTau = t;
                    }
                }
                // The error observed: how far GL's value is from the nearest the reference allows.
                p.error = float(nearestError);
                p.excess = float(best.excess);
                p.tau = float(nearestTau);
                p.allowedLow = nearest - glm::vec4(float(nearestTau + rounding));
                p.allowedHigh = nearest + glm::vec4(float(nearestTau + rounding));
                if (!(best.excess <= 0)) ++r.failing.ambiguous;
                break;
            }
        }
        // A lighting decision that can flip within GL's error (RefImage::ranges): the pixel is
        // ambiguous, and may also take any value of its ranges.
        const std::size_t rangesBegin = nextRange;
        while (nextRange < ref.ranges.size() && ref.ranges[nextRange].pixel == i) ++nextRange;
        if (nextRange > rangesBegin) {
            const bool failed = !(p.excess <= 0);
            switch (p.coverage) {
                case Coverage::interior:
                    --r.pixels.interior;
                    if (failed) --r.failing.interior;
                    p.candidates.assign(1, f);
                    break;
                case Coverage::background:
                    --r.pixels.background;
                    if (failed) --r.failing.background;
                    p.candidates.assign(1, p.allowedLow);
                    break;
                case Coverage::ambiguous:
                    --r.pixels.ambiguous;
                    if (failed) --r.failing.ambiguous;
                    break;
            }
            p.coverage = Coverage::ambiguous;
            ++r.pixels.ambiguous;
            for (std::size_t k = rangesBegin; k < nextRange; ++k) {
                const CandidateRange& range = ref.ranges[k];
                p.candidates.push_back(range.low);
                p.candidates.push_back(range.high);
                const Distance d = rangeDistance(g, range, tau, rounding, tol.framebuffer);
                p.error = std::min(p.error, float(d.error));
                if (explainsBetter(d.excess, tau, p.excess, p.tau)) {
                    p.excess = float(d.excess);
                    p.tau = float(tau);
                    p.allowedLow = range.low - glm::vec4(allowed);
                    p.allowedHigh = range.high + glm::vec4(allowed);
                }
            }
            if (!(p.excess <= 0)) ++r.failing.ambiguous;
        }
        r.maxError = std::max(r.maxError, p.error);
        if (p.coverage != Coverage::background) r.tolerance = std::max(r.tolerance, p.tau);
        // Report the pixel furthest outside its allowance; on a pass, the largest error (the
        // largest excess would be an exact background pixel, whose allowance is zero).
        if (!worstByExcess || p.excess > worstByExcess->excess) worstByExcess = p;
        if (!worstByError || p.error > worstByError->error) worstByError = std::move(p);
    }
    r.verdict = r.failing.total() == 0 ? Verdict::pass : Verdict::fail;
    r.worst = r.verdict == Verdict::pass ? std::move(worstByError) : std::move(worstByExcess);
    return r;
}

std::string describe(const CompareResult& r) {
    if (r.verdict == Verdict::sizeMismatch)
        return fmt::format("SIZE MISMATCH: reference {}×{}, GL {}×{}", r.refWidth, r.refHeight, r.glWidth,
                           r.glHeight);
    std::string s = fmt::format(
        "{}: {} interior ({} failing), {} ambiguous ({} failing), {} background ({} failing)", toString(r.verdict),
        r.pixels.interior, r.failing.interior, r.pixels.ambiguous, r.failing.ambiguous, r.pixels.background,
        r.failing.background);
    if (r.worst) {
        const WorstPixel& w = *r.worst;
        s += fmt::format("; worst pixel ({}, {}) {}: GL {} ref {} allowed [{} .. {}], off by {:.3g}", w.x, w.y,
                         toString(w.coverage), formatColor(w.gl), formatColor(w.ref), formatColor(w.allowedLow),
                         formatColor(w.allowedHigh), w.error);
        if (w.coverage == Coverage::ambiguous) {
            s += "; candidates";
            for (const glm::vec4& c : w.candidates) s += " " + formatColor(c);
        }
    }
    if (r.worst && r.worst->coverage != Coverage::background)
        s += fmt::format("; its τ {:.3g}", r.worst->tau);
    s += fmt::format("; τ = {:.3g}: {}", r.tolerance, r.reason);
    return s;
}

// --- The error budget ---------------------------------------------------------------------------
//
// τ is GL's error before the framebuffer stores it, the same for float32 and rgba8; an rgba8
// comparison adds the conversion's half level to it (above: kHalfLevel, kConversionSlack), against
// the reference's unrounded value. τ is the sum of the terms the scene uses, each an upper estimate of that feature's error
// relative to a double-precision evaluation:
//  - lighting rounding: single-precision evaluation carries ~1e-6 relative error per term of the
//    equation (a few ulps from each product, normalization and rsqrt approximation); the terms are
//    e_cm and a_cm·a_cs, then per contributing light (EffectSet::activeLights) ambient, diffuse and
//    specular, plus the attenuation and spot factors where they are not 1. Every term is ≤ 1 after
//    clamping, so 1e-6 × terms is absolute.
//  - pow near the highlight (Policy::powEvaluation = exp2Log2, the Mesa profiles): llvmpipe
//    evaluates x^s as exp2(s·log2 x) from polynomial approximations (lp_bld_arit.c), whose
//    absolute error in the exponent is multiplied by s. GL-FACTS observed 3e-7 at s = 1 and
//    1.3e-5 at s = 128 over 65 536 random points, ≈ 1e-7·s; that is a sampled maximum, not a
//    bound, so the budget doubles it: 2e-7·s per light, for the shininess (each light whose
//    specular term can be non-zero, EffectSet::specularLights, at the largest shininess it
//    lights) and for the spot exponent (spot lights). The spec policy uses C pow (≤ 1 ulp),
//    which the lighting term already covers.
//  - interpolation rounding (smooth and Phong, not points): llvmpipe evaluates each attribute's
//    plane a0 + x·∂a/∂x + y·∂a/∂y in float; with gradients up to one colour unit per pixel the
//    terms reach max(width, height), each rounded once: 3 × max(w, h) × 2⁻²⁴. Phong interpolates
//    the normal instead, and the specular term's slope in n·ĥ is up to s, so the term is scaled by
//    (1 + s), s the largest shininess a specular term is raised to (0 without specular).
//    softpipe (Policy::planeArithmetic = softpipeQuad) sets its planes up in float at the window
//    origin and evaluates them unfused at the quad's corner (reference/src/pipeline/fragment.cpp,
//    above planeError, derives each rounding from sp_setup.c and tgsi_exec.c, and texture.cpp's
//    softpipePlaneRounding sums them from each plane's own a0 and products); this whole-image
//    estimate counts 9 roundings instead of 3. Per pixel the reference records the primitive's
//    own bound in units of 3·2⁻²⁴ (kInterpolationRoundingPerUnit), so the per-pixel factor is
//    3·2⁻²⁴ for every implementation.
//  - float storage: the double → float conversions of the inputs, 2 ulp of 1 (2⁻²²).
PixelTolerance deriveTolerance(const SceneDesc& scene, const Policy& policy) {
    return deriveTolerance(scene, deriveEffects(scene), policy);
}

PixelTolerance deriveTolerance(const SceneDesc& scene, const EffectSet& effects, const Policy& policy) {
    if (scene.tolerance) {
        PixelTolerance t;
        t.abs = float(scene.tolerance->abs);
        t.reason = "scene override: " + scene.tolerance->reason;
        t.framebuffer = scene.framebuffer;
        return t;
    }
    // The largest shininess a lit specular term is raised to.
    const double shininess = effects.shininess;
    bool anyRasterized = false;
    for (const ObjectDesc& o : scene.objects)
        anyRasterized = anyRasterized || (o.draw != DrawMode::points && o.primitive != Primitive::points);

    int terms = 0;
    double powTerm = 0, shininessPowTerm = 0;
    double maxSpotExponent = 0;
    const bool approximatePow = policy.powEvaluation == PowEvaluation::exp2Log2;
    if (effects.has(Effect::lighting)) {
        terms = 2;
        for (int i : effects.activeLights) {
            const LightDesc& desc = scene.lights[std::size_t(i)];
            const Light& l = desc.light;
            terms += 3;
            const bool spot = !l.spotCutoff.isOmni();
            if (desc.isPositional() && !l.attenuation.isDefault()) ++terms;
            if (spot) ++terms;
            if (!approximatePow) continue;
            if (std::find(effects.specularLights.begin(), effects.specularLights.end(), i) != effects.specularLights.end())
                shininessPowTerm += 2e-7 * shininess;
            if (spot) {
                powTerm += 2e-7 * l.spotExponent.value();
                maxSpotExponent = std::max(maxSpotExponent, l.spotExponent.value());
            }
        }
    }
    const double lightingTerm = 1e-6 * terms;
    double interpolationTerm = 0;
    const bool softpipePlanes = policy.planeArithmetic == PlaneArithmetic::softpipeQuad;
    const double planeRoundings = softpipePlanes ? 9.0 : 3.0;
    const bool phong = effects.has(Effect::phongShading);
    if (anyRasterized && !effects.has(Effect::flatShading)) {
        interpolationTerm = planeRoundings * std::max(scene.width, scene.height) * std::ldexp(1.0, -24);
        if (phong) interpolationTerm *= 1.0 + shininess;
    }
    powTerm += shininessPowTerm;
    const double storageTerm = std::ldexp(1.0, -22);
    const double tau = lightingTerm + powTerm + interpolationTerm + storageTerm;

    // Per pixel (RefImage::sensitivity): the interpolation term from the pixel's own planes and
    // lighting slopes; where the colour is lit per vertex or per fragment (Gouraud, Phong; not
    // flat, whose sensitivities the reference does not record), the lighting rounding and the
    // shininess pow term at the lit points' own values: each term's 1e-6 relative error times a
    // bound on its magnitude from its own coefficients, attenuation and spot factor instead of 1
    // (reference/src/pipeline/sensitivity.h), and 2e-7·max(s, 1)·x^s·s_cm·s_cl·att·spot at the
    // point's own x instead of 2e-7·s (the exponent's error scales x^s, which is 1 only at the
    // highlight's peak). Gouraud takes the largest over the primitive's vertices: its colour is a
    // convex combination of theirs (barycentric or perspective-correct weights, both ≥ 0 and
    // summing to 1), so its error is no larger than theirs.
    const double roundingPerUnit = kInterpolationRoundingPerUnit;
    const bool litPerPoint = effects.has(Effect::lighting) && !effects.has(Effect::flatShading);
    const double perPixelBase = storageTerm + (litPerPoint ? powTerm - shininessPowTerm : lightingTerm + powTerm);

    const bool fixedPoint = scene.framebuffer != FramebufferFormat::float32;
    std::string reason = fixedPoint ? fmt::format("rgba8 framebuffer: GL's level k within ½ + 2^-16 + 255·τ of 255 × the "
                                                  "unrounded reference (round to nearest, GL 2.1 §2.14.9); ")
                                    : std::string("float32 framebuffer: ");
    reason += fmt::format("τ = {:.3g} = lighting rounding 1e-6 × {} terms ({:.3g})", tau, terms, lightingTerm);
    if (approximatePow)
        reason += fmt::format(" + {} exp2/log2 pow, 2e-7 × exponent per light (shininess {:g}, spot exponent ≤ {:g}: {:.3g})",
                              policy.name, shininess, maxSpotExponent, powTerm);
    if (interpolationTerm > 0)
        reason += fmt::format(" + interpolation rounding {:g}{} × {} px × 2^-24{} ({:.3g})", planeRoundings,
                              softpipePlanes ? " (softpipe's float setup and unfused per-quad evaluation)" : "",
                              std::max(scene.width, scene.height),
                              phong ? " × (1 + shininess)" : "",
                              interpolationTerm);
    reason += fmt::format(" + float storage 2^-22 ({:.3g})", storageTerm);
    PixelTolerance t{float(tau), reason, scene.framebuffer};
    t.base = float(perPixelBase);
    t.interpolation = float(anyRasterized && !effects.has(Effect::flatShading) ? roundingPerUnit : 0.0);
    t.pow = float(litPerPoint && approximatePow ? 2e-7 : 0.0);
    t.lighting = float(litPerPoint ? 1e-6 : 0.0);
    t.perPixel = t.interpolation > 0 || t.pow > 0 || t.lighting > 0;
    if (t.perPixel) {
        t.reason += fmt::format("; per pixel, from the reference's sensitivities and never above that: τ_i = {:.3g}",
                                perPixelBase);
        if (t.interpolation > 0)
            t.reason += fmt::format(
                " + 3 × 2^-24 × the pixel's own interpolation sensitivity (its primitive's attribute-plane "
                "{}{})",
                softpipePlanes ? "rounding bound as softpipe sets up and evaluates it, in units of 3·2^-24"
                               : "magnitude",
                phong ? ", through the lighting equation's slopes at the pixel's own n·ĥ: s·x^(s−1)" : "");
        if (t.lighting > 0)
            t.reason += fmt::format(" + lighting rounding 1e-6 × Σ of the lit terms' magnitudes at the {}",
                                    phong ? "fragment" : "primitive's vertices (the largest)");
        if (t.pow > 0)
            t.reason += fmt::format(" + exp2/log2 pow 2e-7 × Σ s_cm·s_cl·att·spot·max(s, 1)·x^s at the {}'s own x",
                                    phong ? "fragment" : "primitive's vertices (the largest)");
    }
    return t;
}

}  // namespace glint::suite
