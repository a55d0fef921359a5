// The ray-cast ground truth of the accuracy study (see truth.h for why it is the truth).
#include "glint/reference/truth.h"

#include "glint/reference/geometry.h"
#include "glint/reference/lighting.h"

#include <algorithm>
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

LitImage renderTruth(const SceneDesc& scene) {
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
    std::vector<Light> lights;
    for (const LightDesc& l : scene.lights) lights.push_back(lightToEye(l, view, scene.objects));
    const Material material = obj.frontMaterial.value_or(scene.frontMaterial);
    const Policy policy;  // the spec

    LitImage out;
    out.width = scene.width;
    out.height = scene.height;
    out.color.assign(std::size_t(out.width) * std::size_t(out.height), glm::dvec4(scene.background));
    out.covered.assign(out.color.size(), 0);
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
            const V3 pEye = V3(pEye4) / pEye4.w;
            const V3 n = safeNormalize(normalMat * nObject);
            const LitColor<LD> c = lightVertex<LD>(pEye, n, material, scene.lightModel, lights, policy);
            const Vec4<LD> sum = colorSum(c, true);
            const std::size_t i = std::size_t(y) * std::size_t(out.width) + std::size_t(x);
            out.color[i] = glm::dvec4(double(sum.x), double(sum.y), double(sum.z), double(sum.w));
            out.covered[i] = 1;
        }
    }
    return out;
}

ErrorStats compareToTruth(const LitImage& image, const LitImage& truth) {
    if (image.width != truth.width || image.height != truth.height)
        throw std::invalid_argument("compareToTruth: image sizes differ");
    ErrorStats s;
    double sum = 0;
    std::size_t over = 0;
    for (std::size_t i = 0; i < truth.color.size(); ++i) {
        if (image.covered[i] != truth.covered[i]) {
            ++s.coverageMismatch;
            continue;
        }
        if (!truth.covered[i]) continue;
        double e = 0;
        for (int c = 0; c < 4; ++c) e = std::max(e, std::abs(image.color[i][c] - truth.color[i][c]) * 255.0);
        s.maxLsb = std::max(s.maxLsb, e);
        sum += e;
        over += e > 1.0 ? 1 : 0;
        ++s.compared;
    }
    if (s.compared > 0) {
        s.meanLsb = sum / double(s.compared);
        s.fractionOver1Lsb = double(over) / double(s.compared);
    }
    return s;
}

}  // namespace glint
