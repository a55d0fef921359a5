// Fragments: GL 2.1 §3.5.1 (interpolation: perspective-correct, eq. 3.6, or screen-linear as
// Policy::colorInterpolation says; the scanline-trapezoid method for polygons of n > 3 vertices),
// §2.14.7 (flat shading: the provoking vertex's colour, chosen in assembly.cpp), Phong shading (the
// §2.14.1 equation per fragment), §3.9 (the colour sum) and §4.1.6 (the depth test under GL_LESS)
// with the set of values GL may leave at each pixel.
//
// Not implemented: see fragment.h.
#include "pipeline/fragment.h"

#include "glint/reference/effects.h"
#include "glint/reference/lighting.h"

#include <array>
#include <limits>
#include <utility>

namespace glint::pipeline {
namespace {

// --- Colour of a fragment ------------------------------------------------------------------------

// The lecture's Gouraud for an n-gon: the scanline through the centre meets the polygon's edges;
// attributes are interpolated along each edge in y, then along the span in x. Not invariant under
// rotation of the polygon (GL allows any convex combination for n > 3: §3.5.1). A centre above or
// below the polygon (a pixel GL may cover near a vertex) takes the nearest scanline inside.
Attrs scanlineAttrs(const ScanlinePolygon& polygon, double cx, double cy) {
    double yLo = 1e300, yHi = -1e300;
    for (const glm::dvec2& p : polygon.window) {
        yLo = std::min(yLo, p.y);
        yHi = std::max(yHi, p.y);
    }
    const double y = std::clamp(cy, yLo, yHi);
    double xl = 1e300, xr = -1e300;
    Attrs al{}, ar{};
    const std::size_t n = polygon.window.size();
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec2 &a = polygon.window[i], &b = polygon.window[(i + 1) % n];
        if (a.y == b.y) {
            if (a.y != y) continue;
            // A horizontal edge on the scanline: both endpoints are span ends.
            for (int end = 0; end < 2; ++end) {
                const glm::dvec2& p = end == 0 ? a : b;
                const Attrs& pa = end == 0 ? polygon.attrs[i] : polygon.attrs[(i + 1) % n];
                if (p.x < xl) { xl = p.x; al = pa; }
                if (p.x > xr) { xr = p.x; ar = pa; }
            }
            continue;
        }
        if (y < std::min(a.y, b.y) || y > std::max(a.y, b.y)) continue;
        const double t = (y - a.y) / (b.y - a.y);
        const double x = a.x + t * (b.x - a.x);
        Attrs e{};
        for (std::size_t k = 0; k < kAttrs; ++k)
            e[k] = float(polygon.attrs[i][k] + t * (polygon.attrs[(i + 1) % n][k] - polygon.attrs[i][k]));
        if (x < xl) { xl = x; al = e; }
        if (x > xr) { xr = x; ar = e; }
    }
    if (!(xr > xl)) return al;
    const double t = (cx - xl) / (xr - xl);
    Attrs out{};
    for (std::size_t k = 0; k < kAttrs; ++k) out[k] = float(al[k] + t * (ar[k] - al[k]));
    return out;
}

// Phong: the equation per fragment at the interpolated position with the renormalized normal.
// Kept out of line, so that the flat and Gouraud paths of shadeFragment stay small enough to inline.
[[gnu::noinline]] glm::vec4 phongFragment(const Pipeline& pipeline, const RasterPrimitive& prim, const Attrs& a) {
    const SceneDesc& s = pipeline.scene;
    const Vec3<float> pos = load3(a, phong::position);
    Vec3<float> n = safeNormalize(load3(a, phong::normal));
    const BatchMaterials& materials = pipeline.batches[std::size_t(prim.batch)];
    const Material& material = prim.back ? materials.back : materials.front;
    if (prim.back) n = -n;
    // Without colour material the batch's material is the one lit: the specialized pipeline
    // neither interpolates the current colour nor copies the material per fragment.
    if (materials.prepared) {
        const PreparedMaterial<float>& pm = prim.back ? materials.preparedBack : materials.preparedFront;
        return toVec4(colorSum(pipeline.light(pos, n, material, &pm), pipeline.fixedPointFramebuffer()));
    }
    const Vec4<float> color = load4(a, phong::color);
    const Color current(color.x, color.y, color.z, color.w);
    const Material m = applyColorMaterial(material, s.colorMaterial, prim.back ? Face::back : Face::front, current);
    const LitColor<float> c = pipeline.light(pos, n, m);
    return toVec4(colorSum(c, pipeline.fixedPointFramebuffer()));
}

// The specialized pipeline's Phong fragment without colour material: the kernel for Mask inlined
// into it, one instantiation per mask, chosen once per scene (Pipeline::phongFn).
template <unsigned Mask>
glm::vec4 phongFragmentSpecialized(const Pipeline& pipeline, const RasterPrimitive& prim, const Attrs& a) {
    const Vec3<float> pos = load3(a, phong::position);
    Vec3<float> n = safeNormalize(load3(a, phong::normal));
    const BatchMaterials& materials = pipeline.batches[std::size_t(prim.batch)];
    if (prim.back) n = -n;
    const PreparedMaterial<float>& pm = prim.back ? materials.preparedBack : materials.preparedFront;
    return toVec4(colorSum(lightVertexSpecialized<float, Mask>(pipeline.prepared, pos, n, pm),
                           pipeline.fixedPointFramebuffer()));
}

template <unsigned... M>
constexpr std::array<PhongFragmentFn, sizeof...(M)> phongFragmentTable(std::integer_sequence<unsigned, M...>) {
    return {&phongFragmentSpecialized<M>...};
}

[[gnu::always_inline]] inline glm::vec4 shadeFragment(const Pipeline& pipeline, const RasterPrimitive& prim,
                                                      const raster::Fragment& f) {
    if (pipeline.shading == Shading::flat || prim.point) {
        if (!(prim.point && pipeline.shading == Shading::phong)) return prim.flatColor;
    }
    Attrs a{};
    if (prim.polygon >= 0) {
        a = scanlineAttrs(pipeline.polygons[std::size_t(prim.polygon)], f.x + 0.5, f.y + 0.5);
    } else {
        std::array<double, 3> mu = f.lambda;
        const bool perspective =
            pipeline.shading == Shading::phong || pipeline.policy.colorInterpolation == Interpolation::perspective;
        if (perspective) {
            // λ_i/w_i normalized: barycentrics in clip space (§3.5.1, eq. 3.6).
            double sum = 0;
            for (std::size_t i = 0; i < 3; ++i) sum += (mu[i] *= prim.invW[i]);
            for (double& m : mu) m /= sum;
        }
        // The specialized pipeline skips the attributes that are zero (or unused) everywhere.
        for (std::size_t k = 0; k < pipeline.attrsUsed; ++k)
            a[k] = float(mu[0] * prim.a[0][k] + mu[1] * prim.a[1][k] + mu[2] * prim.a[2][k]);
    }
    if (pipeline.shading != Shading::phong) {
        LitColor<float> c;
        // No clamp here: the vertex colours were clamped (CLAMP_VERTEX_COLOR), and a float
        // framebuffer keeps what the plane equations give, even a value extrapolated past 1 at a
        // pixel just outside the triangle (an ambiguous pixel's other candidate); colorSum clamps
        // for a fixed-point framebuffer.
        c.primary = load4(a, prim.back ? gouraud::backPrimary : gouraud::frontPrimary);
        c.secondary = load4(a, prim.back ? gouraud::backSecondary : gouraud::frontSecondary);
        return toVec4(colorSum(c, pipeline.fixedPointFramebuffer()));
    }
    return pipeline.phongFn ? pipeline.phongFn(pipeline, prim, a) : phongFragment(pipeline, prim, a);
}

// --- Depth test and candidates -------------------------------------------------------------------

// A fragment's possible fates under GL_LESS with depth values known to ±e: it cannot be the final
// colour when a certain fragment drawn before it is surely no farther (z_f − e_f ≥ z_g + e_g), or
// one drawn after it is surely nearer (z_g + e_g < z_f − e_f); everything else stays a candidate.
// The reference's own result is the exact depth test over the fragments it covers.
void processFragment(const Pipeline& pipeline, const RasterPrimitive& prim, const raster::Fragment& f,
                     BandPixels& band, PixelState& px) {
    // Relative to z_0, so that a constant depth interpolates exactly (coplanar ties stay ties).
    const double z = prim.z[0] + f.lambda[1] * (prim.z[1] - prim.z[0]) + f.lambda[2] * (prim.z[2] - prim.z[0]);
    const double e = prim.zErr;
    if (pipeline.scene.depthTest) {
        const bool refPasses = f.covered && z < px.refDepth;
        const bool candidate = z - e < px.certainMin && z - e < 1.0;
        if (!f.certain) {
            if (!f.watertight) px.nearOpenEdge = true;
            else if (z + e < 1.0) px.watertightHit = true;
        }
        // A completed pair across a shared edge acts as one certain fragment at the farther depth.
        double pairBound = std::numeric_limits<double>::infinity();
        if (f.sharedEdge >= 0 && prim.edgeId[std::size_t(f.sharedEdge)] >= 0) {
            const int id = prim.edgeId[std::size_t(f.sharedEdge)];
            PixelExtra& x = band.extra(px);
            bool paired = false;
            for (std::size_t h = 0; h < x.halfCount; ++h) {
                if (x.halves[h].edge != id) continue;
                pairBound = std::max(x.halves[h].zFar, z + e);
                paired = true;
                break;
            }
            if (!paired && x.halfCount < x.halves.size()) x.halves[x.halfCount++] = {id, z + e};
        }
        if (pairBound < px.certainMin) {
            band.eraseIf(px, [&](const Candidate& c) { return c.zNear > pairBound; });
            px.certainMin = pairBound;
        }
        if (!refPasses && !candidate) return;
        const glm::vec4 color = shadeFragment(pipeline, prim, f);
        if (refPasses) {
            px.refDepth = z;
            px.refColor = color;
            px.refSet = true;
        }
        if (!candidate) return;
        if (f.certain) {
            band.eraseIf(px, [&](const Candidate& c) { return c.zNear > z + e; });
            px.certainMin = std::min(px.certainMin, z + e);
            if (z + e < 1.0) px.backgroundPossible = false;
        }
        band.push(px, {color, z - double(float(e))});
        return;
    }
    if (!f.certain) {
        if (f.watertight) px.watertightHit = true;
        else px.nearOpenEdge = true;
    }
    const glm::vec4 color = shadeFragment(pipeline, prim, f);
    if (f.covered) {
        px.refColor = color;
        px.refSet = true;
    }
    if (f.certain) {
        band.eraseIf(px, [](const Candidate&) { return true; });
        px.backgroundPossible = false;
    }
    band.push(px, {color, z - double(float(e))});
}

}  // namespace

PhongFragmentFn specializedPhongFragment(unsigned mask) {
    static constexpr auto table = phongFragmentTable(std::make_integer_sequence<unsigned, kernel::kMaskCount>{});
    return table[mask];
}

void rasterizeBand(const Pipeline& pipeline, const std::vector<std::uint32_t>& bin, const raster::Grid& grid,
                   const raster::Window& window, BandPixels& pixels) {
    const std::size_t width = std::size_t(window.width);
    for (const std::uint32_t i : bin) {
        const RasterPrimitive& prim = pipeline.primitives[i];
        auto emit = [&](const raster::Fragment& f) {
            processFragment(pipeline, prim, f, pixels,
                            pixels[std::size_t(f.y - window.yBegin) * width + std::size_t(f.x)]);
        };
        if (prim.point) raster::point(prim.window[0], window, emit);
        else raster::triangle(prim.window, grid, window, prim.internalEdge, emit);
    }
}

void resolveBand(const Pipeline& pipeline, const BandPixels& pixels, std::size_t first, std::size_t count,
                 glm::vec4 background, RefImage& out, std::vector<glm::vec4>& candidates) {
    const FramebufferFormat fb = pipeline.scene.framebuffer;
    std::vector<glm::vec4> distinct;
    for (std::size_t j = 0; j < count; ++j) {
        const PixelState& px = pixels[j];
        const std::size_t i = first + j;
        const glm::vec4 own = px.refSet ? quantize(px.refColor, fb) : background;
        out.color.pixels[i] = own;
        out.candidateBegin[i] = std::uint32_t(candidates.size());
        // The common cases first: nothing may cover it, or exactly one fragment must.
        if (pixels.candidateCount(px) == 0 && !px.refSet) {
            out.coverage[i] = Coverage::background;
            continue;
        }
        if (pixels.candidateCount(px) == 1 && !px.mayShowBackground() && px.refSet &&
            quantize(px.first.color, fb) == own) {
            out.coverage[i] = Coverage::interior;
            continue;
        }
        distinct.assign(1, own);
        auto add = [&](const glm::vec4& c) {
            if (std::find(distinct.begin(), distinct.end(), c) == distinct.end()) distinct.push_back(c);
        };
        for (std::size_t k = 0; k < pixels.candidateCount(px); ++k) add(quantize(pixels.candidate(px, k).color, fb));
        if (px.mayShowBackground()) add(background);
        if (distinct.size() > 1) {
            out.coverage[i] = Coverage::ambiguous;
            candidates.insert(candidates.end(), distinct.begin(), distinct.end());
        } else {
            out.coverage[i] = px.refSet ? Coverage::interior : Coverage::background;
        }
    }
}

}  // namespace glint::pipeline
