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
// Not implemented here: the choice of face (front/back) for polygons — the renderer makes it from
// the window-space area and calls with the back material and −n; fog; texturing.
#pragma once

#include "glint/reference/policy.h"
#include "glint/reference/state.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>

namespace glint {

template <class T> using Vec3 = glm::vec<3, T, glm::defaultp>;
template <class T> using Vec4 = glm::vec<4, T, glm::defaultp>;
template <class T> using Mat3 = glm::mat<3, 3, T, glm::defaultp>;
template <class T> using Mat4 = glm::mat<4, 4, T, glm::defaultp>;

template <class T> [[nodiscard]] constexpr Vec3<T> vec3Of(const glm::dvec3& v) { return Vec3<T>(T(v.x), T(v.y), T(v.z)); }
template <class T> [[nodiscard]] constexpr Vec4<T> vec4Of(const glm::dvec4& v) { return Vec4<T>(T(v.x), T(v.y), T(v.z), T(v.w)); }

// u ⊙ v = max(u·v, 0)
template <class T> [[nodiscard]] T clampedDot(const Vec3<T>& u, const Vec3<T>& v) {
    return std::max(glm::dot(u, v), T(0));
}

// Unit vector along v; the zero vector for a zero or non-finite input instead of NaN. Dividing by
// the largest component first keeps ‖v‖² from overflowing (‖v‖ = 1e30 in float) or underflowing
// to zero (denormal components), so any finite non-zero v gets its true direction. Each component
// is tested for finiteness: std::max drops a NaN that is not its first argument, so testing only
// `largest` let (1, NaN, 0) through as NaN.
template <class T> [[nodiscard]] Vec3<T> safeNormalize(const Vec3<T>& v) {
    if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z))) return Vec3<T>(T(0));
    const T largest = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    if (!(largest > T(0))) return Vec3<T>(T(0));
    const Vec3<T> scaled = v / largest;
    return scaled / glm::length(scaled);
}

// cos(cutoff), exact wherever the true value is representable. By Niven's theorem the only legal
// cutoffs with a rational cosine are 0°, 60° and 90°. cos(π/2) rounds to 6e-17 in double, −4e-8 in
// float and −2.5e-20 in long double, and cos(π/3) to 0.5 + 2^−53 in double arithmetic and to
// 0.5 − 8e-20 in long double: either would decide a vertex exactly on the cone (s = 0 at 90°,
// s = 1/2 at 60°) by rounding noise instead of by Policy::spotBoundary. The rest is evaluated in long double so that T = long double gets its own
// precision and float/double get a correctly rounded value but for double rounding.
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

// VP: unit vector from the vertex to the light; for w = 0 the light's (normalized) direction.
// A vertex exactly on a positional light has no direction to it: VP = 0, which turns diffuse,
// specular and the spot factor off for that light (the ambient term remains).
template <class T> [[nodiscard]] Vec3<T> vpUnit(const Light& light, const Vec3<T>& vertexEye) {
    const Vec4<T> p = vec4Of<T>(light.positionEye);
    if (!light.isPositional()) return safeNormalize(Vec3<T>(p));
    return safeNormalize(Vec3<T>(p) / p.w - vertexEye);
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
template <class T> [[nodiscard]] Vec3<T> vpEye(const Vec3<T>& vertexEye, bool localViewer) {
    if (!localViewer) return Vec3<T>(T(0), T(0), T(1));
    return safeNormalize(-vertexEye);
}

// ĥ = normalize(VP + VP_e). When VP = −VP_e the sum vanishes; the zero vector gives n ⊙ ĥ = 0.
template <class T> [[nodiscard]] Vec3<T> halfVector(const Vec3<T>& vp, const Vec3<T>& vpe) {
    return safeNormalize(vp + vpe);
}

// r = 2(n·VP)n − VP, the mirror direction of the classic Phong model.
template <class T> [[nodiscard]] Vec3<T> reflectionVector(const Vec3<T>& n, const Vec3<T>& vp) {
    return T(2) * glm::dot(n, vp) * n - vp;
}

// f_i · (n ⊙ ĥ)^s (or (r ⊙ VP_e)^s): the scalar that multiplies s_cm·s_cl. f_i = 0 when the
// light is behind the surface (n ⊙ VP = 0), which also keeps highlights off unlit faces.
// The base is not clamped to 1: with GL_NORMALIZE off and a scaling modelview, ‖n‖ ≠ 1 and the
// spec's (n ⊙ ĥ)^s exceeds 1 (Mesa's LIT computes exactly that), just as n ⊙ VP does in the
// diffuse term. For unit n the excess is rounding only: at most (1 + 3ε)^s − 1 ≈ 3sε.
template <class T>
[[nodiscard]] T specularTerm(const Vec3<T>& n, const Vec3<T>& vp, const Vec3<T>& vpe, T shininess,
                             const Policy& policy) {
    if (!(glm::dot(n, vp) > T(0))) return T(0);
    const T base = policy.specularModel == SpecularModel::blinnHalfway
                       ? clampedDot(n, halfVector(vp, vpe))
                       : clampedDot(reflectionVector(n, vp), vpe);
    return lightingPow(base, shininess, policy);
}

template <class T> struct LitColor {
    Vec4<T> primary{T(0)};    // everything, or all but specular with SEPARATE_SPECULAR_COLOR
    Vec4<T> secondary{T(0)};  // the specular sum with SEPARATE_SPECULAR_COLOR; alpha always 0
};

// Always inlined: on the per-pixel path an out-of-line call cost more than the clamp.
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

// The whole equation for one vertex and one face, before clamping. `material` is the face's
// material after colour material (applyColorMaterial). Alpha is d_cm's alpha (§2.14.1).
template <class T>
[[nodiscard]] LitColor<T> evaluateLighting(const Vec3<T>& vertexEye, const Vec3<T>& n,
                                           const Material& material, const LightModel& model,
                                           std::span<const Light> lights, const Policy& policy) {
    const Vec3<T> acm = vec3Of<T>(glm::dvec3(material.ambient));
    const Vec3<T> dcm = vec3Of<T>(glm::dvec3(material.diffuse));
    const Vec3<T> scm = vec3Of<T>(glm::dvec3(material.specular));
    const T shininess = T(material.shininess.value());
    const Vec3<T> vpe = vpEye(vertexEye, model.localViewer);

    Vec3<T> sum = vec3Of<T>(glm::dvec3(material.emission)) + acm * vec3Of<T>(glm::dvec3(model.ambient));
    Vec3<T> specularSum(T(0));
    for (const Light& light : lights) {
        const Vec3<T> vp = vpUnit(light, vertexEye);
        const T scale = attenuation(light, vertexEye) * spotFactor(light, vp, policy);
        if (scale == T(0)) continue;
        const Vec3<T> ambient = acm * vec3Of<T>(glm::dvec3(light.ambient));
        const Vec3<T> diffuse = diffuseTerm(n, vp) * dcm * vec3Of<T>(glm::dvec3(light.diffuse));
        const Vec3<T> specular = specularTerm(n, vp, vpe, shininess, policy) * scm *
                                 vec3Of<T>(glm::dvec3(light.specular));
        sum += scale * (ambient + diffuse);
        specularSum += scale * specular;
    }
    return litColor(sum, specularSum, T(material.diffuse.a), model.colorControl);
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
// Always inlined: out of line, its vec4 came back in two registers and was reassembled through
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
};

// n_eye from an object-space normal. GL_NORMALIZE of a zero normal is 0/0 in GL; here the zero
// vector stays zero (no diffuse or specular) instead of becoming NaN.
template <class T>
[[nodiscard]] Vec3<T> normalEye(const Mat3<T>& normalMat, T rescale, const Vec3<T>& nObject,
                                NormalOptions options) {
    Vec3<T> n = normalMat * nObject;
    if (options.rescale) n *= rescale;
    if (options.normalize) n = safeNormalize(n);
    return n;
}

}  // namespace glint
