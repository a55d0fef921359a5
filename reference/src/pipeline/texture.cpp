// The texture stage (texture.h says what it implements and what it does not).
#include "pipeline/texture.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace glint::pipeline {
namespace {

constexpr double kHuge = 1e300;

// The magnitude of the terms of a screen-linear plane through values f at the window vertices, as
// GL evaluates it anchored at the window origin (fragment.cpp's planeMagnitudes: max|f_i| +
// 2·(|∂f/∂x| + |∂f/∂y|)·D, D = max(W, H)).
double planeMagnitude(const std::array<glm::dvec2, 3>& gradMu, const std::array<double, 3>& f, double d) {
    glm::dvec2 g(0.0);
    for (std::size_t i = 0; i < 3; ++i) g += gradMu[i] * f[i];
    return std::max({std::abs(f[0]), std::abs(f[1]), std::abs(f[2])}) + 2 * (std::abs(g.x) + std::abs(g.y)) * d;
}

// The set of texel indices along one axis for u ∈ [lo, hi]: at most `size` distinct ones.
struct AxisCells {
    int own = 0;
    double lo = 0, hi = 0;  // floor(u − δ), floor(u + δ), clamped to a range of `size`
};

AxisCells axisCells(double coord, double err, int size) {
    const double u = coord * size, du = err * size;
    AxisCells a;
    // Coordinates are bounded by the loader (|s| ≤ 1024) so floor(u) fits an int; a huge bound
    // covers the whole axis.
    a.own = std::isfinite(u) ? int(std::floor(u)) : 0;
    a.lo = std::floor(u - du);
    a.hi = std::floor(u + du);
    // Every cell once, also for an infinite or NaN bound.
    if (!(a.hi - a.lo < size)) a.lo = a.own, a.hi = double(a.own) + size - 1;
    return a;
}

}  // namespace

namespace {

// A vertex's window error as softpipe's setup sees it: draw's float viewport transform, without
// the subpixel snapping that WindowVertex::err also allows for (softpipe sorts its vertices and
// sets its planes up in float window coordinates, sp_setup.c; it snaps nothing).
double floatWindowError(const raster::WindowVertex& v, int subpixelBits) {
    return v.err > 0 ? std::max(v.err - raster::snapError(subpixelBits), 0.0) : 0.0;
}

// Whether setup_sort_vertices may take vertex o as vmin: the lowest in the driver's window y,
// which runs as GL's or the other way up (`flipped`: y' = H − y; policy.h, WindowRows), so the
// lowest or the highest here, ties and the float positions' error included.
bool vminCandidate(const RasterPrimitive& prim, std::size_t o, bool flipped, int subpixelBits) {
    const std::array<raster::WindowVertex, 3>& w = prim.window;
    const double eo = floatWindowError(w[o], subpixelBits);
    for (const raster::WindowVertex& v : w) {
        const double e = floatWindowError(v, subpixelBits);
        if (flipped ? w[o].y + eo < v.y - e : w[o].y - eo > v.y + e) return false;
    }
    return true;
}

// The gradients' term (fragment.cpp, above planeError) with vmin = vertex o; −1 where the
// triangle has no area.
double gradientErrorFrom(const RasterPrimitive& prim, const std::array<double, 3>& f, std::size_t o,
                         int subpixelBits, bool alongEdges) {
    const std::array<raster::WindowVertex, 3>& w = prim.window;
    const std::size_t a = (o + 1) % 3, b = (o + 2) % 3;
    const double dx1 = w[a].x - w[o].x, dy1 = w[a].y - w[o].y, dx2 = w[b].x - w[o].x, dy2 = w[b].y - w[o].y;
    const double df1 = f[a] - f[o], df2 = f[b] - f[o];
    const double area = std::abs(dx2 * dy1 - dx1 * dy2);
    if (area == 0) return -1;
    const double kappa = (std::abs(dx2 * dy1) + std::abs(dx1 * dy2)) / area;
    const double gx = std::abs(dy1 * df2 - df1 * dy2) / area, gy = std::abs(dx2 * df1 - df2 * dx1) / area;
    const double ex = 3 * (std::abs(dy1 * df2) + std::abs(df1 * dy2)) / area + gx * (3 * kappa + 4);
    const double ey = 3 * (std::abs(dx2 * df1) + std::abs(df2 * dx1)) / area + gy * (3 * kappa + 4);
    double lx = 0, ly = 0;
    for (const raster::WindowVertex& v : w) {
        lx = std::max(lx, std::abs(v.x - w[o].x) + v.err + w[o].err + 1);
        ly = std::max(ly, std::abs(v.y - w[o].y) + v.err + w[o].err + 1);
    }
    if (!alongEdges) return ex * lx + ey * ly;
    // The same error along the edges instead: a kept pixel centre P lies inside GL's triangle,
    // P − vmin = μ_a·e_a + μ_b·e_b with μ ≥ 0, μ_a + μ_b ≤ 1, so δg·(P − vmin) is at most the
    // larger of |δg·e_a| and |δg·e_b|, where the exact gradient reproduces each edge's delta
    // (g·e_a = df_a). With the roundings above (the deltas', the products', the differences',
    // 1/area's and the last products'), to first order, for e = e_a and the other edge's delta
    // df_b: |δg·e| ≤ u·(2|df_b·e.x·e.y|/area + |df_a|·(2κ + 3) + 3(|g.x·e.x| + |g.y·e.y|)), e's
    // components widened by both vertices' float window error (GL's edges, not these).
    const std::size_t ends[2] = {a, b};
    double along = 0;
    for (std::size_t k = 0; k < 2; ++k) {
        const std::size_t end = ends[k];
        const double slack = floatWindowError(w[end], subpixelBits) + floatWindowError(w[o], subpixelBits);
        const double exk = std::abs(w[end].x - w[o].x) + slack, eyk = std::abs(w[end].y - w[o].y) + slack;
        const double own = k == 0 ? df1 : df2, other = k == 0 ? df2 : df1;
        along = std::max(along, 2 * std::abs(other) * exk * eyk / area + std::abs(own) * (2 * kappa + 3) +
                                    3 * (gx * exk + gy * eyk));
    }
    return std::min(ex * lx + ey * ly, along);
}

}  // namespace

// The gradients' term of softpipe's plane rounding: fragment.cpp derives it, above planeError.
// The texture coordinates' bound keeps the first form, from every vertex (texture.h).
double softpipeGradientError(const RasterPrimitive& prim, const std::array<double, 3>& f) {
    double worst = 0;
    for (std::size_t o = 0; o < 3; ++o) {
        const double g = gradientErrorFrom(prim, f, o, 0, false);
        // No plane (softpipe culls it); planeMagnitude's fallback already allows the whole spread.
        if (g < 0) return 0;
        worst = std::max(worst, g);
    }
    return worst;
}

// softpipe's whole rounding of one plane (fragment.cpp derives each term, above planeError), from
// the plane's own a0 and products at each vmin, its rows running as `rows` says (or each way).
double softpipePlaneRounding(const RasterPrimitive& prim, const std::array<double, 3>& f, int height,
                             int subpixelBits, bool premultiplied, WindowRows rows) {
    const std::array<raster::WindowVertex, 3>& w = prim.window;
    const double x1 = w[1].x - w[0].x, y1 = w[1].y - w[0].y, x2 = w[2].x - w[0].x, y2 = w[2].y - w[0].y;
    const double det = x1 * y2 - x2 * y1;
    if (det == 0) return -1;
    const double f1 = f[1] - f[0], f2 = f[2] - f[0];
    const double gx = (f1 * y2 - f2 * y1) / det, gy = (x1 * f2 - x2 * f1) / det;
    const double ax = std::abs(gx), ay = std::abs(gy);
    double fMax = 0, eMax = 0;
    for (std::size_t i = 0; i < 3; ++i) {
        fMax = std::max(fMax, std::abs(f[i]));
        eMax = std::max(eMax, w[i].err);
    }
    if (!std::isfinite(eMax)) return std::numeric_limits<double>::infinity();  // a vertex anywhere
    // Any value a quad holds: each of its pixels lies within a pixel, in x and in y, of a pixel
    // centre inside GL's triangle, whose vertices are within their window error of these.
    const double vq = fMax + (ax + ay) * (1 + eMax);
    // The premultiplied f_i·(1/w_i) each rounded: a plane through errors ≤ u·max|f_i|, which at a
    // pixel centre inside GL's triangle (the only pixels whose value is kept) is a convex
    // combination of them.
    const double products = premultiplied ? fMax : 0.0;
    double worst = 0;
    for (const bool flipped : {false, true}) {
        if (rows != WindowRows::either && flipped != (rows == WindowRows::topDown)) continue;
        const auto yOf = [&](const raster::WindowVertex& v) { return flipped ? double(height) - v.y : v.y; };
        const double gyRun = flipped ? -gy : gy;
        double X = 0, Y = 0;  // the quad corners' |x| and |y| (planeExtent)
        for (const raster::WindowVertex& v : w) {
            X = std::max(X, std::abs(v.x) + v.err + 1);
            Y = std::max(Y, std::abs(yOf(v)) + v.err + 1);
        }
        for (std::size_t o = 0; o < 3; ++o) {
            if (!vminCandidate(prim, o, flipped, subpixelBits)) continue;
            const double x0 = w[o].x - 0.5, y0 = yOf(w[o]) - 0.5;
            const double a0 = std::abs(f[o] - gx * x0 - gyRun * y0) + (ax + ay) * w[o].err;
            const double setup = 3 * ax * (std::abs(x0) + w[o].err) + 3 * ay * (std::abs(y0) + w[o].err) + a0;
            const double corner = 2 * ax * X + a0 + ay * Y + vq;
            const double g = gradientErrorFrom(prim, f, o, subpixelBits, true);
            worst = std::max(worst, setup + corner + 2 * vq + products + std::max(g, 0.0));
        }
    }
    return worst;
}

glm::vec4 texelValue(const TextureDesc& texture, int i, int j) {
    const auto& k = texture.texels[std::size_t(j) * std::size_t(texture.width) + std::size_t(i)];
    return glm::vec4(float(k[0]) / 255.0f, float(k[1]) / 255.0f, float(k[2]) / 255.0f, float(k[3]) / 255.0f);
}

int wrapTexel(TextureWrap wrap, double cell, int size) {
    if (wrap == TextureWrap::clampToEdge) return int(std::clamp(cell, 0.0, double(size - 1)));
    const double m = std::fmod(cell, double(size));
    return int(m < 0 ? m + size : m);
}

TexelChoice selectTexels(const TextureDesc& texture, double s, double t, double errS, double errT) {
    const AxisCells a = axisCells(s, errS, texture.width), b = axisCells(t, errT, texture.height);
    TexelChoice out;
    out.own = texelValue(texture, wrapTexel(texture.wrapS, a.own, texture.width),
                         wrapTexel(texture.wrapT, b.own, texture.height));
    if (a.lo == a.hi && b.lo == b.hi) return out;  // the common case: one cell, the own one
    for (double j = b.lo; j <= b.hi; ++j)
        for (double i = a.lo; i <= a.hi; ++i) {
            const glm::vec4 v = texelValue(texture, wrapTexel(texture.wrapS, i, texture.width),
                                           wrapTexel(texture.wrapT, j, texture.height));
            if (v != out.own && std::find(out.others.begin(), out.others.end(), v) == out.others.end())
                out.others.push_back(v);
        }
    return out;
}

Vec4<float> textureEnvironment(TextureEnv env, const Vec4<float>& fragment, const glm::vec4& texel) {
    const Vec4<float> ct(texel.r, texel.g, texel.b, texel.a);
    return env == TextureEnv::replace ? ct : fragment * ct;
}

TexcoordBound texcoordAt(const Pipeline& pipeline, const RasterPrimitive& prim, const raster::Fragment& f,
                         const Attrs& attrs) {
    const Policy& policy = pipeline.policy;
    // Per plane magnitude, as fragment.cpp's planeError counts it: llvmpipe 3 roundings; softpipe
    // 8 (setup and unfused evaluation) and 1 more on the premultiplied s/w plane, plus the
    // gradients' term and, for the division and the 1/w_i, 3 roundings on |s|.
    const bool softpipe = policy.planeArithmetic == PlaneArithmetic::softpipeQuad;
    const double rounding = (softpipe ? 8.0 : 3.0) * 0x1p-24;
    const double productError = 2 * 0x1p-24;
    TexcoordBound b;
    if (prim.polygon >= 0) {
        // The scanline-trapezoid method (no GL implements it): its coordinates, with the rounding
        // of its two linear steps on the polygon's values.
        const ScanlinePolygon& poly = pipeline.polygons[std::size_t(prim.polygon)];
        double ms = 0, mt = 0;
        for (const Attrs& a : poly.attrs) {
            ms = std::max(ms, double(std::abs(a[texcoord::s])));
            mt = std::max(mt, double(std::abs(a[texcoord::t])));
        }
        b.s = attrs[texcoord::s];
        b.t = attrs[texcoord::t];
        b.errS = rounding * 2 * ms + productError * (std::abs(b.s) + 1);
        b.errT = rounding * 2 * mt + productError * (std::abs(b.t) + 1);
        return b;
    }
    const std::array<raster::WindowVertex, 3>& w = prim.window;
    const double x1 = w[1].x - w[0].x, y1 = w[1].y - w[0].y, x2 = w[2].x - w[0].x, y2 = w[2].y - w[0].y;
    const double det = x1 * y2 - x2 * y1;
    const bool perspective = policy.texcoordInterpolation == Interpolation::perspective;
    const std::array<double, 3>& mu = f.lambda;
    std::array<glm::dvec2, 3> gradMu{};
    if (det != 0) {
        gradMu[1] = glm::dvec2(y2, -x2) / det;
        gradMu[2] = glm::dvec2(-y1, x1) / det;
        gradMu[0] = -gradMu[1] - gradMu[2];
    }
    const std::array<double, 3> q = perspective ? prim.invW : std::array<double, 3>{1.0, 1.0, 1.0};
    double muErr = 0;
    for (std::size_t i = 0; i < 3; ++i) muErr += std::abs(mu[i]) * w[i].err;
    const double d = double(std::max(pipeline.scene.width, pipeline.scene.height));
    const double qMin = std::min({q[0], q[1], q[2]});
    std::array<double, 3> qs{};
    double sumQ = 0;
    glm::dvec2 gradQ(0.0);
    for (std::size_t i = 0; i < 3; ++i) {
        sumQ += mu[i] * q[i];
        gradQ += gradMu[i] * q[i];
    }
    const double magQ = perspective ? planeMagnitude(gradMu, q, d) : 0.0;
    const double gradientQ =
        softpipe && perspective ? softpipeGradientError(prim, q) * 0x1p-24 : 0.0;
    const auto axis = [&](std::size_t k, double& value, double& err) {
        double p = 0;
        glm::dvec2 gradP(0.0);
        for (std::size_t i = 0; i < 3; ++i) {
            qs[i] = double(prim.a[i][k]) * q[i];
            p += mu[i] * qs[i];
            gradP += gradMu[i] * qs[i];
        }
        value = double(float(p / sumQ));
        const double gradS = glm::length((gradP - value * gradQ) / sumQ);
        double round = rounding * (planeMagnitude(gradMu, qs, d) + std::abs(value) * magQ) / qMin;
        if (softpipe)
            round += (0x1p-24 * planeMagnitude(gradMu, qs, d) +
                      softpipeGradientError(prim, qs) * 0x1p-24 + std::abs(value) * gradientQ) /
                         qMin +
                     3 * 0x1p-24 * std::abs(value);
        err = det != 0 ? round + gradS * muErr + productError * (std::abs(value) + 1) : kHuge;
        if (!std::isfinite(err)) err = kHuge;
    };
    axis(texcoord::s, b.s, b.errS);
    axis(texcoord::t, b.t, b.errT);
    return b;
}

}  // namespace glint::pipeline
