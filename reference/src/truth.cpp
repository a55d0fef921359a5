// The ray-cast ground truth of the accuracy study (see truth.h for why it is the truth).
#include "glint/reference/truth.h"

#include "glint/reference/geometry.h"
#include "glint/reference/lighting.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace glint {
namespace {

using LD = long double;
using V3 = Vec3<LD>;

V3 ld(const glm::dvec3& v) { return V3(LD(v.x), LD(v.y), LD(v.z)); }

// The torus' exact Euclidean distance: a sphere-tracing step never crosses the surface.
LD torusDistance(const V3& p, LD R, LD r) {
    const LD ring = std::sqrt(p.x * p.x + p.y * p.y) - R;
    return std::sqrt(ring * ring + p.z * p.z) - r;
}

// f = (‖x‖² + R² − r²)² − 4R²(x² + y²) and its gradient.
LD torusQuartic(const V3& p, LD R, LD r) {
    const LD k = glm::dot(p, p) + R * R - r * r;
    return k * k - 4 * R * R * (p.x * p.x + p.y * p.y);
}
V3 torusGradient(const V3& p, LD R, LD r) {
    const LD k = glm::dot(p, p) + R * R - r * r;
    return LD(4) * k * p - LD(8) * R * R * V3(p.x, p.y, LD(0));
}

}  // namespace

std::optional<long double> raySphere(const glm::dvec3& o, const glm::dvec3& d, long double r) {
    const V3 O = ld(o), D = ld(d);
    // |O + tD|² = r²: a t² + 2b t + c = 0 with b = O·D; the root nearer 0 first, written as
    // c / (−b + √disc) where that avoids cancellation.
    const LD a = glm::dot(D, D), b = glm::dot(O, D), c = glm::dot(O, O) - r * r;
    const LD disc = b * b - a * c;
    if (disc < 0) return std::nullopt;
    const LD q = -b - std::copysign(std::sqrt(disc), b);
    LD t0 = q / a, t1 = c / q;
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > 0) return t0;
    if (t1 > 0) return t1;
    return std::nullopt;
}

std::optional<long double> rayTorus(const glm::dvec3& o, const glm::dvec3& dIn, long double R, long double r) {
    const glm::dvec3 d = glm::normalize(dIn);
    const auto enter = raySphere(o, d, R + r);
    if (!enter) return std::nullopt;
    const V3 O = ld(o), D = ld(d);
    // The far side of the bounding sphere ends the march.
    const LD b = glm::dot(O, D), c = glm::dot(O, O) - (R + r) * (R + r);
    const LD tExit = -b + std::sqrt(std::max(b * b - c, LD(0)));
    LD t = glm::dot(O, O) > (R + r) * (R + r) ? *enter : LD(0);
    for (int i = 0; i < 4000 && t <= tExit; ++i) {
        const LD dist = torusDistance(O + t * D, R, r);
        if (dist < LD(1e-13)) {
            // Newton on the quartic along the ray: f'(t) = ∇f · D; a simple root, quadratic steps.
            for (int k = 0; k < 8; ++k) {
                const V3 p = O + t * D;
                const LD df = glm::dot(torusGradient(p, R, r), D);
                if (df == 0) break;
                t -= torusQuartic(p, R, r) / df;
            }
            return t / glm::length(ld(dIn));
        }
        t += dist;
    }
    return std::nullopt;
}

SurfaceSamples castSurface(const SceneDesc& scene) {
    if (scene.objects.size() != 1 || !scene.objects[0].surface)
        throw std::invalid_argument("truth: the scene must have exactly one surface object");
    const ObjectDesc& obj = scene.objects[0];
    const SurfaceDesc& surf = *obj.surface;
    if (surf.kind != SurfaceKind::sphere && surf.kind != SurfaceKind::torus)
        throw std::invalid_argument("truth: only spheres and tori have an exact ray cast here");
    if (scene.colorMaterial.enabled) throw std::invalid_argument("truth: colour material is not modelled");

    const glm::dmat4 projection = projectionMatrix(scene.camera, scene.width, scene.height);
    const glm::dmat4 view = viewMatrix(scene.camera);
    const glm::dmat4 modelview = view * transformMatrix(obj.transform);
    const glm::dmat4 invProjection = glm::inverse(projection), objectFromEye = glm::inverse(modelview);
    const Mat4<LD> eyeFromObject(modelview);
    const Mat3<LD> normalMat = normalMatrix<LD>(modelview);
    SurfaceSamples out;
    for (const LightDesc& l : scene.lights) out.lights.push_back(lightToEye(l, view, scene.objects));
    out.material = obj.frontMaterial.value_or(scene.frontMaterial);
    out.model = scene.lightModel;
    out.background = glm::dvec4(scene.background);
    out.width = scene.width;
    out.height = scene.height;
    const std::size_t n = std::size_t(out.width) * std::size_t(out.height);
    out.covered.assign(n, 0);
    out.position.assign(n, V3(0));
    out.normal.assign(n, V3(0));
    for (int y = 0; y < out.height; ++y) {
        for (int x = 0; x < out.width; ++x) {
            // The pixel centre's ray: unproject it at the near and the far plane.
            const double nx = (x + 0.5) / out.width * 2 - 1, ny = (y + 0.5) / out.height * 2 - 1;
            const glm::dvec4 a = invProjection * glm::dvec4(nx, ny, -1, 1), b = invProjection * glm::dvec4(nx, ny, 1, 1);
            const glm::dvec3 nearEye = glm::dvec3(a) / a.w, farEye = glm::dvec3(b) / b.w;
            const glm::dvec3 o = glm::dvec3(objectFromEye * glm::dvec4(nearEye, 1.0));
            const glm::dvec3 d = glm::dvec3(objectFromEye * glm::dvec4(farEye - nearEye, 0.0));
            const std::optional<LD> t = surf.kind == SurfaceKind::sphere
                                            ? raySphere(o, d, LD(surf.radius))
                                            : rayTorus(o, d, LD(surf.majorRadius), LD(surf.minorRadius));
            if (!t) continue;
            const V3 pObject = ld(o) + *t * ld(d);
            const V3 nObject = surf.kind == SurfaceKind::sphere ? pObject
                                                                : torusGradient(pObject, LD(surf.majorRadius), LD(surf.minorRadius));
            const Vec4<LD> pEye4 = eyeFromObject * Vec4<LD>(pObject, LD(1));
            const std::size_t i = std::size_t(y) * std::size_t(out.width) + std::size_t(x);
            out.position[i] = V3(pEye4) / pEye4.w;
            out.normal[i] = safeNormalize(normalMat * nObject);
            out.covered[i] = 1;
        }
    }
    return out;
}

LitImage shadeTruth(const SurfaceSamples& samples) {
    const Policy policy;  // the spec
    LitImage out;
    out.width = samples.width;
    out.height = samples.height;
    out.color.assign(samples.covered.size(), samples.background);
    out.covered = samples.covered;
    for (std::size_t i = 0; i < samples.covered.size(); ++i) {
        if (!samples.covered[i]) continue;
        const LitColor<LD> c = lightVertex<LD>(samples.position[i], samples.normal[i], samples.material, samples.model,
                                               samples.lights, policy);
        const Vec4<LD> sum = colorSum(c, true);
        out.color[i] = glm::dvec4(double(sum.x), double(sum.y), double(sum.z), double(sum.w));
    }
    return out;
}

LitImage renderTruth(const SceneDesc& scene) { return shadeTruth(castSurface(scene)); }

// --- The extended truth, in __float128 ----------------------------------------------------------

namespace {

using Q = __float128;

struct Q3 {
    Q x = 0, y = 0, z = 0;
};
Q3 operator+(const Q3& a, const Q3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Q3 operator-(const Q3& a, const Q3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Q3 operator*(Q k, const Q3& a) { return {k * a.x, k * a.y, k * a.z}; }
Q3 operator*(const Q3& a, const Q3& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
Q dot(const Q3& a, const Q3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Q3 q3(const V3& v) { return {Q(v.x), Q(v.y), Q(v.z)}; }
Q3 q3(const glm::dvec3& v) { return {Q(v.x), Q(v.y), Q(v.z)}; }
Q3 rgb(const Color& c) { return {Q(c.r), Q(c.g), Q(c.b)}; }
Q clamp01(Q v) { return v < 0 ? Q(0) : v > 1 ? Q(1) : v; }

// √x: the long double root and one Newton step, which doubles its 64 correct bits past the 113
// of the format.
Q qsqrt(Q x) {
    if (!(x > 0)) return 0;
    const Q y = Q(std::sqrt(static_cast<long double>(x)));
    return (y + x / y) / 2;
}
Q3 qnormalize(const Q3& v) {
    const Q len = qsqrt(dot(v, v));
    return len > 0 ? (Q(1) / len) * v : Q3{};
}
// x^k for a non-negative integer k, by squaring: at most 2·log2(k) roundings of 2^-113.
Q qpow(Q x, unsigned k) {
    Q result = 1;
    while (k) {
        if (k & 1u) result *= x;
        x *= x;
        k >>= 1;
    }
    return result;
}

}  // namespace

ExtendedImage renderTruthExtended(const SurfaceSamples& samples) {
    const Policy policy;  // the spec: Blinn's half vector, 0^0 = 1
    const double s = samples.material.shininess.value();
    if (s != std::floor(s)) throw std::invalid_argument("extended truth: non-integer shininess is not implemented");
    for (const Light& l : samples.lights)
        if (!l.spotCutoff.isOmni()) throw std::invalid_argument("extended truth: spotlights are not implemented");
    const Material& m = samples.material;
    const Q3 acm = rgb(m.ambient), dcm = rgb(m.diffuse), scm = rgb(m.specular);
    const Q3 base = rgb(m.emission) + acm * rgb(samples.model.ambient);
    const bool separate = samples.model.colorControl == ColorControl::separateSpecular;
    ExtendedImage out;
    out.width = samples.width;
    out.height = samples.height;
    out.color.assign(samples.covered.size(), samples.background);
    out.residual.assign(samples.covered.size(), glm::dvec4(0));
    out.covered = samples.covered;
    for (std::size_t i = 0; i < samples.covered.size(); ++i) {
        if (!samples.covered[i]) continue;
        const Q3 p = q3(samples.position[i]), n = q3(samples.normal[i]);
        const Q3 vpe = samples.model.localViewer ? qnormalize(Q(-1) * p) : Q3{0, 0, 1};
        Q3 sum = base, spec{};
        for (const Light& l : samples.lights) {
            const bool positional = l.isPositional();
            const Q3 toLight = positional ? (Q(1) / Q(l.positionEye.w)) * q3(glm::dvec3(l.positionEye)) - p
                                          : q3(glm::dvec3(l.positionEye));
            const Q3 vp = qnormalize(toLight);
            Q att = 1;
            if (positional) {
                const Q d = qsqrt(dot(toLight, toLight));
                const Attenuation& k = l.attenuation;
                att = Q(1) / (Q(k.constant()) + Q(k.linear()) * d + Q(k.quadratic()) * d * d);
            }
            const Q ndotvp = dot(n, vp);
            sum = sum + att * (acm * rgb(l.ambient) + (ndotvp > 0 ? ndotvp : Q(0)) * (dcm * rgb(l.diffuse)));
            if (ndotvp > 0) {
                Q ndoth = dot(n, qnormalize(vp + vpe));
                if (ndoth < 0) ndoth = 0;
                const Q f = s == 0 ? (ndoth > 0 || policy.zeroPowZero == ZeroPowZero::one ? Q(1) : Q(0))
                                   : qpow(ndoth, unsigned(s));
                spec = spec + (att * f) * (scm * rgb(l.specular));
            }
        }
        // lightVertex() clamps the primary and the secondary colour, colorSum() their sum.
        const Q alpha = clamp01(Q(m.diffuse.a));
        Q3 primary = separate ? sum : sum + spec, secondary = separate ? spec : Q3{};
        primary = {clamp01(primary.x), clamp01(primary.y), clamp01(primary.z)};
        secondary = {clamp01(secondary.x), clamp01(secondary.y), clamp01(secondary.z)};
        const Q3 c = primary + secondary;
        const Q channels[4] = {clamp01(c.x), clamp01(c.y), clamp01(c.z), alpha};
        for (int k = 0; k < 4; ++k) {
            out.color[i][k] = double(channels[k]);
            out.residual[i][k] = double(channels[k] - Q(out.color[i][k]));
        }
    }
    return out;
}

namespace {

struct Accumulator {
    ErrorStats stats;
    long double sumLsb = 0, sumRelative = 0;
    std::size_t over = 0;
};

// One compared pixel: `d` its difference from the truth per channel, in long double so that a
// long double image's error of ~1e-19 is not lost; the worst channel counts, in LSBs and relative
// to the truth's channel (channels where the truth is 0 count only in LSBs).
void accumulate(Accumulator& acc, const std::array<long double, 4>& d, const glm::dvec4& truth) {
    long double lsb = 0, relative = 0;
    for (std::size_t c = 0; c < 4; ++c) {
        const long double e = std::abs(d[c]);
        lsb = std::max(lsb, e * 255);
        if (truth[int(c)] != 0) relative = std::max(relative, e / std::abs(LD(truth[int(c)])));
    }
    acc.stats.maxLsb = std::max(acc.stats.maxLsb, double(lsb));
    acc.stats.maxRelative = std::max(acc.stats.maxRelative, double(relative));
    acc.sumLsb += lsb;
    acc.sumRelative += relative;
    acc.over += lsb > 1 ? 1 : 0;
    ++acc.stats.compared;
}

ErrorStats finish(const Accumulator& acc) {
    ErrorStats s = acc.stats;
    if (s.compared > 0) {
        s.meanLsb = double(acc.sumLsb / LD(s.compared));
        s.meanRelative = double(acc.sumRelative / LD(s.compared));
        s.fractionOver1Lsb = double(acc.over) / double(s.compared);
    }
    return s;
}

// The statistics over the pixels both images cover, with difference(i) the colour error at pixel i.
template <class Image, class Truth, class Difference>
ErrorStats compareCovered(const Image& image, const Truth& truth, Difference&& difference) {
    if (image.width != truth.width || image.height != truth.height)
        throw std::invalid_argument("compareToTruth: image sizes differ");
    Accumulator acc;
    for (std::size_t i = 0; i < truth.color.size(); ++i) {
        if (image.covered[i] != truth.covered[i]) {
            ++acc.stats.coverageMismatch;
            continue;
        }
        if (!truth.covered[i]) continue;
        accumulate(acc, difference(i), truth.color[i]);
    }
    return finish(acc);
}

}  // namespace

ErrorStats compareToTruth(const LitImage& image, const LitImage& truth) {
    return compareCovered(image, truth, [&](std::size_t i) {
        std::array<long double, 4> d{};
        for (int c = 0; c < 4; ++c) d[std::size_t(c)] = LD(image.color[i][c]) - LD(truth.color[i][c]);
        return d;
    });
}

ErrorStats compareToTruth(const LongImage& image, const ExtendedImage& truth) {
    return compareCovered(image, truth, [&](std::size_t i) {
        std::array<long double, 4> d{};
        for (int c = 0; c < 4; ++c)
            d[std::size_t(c)] = (image.color[i][c] - LD(truth.color[i][c])) - LD(truth.residual[i][c]);
        return d;
    });
}

}  // namespace glint
