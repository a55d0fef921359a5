// The GL 2.1 §2.14.1 lighting equation, one function per term, templated on the scalar type.
//
//   c = e_cm + a_cm·a_cs + Σ_i att_i · spot_i · [ a_cm·a_cli + (n ⊙ VP_i)·d_cm·d_cli
//                                                + f_i·(n ⊙ ĥ_i)^s_rm · s_cm·s_cli ]
//
// All vectors are in eye coordinates; `n` must already be the transformed (and, if the scene asks,
// normalized) normal — see normalEye() below for §2.11.3. Every choice the spec leaves open is read
// from Policy. Where GL's formula is singular (vertex on the light, all attenuation coefficients
// zero, VP opposite the eye vector) these functions return a defined finite value and say so at
// the guard; Mesa has no such guards (GL-FACTS.md, item 7).
//
// The sum over lights is written once, in sumOverLights(): the general lightVertex() runs it with
// every term, the specialized kernel (effects.h) with the terms a scene's effects leave out
// removed at compile time, and the accuracy study (accuracy.cpp) with its approximations of the
// normalization and the pow substituted through an Arithmetic.
//
// Not implemented here: the choice of face (front/back) for polygons — the renderer makes it from
// the window-space area and calls with the back material and −n; fog; texturing.
#pragma once

#include "glint/reference/policy.h"
#include "glint/reference/state.h"
#include "glint/reference/vecmath.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>

namespace glint {

// u ⊙ v = max(u·v, 0). A NaN dot (an infinite normal of VectorNormalization::rsqFlushToZero times
// a zero component) gives 0, as GL's max(x, 0) does in the drivers measured; the argument order
// makes std::max return 0 for it and changes nothing else (−0 becomes +0).
template <class T> [[nodiscard]] T clampedDot(const Vec3<T>& u, const Vec3<T>& v) {
    return std::max(T(0), glm::dot(u, v));
}

// VectorNormalization::rsqFlushToZero: v·rsq(v·v) as Mesa's fixed-function program computes it
// (DP3, RSQ, MUL) with every operand and result below T's smallest normal flushed to zero
// (FTZ/DAZ). v·v under 2^-126 (|v| ≲ 1.1e-19 in float) flushes to 0 and rsq(0) = +∞, so v
// becomes ±∞ per component (NaN where one is 0); past FLT_MAX (|v| ≳ 1.8e19) v·v = ∞ and v
// becomes 0; a square under 2^-126 drops out of the sum, which lengthens v. The lighting then
// sees what GL sees: a NaN dot clamps to 0 (clampedDot, the specular gate), +∞ saturates.
template <class T> [[nodiscard]] T flushDenormal(T x) {
    return std::fpclassify(x) == FP_SUBNORMAL ? std::copysign(T(0), x) : x;
}
template <class T> [[nodiscard]] Vec3<T> rsqNormalizeFlushToZero(const Vec3<T>& v) {
    const Vec3<T> a(flushDenormal(v.x), flushDenormal(v.y), flushDenormal(v.z));
    T dot = flushDenormal(a.x * a.x);
    dot = flushDenormal(dot + flushDenormal(a.y * a.y));
    dot = flushDenormal(dot + flushDenormal(a.z * a.z));
    const T rsq = T(1) / std::sqrt(dot);
    return Vec3<T>(flushDenormal(a.x * rsq), flushDenormal(a.y * rsq), flushDenormal(a.z * rsq));
}

template <class T> [[nodiscard]] Vec3<T> normalizeAs(const Vec3<T>& v, VectorNormalization how) {
    return how == VectorNormalization::safe ? safeNormalize(v) : rsqNormalizeFlushToZero(v);
}

// cos(cutoff), exact wherever the true value is representable. By Niven's theorem the only legal
// cutoffs with a rational cosine are 0°, 60° and 90°. cos(π/2) rounds to 6e-17 in double, −4e-8 in
// float and −2.5e-20 in long double, and cos(π/3) to 0.5 + 2^−53 in double arithmetic and to
// 0.5 − 8e-20 in long double: either would decide a vertex exactly on the cone (s = 0 at 90°,
// s = 1/2 at 60°) by rounding noise instead of by Policy::spotBoundary. The rest is evaluated in
// long double so that T = long double gets its own precision and float/double get a correctly
// rounded value but for double rounding.
template <class T> [[nodiscard]] T cosDegrees(double degrees) {
    if (degrees == 90.0) return T(0);
    if (degrees == 60.0) return T(0.5);
    return static_cast<T>(std::cos(static_cast<long double>(degrees) * std::numbers::pi_v<long double> / 180.0L));
}

// a^b for the lighting exponents (b ∈ [0,128], a ≥ 0; a > 1 only for a non-unit normal); 0^0 is
// the Policy's to decide.
template <class T> [[nodiscard]] T lightingPow(T base, T exponent, const Policy& policy) {
    if (exponent == T(0)) {
        if (base > T(0)) return T(1);
        return policy.zeroPowZero == ZeroPowZero::one ? T(1) : T(0);
    }
    return std::pow(base, exponent);
}

// The arithmetic the direction vectors (VP, VP_e, ĥ) and the specular power are evaluated with:
// the reference's own, exact to the scalar's rounding. The accuracy study passes another type
// with the same two members to measure an approximation of one of them; nothing else does.
struct ExactArithmetic {
    template <class T> [[nodiscard]] Vec3<T> normalize(const Vec3<T>& v) const { return safeNormalize(v); }
    template <class T> [[nodiscard]] T pow(T base, T exponent, const Policy& policy) const {
        return lightingPow(base, exponent, policy);
    }
};

// VP: unit vector from the vertex to the light; for w = 0 the light's (normalized) direction.
// A vertex exactly on a positional light has no direction to it: VP = 0, which turns diffuse,
// specular and the spot factor off for that light (the ambient term remains).
template <class T, class Arithmetic = ExactArithmetic>
[[nodiscard]] Vec3<T> vpUnit(const Light& light, const Vec3<T>& vertexEye, const Arithmetic& arithmetic = {}) {
    const Vec4<T> p = vec4Of<T>(light.positionEye);
    if (!light.isPositional()) return arithmetic.normalize(Vec3<T>(p));
    return arithmetic.normalize(Vec3<T>(p) / p.w - vertexEye);
}

// vpUnit() of a positional light, normalized as `how` says (Policy::normalization).
template <class T> [[nodiscard]] Vec3<T> vpUnitAs(const Light& light, const Vec3<T>& vertexEye, VectorNormalization how) {
    const Vec4<T> p = vec4Of<T>(light.positionEye);
    return normalizeAs(Vec3<T>(p) / p.w - vertexEye, how);
}

// att_i = 1/(k0 + k1·d + k2·d²), d = ‖V − P‖ the *distance* (not its square: the lecture handout's
// d = |p − p0|² is an erratum). 1 for directional lights. A zero denominator (k = 0 with d = 0,
// or all k zero) is GL's 1/0; it is replaced by the largest finite T so that lit terms saturate
// after clamping and zero terms stay zero instead of becoming 0·∞ = NaN.
template <class T> [[nodiscard]] T attenuation(const Light& light, const Vec3<T>& vertexEye) {
    if (!light.isPositional()) return T(1);
    const Vec4<T> p = vec4Of<T>(light.positionEye);
    const T d = glm::length(Vec3<T>(p) / p.w - vertexEye);
    const Attenuation& k = light.attenuation;
    const T denom = T(k.constant()) + T(k.linear()) * d + T(k.quadratic()) * d * d;
    if (!(denom > T(0))) return std::numeric_limits<T>::max();
    const T att = T(1) / denom;
    return std::isfinite(att) ? att : std::numeric_limits<T>::max();
}

// spot_i = (−VP ⊙ ŝ)^s_rl inside the cone, 0 outside, 1 for cutoff 180. `vp` is vpUnit().
template <class T>
[[nodiscard]] T spotFactor(const Light& light, const Vec3<T>& vp, const Policy& policy) {
    if (light.spotCutoff.isOmni()) return T(1);
    if (!light.isPositional() && !policy.spotOnDirectional) return T(1);
    const Vec3<T> s = safeNormalize(vec3Of<T>(light.spotDirectionEye));
    // The spec compares −VP ⊙ ŝ, the clamped dot: at cutoff 90 every direction, even behind the
    // light, is inside with factor 0^e (0 unless e = 0, then Policy::zeroPowZero).
    const T cosAngle = clampedDot(-vp, s);
    T cosCutoff = cosDegrees<T>(light.spotCutoff.degrees());
    // Mesa's clamp guards a float cos(90°) of −4e-8. cosDegrees() is exact at 90° and ≥ 0 on the
    // whole legal range [0, 90], so here the clamp never changes cosCutoff; it is kept so that a
    // Policy written for Mesa reads as Mesa does.
    if (policy.clampSpotCosToZero) cosCutoff = std::max(cosCutoff, T(0));
    const bool inside = policy.spotBoundary == SpotBoundary::inclusive ? cosAngle >= cosCutoff
                                                                       : cosCutoff < cosAngle;
    if (!inside) return T(0);
    return lightingPow(cosAngle, T(light.spotExponent.value()), policy);
}

// n ⊙ VP
template <class T> [[nodiscard]] T diffuseTerm(const Vec3<T>& n, const Vec3<T>& vp) {
    return clampedDot(n, vp);
}

// VP_e: unit vector from the vertex to the eye; (0,0,1) for the infinite viewer.
template <class T, class Arithmetic = ExactArithmetic>
[[nodiscard]] Vec3<T> vpEye(const Vec3<T>& vertexEye, bool localViewer, const Arithmetic& arithmetic = {}) {
    if (!localViewer) return Vec3<T>(T(0), T(0), T(1));
    return arithmetic.normalize(-vertexEye);
}

// ĥ = normalize(VP + VP_e). When VP = −VP_e the sum vanishes; the zero vector gives n ⊙ ĥ = 0.
template <class T, class Arithmetic = ExactArithmetic>
[[nodiscard]] Vec3<T> halfVector(const Vec3<T>& vp, const Vec3<T>& vpe, const Arithmetic& arithmetic = {}) {
    return arithmetic.normalize(vp + vpe);
}

// r = 2(n·VP)n − VP, the mirror direction of the classic Phong model.
template <class T> [[nodiscard]] Vec3<T> reflectionVector(const Vec3<T>& n, const Vec3<T>& vp) {
    return T(2) * glm::dot(n, vp) * n - vp;
}

// f_i · (n ⊙ ĥ)^s (or (r ⊙ VP_e)^s): the scalar that multiplies s_cm·s_cl, and the only place
// the specular power is taken. f_i = 0 when the light is behind the surface (n ⊙ VP = 0), which
// also keeps highlights off unlit faces. The base is not clamped to 1: with GL_NORMALIZE off and a
// scaling modelview, ‖n‖ ≠ 1 and the spec's (n ⊙ ĥ)^s exceeds 1 (Mesa's LIT computes exactly
// that), just as n ⊙ VP does in the diffuse term. For unit n the excess is rounding only: at most
// (1 + 3ε)^s − 1 ≈ 3sε. `halfway`: ĥ when the caller has it already (a directional light under
// the infinite viewer has the same ĥ at every vertex), else null and it is computed here.
template <class T, class Arithmetic = ExactArithmetic>
[[nodiscard]] T specularTerm(const Vec3<T>& n, const Vec3<T>& vp, const Vec3<T>& vpe, T shininess,
                             const Policy& policy, const Arithmetic& arithmetic = {},
                             const Vec3<T>* halfway = nullptr) {
    if (!(glm::dot(n, vp) > T(0))) return T(0);
    const T base = policy.specularModel == SpecularModel::blinnHalfway
                       ? clampedDot(n, halfway ? *halfway : halfVector(vp, vpe, arithmetic))
                       : clampedDot(reflectionVector(n, vp), vpe);
    return arithmetic.pow(base, shininess, policy);
}

template <class T> struct LitColor {
    Vec4<T> primary{T(0)};    // everything, or all but specular with SEPARATE_SPECULAR_COLOR
    Vec4<T> secondary{T(0)};  // the specular sum with SEPARATE_SPECULAR_COLOR; alpha always 0
};

// Always inlined: on the per-pixel path an out-of-line call costs more than the clamp.
template <class T> [[nodiscard, gnu::always_inline]] inline Vec4<T> clampColor(const Vec4<T>& c) {
    return glm::clamp(c, Vec4<T>(T(0)), Vec4<T>(T(1)));
}

// The sums as GL hands them on: with SEPARATE_SPECULAR_COLOR the specular sum is the secondary
// colour (alpha 0), otherwise it joins the primary. Alpha is d_cm's alpha (§2.14.1).
template <class T>
[[nodiscard]] LitColor<T> litColor(const Vec3<T>& sum, const Vec3<T>& specularSum, T alpha, ColorControl control) {
    LitColor<T> out;
    if (control == ColorControl::separateSpecular) {
        out.primary = Vec4<T>(sum, alpha);
        out.secondary = Vec4<T>(specularSum, T(0));
    } else {
        out.primary = Vec4<T>(sum + specularSum, alpha);
    }
    return out;
}

// --- The inputs of the sum over lights -------------------------------------------------------
//
// What the sum needs of a light and of a material that does not depend on the vertex. The general
// path computes them at every call, the specialized pipeline once per scene (effects.h); the
// values are the same expressions either way, so caching them changes no bit.

// One light: its colours in T, and for a w = 0 light the direction VP and, under the infinite
// viewer, the half vector ĥ, which are then the same at every vertex (zero otherwise). No default
// member initializers: the general path keeps them in an uninitialized array, filled per call.
template <class T> struct LightInputs {
    const Light* light;
    Vec3<T> ambient, diffuse, specular;  // a_cl, d_cl, s_cl
    Vec3<T> vpDirectional;               // vpUnit() of a w = 0 light
    Vec3<T> halfInfinite;                // halfVector(vpDirectional, (0,0,1)) without a local viewer
};

template <class T, class Arithmetic = ExactArithmetic>
[[nodiscard]] LightInputs<T> lightInputs(const Light& light, const LightModel& model, const Arithmetic& arithmetic = {}) {
    LightInputs<T> in;
    in.light = &light;
    in.ambient = vec3Of<T>(glm::dvec3(light.ambient));
    in.diffuse = vec3Of<T>(glm::dvec3(light.diffuse));
    in.specular = vec3Of<T>(glm::dvec3(light.specular));
    in.vpDirectional = Vec3<T>(T(0));
    in.halfInfinite = Vec3<T>(T(0));
    if (!light.isPositional()) {
        in.vpDirectional = vpUnit(light, Vec3<T>(T(0)), arithmetic);
        if (!model.localViewer) in.halfInfinite = halfVector(in.vpDirectional, Vec3<T>(T(0), T(0), T(1)), arithmetic);
    }
    return in;
}

// One face's material (after colour material) with the lights it is summed over: `ambient[i]` is
// a_cm·a_cl of the i-th light. A fixed array, not a vector: with colour material the specialized
// kernel builds one per vertex or pixel.
template <class T> struct MaterialInputs {
    Vec3<T> acm{T(0)}, dcm{T(0)}, scm{T(0)};
    Vec3<T> base{T(0)};  // e_cm + a_cm·a_cs
    T shininess = T(0), alpha = T(0);
    std::array<Vec3<T>, kMaxLights> ambient{};
};

template <class T>
[[nodiscard]] MaterialInputs<T> materialInputs(const Material& material, const LightModel& model,
                                               std::span<const LightInputs<T>> lights) {
    if (lights.size() > std::size_t(kMaxLights)) throw std::invalid_argument("lighting: more than 8 lights");
    MaterialInputs<T> m;
    m.acm = vec3Of<T>(glm::dvec3(material.ambient));
    m.dcm = vec3Of<T>(glm::dvec3(material.diffuse));
    m.scm = vec3Of<T>(glm::dvec3(material.specular));
    m.base = vec3Of<T>(glm::dvec3(material.emission)) + m.acm * vec3Of<T>(glm::dvec3(model.ambient));
    m.shininess = T(material.shininess.value());
    m.alpha = T(material.diffuse.a);
    for (std::size_t i = 0; i < lights.size(); ++i) m.ambient[i] = m.acm * lights[i].ambient;
    return m;
}

// Policy::backLightProducts = mesa22_3 where Mesa's back product of a term takes green, blue and
// alpha from the front product of the same term (`fromFront`: ambient, diffuse, specular; which
// terms that is, is the caller's to say, pipeline/back_products.h): the back face's inputs with
// those channels of a_cm·a_cl (each of the first `lights` lights), d_cm and s_cm replaced by the
// front's, so that each product reads (back.r·l.r, front.g·l.g, front.b·l.b). The scene colour
// e_cm + a_cm·a_cs is not a light product and stays the back's (Mesa's is a full MAD of the back
// attributes), and so does alpha (Mesa's output alpha is the scene colour's: d_cm's).
template <class T>
[[nodiscard]] MaterialInputs<T> mesaBackLightProducts(MaterialInputs<T> back, const MaterialInputs<T>& front,
                                                      std::array<bool, 3> fromFront, std::size_t lights) {
    const auto greenBlue = [](Vec3<T>& to, const Vec3<T>& from) {
        to.y = from.y;
        to.z = from.z;
    };
    if (fromFront[0])
        for (std::size_t i = 0; i < lights; ++i) greenBlue(back.ambient[i], front.ambient[i]);
    if (fromFront[1]) greenBlue(back.dcm, front.dcm);
    if (fromFront[2]) greenBlue(back.scm, front.scm);
    return back;
}

// The terms sumOverLights() may leave out, as bits of its Mask. Each bit may be cleared only
// where the term is exactly neutral for every input the caller passes (effects.h derives that
// from the scene): without kSpecular, s_cm·s_cl = 0; without kPositional, every light has w = 0;
// without kAttenuation, att_i = 1; without kSpot, spot_i = 1; without kLocalViewer, VP_e = (0,0,1).
namespace kernel {
inline constexpr unsigned kSpecular = 1u << 0;
inline constexpr unsigned kPositional = 1u << 1;
inline constexpr unsigned kAttenuation = 1u << 2;
inline constexpr unsigned kSpot = 1u << 3;
inline constexpr unsigned kLocalViewer = 1u << 4;
inline constexpr unsigned kMaskCount = 1u << 5;
inline constexpr unsigned kAll = kMaskCount - 1;
}  // namespace kernel

// VP_i and VP_e as the caller has them instead of computing them at the vertex (the accuracy
// study interpolates them from the vertices); they are normalized here.
template <class T> struct GivenVectors {
    const Vec3<T>* vp = nullptr;   // one per light
    const Vec3<T>* vpe = nullptr;
};

// The sum of §2.14.1 over `lights`, before clamping: the one loop over lights of the reference.
// With a bit of Mask cleared its term is not computed at all (a neutral 1 or +0 contributes
// nothing), so the specialized kernels differ from the full equation only in what they skip.
// `m.ambient` is indexed like `lights`. Always inlined, so that each Mask gets its own code.
template <class T, unsigned Mask = kernel::kAll, class Arithmetic = ExactArithmetic>
[[nodiscard, gnu::always_inline]] inline LitColor<T>
sumOverLights(std::span<const LightInputs<T>> lights, const MaterialInputs<T>& m, const Vec3<T>& vertexEye,
              const Vec3<T>& n, const LightModel& model, const Policy& policy, const Arithmetic& arithmetic = {},
              const GivenVectors<T>* given = nullptr) {
    constexpr bool specularOn = (Mask & kernel::kSpecular) != 0;
    constexpr bool positionalOn = (Mask & kernel::kPositional) != 0;
    constexpr bool attenuationOn = (Mask & kernel::kAttenuation) != 0;
    constexpr bool spotOn = (Mask & kernel::kSpot) != 0;
    // Without attenuation and spot, att·spot = 1·1: the scale is exactly 1 and multiplying by it
    // is the identity, so both the product and the `scale == 0` test drop out.
    constexpr bool scaled = attenuationOn || spotOn;
    const bool localViewer = (Mask & kernel::kLocalViewer) != 0 && model.localViewer;
    Vec3<T> sum = m.base;
    Vec3<T> specularSum(T(0));
    [[maybe_unused]] Vec3<T> vpe(T(0), T(0), T(1));
    if constexpr (specularOn) {
        if (given) vpe = arithmetic.normalize(*given->vpe);
        else if (localViewer) vpe = vpEye(vertexEye, true, arithmetic);
    }
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const LightInputs<T>& in = lights[i];
        const Light& light = *in.light;
        const bool positional = positionalOn && light.isPositional();
        const Vec3<T> vp = given ? arithmetic.normalize(given->vp[i])
                           : positional ? (policy.normalization == VectorNormalization::safe
                                               ? vpUnit(light, vertexEye, arithmetic)
                                               : vpUnitAs(light, vertexEye, policy.normalization))
                                        : in.vpDirectional;
        [[maybe_unused]] T scale = T(1);
        if constexpr (scaled) {
            const T att = attenuationOn && positional ? attenuation(light, vertexEye) : T(1);
            const T spot = spotOn ? spotFactor(light, vp, policy) : T(1);
            scale = att * spot;
            if (scale == T(0)) continue;
        }
        const Vec3<T> diffuse = diffuseTerm(n, vp) * m.dcm * in.diffuse;
        if constexpr (scaled) sum += scale * (m.ambient[i] + diffuse);
        else sum += m.ambient[i] + diffuse;
        if constexpr (specularOn) {
            const bool constantHalf = !given && !positional && !localViewer;
            const T f = specularTerm(n, vp, vpe, m.shininess, policy, arithmetic,
                                     constantHalf ? &in.halfInfinite : nullptr);
            const Vec3<T> specular = f * m.scm * in.specular;
            if constexpr (scaled) specularSum += scale * specular;
            else specularSum += specular;
        }
    }
    return litColor(sum, specularSum, m.alpha, model.colorControl);
}

// The whole equation for one vertex and one face, before clamping. `material` is the face's
// material after colour material (applyColorMaterial). Alpha is d_cm's alpha (§2.14.1).
template <class T>
[[nodiscard]] LitColor<T> evaluateLighting(const Vec3<T>& vertexEye, const Vec3<T>& n,
                                           const Material& material, const LightModel& model,
                                           std::span<const Light> lights, const Policy& policy) {
    if (lights.size() > std::size_t(kMaxLights)) throw std::invalid_argument("lighting: more than 8 lights");
    std::array<LightInputs<T>, kMaxLights> inputs;  // the first lights.size() are set
    for (std::size_t i = 0; i < lights.size(); ++i) inputs[i] = lightInputs<T>(lights[i], model);
    const std::span<const LightInputs<T>> used(inputs.data(), lights.size());
    return sumOverLights<T>(used, materialInputs(material, model, used), vertexEye, n, model, policy);
}

// GL's per-vertex result: primary and secondary each clamped to [0,1] (CLAMP_VERTEX_COLOR).
template <class T>
[[nodiscard]] LitColor<T> lightVertex(const Vec3<T>& vertexEye, const Vec3<T>& n,
                                      const Material& material, const LightModel& model,
                                      std::span<const Light> lights, const Policy& policy) {
    LitColor<T> c = evaluateLighting(vertexEye, n, material, model, lights, policy);
    return {clampColor(c.primary), clampColor(c.secondary)};
}

// The colour sum (§3.9): primary + secondary. A fixed-point framebuffer clamps the sum; a float
// framebuffer keeps it, as CLAMP_FRAGMENT_COLOR's default FIXED_ONLY says (GL 3.0 §3.9,
// ARB_color_buffer_float) and llvmpipe does: with SEPARATE_SPECULAR_COLOR a float pixel can
// reach 2 in a channel. (GL 2.1 predates float framebuffers and always clamps.)
// Always inlined: out of line, its vec4 comes back in two registers and is reassembled through
// memory, a store-forwarding stall on every Gouraud fragment.
template <class T> [[nodiscard, gnu::always_inline]] inline Vec4<T> colorSum(const LitColor<T>& c, bool clampSum = true) {
    const Vec4<T> sum = c.primary + c.secondary;
    return clampSum ? clampColor(sum) : sum;
}

// --- Normal transformation, GL 2.1 §2.11.3 ---------------------------------------------------

// M⁻ᵀ of the modelview's upper 3×3: n_eye = n·M⁻¹ as a row vector.
template <class T> [[nodiscard]] Mat3<T> normalMatrix(const glm::dmat4& modelview) {
    return Mat3<T>(glm::transpose(glm::inverse(glm::dmat3(modelview))));
}

// GL_RESCALE_NORMAL's factor f = 1/√(m31² + m32² + m33²), m the entries of M⁻¹'s third row.
template <class T> [[nodiscard]] T rescaleFactor(const glm::dmat4& modelview) {
    const glm::dmat3 inv = glm::inverse(glm::dmat3(modelview));
    // glm is column-major: inv[c][r]; the third row is (inv[0][2], inv[1][2], inv[2][2]).
    const double len = std::sqrt(inv[0][2] * inv[0][2] + inv[1][2] * inv[1][2] + inv[2][2] * inv[2][2]);
    return T(1.0 / len);
}

struct NormalOptions {
    bool rescale = false;    // GL_RESCALE_NORMAL
    bool normalize = false;  // GL_NORMALIZE
    VectorNormalization normalization = VectorNormalization::safe;  // how GL_NORMALIZE divides
};

// n_eye from an object-space normal. GL_NORMALIZE of a zero normal is 0/0 in GL; here the zero
// vector stays zero (no diffuse or specular) instead of becoming NaN.
template <class T>
[[nodiscard]] Vec3<T> normalEye(const Mat3<T>& normalMat, T rescale, const Vec3<T>& nObject,
                                NormalOptions options) {
    Vec3<T> n = normalMat * nObject;
    if (options.rescale) n *= rescale;
    if (options.normalize) n = normalizeAs(n, options.normalization);
    return n;
}

}  // namespace glint
