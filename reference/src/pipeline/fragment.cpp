// Fragments: GL 2.1 §3.5.1 (interpolation: perspective-correct, eq. 3.6, or screen-linear as
// Policy::colorInterpolation says; the scanline-trapezoid method for polygons of n > 3 vertices),
// §2.14.7 (flat shading: the provoking vertex's colour, chosen in assembly.cpp), Phong shading (the
// §2.14.1 equation per fragment), texturing (texture.h, before the colour sum), §3.9 (the colour
// sum) and §4.1.6 (the depth test under GL_LESS) with the set of values GL may leave at each pixel.
//
// Not implemented: see fragment.h.
#include "pipeline/fragment.h"
#include "pipeline/sensitivity.h"
#include "pipeline/texture.h"

#include "glint/reference/effects.h"
#include "glint/reference/lighting.h"

#include <array>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <span>
#include <type_traits>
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
[[gnu::noinline]] LitColor<float> phongFragment(const Pipeline& pipeline, const RasterPrimitive& prim, const Attrs& a) {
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
        return pipeline.light(pos, n, material, &pm);
    }
    const Vec4<float> color = load4(a, phong::color);
    const Color current(color.x, color.y, color.z, color.w);
    const Material m = applyColorMaterial(material, s.colorMaterial, prim.back ? Face::back : Face::front, current);
    return pipeline.light(pos, n, m);
}

// The specialized pipeline's Phong fragment without colour material: the kernel for Mask inlined
// into it, one instantiation per mask, chosen once per scene (Pipeline::phongFn).
template <unsigned Mask>
LitColor<float> phongFragmentSpecialized(const Pipeline& pipeline, const RasterPrimitive& prim, const Attrs& a) {
    const Vec3<float> pos = load3(a, phong::position);
    Vec3<float> n = safeNormalize(load3(a, phong::normal));
    const BatchMaterials& materials = pipeline.batches[std::size_t(prim.batch)];
    if (prim.back) n = -n;
    const PreparedMaterial<float>& pm = prim.back ? materials.preparedBack : materials.preparedFront;
    return lightVertexSpecialized<float, Mask>(pipeline.prepared, pos, n, pm);
}

template <unsigned... M>
constexpr std::array<PhongFragmentFn, sizeof...(M)> phongFragmentTable(std::integer_sequence<unsigned, M...>) {
    return {&phongFragmentSpecialized<M>...};
}

// The weights of the vertices' attributes at a fragment: its screen-space barycentrics, or for
// perspective-correct interpolation λ_i/w_i normalized, barycentrics in clip space (§3.5.1, eq. 3.6).
using Weights = std::array<double, 3>;
[[gnu::always_inline]] inline bool perspectiveWeights(const Pipeline& pipeline) {
    return pipeline.shading == Shading::phong || pipeline.policy.colorInterpolation == Interpolation::perspective;
}
// λ_i/w_i normalized, in place: T is double, or a vector of doubles whose lanes are fragments
// (interiorRun), each lane the same chain of IEEE operations. In named values, not an array:
// -O2 kept the array in memory.
template <class T>
[[gnu::always_inline]] inline void perspectiveNormalize(T& mu0, T& mu1, T& mu2, T invW0, T invW1, T invW2) {
    mu0 *= invW0;
    mu1 *= invW1;
    mu2 *= invW2;
    T sum = T{} + mu0;  // 0 + μ0 as `sum = 0; sum += μ0` (−0 becomes +0), T{} +0 in every lane
    sum += mu1;
    sum += mu2;
    mu0 /= sum;
    mu1 /= sum;
    mu2 /= sum;
}
[[gnu::always_inline]] inline Weights interpolationWeights(bool perspective, const RasterPrimitive& prim,
                                                           const raster::Fragment& f) {
    double mu0 = f.lambda[0], mu1 = f.lambda[1], mu2 = f.lambda[2];
    if (perspective) perspectiveNormalize(mu0, mu1, mu2, prim.invW[0], prim.invW[1], prim.invW[2]);
    return {mu0, mu1, mu2};
}
[[gnu::always_inline]] inline Weights interpolationWeights(const Pipeline& pipeline, const RasterPrimitive& prim,
                                                           const raster::Fragment& f) {
    return interpolationWeights(perspectiveWeights(pipeline), prim, f);
}

// Attributes [at, at + 4) at a fragment as interpolateAttrs leaves them (0 from attrsUsed on),
// without the rest: a Gouraud fragment reads two such colours of its 18 attributes.
[[gnu::always_inline]] inline glm::vec4 interpolate4(const Pipeline& pipeline, const RasterPrimitive& prim,
                                                     const Weights& mu, std::size_t at) {
    const std::size_t used = pipeline.attrsUsed;
    if (at >= used) return glm::vec4(0.0f);
    if (at + 4 > used) {
        glm::vec4 out(0.0f);
        for (std::size_t k = at; k < used; ++k)
            out[int(k - at)] = float(mu[0] * prim.a[0][k] + mu[1] * prim.a[1][k] + mu[2] * prim.a[2][k]);
        return out;
    }
    // As interpolateAttrs's pairs, bit for bit.
    using Float2 = float __attribute__((vector_size(8)));
    using Double2 = double __attribute__((vector_size(16)));
    const Double2 m0 = {mu[0], mu[0]}, m1 = {mu[1], mu[1]}, m2 = {mu[2], mu[2]};
    float out[4];
    for (std::size_t j = 0; j < 4; j += 2) {
        Float2 f0, f1, f2;
        std::memcpy(&f0, &prim.a[0][at + j], sizeof f0);
        std::memcpy(&f1, &prim.a[1][at + j], sizeof f1);
        std::memcpy(&f2, &prim.a[2][at + j], sizeof f2);
        const Double2 v = m0 * __builtin_convertvector(f0, Double2) + m1 * __builtin_convertvector(f1, Double2) +
                          m2 * __builtin_convertvector(f2, Double2);
        const Float2 r = __builtin_convertvector(v, Float2);
        std::memcpy(&out[j], &r, sizeof r);
    }
    return glm::vec4(out[0], out[1], out[2], out[3]);
}

// The fragment's interpolated attributes (smooth and Phong shading).
[[gnu::always_inline]] inline Attrs interpolateAttrs(const Pipeline& pipeline, const RasterPrimitive& prim,
                                                     const raster::Fragment& f) {
    if (prim.polygon >= 0) return scanlineAttrs(pipeline.polygons[std::size_t(prim.polygon)], f.x + 0.5, f.y + 0.5);
    Attrs a{};
    const Weights mu = interpolationWeights(pipeline, prim, f);
    const double mu0 = mu[0], mu1 = mu[1], mu2 = mu[2];
    // The specialized pipeline skips the attributes that are zero (or unused) everywhere. Two
    // attributes at a time in SSE2-sized vectors: each lane is the scalar expression's own chain
    // of IEEE operations (widen, multiply, add in the same order, narrow), so the values are bit
    // for bit those of the scalar loop.
    using Float2 = float __attribute__((vector_size(8)));
    using Double2 = double __attribute__((vector_size(16)));
    const Double2 m0 = {mu0, mu0}, m1 = {mu1, mu1}, m2 = {mu2, mu2};
    const std::size_t used = pipeline.attrsUsed, pairs = used / 2 * 2;
    for (std::size_t k = 0; k < pairs; k += 2) {
        Float2 f0, f1, f2;
        std::memcpy(&f0, &prim.a[0][k], sizeof f0);
        std::memcpy(&f1, &prim.a[1][k], sizeof f1);
        std::memcpy(&f2, &prim.a[2][k], sizeof f2);
        const Double2 v = m0 * __builtin_convertvector(f0, Double2) + m1 * __builtin_convertvector(f1, Double2) +
                          m2 * __builtin_convertvector(f2, Double2);
        const Float2 r = __builtin_convertvector(v, Float2);
        std::memcpy(&a[k], &r, sizeof r);
    }
    for (std::size_t k = pairs; k < used; ++k)
        a[k] = float(mu[0] * prim.a[0][k] + mu[1] * prim.a[1][k] + mu[2] * prim.a[2][k]);
    return a;
}

// Smooth and Phong shading: the fragment's primary and secondary colours before texturing and the
// colour sum. No clamp here: the vertex colours were clamped (CLAMP_VERTEX_COLOR), and a float
// framebuffer keeps what the plane equations give, even a value extrapolated past 1 at a pixel
// just outside the triangle (an ambiguous pixel's other candidate); colorSum clamps for a
// fixed-point framebuffer.
[[gnu::always_inline]] inline LitColor<float> litFragment(const Pipeline& pipeline, const RasterPrimitive& prim,
                                                          const Attrs& a) {
    if (pipeline.shading != Shading::phong) {
        LitColor<float> c;
        c.primary = load4(a, prim.back ? gouraud::backPrimary : gouraud::frontPrimary);
        c.secondary = load4(a, prim.back ? gouraud::backSecondary : gouraud::frontSecondary);
        return c;
    }
    return pipeline.phongFn ? pipeline.phongFn(pipeline, prim, a) : phongFragment(pipeline, prim, a);
}

// `attrs`: the fragment's attributes where the caller interpolated them already (Phong, whose
// sensitivity needs them too), else null.
[[gnu::always_inline]] inline glm::vec4 shadeFragment(const Pipeline& pipeline, const RasterPrimitive& prim,
                                                      const raster::Fragment& f, const Attrs* attrs) {
    if (pipeline.shading == Shading::flat || prim.point) {
        if (!(prim.point && pipeline.shading == Shading::phong)) return prim.flatColor;
    }
    if (attrs) return toVec4(colorSum(litFragment(pipeline, prim, *attrs), pipeline.fixedPointFramebuffer()));
    if (pipeline.shading == Shading::smooth && prim.polygon < 0) {
        // litFragment's Gouraud colours, interpolated alone.
        const Weights mu = interpolationWeights(pipeline, prim, f);
        LitColor<float> c;
        c.primary = interpolate4(pipeline, prim, mu, prim.back ? gouraud::backPrimary : gouraud::frontPrimary);
        c.secondary = interpolate4(pipeline, prim, mu, prim.back ? gouraud::backSecondary : gouraud::frontSecondary);
        return toVec4(colorSum(c, pipeline.fixedPointFramebuffer()));
    }
    const Attrs a = interpolateAttrs(pipeline, prim, f);
    return toVec4(colorSum(litFragment(pipeline, prim, a), pipeline.fixedPointFramebuffer()));
}

// A fragment of a textured batch (texture.h): the texture environment on its primary colour, then
// the colour sum, for the reference's own texel; `texels.others` is left holding the colour of
// each other texel GL may select there.
[[gnu::noinline]] glm::vec4 texturedFragment(const Pipeline& pipeline, const RasterPrimitive& prim,
                                             const raster::Fragment& f, const TextureDesc& texture,
                                             TexelChoice& texels, const Attrs* attrs) {
    const Attrs a = attrs ? *attrs : interpolateAttrs(pipeline, prim, f);
    const LitColor<float> c = litFragment(pipeline, prim, a);
    const TexcoordBound tc = texcoordAt(pipeline, prim, f, a);
    texels = selectTexels(texture, tc.s, tc.t, tc.errS, tc.errT);
    const bool clampSum = pipeline.fixedPointFramebuffer();
    const auto finish = [&](const glm::vec4& texel) {
        LitColor<float> t = c;
        t.primary = textureEnvironment(texture.env, c.primary, texel);
        return toVec4(colorSum(t, clampSum));  // §3.9: the secondary colour after texturing
    };
    for (glm::vec4& v : texels.others) v = finish(v);
    return finish(texels.own);
}

// --- Sensitivity of a fragment's colour (render.h: PixelSensitivity) -----------------------------

// The magnitude of the terms of a primitive's attribute planes as GL evaluates them. For f with
// values f_i at the window vertices, the plane a0 + x·∂f/∂x + y·∂f/∂y anchored at the window
// origin (llvmpipe's and softpipe's setup both compute a0 = f_0 − x_0·∂f/∂x − y_0·∂f/∂y there and
// evaluate at the fragment's own window position) has |a0| + |x·∂f/∂x| + |y·∂f/∂y| ≤ max|f_i| +
// 2·(X·|∂f/∂x| + Y·|∂f/∂y|), X and Y bounds on |x| of the primitive's vertices and of every pixel
// it can emit: the largest |x_i| plus its window error and one pixel (a pixel centre GL may
// cover lies within that of the triangle), and the same in y. (It was 2·(|∂f/∂x| + |∂f/∂y|)·D,
// D = max(W, H), before: as large as X and Y only for a primitive at the window's far corner.) Perspective-correct interpolation
// evaluates the planes of f/w and of 1/w and divides; relative to 1/w ≥ 1/w_max their terms are
// w_max·(mag(f/w) + max|f|·mag(1/w)).
struct PlaneExtent {
    double x = 0, y = 0;  // X and Y above
    // The edges from vertex 0 and their cross product: what every plane of the primitive shares,
    // computed once per primitive, not once per attribute.
    double x1 = 0, y1 = 0, x2 = 0, y2 = 0, det = 0;
};

// Two values at a time in SSE2-sized vectors (x and y of the extent; two attributes' planes where
// PlaneSetup::vectorized): each lane is the scalar code's own chain of IEEE operations (std::max(a,
// b) is a < b ? b : a, std::abs clears the sign bit; no fused multiply-add on x86-64's baseline),
// so each value is bit for bit the scalar one. A primitive's four colours (the common case) were a
// thousand instructions one attribute at a time.
using Double2 = double __attribute__((vector_size(16)));
using Bits2 = std::int64_t __attribute__((vector_size(16)));

[[gnu::always_inline]] inline Double2 splat(double v) { return Double2{v, v}; }
[[gnu::always_inline]] inline Double2 abs2(Double2 v) {
    constexpr std::int64_t magnitude = std::numeric_limits<std::int64_t>::max();
    return (Double2)((Bits2)v & Bits2{magnitude, magnitude});
}
[[gnu::always_inline]] inline Double2 max2(Double2 a, Double2 b) { return a < b ? b : a; }

// y is taken both ways up (|y| and |H − y|): OSMesa's rows are flipped against an FBO's, and
// which way the driver's own window y runs is not the reference's concern.
[[gnu::always_inline]] inline PlaneExtent planeExtent(const RasterPrimitive& prim, int height) {
    // In x and y lanes: X's std::max(e.x, std::abs(w.x) + w.err + 1), Y's with std::max(std::abs(w.y),
    // std::abs(H − w.y)) for the absolute value.
    const std::array<raster::WindowVertex, 3>& w = prim.window;
    std::array<Double2, 3> at;
    for (std::size_t i = 0; i < 3; ++i) at[i] = Double2{w[i].x, w[i].y};
    Double2 extent = splat(0);
    for (std::size_t i = 0; i < 3; ++i) {
        const Double2 magnitude = abs2(at[i]);
        const Double2 flipped = max2(magnitude, abs2(splat(double(height)) - at[i]));
        extent = max2(extent, Double2{magnitude[0], flipped[1]} + splat(w[i].err) + splat(1));
    }
    const Double2 d1 = at[1] - at[0], d2 = at[2] - at[0];
    PlaneExtent e;
    e.x = extent[0];
    e.y = extent[1];
    e.x1 = d1[0];
    e.y1 = d1[1];
    e.x2 = d2[0];
    e.y2 = d2[1];
    e.det = e.x1 * e.y2 - e.x2 * e.y1;
    return e;
}

[[gnu::always_inline]] inline double planeMagnitude(const std::array<double, 3>& f, const PlaneExtent& extent) {
    const double x1 = extent.x1, y1 = extent.y1, x2 = extent.x2, y2 = extent.y2, det = extent.det;
    const double f1 = f[1] - f[0], f2 = f[2] - f[0];
    const double fMax = std::max({std::abs(f[0]), std::abs(f[1]), std::abs(f[2])});
    // A triangle of zero area has no plane; GL draws none of its pixels or a line of them, and its
    // gradient is as large as its values' spread over a pixel.
    if (det == 0) return fMax + 2 * (std::abs(f1) + std::abs(f2)) * std::max(extent.x, extent.y);
    const double gx = std::abs(f1 * y2 - f2 * y1) / std::abs(det), gy = std::abs(x1 * f2 - x2 * f1) / std::abs(det);
    return fMax + 2 * (gx * extent.x + gy * extent.y);
}

// softpipe's rounding of one attribute's plane, in units of u = 2^-24 (Mesa 22.3.6, checked against
// its source: Debian's mesa_22.3.6 orig tarball, `apt-get source mesa`; each float operation's
// result carries a relative error ≤ u, summed to first order), from the plane's own
// terms (texture.cpp, softpipePlaneRounding) rather than a bound on them: g = (∂f/∂x, ∂f/∂y),
// (x0, y0) the window position of vmin (the vertex lowest in the driver's y: OSMesa's
// window-system buffer runs top-down, y' = H − y, a framebuffer object as GL's y, Policy::windowRows,
// and both are taken where that is not known; each vertex that may be vmin, within its float window
// error, is taken and the largest bound kept), a0 = f(vmin) − g·(x0 − ½, y0 − ½) its actual value
// there, X and Y the
// largest |x| and |y| a quad's corner can have (planeExtent, that way up), V_q = max|f_i| +
// (|∂f/∂x| + |∂f/∂y|)·(1 + err) the largest value any pixel of a quad holds (each lies within a
// pixel, in x and in y, of a pixel centre inside GL's triangle).
//  - a0 (sp_setup.c tri_linear_coeff, tri_persp_coeff): v0 − (dadx·(x0 − ½) + dady·(y0 − ½))
//    rounds x0 − ½, y0 − ½, both products, their sum and the difference: ≤ 3|∂f/∂x·(x0 − ½)| +
//    3|∂f/∂y·(y0 − ½)| + |a0|, added to every pixel.
//  - Evaluation (sp_fs_exec.c setup_pos_vector for 1/w, tgsi_exec.c eval_linear_coef and
//    eval_perspective_coef for the rest, no fused multiply-add: plain C): at the quad's corner
//    (X, Y), A = (a0 + dadx·X) + dady·Y rounds dadx·X, the sum, dady·Y and A: ≤ 2|∂f/∂x|·X + |a0|
//    + |∂f/∂y|·Y + V_q; its pixels A + dadx, A + dady, (A + dadx) + dady round once or twice
//    more, ≤ 2V_q. (llvmpipe's fused a0 + x·dadx, + y·dady at the pixel itself,
//    lp_bld_interp.c attribs_update_simple, rounds twice: the 3uP budgeted for it covers that.)
//  - The gradients (same functions): with the vertices' deltas from vmin,
//    dadx = (ebot.dy·majda − botda·emaj.dy)·(1/area), area = emaj.dx·ebot.dy − ebot.dx·emaj.dy.
//    Each delta rounds once and each product once (3u on each product's magnitude), the
//    differences once, 1/area and the last product once: |δdadx| ≤ u·(3(|ebot.dy·majda| +
//    |botda·emaj.dy|)/|area| + |dadx|·(3κ + 4)), κ = (|emaj.dx·ebot.dy| + |ebot.dx·emaj.dy|)/|area|
//    (1 unless the triangle is a sliver), and the same in y. a0 anchors the plane at vmin, so a
//    gradient's error moves a pixel's value by it times the pixel centre's distance from vmin:
//    at most the primitive's extent from it plus the vertices' window error and one pixel. Only
//    the lowest and the highest vertex can be vmin: for a sliver along x whose middle vertex is
//    far from both, vmid's deltas would make this term hundreds of times larger (hard/slivers).
//    The same error bounded along the edges instead (softpipe's float deltas reproduce each edge's
//    value delta up to their roundings; a kept pixel is a convex combination of vmin and the
//    edges' ends) is often much smaller: the smaller of the two is taken (texture.cpp,
//    gradientErrorFrom).
// Not charged (as llvmpipe's 3uP does not): the float window positions themselves, through which
// the plane goes (softpipe snaps nothing). Moving vertex k by d moves the value at a pixel of GL's
// triangle by μ_k·(g ⊙ d), Σ μ_k = 1, ≤ (|∂f/∂x| + |∂f/∂y|)·max err_k: real, but the window error
// bounds (vertex_stage.cpp: 6e-5 px on the catalogue's spheres, some 1000 ulps of a 64-px window)
// would make it 300u there, the largest term; it waits on a tighter window error.
// Perspective-correct (eval_perspective_coef divides the plane of f/w by the plane of 1/w, both so
// set up): the premultiplied f_i·(1/w_i) round once more (a plane through errors ≤ u·max|f_i/w_i|,
// a convex combination of them at a kept pixel), the division once, and the draw module's 1/w_i in
// float once, which perturbs the weights of a convex combination of the f_i by ≤ 2u relative: ≤
// 3u·max|f| beyond (E(f/w) + max|f|·E(1/w))·w_max. reference/tests/plane_rounding_test.cpp checks
// the whole against an emulation of softpipe's float arithmetic, slivers and perspective included.
// The rounding bound of one plane through values f, in units of 3u (the unit of
// PixelTolerance::interpolation): llvmpipe's is the plane's magnitude P itself (3uP), softpipe's
// as derived above.
double planeError(const Policy& policy, const RasterPrimitive& prim, const std::array<double, 3>& f,
                  const PlaneExtent& extent, int height, bool premultiplied) {
    const double p = planeMagnitude(f, extent);
    if (policy.planeArithmetic == PlaneArithmetic::fusedAtPixel) return p;
    const double rounding =
        softpipePlaneRounding(prim, f, height, policy.subpixelBits, premultiplied, policy.windowRows);
    if (rounding >= 0) return rounding / 3;
    return (premultiplied ? 9 : 8) * p / 3;  // no plane: planeMagnitude's fallback, the whole spread
}

// One attribute's plane rounding bound, in units of 3u: at a pixel whose w is w, perW·w + fixed
// (perspective-correct interpolation divides the plane of f/w by the plane of 1/w, which scales
// both planes' errors by w; linear interpolation has perW = 0), and atMax that at the primitive's
// largest w, which holds at every pixel.
struct PlaneBound {
    double perW = 0, fixed = 0, atMax = 0;
};

// A bound on both: each part the larger (the larger of two affine functions of w lies below the
// affine function of their larger coefficients).
PlaneBound largerOf(const PlaneBound& a, const PlaneBound& b) {
    return {std::max(a.perW, b.perW), std::max(a.fixed, b.fixed), std::max(a.atMax, b.atMax)};
}

// PlaneSetup's values in both lanes, made once per primitive rather than once per pair.
struct PlaneLanes {
    std::array<Double2, 3> invW;
    Double2 x1, y1, x2, y2, absDet, x, y;  // PlaneExtent's
    Double2 invWMagnitude, division, wMax;
};

// What every plane rounding bound of a primitive shares, computed once per primitive: the extent,
// w_max and, under perspective, the 1/w plane's bound.
struct PlaneSetup {
    PlaneExtent extent;
    bool perspective = false;
    double wMax = 0, invWMagnitude = 0;
    double division = 0;  // softpipe's 1/w_i and the division (above), in units of 3u
    // llvmpipe's bound (the plane's magnitude) of a primitive with a plane: attributeBounds2 serves.
    bool vectorized = false;
};

[[gnu::always_inline]] inline PlaneSetup planeSetup(const Pipeline& pipeline, const RasterPrimitive& prim) {
    const int height = pipeline.scene.height;
    const Policy& policy = pipeline.policy;
    PlaneSetup s;
    s.extent = planeExtent(prim, height);
    s.perspective = pipeline.shading == Shading::phong || policy.colorInterpolation == Interpolation::perspective;
    s.wMax = 1.0 / std::min({prim.invW[0], prim.invW[1], prim.invW[2]});
    const bool fused = policy.planeArithmetic == PlaneArithmetic::fusedAtPixel;
    // planeError, whose llvmpipe bound is planeMagnitude's, without its call.
    if (s.perspective)
        s.invWMagnitude =
            fused ? planeMagnitude(prim.invW, s.extent) : planeError(policy, prim, prim.invW, s.extent, height, false);
    s.division = policy.planeArithmetic == PlaneArithmetic::softpipeQuad ? 1.0 : 0.0;
    s.vectorized = fused && s.extent.det != 0;
    return s;
}

[[gnu::always_inline]] inline PlaneLanes planeLanes(const RasterPrimitive& prim, const PlaneSetup& s) {
    const PlaneExtent& e = s.extent;
    PlaneLanes l;
    l.invW = {splat(prim.invW[0]), splat(prim.invW[1]), splat(prim.invW[2])};
    l.x1 = splat(e.x1);
    l.y1 = splat(e.y1);
    l.x2 = splat(e.x2);
    l.y2 = splat(e.y2);
    l.absDet = splat(std::abs(e.det));
    l.x = splat(e.x);
    l.y = splat(e.y);
    l.invWMagnitude = splat(s.invWMagnitude);
    l.division = splat(s.division);
    l.wMax = splat(s.wMax);
    return l;
}

// Attribute k's plane rounding bound (planeError; under perspective with the 1/w plane's and the
// division's): atMax = max(0, bound).
PlaneBound attributeBound(const Pipeline& pipeline, const RasterPrimitive& prim, const PlaneSetup& s, std::size_t k) {
    const int height = pipeline.scene.height;
    std::array<double, 3> f{}, fOverW{};
    double fMax = 0;
    for (std::size_t i = 0; i < 3; ++i) {
        f[i] = double(prim.a[i][k]);
        fOverW[i] = f[i] * prim.invW[i];
        fMax = std::max(fMax, std::abs(f[i]));
    }
    PlaneBound b;
    if (s.perspective) {
        b.perW =
            std::max(0.0, planeError(pipeline.policy, prim, fOverW, s.extent, height, true) + fMax * s.invWMagnitude);
        b.fixed = s.division * fMax;
        b.atMax = std::max(0.0, s.wMax * b.perW + b.fixed);
    } else {
        b.fixed = b.atMax = std::max(0.0, planeError(pipeline.policy, prim, f, s.extent, height, false));
    }
    return b;
}

// planeMagnitude of two planes of a primitive with a plane (extent.det ≠ 0).
[[gnu::always_inline]] inline Double2 planeMagnitude2(Double2 f0, Double2 f1, Double2 f2, const PlaneLanes& e) {
    const Double2 f1d = f1 - f0, f2d = f2 - f0;
    const Double2 fMax = max2(max2(abs2(f0), abs2(f1)), abs2(f2));
    const Double2 gx = abs2(f1d * e.y2 - f2d * e.y1) / e.absDet;
    const Double2 gy = abs2(e.x1 * f2d - e.x2 * f1d) / e.absDet;
    return fMax + splat(2) * (gx * e.x + gy * e.y);
}

struct PlaneBound2 {
    Double2 perW, fixed, atMax;
};

// attributeBound of attributes k and k + 1 (`pair`), or of k in both lanes.
[[gnu::always_inline]] inline PlaneBound2 attributeBounds2(const RasterPrimitive& prim, const PlaneSetup& s,
                                                           const PlaneLanes& l, std::size_t k, bool pair) {
    std::array<Double2, 3> f;
    if (pair) {
        for (std::size_t i = 0; i < 3; ++i) f[i] = Double2{double(prim.a[i][k]), double(prim.a[i][k + 1])};
    } else {
        for (std::size_t i = 0; i < 3; ++i) f[i] = splat(double(prim.a[i][k]));
    }
    const Double2 zero = splat(0);
    Double2 fMax = zero;
    for (std::size_t i = 0; i < 3; ++i) fMax = max2(fMax, abs2(f[i]));
    PlaneBound2 b;
    if (s.perspective) {
        const Double2 p = planeMagnitude2(f[0] * l.invW[0], f[1] * l.invW[1], f[2] * l.invW[2], l);
        b.perW = max2(zero, p + fMax * l.invWMagnitude);
        b.fixed = l.division * fMax;
        b.atMax = max2(zero, l.wMax * b.perW + b.fixed);
    } else {
        b.perW = zero;
        b.fixed = b.atMax = max2(zero, planeMagnitude2(f[0], f[1], f[2], l));
    }
    return b;
}

// Each attribute's bound (attributeBound) of attributes [begin, end) of `prim` in use, handed to
// sink(j, bound) for attribute begin + j; those past the attributes in use are not handed on (0).
template <class Sink>
void attributeBounds(const Pipeline& pipeline, const RasterPrimitive& prim, const PlaneSetup& s, std::size_t begin,
                     std::size_t end, Sink&& sink) {
    const std::size_t used = std::clamp(pipeline.attrsUsed, begin, end) - begin;
    if (!s.vectorized) {
        for (std::size_t j = 0; j < used; ++j) sink(j, attributeBound(pipeline, prim, s, begin + j));
        return;
    }
    const PlaneLanes l = planeLanes(prim, s);
    std::size_t j = 0;
    for (; j + 1 < used; j += 2) {
        const PlaneBound2 b = attributeBounds2(prim, s, l, begin + j, true);
        sink(j, PlaneBound{b.perW[0], b.fixed[0], b.atMax[0]});
        sink(j + 1, PlaneBound{b.perW[1], b.fixed[1], b.atMax[1]});
    }
    if (j < used) {
        const PlaneBound2 b = attributeBounds2(prim, s, l, begin + j, false);
        sink(j, PlaneBound{b.perW[0], b.fixed[0], b.atMax[0]});
    }
}

// A bound that is not finite allows anything.
double finiteBound(double m) { return std::isfinite(m) ? m : std::numeric_limits<double>::max(); }

// A bound on every plane rounding bound (attributeBound) over attributes [begin, end) of `prim`
// (largerOf over them, from 0: those past the attributes in use are 0).
[[gnu::always_inline]] inline PlaneBound attributeMagnitude(const Pipeline& pipeline, const RasterPrimitive& prim,
                                                            const PlaneSetup& s, std::size_t begin, std::size_t end) {
    PlaneBound m;
    if (s.vectorized) {
        // largerOf in each lane, then over the lanes. Each part of a bound is ≥ +0, or NaN (a
        // fixed part 0·∞), which std::max(m, NaN) ignores in either: the order changes nothing.
        const std::size_t used = std::clamp(pipeline.attrsUsed, begin, end) - begin;
        PlaneBound2 lanes{splat(0), splat(0), splat(0)};
        const auto add = [&](const PlaneBound2& b) {
            lanes = {max2(lanes.perW, b.perW), max2(lanes.fixed, b.fixed), max2(lanes.atMax, b.atMax)};
        };
        const PlaneLanes l = planeLanes(prim, s);
        std::size_t j = 0;
        for (; j + 1 < used; j += 2) add(attributeBounds2(prim, s, l, begin + j, true));
        if (j < used) add(attributeBounds2(prim, s, l, begin + j, false));  // in both lanes
        m = largerOf({lanes.perW[0], lanes.fixed[0], lanes.atMax[0]}, {lanes.perW[1], lanes.fixed[1], lanes.atMax[1]});
    } else {
        attributeBounds(pipeline, prim, s, begin, end, [&](std::size_t, const PlaneBound& b) { m = largerOf(m, b); });
    }
    return {finiteBound(m.perW), finiteBound(m.fixed), finiteBound(m.atMax)};
}

// The colour's part of a primitive's plane magnitudes.
void setColor(PlaneMagnitudes& m, const PlaneBound& b) {
    m.color = b.atMax;
    m.colorPerW = b.perW;
    m.colorFixed = b.fixed;
}

PlaneMagnitudes planeMagnitudes(const Pipeline& pipeline, const RasterPrimitive& prim) {
    PlaneMagnitudes m;
    if (prim.point || pipeline.shading == Shading::flat) return m;  // nothing is interpolated
    const PlaneSetup s = planeSetup(pipeline, prim);
    if (pipeline.shading == Shading::smooth) {
        // GL_REPLACE takes the texel for the primary colour (§3.8.13, table 3.22): only the
        // secondary colour, added after texturing (§3.9), reaches the pixel from the planes; the
        // texture coordinates' planes decide which texel, in the candidates (texture.cpp).
        const std::optional<TextureDesc>& texture = pipeline.expanded.batches[std::size_t(prim.batch)].texture;
        if (texture && texture->env == TextureEnv::replace) {
            const PlaneBound front =
                attributeMagnitude(pipeline, prim, s, gouraud::frontSecondary, gouraud::frontSecondary + 4);
            const PlaneBound back =
                attributeMagnitude(pipeline, prim, s, gouraud::backSecondary, gouraud::backSecondary + 4);
            setColor(m, largerOf(front, back));
            return m;
        }
        setColor(m, attributeMagnitude(pipeline, prim, s, 0, texcoord::s));
        return m;
    }
    // Per component (a box each), position and normal in one pass (they are attributes 0 … 5).
    static_assert(phong::position + 3 == phong::normal);
    attributeBounds(pipeline, prim, s, phong::position, phong::normal + 3, [&](std::size_t j, const PlaneBound& b) {
        double& box = j < 3 ? m.position[int(j)] : m.normal[int(j - 3)];
        box = finiteBound(b.atMax);
    });
    if (!pipeline.batches[std::size_t(prim.batch)].prepared)
        m.color = attributeMagnitude(pipeline, prim, s, phong::color, phong::color + 4).atMax;
    return m;
}

// What a Phong fragment's sensitivity reads that is the same at every fragment of a primitive:
// its planes' error boxes, and the batch's material with the lights where colour material does
// not change it per fragment. Made at the primitive's first fragment that asks (a surely hidden
// primitive asks none).
struct PhongPrimitive {
    bool ready = false;
    PhongErrors errors;
    PhongMaterial material;  // `materials.prepared` only
};

void preparePhongPrimitive(const Pipeline& pipeline, const RasterPrimitive& prim, const PhongLights& lights,
                           const PlaneMagnitudes& m, PhongPrimitive& out) {
    const double perUnit = interpolationRoundingPerUnit();
    out.errors = phongErrors(perUnit * m.normal, perUnit * m.position);
    const BatchMaterials& materials = pipeline.batches[std::size_t(prim.batch)];
    if (materials.prepared)
        out.material = phongMaterial(lights, pipeline.scene.lightModel, prim.back ? materials.back : materials.front);
    out.ready = true;
}

// A Phong fragment's sensitivity at its own attributes, `a` as the shading interpolated them:
// each component of the normal and of the position is known to interpolationRoundingPerUnit()
// times its own planes' magnitude (PlaneMagnitudes' boxes); sensitivity.h bounds how far errors
// inside those boxes can move the colour (not to first order only: sound at the highlight's peak
// too), returned per unit of the comparator's interpolation term. `lights` and `primitive`
// (prepared here at its first call) are phongSensitivity()'s parts that do not vary per fragment.
PixelSensitivity phongSensitivity(const Pipeline& pipeline, const RasterPrimitive& prim, const Attrs& a,
                                  const PlaneMagnitudes& m, const PhongLights& lights, PhongPrimitive& primitive) {
    if (!primitive.ready) preparePhongPrimitive(pipeline, prim, lights, m, primitive);
    const SceneDesc& scene = pipeline.scene;
    const Vec3<double> pos(a[phong::position], a[phong::position + 1], a[phong::position + 2]);
    const Vec3<double> nRaw(a[phong::normal], a[phong::normal + 1], a[phong::normal + 2]);
    const double nLength = glm::length(nRaw);
    const Vec3<double> n = (prim.back ? -1.0 : 1.0) * (nLength > 0 ? nRaw / nLength : nRaw);
    const BatchMaterials& materials = pipeline.batches[std::size_t(prim.batch)];
    const double perUnit = interpolationRoundingPerUnit();
    const auto litWith = [&](const PhongMaterial& material) {
        return pipeline::phongSensitivity(lights, material, primitive.errors, pos, n, nLength);
    };
    // The batch's own material, prepared once per primitive, unless colour material changes it here.
    const auto colored = [&] {
        const Material& batchMaterial = prim.back ? materials.back : materials.front;
        const Color current(a[phong::color], a[phong::color + 1], a[phong::color + 2], a[phong::color + 3]);
        return phongMaterial(lights, scene.lightModel,
                             applyColorMaterial(batchMaterial, scene.colorMaterial,
                                                prim.back ? Face::back : Face::front, current));
    };
    const PhongSensitivity p = materials.prepared ? litWith(primitive.material) : litWith(colored());
    // The current colour's planes move the colour only through colour material: the general
    // pipeline interpolates them regardless (`materials.prepared` is the specialized pipeline's).
    const double color = scene.colorMaterial.enabled ? m.color : 0.0;
    const double geometry = perUnit > 0 ? p.change / perUnit : 0.0;
    PixelSensitivity out;
    out.interpolation = float(std::min(color + geometry, double(std::numeric_limits<float>::max())));
    out.pow = float(p.pow);
    out.lighting = float(p.rounding);  // the equation's own rounding at the fragment's point
    return out;
}

// A deferred Phong fragment (band_pixels.h: DeferredFragment) made when it is wanted: its
// attributes interpolated again from its barycentrics, bit for bit as at the fragment
// (interpolateAttrs reads nothing else of it but its pixel), then what waits for it of its colour
// (shadeFragment) and its sensitivity (phongSensitivity). The primitive's parts (PhongPrimitive)
// are kept for the next of the same primitive.
class DeferredPhong {
public:
    struct Made {
        glm::vec4 color{0.0f};
        PixelSensitivity sensitivity;
    };
    DeferredPhong(const Pipeline& pipeline, const PhongLights& lights) : pipeline_(pipeline), lights_(lights) {}
    Made operator()(const DeferredFragment& d, int x, int y) {
        const RasterPrimitive& prim = pipeline_.primitives[d.primitive];
        if (d.primitive != cached_) {
            primitive_.ready = false;
            cached_ = d.primitive;
        }
        raster::Fragment f;
        f.x = x;
        f.y = y;
        f.lambda = d.lambda;
        const Attrs a = interpolateAttrs(pipeline_, prim, f);
        Made out;
        if (d.refColor || d.firstColor) out.color = shadeFragment(pipeline_, prim, f, &a);
        if (d.firstSensitivity) out.sensitivity = phongSensitivity(pipeline_, prim, a, prim.planes, lights_, primitive_);
        return out;
    }

private:
    const Pipeline& pipeline_;
    const PhongLights& lights_;
    std::uint32_t cached_ = ~std::uint32_t(0);
    PhongPrimitive primitive_;
};

// Gouraud: the colour planes' magnitude, and the lighting's sensitivities at the primitive's
// vertices (the largest of them: the fragment's colour is a convex combination of theirs).
PixelSensitivity gouraudSensitivity(const RasterPrimitive& prim, const PlaneMagnitudes& m) {
    return {float(m.color), prim.sensitivity.pow, prim.sensitivity.rounding};
}

// Where the primitive's w varies by less than this factor, its bound at w_max is within as much of
// each fragment's (gouraudSensitivityAt is then not worth its division per fragment).
constexpr double kPerFragmentW = 1.25;

// The same at fragment f under perspective-correct interpolation, from `s` (gouraudSensitivity's),
// the planes' error scaled by the fragment's own w rather than the primitive's largest
// (PlaneMagnitudes::colorPerW): 1/w at the pixel is the plane of the vertices' 1/w (screen-space
// weights), taken within their range [invWLo, invWHi], as at every pixel GL's triangle keeps (a
// convex combination of them).
// The fragment's barycentrics λ1 and λ2 come by value: a fragment whose address is taken is kept
// in memory, every field of it, at every fragment of the run.
PixelSensitivity gouraudSensitivityAt(PixelSensitivity s, const RasterPrimitive& prim, const PlaneMagnitudes& m,
                                      double invWLo, double invWHi, double lambda1, double lambda2) {
    const double invW =
        prim.invW[0] + lambda1 * (prim.invW[1] - prim.invW[0]) + lambda2 * (prim.invW[2] - prim.invW[0]);
    const double w = 1.0 / std::clamp(invW, invWLo, invWHi);
    s.interpolation = float(std::min(m.color, m.colorPerW * w + m.colorFixed));
    return s;
}

// --- Depth test and candidates -------------------------------------------------------------------

// A fragment's possible fates under GL_LESS with depth values known to ±e: it cannot be the final
// colour when a certain fragment drawn before it is surely no farther (z_f − e_f ≥ z_g + e_g), or
// one drawn after it is surely nearer (z_g + e_g < z_f − e_f); everything else stays a candidate.
// The reference's own result is the exact depth test over the fragments it covers.
// `sense()` gives the fragment's sensitivity (render.h: PixelSensitivity), which its candidates
// carry; it is asked only of a fragment that may be GL's final one, so a surely hidden Phong
// fragment costs no sensitivity bound.
// Inlined into the rasterizer's loop, once with and once without a texture (the batch's, or
// null): a call per fragment with the fragment passed through memory was a sixth of its cost.
// A primitive's depth at its fragments, relative to z_0 so that a constant depth interpolates
// exactly (coplanar ties stay ties), and its error bound e (also as the candidates' zNear takes
// it, rounded to float): read from the primitive once, not at every fragment.
struct PrimitiveDepth {
    double z0, dz1, dz2, e, eFloat;
    explicit PrimitiveDepth(const RasterPrimitive& prim)
        : z0(prim.z[0]), dz1(prim.z[1] - prim.z[0]), dz2(prim.z[2] - prim.z[0]), e(prim.zErr),
          eFloat(double(float(prim.zErr))) {}
    [[nodiscard]] double at(const raster::Fragment& f) const { return z0 + f.lambda[1] * dz1 + f.lambda[2] * dz2; }
};

// A smooth-shaded triangle's colours as shadeFragment interpolates them (interpolate4), with the
// vertices' values widened to double once per primitive instead of at every fragment: the same
// IEEE operations on the same values, so bit for bit the same colours. Made only where
// interpolate4 takes its vector path for the primary colour and either that or zero for the
// secondary (ready false: shadeFragment's own path), at the primitive's first fragment (a frame of
// 524 k small triangles has many with none).
struct GouraudColors {
    using Double2 = double __attribute__((vector_size(16)));
    using Float2 = float __attribute__((vector_size(8)));
    bool made = false;  // prepare() was called for the current primitive
    bool ready = false, secondary = false;
    bool perspective = false, clampSum = false;  // the frame's, read once
    std::array<std::array<Double2, 4>, 3> v{};  // per vertex: the primary's two pairs, the secondary's two

    void prepare(const Pipeline& pipeline, const RasterPrimitive& prim) {
        made = true;
        ready = false;
        const std::size_t used = pipeline.attrsUsed;
        const std::size_t primary = prim.back ? gouraud::backPrimary : gouraud::frontPrimary;
        const std::size_t second = prim.back ? gouraud::backSecondary : gouraud::frontSecondary;
        if (prim.point || prim.polygon >= 0 || primary + 4 > used || (second < used && second + 4 > used)) return;
        secondary = second < used;
        perspective = perspectiveWeights(pipeline);
        clampSum = pipeline.fixedPointFramebuffer();
        for (std::size_t i = 0; i < 3; ++i)
            for (std::size_t j = 0; j < 4; ++j) {
                Float2 pair;
                std::memcpy(&pair, &prim.a[i][(j < 2 ? primary : second) + 2 * (j % 2)], sizeof pair);
                v[i][j] = __builtin_convertvector(pair, Double2);
            }
        ready = true;
    }
    // Colour `first` (0: the primary, 2: the secondary) at weights mu, as one vector.
    using Float4 = float __attribute__((vector_size(16)));
    [[nodiscard, gnu::always_inline]] Float4 four4(const Weights& mu, std::size_t first) const {
        const Double2 m0 = {mu[0], mu[0]}, m1 = {mu[1], mu[1]}, m2 = {mu[2], mu[2]};
        const Float2 lo = __builtin_convertvector(m0 * v[0][first] + m1 * v[1][first] + m2 * v[2][first], Float2);
        const Float2 hi =
            __builtin_convertvector(m0 * v[0][first + 1] + m1 * v[1][first + 1] + m2 * v[2][first + 1], Float2);
        return Float4{lo[0], lo[1], hi[0], hi[1]};
    }
    [[nodiscard, gnu::always_inline]] glm::vec4 four(const Weights& mu, std::size_t first) const {
        const Float4 r = four4(mu, first);
        glm::vec4 out;
        std::memcpy(&out, &r, sizeof out);
        return out;
    }
    [[nodiscard, gnu::always_inline]] glm::vec4 at(const RasterPrimitive& prim, const raster::Fragment& f) const {
        return withWeights(interpolationWeights(perspective, prim, f));
    }
    // The colour at the fragment whose weights (interpolationWeights) are mu. Always inlined
    // (interiorRun's pairs): out of line, the weights went through memory and the vec4 came back
    // in two registers, reassembled through memory.
    [[nodiscard, gnu::always_inline]] glm::vec4 withWeights(const Weights& mu) const {
        if (!clampSum) {
            // colorSum's primary + secondary (+ 0 without one) in the four lanes of one vector,
            // each lane the scalar sum: the colour never leaves its register.
            const Float4 sum = four4(mu, 0) + (secondary ? four4(mu, 2) : Float4{0.0f, 0.0f, 0.0f, 0.0f});
            glm::vec4 out;
            std::memcpy(&out, &sum, sizeof out);
            return out;
        }
        LitColor<float> c;
        c.primary = four(mu, 0);
        c.secondary = secondary ? four(mu, 2) : glm::vec4(0.0f);
        return toVec4(colorSum(c, clampSum));
    }
};

// Phong (`deferred` not null): a fragment that becomes its pixel's first candidate defers its
// sensitivity, and one that also becomes its own colour defers its colour too (most are surely
// hidden by a fragment drawn later, and the two are nearly all of a Phong fragment's cost); what
// needs a deferred part has it made first (DeferredPhong).
// `attrsOf()`: the fragment's interpolated attributes where shading needs them (Phong: made at the
// first call, so that a deferred or surely hidden fragment makes none), else null.
template <bool Textured, Shading S, bool DepthTest, class AttrsOf, class Sense>
[[gnu::always_inline]] inline void processFragment(const Pipeline& pipeline, const RasterPrimitive& prim,
                                                   std::uint32_t primIndex, const PrimitiveDepth& depth,
                                                   GouraudColors* gouraudColors, DeferredPhong* deferred,
                                                   const TextureDesc* texture, const raster::Fragment& f,
                                                   AttrsOf&& attrsOf, BandPixels& band, PixelState& px,
                                                   Sense&& sense) {
    const double z = depth.at(f);
    const double e = depth.e;
    struct NoTexels {};
    [[maybe_unused]] std::conditional_t<Textured, TexelChoice, NoTexels> texels;
    // Lambdas here were left out of line (a call per fragment again): always inlined by hand.
    const auto shade = [&]() __attribute__((always_inline)) {
        if constexpr (Textured) return texturedFragment(pipeline, prim, f, *texture, texels, attrsOf());
        else if constexpr (S == Shading::flat) return prim.flatColor;  // shadeFragment's flat case
        else if constexpr (S == Shading::smooth) {
            if (!gouraudColors->made) gouraudColors->prepare(pipeline, prim);
            return gouraudColors->ready ? gouraudColors->at(prim, f) : shadeFragment(pipeline, prim, f, attrsOf());
        } else {
            return shadeFragment(pipeline, prim, f, attrsOf());
        }
    };
    const auto make = [&](const DeferredFragment& d) { return (*deferred)(d, f.x, f.y); };
    const auto pushAll = [&](const glm::vec4& color) __attribute__((always_inline)) {
        const Candidate c{color, z - depth.eFloat};
        if constexpr (S == Shading::phong) {
            band.settle(px, make);
            if (!Textured && !px.hasFirst) {
                band.pushDeferred(px, c, {.primitive = primIndex, .lambda = f.lambda});
                return;
            }
        }
        const PixelSensitivity s = sense();
        band.push(px, c, s);
        if constexpr (Textured)
            for (const glm::vec4& other : texels.others) band.push(px, {other, z - depth.eFloat}, s);
    };
    if constexpr (DepthTest) {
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
        // A certain candidate hides what lies surely behind it (it reads no colour).
        const auto hideBehind = [&]() __attribute__((always_inline)) {
            if (!f.certain) return;
            band.eraseIf(px, [&](const Candidate& c) { return c.zNear > z + e; });
            px.certainMin = std::min(px.certainMin, z + e);
            if (z + e < 1.0) px.backgroundPossible = false;
        };
        if constexpr (S == Shading::phong && !Textured) {
            if (refPasses && candidate) {
                hideBehind();
                px.refDepth = z;
                px.refSet = true;
                if (!px.hasFirst) {  // its own colour and the only candidate: both deferred
                    band.pushDeferredOwn(px, z - depth.eFloat, {.primitive = primIndex, .lambda = f.lambda});
                    return;
                }
                const glm::vec4 color = shade();
                px.refColor = color;
                band.ownColorWritten(px);
                pushAll(color);
                return;
            }
        }
        const glm::vec4 color = shade();
        if (refPasses) {
            px.refDepth = z;
            px.refColor = color;
            px.refSet = true;
            if constexpr (S == Shading::phong) band.ownColorWritten(px);
        }
        if (!candidate) return;
        hideBehind();
        pushAll(color);
        return;
    }
    if (!f.certain) {
        if (f.watertight) px.watertightHit = true;
        else px.nearOpenEdge = true;
    }
    const glm::vec4 color = shade();
    if (f.covered) {
        px.refColor = color;
        px.refSet = true;
    }
    if (f.certain) {
        band.eraseIf(px, [](const Candidate&) { return true; });
        px.backgroundPossible = false;
    }
    pushAll(color);
}

// What a Gouraud fragment's sensitivity takes of its primitive (rasterizeBandAs' gouraudSense):
// the primitive's own, and where w varies enough (perFragment) gouraudSensitivityAt's terms.
struct RunSensitivity {
    PixelSensitivity primitive;
    bool perFragment = false;
    double invWLo = 0, invWHi = 0;
    const PlaneMagnitudes* magnitudes = nullptr;
};

// An interior run (raster::InteriorSpan: every fragment covered and certain, no shared edge) of a
// flat or Gouraud triangle without a texture, whose colours GouraudColors makes (`colors` ready;
// unread for flat shading): processFragment's path for such fragments, two at a time. A pair's
// arithmetic (barycentrics, depth, perspective weights, the sensitivity's 1/w) is in the two lanes
// of SSE2 vectors, each lane the scalar code's own chain of IEEE operations (the same expressions
// in the same order, divisions included), so bit for bit the values processFragment computes; the
// per-pixel decisions are then made lane by lane, as processFragment makes them. The two pixels of
// a pair are distinct, so that deciding both before writing either reads what it would have read.
// The weights' three divisions and the sensitivity's one were most of a smooth fragment's latency
// at 2048² (8 k triangles); a pair whose two fragments are both surely hidden makes no colour.
template <Shading S, bool DepthTest, raster::InteriorSpan::Planes P>
void interiorRun(const raster::InteriorSpan& span, const RasterPrimitive& prim, const PrimitiveDepth& depth,
                 const GouraudColors& colors, const RunSensitivity& sense, BandPixels& band, PixelState* row) {
    static_assert(S != Shading::phong);
    using D2 = raster::InteriorSpan::Double2;
    const double e = depth.e;
    const D2 invW0 = splat(prim.invW[0]), invW1 = splat(prim.invW[1]), invW2 = splat(prim.invW[2]);
    // gouraudSensitivityAt's differences, the same at every fragment.
    const D2 dInvW1 = splat(prim.invW[1] - prim.invW[0]), dInvW2 = splat(prim.invW[2] - prim.invW[0]);
    // Whether a fragment at depth z reaches its pixel (processFragment's refPasses and candidate).
    struct Fate {
        bool refPasses, candidate;
    };
    const auto fateAt = [&](const PixelState& px, double z) __attribute__((always_inline)) {
        if constexpr (DepthTest) return Fate{z < px.refDepth, z - e < px.certainMin && z - e < 1.0};
        else return Fate{true, true};
    };
    // processFragment's updates for a certain, covered fragment at depth z that reaches the pixel.
    const auto land = [&](PixelState& px, Fate fate, double z, const glm::vec4& color,
                          const PixelSensitivity& s) __attribute__((always_inline)) {
        if constexpr (DepthTest) {
            if (fate.refPasses) {
                px.refDepth = z;
                px.refColor = color;
                px.refSet = true;
            }
            if (!fate.candidate) return;
            band.eraseIf(px, [&](const Candidate& c) { return c.zNear > z + e; });
            px.certainMin = std::min(px.certainMin, z + e);
            if (z + e < 1.0) px.backgroundPossible = false;
        } else {
            px.refColor = color;
            px.refSet = true;
            band.eraseIf(px, [](const Candidate&) { return true; });
            px.backgroundPossible = false;
        }
        band.push(px, {color, z - depth.eFloat}, s);
    };
    for (int x = span.xBegin; x <= span.xEnd; x += 2) {
        // Lane 1 is x + 1, past the run's end when x is its last: computed, never landed.
        const bool two = x < span.xEnd;
        const std::array<D2, 3> lambda = span.lambdaPairAs<P>(x);
        const D2 z = depth.z0 + lambda[1] * depth.dz1 + lambda[2] * depth.dz2;
        PixelState& px0 = row[x];
        const Fate fate0 = fateAt(px0, z[0]);
        const bool land0 = fate0.refPasses || fate0.candidate;
        PixelState* const px1 = two ? &row[x + 1] : nullptr;
        const Fate fate1 = two ? fateAt(*px1, z[1]) : Fate{false, false};
        const bool land1 = fate1.refPasses || fate1.candidate;
        if (!land0 && !land1) continue;
        if constexpr (S == Shading::flat) {
            if (land0) land(px0, fate0, z[0], prim.flatColor, PixelSensitivity{});
            if (land1) land(*px1, fate1, z[1], prim.flatColor, PixelSensitivity{});
        } else {
            // interpolationWeights.
            D2 mu0 = lambda[0], mu1 = lambda[1], mu2 = lambda[2];
            if (colors.perspective) perspectiveNormalize(mu0, mu1, mu2, invW0, invW1, invW2);
            // gouraudSensitivityAt: std::clamp is min(max(v, lo), hi), std::min(a, b) b < a ? b : a.
            PixelSensitivity s0 = sense.primitive, s1 = sense.primitive;
            if (sense.perFragment) {
                const D2 invW = invW0 + lambda[1] * dInvW1 + lambda[2] * dInvW2;
                const D2 lo = splat(sense.invWLo), hi = splat(sense.invWHi);
                const D2 atLeast = invW < lo ? lo : invW;
                const D2 w = splat(1.0) / (hi < atLeast ? hi : atLeast);
                const PlaneMagnitudes& m = *sense.magnitudes;
                const D2 t = splat(m.colorPerW) * w + splat(m.colorFixed);
                const D2 bound = t < splat(m.color) ? t : splat(m.color);
                s0.interpolation = float(bound[0]);
                s1.interpolation = float(bound[1]);
            }
            if (land0) land(px0, fate0, z[0], colors.withWeights({mu0[0], mu1[0], mu2[0]}), s0);
            if (land1) land(*px1, fate1, z[1], colors.withWeights({mu0[1], mu1[1], mu2[1]}), s1);
        }
    }
}

}  // namespace

PlaneMagnitudes primitivePlaneMagnitudes(const Pipeline& pipeline, const RasterPrimitive& prim) {
    return planeMagnitudes(pipeline, prim);
}

PhongFragmentFn specializedPhongFragment(unsigned mask) {
    static constexpr auto table = phongFragmentTable(std::make_integer_sequence<unsigned, kernel::kMaskCount>{});
    return table[mask];
}

namespace {

// rasterizeBand for shading S, with or without the depth test: both fixed for the frame, and
// known at compile time here so that each fragment's tests of them fold away.
template <Shading S, bool DepthTest>
void rasterizeBandAs(const Pipeline& pipeline, const std::vector<std::uint32_t>& bin, const raster::Grid& grid,
                     const raster::Window& window, BandPixels& pixels) {
    const std::size_t width = std::size_t(window.width);
    // A primitive is eight cache lines, and a band's bin jumps through the frame's list: fetched on
    // demand, the first read of each (a frame of 524 k small triangles) was a fifth of this loop.
    // Flat shading reads only its leading three (kFlatPrimitiveBytes).
    constexpr std::size_t kAhead = 4;
    constexpr std::size_t kBytes = S == Shading::flat ? kFlatPrimitiveBytes : sizeof(RasterPrimitive);
    const auto prefetch = [&](std::size_t j) {
        const char* p = reinterpret_cast<const char*>(&pipeline.primitives[bin[j]]);
        for (std::size_t line = 0; line < kBytes; line += 64) __builtin_prefetch(p + line);
        __builtin_prefetch(p + kBytes - 1);  // the last line, where the primitive does not start one
    };
    for (std::size_t j = 0; j < std::min(kAhead, bin.size()); ++j) prefetch(j);
    // What every Phong fragment's sensitivity reads of the lights, once per band.
    const PhongLights phongLightSet =
        S == Shading::phong
            ? phongLights(std::span<const Light>(pipeline.expanded.lightsEye), pipeline.scene.lightModel, pipeline.policy)
            : PhongLights{};
    PhongPrimitive phongPrimitive;  // the current primitive's, made again for each
    GouraudColors gouraudColors;    // the same
    DeferredPhong deferredPhong(pipeline, phongLightSet);
    DeferredPhong* const deferred = S == Shading::phong ? &deferredPhong : nullptr;
    for (std::size_t j = 0; j < bin.size(); ++j) {
        phongPrimitive.ready = false;
        if (j + kAhead < bin.size()) prefetch(j + kAhead);
        const std::uint32_t i = bin[j];
        const RasterPrimitive& prim = pipeline.primitives[i];
        const PrimitiveDepth depth(prim);
        gouraudColors.made = false;
        const bool sensitive = S != Shading::flat || prim.point;
        // Once per primitive, by assembly (primitivePlaneMagnitudes), not per band it is drawn in.
        const PlaneMagnitudes& magnitudes = prim.planes;
        const std::optional<TextureDesc>& batchTexture = pipeline.expanded.batches[std::size_t(prim.batch)].texture;
        const auto draw = [&](auto textured) {
            constexpr bool kTextured = decltype(textured)::value;
            const TextureDesc* texture = kTextured ? &*batchTexture : nullptr;
            const auto process = [&](const raster::Fragment& f, auto&& attrsOf, PixelState& px, auto&& sense)
                                     __attribute__((always_inline)) {
                processFragment<kTextured, S, DepthTest>(pipeline, prim, i, depth, &gouraudColors, deferred, texture,
                                                         f, attrsOf, pixels, px, sense);
            };
            const auto noAttrs = []() -> const Attrs* { return nullptr; };
            // A Phong fragment: interpolated at most once, for the shading and its sensitivity, and
            // only if one of them is made here. Inlined into both callers, so that an interior run's
            // known classification folds its tests away.
            const auto phongAt = [&](const raster::Fragment& f, std::size_t at) __attribute__((always_inline)) {
                Attrs a;
                bool interpolated = false;
                const auto attrsOf = [&]() -> const Attrs* {
                    if (!interpolated) a = interpolateAttrs(pipeline, prim, f);
                    interpolated = true;
                    return &a;
                };
                process(f, attrsOf, pixels[at], [&] {
                    return phongSensitivity(pipeline, prim, *attrsOf(), magnitudes, phongLightSet, phongPrimitive);
                });
            };
            // A Gouraud fragment's sensitivity is its primitive's (gouraudSensitivity reads no
            // fragment); flat shading records none.
            const PixelSensitivity primSensitivity =
                sensitive ? gouraudSensitivity(prim, magnitudes) : PixelSensitivity{};
            // Per fragment where w varies enough across the primitive to matter (a division per
            // fragment; the primitive's bound, at its largest w, holds at every one).
            const auto [invWLo, invWHi] = std::minmax({prim.invW[0], prim.invW[1], prim.invW[2]});
            const bool perFragment = sensitive && magnitudes.colorPerW > 0 && invWHi > kPerFragmentW * invWLo;
            const auto gouraudSense = [&](const raster::Fragment& f) __attribute__((always_inline)) {
                return perFragment ? gouraudSensitivityAt(primSensitivity, prim, magnitudes, invWLo, invWHi, f.lambda[1],
                                                         f.lambda[2])
                                   : primSensitivity;
            };
            auto emit = [&](const raster::Fragment& f) {
                const std::size_t at = std::size_t(f.y - window.yBegin) * width + std::size_t(f.x);
                if constexpr (S == Shading::phong) phongAt(f, at);
                else process(f, noAttrs, pixels[at], [&] { return gouraudSense(f); });
            };
            // The surely covered runs: the same per fragment, with the fragment's classification
            // known here (covered and certain, no shared edge), so that its tests fold away.
            auto emitInterior = [&](const raster::InteriorSpan& span) {
                const std::size_t row = std::size_t(span.y - window.yBegin) * width;
                if constexpr (S != Shading::phong && !kTextured) {
                    if constexpr (S == Shading::smooth)
                        if (!gouraudColors.made) gouraudColors.prepare(pipeline, prim);
                    if (S == Shading::flat || gouraudColors.ready) {
                        const RunSensitivity runSense{primSensitivity, perFragment, invWLo, invWHi, &magnitudes};
                        PixelState* const rowPixels = &pixels[row];
                        using Planes = raster::InteriorSpan::Planes;
                        const auto run = [&]<Planes P>() {
                            interiorRun<S, DepthTest, P>(span, prim, depth, gouraudColors, runSense, pixels, rowPixels);
                        };
                        switch (span.planes) {
                        case Planes::edges: run.template operator()<Planes::edges>(); return;
                        case Planes::snapped: run.template operator()<Planes::snapped>(); return;
                        case Planes::none: run.template operator()<Planes::none>(); return;
                        }
                        return;
                    }
                }
                span.forEach([&](const raster::Fragment& f) __attribute__((always_inline)) {
                    // Each fragment's own sensitivity: emit's path, with the run's fragments.
                    if constexpr (S == Shading::phong) phongAt(f, row + std::size_t(f.x));
                    // Flat: a point has no interior runs, so gouraudSense's is none.
                    else if constexpr (S == Shading::flat)
                        process(f, noAttrs, pixels[row + std::size_t(f.x)], [] { return PixelSensitivity{}; });
                    else
                        process(f, noAttrs, pixels[row + std::size_t(f.x)], [&] { return gouraudSense(f); });
                });
            };
            if (prim.point) raster::point(prim.window[0], window, emit);
            else raster::triangleSpans(prim.window, grid, window, prim.internalEdge, emit, emitInterior);
        };
        if (batchTexture) draw(std::true_type{});
        else draw(std::false_type{});
    }
}

}  // namespace

void rasterizeBand(const Pipeline& pipeline, const std::vector<std::uint32_t>& bin, const raster::Grid& grid,
                   const raster::Window& window, BandPixels& pixels) {
    const auto as = [&]<Shading S>() {
        if (pipeline.scene.depthTest) rasterizeBandAs<S, true>(pipeline, bin, grid, window, pixels);
        else rasterizeBandAs<S, false>(pipeline, bin, grid, window, pixels);
    };
    switch (pipeline.shading) {
    case Shading::flat: as.template operator()<Shading::flat>(); return;
    case Shading::smooth: as.template operator()<Shading::smooth>(); return;
    case Shading::phong: as.template operator()<Shading::phong>(); return;
    }
}

namespace {

// resolveBand for a float (FixedPoint false) or an rgba8 frame, known at compile time so that a
// float frame's pixels skip the rounding's tests.
template <bool FixedPoint>
void resolveBandAs(const Pipeline& pipeline, BandPixels& pixels, std::size_t first, std::size_t begin,
                   std::size_t end, glm::vec4 background, RefImage& out, BandCandidates& band) {
    constexpr FramebufferFormat fb = FixedPoint ? FramebufferFormat::rgba8 : FramebufferFormat::float32;
    constexpr bool fixedPoint = FixedPoint;
    // The background as the fixed-point conversion sees it: clamped, not rounded.
    const glm::vec4 backgroundUnrounded = glm::clamp(glm::vec4(pipeline.scene.background), 0.0f, 1.0f);
    // Distinct values before rounding (rgba8; float: the values themselves), what each stores, and
    // the largest sensitivity of the candidates that give it.
    std::vector<glm::vec4> distinct, distinctStored;
    std::vector<PixelSensitivity> distinctSensitivity;
    // The frame's arrays, by pointer: a coverage store is a byte's, which may alias anything, and
    // the vectors' own pointers were loaded again after each.
    glm::vec4* const color = out.color.pixels.data();
    glm::vec4* const unroundedOut = out.unrounded.data();
    Coverage* const coverage = out.coverage.data();
    PixelSensitivity* const sensitivities = out.sensitivity.data();
    std::uint32_t* const candidateBegin = out.candidateBegin.data();
    // What rasterizeBand deferred of the Phong fragments still there.
    if (pixels.deferring()) {
        const PhongLights lights = phongLights(std::span<const Light>(pipeline.expanded.lightsEye),
                                               pipeline.scene.lightModel, pipeline.policy);
        DeferredPhong make(pipeline, lights);
        const std::size_t W = std::size_t(pipeline.scene.width);
        for (std::size_t j = begin; j < end; ++j)
            pixels.settle(pixels[j], [&](const DeferredFragment& d) {
                return make(d, int((first + j) % W), int((first + j) / W));
            });
    }
    // Where the next ambiguous pixel's candidates begin in `band` (its size, kept here).
    auto nextCandidate = std::uint32_t(band.colors.size());
    // Pixel j of the band, read in place.
    pixels.takeEach(begin, end, [&](std::size_t j, const PixelState& px, const PixelSensitivity& firstSensitivity)
                                    __attribute__((always_inline)) {
        const std::size_t i = first + j;
        // The first candidate's sensitivity, which is the pixel's unless it has others.
        PixelSensitivity& sensitivity = sensitivities[i];
        sensitivity = firstSensitivity;
        // Read only for a fixed-point frame.
        const glm::vec4 ownUnrounded =
            !fixedPoint ? glm::vec4(0.0f) : px.refSet ? glm::clamp(px.refColor, 0.0f, 1.0f) : backgroundUnrounded;
        const glm::vec4 own = px.refSet ? quantize(px.refColor, fb) : background;
        color[i] = own;
        if (fixedPoint) unroundedOut[i] = ownUnrounded;
        candidateBegin[i] = nextCandidate;
        // The common cases first: nothing may cover it, or exactly one fragment must.
        if (pixels.candidateCount(px) == 0 && !px.refSet) {
            coverage[i] = Coverage::background;
            sensitivity = PixelSensitivity{};
            return;
        }
        if (pixels.candidateCount(px) == 1 && !px.mayShowBackground() && px.refSet &&
            px.first.color == px.refColor) {
            coverage[i] = Coverage::interior;
            return;
        }
        const auto key = [&](const glm::vec4& c) { return fixedPoint ? glm::clamp(c, 0.0f, 1.0f) : c; };
        distinct.assign(1, fixedPoint ? ownUnrounded : own);
        distinctStored.assign(1, own);
        distinctSensitivity.assign(1, PixelSensitivity{});
        bool ownFromCandidate = false;
        auto add = [&](const glm::vec4& unrounded, const glm::vec4& stored, const PixelSensitivity& s) {
            const auto at = std::find(distinct.begin(), distinct.end(), unrounded);
            if (at != distinct.end()) {
                const std::size_t k = std::size_t(at - distinct.begin());
                ownFromCandidate = ownFromCandidate || k == 0;
                mergeSensitivity(distinctSensitivity[k], s);
                return;
            }
            distinct.push_back(unrounded);
            distinctStored.push_back(stored);
            distinctSensitivity.push_back(s);
        };
        for (std::size_t k = 0; k < pixels.candidateCount(px); ++k) {
            const glm::vec4& c = pixels.candidate(px, k).color;
            add(key(c), quantize(c, fb), k == 0 ? sensitivity : pixels.moreSensitivity(px, k));
        }
        // The background is exact. The reference's own colour is one of the candidates (its
        // fragment passes every test a candidate must); should it not be, it takes the largest.
        if (px.mayShowBackground()) add(fixedPoint ? backgroundUnrounded : background, background, PixelSensitivity{});
        PixelSensitivity largest;
        for (const PixelSensitivity& s : distinctSensitivity) mergeSensitivity(largest, s);
        if (px.refSet && !ownFromCandidate) distinctSensitivity[0] = largest;
        sensitivity = largest;
        if (distinct.size() > 1) {
            coverage[i] = Coverage::ambiguous;
            band.colors.insert(band.colors.end(), distinctStored.begin(), distinctStored.end());
            band.sensitivity.insert(band.sensitivity.end(), distinctSensitivity.begin(), distinctSensitivity.end());
            if (fixedPoint) band.unrounded.insert(band.unrounded.end(), distinct.begin(), distinct.end());
            nextCandidate = std::uint32_t(band.colors.size());
        } else {
            coverage[i] = px.refSet ? Coverage::interior : Coverage::background;
        }
    });
}

}  // namespace

void resolveBand(const Pipeline& pipeline, BandPixels& pixels, std::size_t first, std::size_t begin, std::size_t end,
                 glm::vec4 background, RefImage& out, BandCandidates& band) {
    if (pipeline.scene.framebuffer == FramebufferFormat::float32)
        resolveBandAs<false>(pipeline, pixels, first, begin, end, background, out, band);
    else
        resolveBandAs<true>(pipeline, pixels, first, begin, end, background, out, band);
}

}  // namespace glint::pipeline
