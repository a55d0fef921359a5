// Triangle and point rasterization with GL's rules, and the set of pixels whose coverage GL may
// decide either way.
//
// A vertex reaches this stage as a window position (x, y) in double, computed without rounding
// error worth speaking of, plus `err`: a bound on how far the implementation's *snapped* vertex
// may lie from it (its float transform error plus the rounding to the subpixel grid; 0 when the
// vertex is exactly on the grid and the implementation computes it exactly). The reference makes
// its own decision the way GL does (vertices rounded to a 1/2^b grid, int64 edge functions, pixel
// centres at +0.5, ties on an edge broken by the fill convention) and, beside it, classifies each
// pixel centre against the triangle dilated and eroded by `err`: a centre in the dilated but not
// the eroded triangle may or may not be covered by GL (`certain` false), one in the eroded
// triangle must be covered.
//
// Edges whose two vertices are both exact (err 0) are decided by the fixed-point test alone,
// fill convention included: nothing about them is uncertain once the convention is known.
//
// Not implemented: lines, wide points, multisampling, polygon offset, polygon stipple.
#pragma once

#include "glint/reference/policy.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

namespace glint::raster {

struct WindowVertex {
    double x = 0, y = 0;  // window coordinates, y up, pixel (i, j) covers [i, i+1) × [j, j+1)
    double err = 0;       // bound on |GL's snapped vertex − (x, y)|, in pixels
};

struct Grid {
    int subpixelBits = 8;
    FillConvention fill = FillConvention::topLeft;
    // Policy::planesThroughSnappedVertices: Fragment::lambda with respect to the snapped vertices.
    bool planesThroughSnappedVertices = false;
};

// The pixels a call may touch: columns [xBegin, xEnd), rows [yBegin, yEnd), of a picture `width`
// wide. Every column unless narrowed (the renderer's decision frames draw only the columns where
// their colours can differ): a fragment inside a narrowed window is the very one the whole row's
// call makes there.
struct Window {
    int width = 0, height = 0;
    int yBegin = 0, yEnd = 0;
    int xBegin = 0, xEnd = width;
};

struct Fragment {
    int x = 0, y = 0;
    bool covered = false;  // the reference's own decision (snapped vertices, fill convention)
    bool certain = false;  // GL must cover it too; false: GL may or may not
    // Not certain only because of edges shared with another drawn triangle of the same batch
    // (`internal` edges): GL covers it with this triangle or with its neighbour across that edge,
    // since both use the very same snapped vertices and GL's rasterization is watertight.
    bool watertight = false;
    int sharedEdge = -1;  // watertight and uncertain at exactly one edge: that edge's index k
    // Screen-space barycentrics of the pixel centre with respect to the unsnapped vertices (the
    // snapped ones under Grid::planesThroughSnappedVertices); they sum to 1 and are negative outside the triangle (values extrapolate there, as GL's plane
    // equations do for a pixel GL covers and the reference does not).
    std::array<double, 3> lambda{};
};

// Rounding to the grid, as llvmpipe's subpixel_snap (round to nearest, ties to even: lrint).
[[nodiscard]] inline std::int64_t snap(double v, int bits) {
    return std::int64_t(std::nearbyint(std::ldexp(v, bits)));
}

// The same with scale = 2^bits given (v·scale is exact), without a call into libm: below 2^51,
// adding and subtracting 1.5·2^52 rounds to the nearest integer, ties to even, exactly as
// nearbyint does in the default rounding mode.
[[nodiscard]] inline std::int64_t snapScaled(double v, double scale) {
    const double x = v * scale;
    if (!(std::abs(x) < 0x1p51)) return std::int64_t(std::nearbyint(x));
    constexpr double kRound = 0x1.8p52;
    return std::int64_t((x + kRound) - kRound);
}

// A pixel index bound (an already floored or ceiled v) clamped to [lo, hi] before it becomes an
// int: a vertex's error bound can be astronomically large (a vertex the clipper creates inherits
// its parents', ~1/w for a parent at w = 1e-30), and converting a double outside int's range is
// undefined behaviour (on x86 it gave INT_MIN, and INT_MIN − 1 then overflowed). NaN gives lo.
[[nodiscard]] inline int pixelBound(double v, int lo, int hi) {
    if (!(v > double(lo))) return lo;
    if (!(v < double(hi))) return hi;
    return int(v);
}

// pixelBound(std::floor(v), lo, hi) and pixelBound(std::ceil(v), lo, hi) for bounds lo ≤ hi
// within ±2^30, without a rounding call: v is clamped first, so that the int conversion (which
// truncates) is exact up to the adjustment. NaN gives lo.
[[nodiscard]] inline int floorBound(double v, int lo, int hi) {
    if (!(v > double(lo))) return lo;
    if (!(v < double(hi))) return hi;
    const int t = int(v);
    return t - (double(t) > v ? 1 : 0);
}
[[nodiscard]] inline int ceilBound(double v, int lo, int hi) {
    if (!(v > double(lo))) return lo;
    if (!(v < double(hi))) return hi;
    const int t = int(v);
    return t + (double(t) < v ? 1 : 0);
}

// A vertex rounded to the 1/2^b grid moves by at most 2^−(b+1) on each axis: √2·2^−(b+1) in all.
[[nodiscard]] inline double snapError(int bits) { return std::sqrt(2.0) * std::ldexp(1.0, -(bits + 1)); }

// Whether an edge, directed so that the interior is on its left (counter-clockwise in the y-up
// window frame), owns the pixel centres that lie exactly on it.
[[nodiscard]] inline bool ownsCentres(std::int64_t dx, std::int64_t dy, FillConvention fill) {
    // dy < 0: the edge goes down with the interior to its right, a left edge. dy = 0 and dx < 0:
    // a horizontal edge with the interior below, the top edge in the y-up frame; dx > 0: the
    // bottom edge, which is the top edge of the same picture stored y-down.
    if (dy < 0) return true;
    if (dy > 0) return false;
    return fill == FillConvention::topLeft ? dx < 0 : dx > 0;
}

// How triangle() visits pixels: `spans` tests, per row, only the centres between the row's
// bounds from the three edges (exact: a centre outside them fails some edge's test); `boundingBox`
// tests every centre of the bounding box, the plain loop the span bounds are checked against.
enum class Traversal { spans, boundingBox };

// A run of centres in one row, [xBegin, xEnd], that the triangle surely covers: every fragment
// there has covered and certain true, watertight false and sharedEdge −1, so that a caller can
// process them without looking at those fields (triangleSpans). fragment(x) is the very Fragment
// the pixel-by-pixel loop makes at x, lambda computed by the same expressions.
struct InteriorSpan {
    enum class Planes { edges, snapped, none };
    int y = 0, xBegin = 0, xEnd = -1;
    Planes planes = Planes::edges;
    // Planes::edges: λ_k = (rowTerm_k − ddy_k·(c_x − dx0_k))·invArea; Planes::snapped: λ_k =
    // sx_k·c_x + sy_k·c_y + sq_k; Planes::none: 1/3 each.
    std::array<double, 3> rowTerm{}, ddy{}, dx0{};
    double invArea = 0;
    std::array<double, 3> sx{}, sy{}, sq{};

    template <Planes P> [[nodiscard]] std::array<double, 3> lambdaAs(int x) const {
        const double cx = x + 0.5;
        if constexpr (P == Planes::edges)
            return {(rowTerm[0] - ddy[0] * (cx - dx0[0])) * invArea, (rowTerm[1] - ddy[1] * (cx - dx0[1])) * invArea,
                    (rowTerm[2] - ddy[2] * (cx - dx0[2])) * invArea};
        else if constexpr (P == Planes::snapped)
            return {sx[0] * cx + sy[0] * (y + 0.5) + sq[0], sx[1] * cx + sy[1] * (y + 0.5) + sq[1],
                    sx[2] * cx + sy[2] * (y + 0.5) + sq[2]};
        else
            return {1.0 / 3, 1.0 / 3, 1.0 / 3};
    }
    // lambdaAs(x) and lambdaAs(x + 1) in the two lanes of SSE2-sized vectors, λ_k in element k:
    // each lane is the scalar expressions' own chain of IEEE operations (the shared y term is
    // computed once, as the same scalar), so bit for bit the scalar values. A caller's run
    // arithmetic then takes two fragments per instruction.
    using Double2 = double __attribute__((vector_size(16)));
    template <Planes P> [[nodiscard]] std::array<Double2, 3> lambdaPairAs(int x) const {
        const Double2 cx = Double2{double(x), double(x + 1)} + 0.5;
        // Written out, not a loop over k: -O2 kept a loop's array in memory.
        if constexpr (P == Planes::edges) {
            return {(rowTerm[0] - ddy[0] * (cx - dx0[0])) * invArea, (rowTerm[1] - ddy[1] * (cx - dx0[1])) * invArea,
                    (rowTerm[2] - ddy[2] * (cx - dx0[2])) * invArea};
        } else if constexpr (P == Planes::snapped) {
            const double cy = y + 0.5;
            return {sx[0] * cx + sy[0] * cy + sq[0], sx[1] * cx + sy[1] * cy + sq[1], sx[2] * cx + sy[2] * cy + sq[2]};
        } else {
            const Double2 third = {1.0 / 3, 1.0 / 3};
            return {third, third, third};
        }
    }
    template <Planes P> [[nodiscard]] Fragment fragmentAs(int x) const {
        Fragment f;
        f.x = x;
        f.y = y;
        f.covered = true;
        f.certain = true;
        f.lambda = lambdaAs<P>(x);
        return f;
    }
    [[nodiscard]] std::array<double, 3> lambdaAt(int x) const {
        switch (planes) {
        case Planes::edges: return lambdaAs<Planes::edges>(x);
        case Planes::snapped: return lambdaAs<Planes::snapped>(x);
        case Planes::none: break;
        }
        return lambdaAs<Planes::none>(x);
    }
    [[nodiscard]] Fragment fragment(int x) const {
        Fragment f = fragmentAs<Planes::none>(x);
        f.lambda = lambdaAt(x);
        return f;
    }
    // visit(fragment(x)) for x = xBegin … xEnd, with the kind of planes decided once for the run
    // (the per-fragment switch was a tenth of an interior fragment's cost).
    template <class Visit> void forEach(Visit&& visit) const {
        const auto run = [&]<Planes P>() {
            for (int x = xBegin; x <= xEnd; ++x) visit(fragmentAs<P>(x));
        };
        switch (planes) {
        case Planes::edges: run.template operator()<Planes::edges>(); return;
        case Planes::snapped: run.template operator()<Planes::snapped>(); return;
        case Planes::none: run.template operator()<Planes::none>(); return;
        }
    }
};

template <class Emit, class EmitInterior>
void triangleInBand(const std::array<WindowVertex, 3>& v, const Grid& grid, const Window& window,
                    const std::array<bool, 3>& internal, Emit&& emit, EmitInterior&& emitInterior,
                    bool interiorSpans, Traversal traversal);

// triangle()'s vertices pulled back to the band |x|, |y| ≤ 2^21 (their error bounds widened by
// the distance), or false for a vertex that is not finite: such a triangle draws nothing.
[[nodiscard]] inline bool bandVertices(const std::array<WindowVertex, 3>& v, std::array<WindowVertex, 3>& banded) {
    for (const WindowVertex& w : v)
        if (!std::isfinite(w.x) || !std::isfinite(w.y)) return false;
    banded = v;
    for (WindowVertex& w : banded) {
        constexpr double kBand = 0x1p21;
        const double x = std::clamp(w.x, -kBand, kBand), y = std::clamp(w.y, -kBand, kBand);
        if (x == w.x && y == w.y) continue;
        w.err = std::max(w.err, std::hypot(w.x - x, w.y - y));
        w.x = x;
        w.y = y;
    }
    return true;
}

// Whether every vertex lies within the band |x|, |y| ≤ 2^21 (NaN and ±∞ do not): then it is its
// own banded copy (bandVertices), and nothing need be copied.
[[nodiscard]] inline bool withinBand(const std::array<WindowVertex, 3>& v) {
    const auto inBand = [](const WindowVertex& w) { return std::abs(w.x) <= 0x1p21 && std::abs(w.y) <= 0x1p21; };
    return inBand(v[0]) && inBand(v[1]) && inBand(v[2]);
}

// The columns [xMin, xMax] (within [0, width − 1]) and rows [yMin, yMax] (within [−1, height])
// outside which triangle() visits no pixel of a window `width` wide: the bounds triangleInBand
// takes, from the same vertices (pulled back to the band) and by the same expressions, before it
// clamps them to its window. Empty (yMax < yMin, and then xMax < xMin too) for a triangle that
// draws nothing anywhere: a vertex that is not finite, or columns outside [0, width). A renderer
// that lists a triangle in the bands of rows these bounds meet draws the same pixels as one that
// lists it in every band, and one that draws a window narrowed to some columns needs only the
// triangles whose columns meet them.
struct PixelBox {
    int xMin = 0, xMax = -1, yMin = 0, yMax = -1;
};
[[nodiscard]] inline PixelBox trianglePixels(const std::array<WindowVertex, 3>& vertices, int width, int height) {
    // Vertices within the band (nearly all; NaN and ±∞ are not) are their own banded copies: only
    // the others are copied and pulled back (bandVertices), which was a third of this function.
    std::array<WindowVertex, 3> banded{};
    const bool copy = !withinBand(vertices);
    if (copy && !bandVertices(vertices, banded)) return {};
    const std::array<WindowVertex, 3>& v = copy ? banded : vertices;
    // std::min({a, b, c}) and std::max({…}) as min_element and max_element take them (the first
    // extreme, NaN as they order it), without the initializer lists' copies.
    const auto min3 = [](double a, double b, double c) { return c < (b < a ? b : a) ? c : (b < a ? b : a); };
    const auto max3 = [](double a, double b, double c) { return (a < b ? b : a) < c ? c : (a < b ? b : a); };
    const double maxErr = max3(v[0].err, v[1].err, v[2].err);
    const double minX = min3(v[0].x, v[1].x, v[2].x) - maxErr;
    const double maxX = max3(v[0].x, v[1].x, v[2].x) + maxErr;
    const double minY = min3(v[0].y, v[1].y, v[2].y) - maxErr;
    const double maxY = max3(v[0].y, v[1].y, v[2].y) + maxErr;
    // floorBound and ceilBound: pixelBound of the floor and the ceiling (triangleInBand's
    // expressions), without the rounding sequences.
    const int x0 = floorBound(minX - 0.5, 0, width);
    const int x1 = ceilBound(maxX - 0.5, -1, width - 1);
    if (x0 > x1) return {};
    return {x0, x1, floorBound(minY - 0.5, -1, height), ceilBound(maxY - 0.5, -1, height)};
}

// trianglePixels' rows alone.
struct RowBounds {
    int yMin = 0, yMax = -1;
};
[[nodiscard]] inline RowBounds triangleRows(const std::array<WindowVertex, 3>& vertices, int width, int height) {
    const PixelBox box = trianglePixels(vertices, width, height);
    return {box.yMin, box.yMax};
}

// The columns [xMin, xMax] outside which point() visits no pixel of a window `width` wide (empty
// for a point that draws nothing anywhere).
[[nodiscard]] inline PixelBox pointPixels(const WindowVertex& v, int width, int height) {
    if (!(v.x >= -2.0 && v.x < width + 2.0 && v.y >= -2.0 && v.y < height + 2.0)) return {};
    const int rx = int(std::floor(v.x)), ry = int(std::floor(v.y));
    return {std::max(rx - 1, 0), std::min(rx + 1, width - 1), ry - 1, ry + 1};
}

// Calls emit(Fragment) for every pixel of `window` that the triangle may cover, row by row.
// internal[k]: edge k (from vertex k+1 to k+2) is shared, in the opposite direction, with another
// triangle drawn from the same vertices (see Fragment::watertight).
template <class Emit>
void triangle(const std::array<WindowVertex, 3>& v, const Grid& grid, const Window& window,
              const std::array<bool, 3>& internal, Emit&& emit, Traversal traversal = Traversal::spans) {
    // The renderer's guard band keeps finite window coordinates within 2^21, where the int64
    // snapping and edge functions below cannot overflow; a vertex whose clip coordinates overflowed
    // double (a projection scaling by 1e300) comes out of the clipper as ±∞ or NaN, and converting
    // that to int64 is undefined: such a triangle draws nothing.
    //
    // The clipper's own rounding can leave a vertex it created outside the band: with clip
    // coordinates of 1e300 (an object scaled by 1e300), c_a + t·(c_b − c_a) cancels to a window
    // position of ~1e270 that should have been on the band's plane. Its error bound (the clipper's
    // δc, ClipVertex::clipErr) is then at least as large as the overshoot, so such a vertex is
    // pulled back to the band with its error widened by the distance it moved, which keeps every
    // pixel it could reach ambiguous and the fixed-point arithmetic in range.
    std::array<WindowVertex, 3> banded{};
    if (!bandVertices(v, banded)) return;
    // Traversal::spans hands the surely covered runs to emit pixel by pixel, as Fragments made by
    // InteriorSpan::fragment; Traversal::boundingBox classifies every centre, the plain loop.
    const auto expand = [&](const InteriorSpan& span) {
        for (int x = span.xBegin; x <= span.xEnd; ++x) emit(span.fragment(x));
    };
    triangleInBand(banded, grid, window, internal, emit, expand, traversal == Traversal::spans, traversal);
}

// triangle() with its surely covered runs handed to emitInterior(const InteriorSpan&) as whole
// runs instead of to emit: the same fragments in the same order (row by row, x rising), so that
// a caller can process the common case without classification. Traversal::spans.
template <class Emit, class EmitInterior>
void triangleSpans(const std::array<WindowVertex, 3>& v, const Grid& grid, const Window& window,
                   const std::array<bool, 3>& internal, Emit&& emit, EmitInterior&& emitInterior) {
    // Nearly every triangle is within the band already: only the others are copied and pulled back.
    // One call, so that it is inlined into the caller with its callbacks (two made it a call, and
    // the callbacks' closures then went through memory).
    std::array<WindowVertex, 3> banded{};
    const bool within = withinBand(v);
    if (!within && !bandVertices(v, banded)) return;
    triangleInBand(within ? v : banded, grid, window, internal, emit, emitInterior, true, Traversal::spans);
}

// triangle() for vertices within the band |x|, |y| ≤ 2^21, where the int64 snapping and edge
// functions cannot overflow.
template <class Emit, class EmitInterior>
void triangleInBand(const std::array<WindowVertex, 3>& v, const Grid& grid, const Window& window,
                    const std::array<bool, 3>& internal, Emit&& emit, EmitInterior&& emitInterior,
                    bool interiorSpans, Traversal traversal) {
    const double maxErr = std::max({v[0].err, v[1].err, v[2].err});
    const double minX = std::min({v[0].x, v[1].x, v[2].x}) - maxErr;
    const double maxX = std::max({v[0].x, v[1].x, v[2].x}) + maxErr;
    const double minY = std::min({v[0].y, v[1].y, v[2].y}) - maxErr;
    const double maxY = std::max({v[0].y, v[1].y, v[2].y}) + maxErr;
    // Centres (i + 0.5) inside [min, max]. The bounds already include maxErr, which covers where
    // GL's snapped vertices and the reference's own snapped ones may lie, so no further margin.
    // First of all: a triangle binned to a band it misses, or narrowed out of the window's
    // columns, costs no more than this. floorBound and ceilBound are pixelBound of the floor and
    // the ceiling without the rounding sequences.
    const int x0 = floorBound(minX - 0.5, window.xBegin, window.xEnd);
    const int x1 = ceilBound(maxX - 0.5, window.xBegin - 1, window.xEnd - 1);
    const int y0 = floorBound(minY - 0.5, window.yBegin, window.yEnd);
    const int y1 = ceilBound(maxY - 0.5, window.yBegin - 1, window.yEnd - 1);
    if (x0 > x1 || y0 > y1) return;

    const int b = grid.subpixelBits;
    // 2^b, exactly (b ≤ 16: render checks): ldexp was a libm call per triangle and band.
    const double scale = double(std::int64_t(1) << b);
    std::array<std::int64_t, 3> X{}, Y{};
    for (int i = 0; i < 3; ++i) {
        X[std::size_t(i)] = snapScaled(v[std::size_t(i)].x, scale);
        Y[std::size_t(i)] = snapScaled(v[std::size_t(i)].y, scale);
    }
    const std::int64_t areaFixed = (X[1] - X[0]) * (Y[2] - Y[0]) - (Y[1] - Y[0]) * (X[2] - X[0]);
    const double areaDouble = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[1].y - v[0].y) * (v[2].x - v[0].x);
    int orient = areaFixed > 0 ? 1 : areaFixed < 0 ? -1 : (areaDouble > 0 ? 1 : areaDouble < 0 ? -1 : 0);
    if (orient == 0 && maxErr == 0) return;  // exactly degenerate: GL draws nothing either
    if (orient == 0) orient = 1;
    const bool degenerateFixed = areaFixed == 0;

    // Edge k runs from vertex k+1 to vertex k+2 (opposite vertex k), multiplied by `orient` so
    // that the interior is where every edge function is positive. Each quantity of the three edges
    // in an array of its own, which the loops below read directly: a struct of the edges, copied
    // into such arrays for the pixel loop, was written and read back, and the rows' terms and
    // span bounds reloaded its fields (a third of a small triangle's visit). Every element is set
    // below (zeroed arrays were a tenth of the setup). k + 1 and k + 2 modulo 3 from tables: two
    // integer divisions per edge otherwise.
    static constexpr std::array<std::size_t, 3> kNext = {1, 2, 0}, kAfterNext = {2, 0, 1};
    std::array<std::int64_t, 3> eDx, eDy, eX0, eY0;  // fixed point, oriented
    std::array<bool, 3> eOwns;
    std::array<double, 3> eDdx, eDdy, eDx0, eDy0;  // double, oriented
    std::array<double, 3> eLen, eInvLen, eErr;
    std::array<double, 3> eInvDdy;  // 1 / ddy (0 when ddy is 0), for the span bounds
#pragma GCC unroll 3
    for (std::size_t k = 0; k < 3; ++k) {
        const std::size_t a = kNext[k], c = kAfterNext[k];
        eDx[k] = orient * (X[c] - X[a]);
        eDy[k] = orient * (Y[c] - Y[a]);
        eX0[k] = X[a];
        eY0[k] = Y[a];
        eOwns[k] = ownsCentres(eDx[k], eDy[k], grid.fill);
        eDdx[k] = orient * (v[c].x - v[a].x);
        eDdy[k] = orient * (v[c].y - v[a].y);
        eDx0[k] = v[a].x;
        eDy0[k] = v[a].y;
        // No overflow: the renderer clips window coordinates to within 2^21 (its guard band).
        eLen[k] = std::sqrt(eDdx[k] * eDdx[k] + eDdy[k] * eDdy[k]);
        eInvLen[k] = eLen[k] > 0 ? 1.0 / eLen[k] : 0.0;
        eErr[k] = std::max(v[a].err, v[c].err);
        eInvDdy[k] = eDdy[k] != 0 ? 1.0 / eDdy[k] : 0.0;
    }

    // Span bounds. With E(P) = ddx·(P_y − y0) − ddy·(P_x − x0) an edge's double edge function
    // (len = its length), a centre passes that edge's test only if E ≥ −M: the double test asks
    // E > −err·len, and the fixed-point one asks E' ≥ 0 for the snapped edge, whose endpoints move
    // by at most s each, so that |E' − E| ≤ 2s·|P − A| + s·len + 2s² with |P − A| ≤ D, the
    // bounding box's diagonal (P and the vertex A both lie in it). An eighth of a pixel more
    // covers the rounding of the bound itself (a few ulps of a coordinate below 2^21, the bound's
    // quotient taken as a product with 1/ddy included).
    const double s = std::sqrt(0.5) / scale;  // snapError(b)
    const double diag = std::sqrt((maxX - minX) * (maxX - minX) + (maxY - minY) * (maxY - minY));
    std::array<double, 3> margin;
#pragma GCC unroll 3
    for (std::size_t k = 0; k < 3; ++k) {
        const double len = eLen[k];
        margin[k] = eErr[k] * len + 2 * s * diag + s * len + 2 * s * s + 0.125 * len;
    }

    const std::int64_t half = std::int64_t(1) << (b - 1);
    const bool haveArea = areaDouble != 0;
    // ed[k] = orient · (twice the signed area of (centre, edge k)): λ_k = ed[k] / (orient · A).
    const double invArea = haveArea ? 1.0 / (orient * areaDouble) : 0.0;
    // Planes through the snapped vertices: λ_k = (P_k·c + Q_k) / area of the snapped triangle, the
    // same barycentrics the double edge functions give, with every vertex on the 2^−b grid.
    const bool snappedPlanes = grid.planesThroughSnappedVertices && !degenerateFixed;
    std::array<double, 3> sx{}, sy{}, sq{};
    if (snappedPlanes) {
        const double invScale = 1.0 / scale, invAreaFixed = scale * scale / double(areaFixed);
        for (std::size_t k = 0; k < 3; ++k) {
            const std::size_t a = kNext[k], c = kAfterNext[k];
            const double ax = double(X[a]) * invScale, ay = double(Y[a]) * invScale;
            const double dx = double(X[c] - X[a]) * invScale, dy = double(Y[c] - Y[a]) * invScale;
            // λ_k(c) = (dx·(c_y − a_y) − dy·(c_x − a_x)) / A  =  sx·c_x + sy·c_y + sq
            sx[k] = -dy * invAreaFixed;
            sy[k] = dx * invAreaFixed;
            sq[k] = (dy * ax - dx * ay) * invAreaFixed;
        }
    }
    // The fixed-point function steps by −dy·2^b per column.
    std::array<std::int64_t, 3> step;
    for (std::size_t k = 0; k < 3; ++k) step[k] = eDy[k] << b;
    for (int y = y0; y <= y1; ++y) {
        const double cy = y + 0.5;
        // Per row: the row's part of each edge's double function, which the span bounds, the
        // interior run's ends and the pixel loop all take.
        const std::array<double, 3> rowTerm = {eDdx[0] * (cy - eDy0[0]), eDdx[1] * (cy - eDy0[1]),
                                               eDdx[2] * (cy - eDy0[2])};
        int xa = x0, xb = x1;
        if (traversal == Traversal::spans) {
#pragma GCC unroll 3
            for (std::size_t k = 0; k < 3; ++k) {
                if (xa > xb) break;
                // E ≥ −M  ⇔  ddy·(c_x − x0) ≤ M + ddx·(c_y − y0), with c_x = x + 0.5.
                const double rhs = margin[k] + rowTerm[k];
                if (std::isnan(rhs)) continue;  // an infinite error bound: no restriction
                // min(xb, floorBound(…, x0 − 1, x1)) and max(xa, ceilBound(…, x0, x1 + 1)) with the
                // running bound as the clamp: the same values (x0 ≤ xa ≤ xb ≤ x1 here), one step less.
                if (eDdy[k] > 0) {
                    xb = floorBound(rhs * eInvDdy[k] + eDx0[k] - 0.5, x0 - 1, xb);
                } else if (eDdy[k] < 0) {
                    xa = ceilBound(rhs * eInvDdy[k] + eDx0[k] - 0.5, xa, x1 + 1);
                } else if (rhs < 0) {
                    xb = xa - 1;
                }
            }
        }
        if (xa > xb) continue;  // no centre of the row: nothing below would be done
        const std::int64_t py = (std::int64_t(y) << b) + half;
        // Each edge's fixed-point function at centre x (it steps by −dy·2^b per column, exactly).
        const auto fixedAt = [&](std::size_t k, int x) {
            return eDx[k] * (py - eY0[k]) - eDy[k] * (((std::int64_t(x) << b) + half) - eX0[k]);
        };
        // The surely covered run [ca, cb] of the row (empty: ca > cb), handed to emitInterior.
        // A centre is certain when it passes, for every edge, the fixed-point test and (err > 0)
        // the double test dist > err, the loop's predicate below. Each of these tests is monotone
        // in x along a row: the fixed-point function is exact and linear in x, and the double one
        // is a chain of rounded subtractions and products by constants, each monotone in its
        // argument. So the certain centres of a row form one run, and a run whose two ends are
        // certain is certain throughout. The ends are estimated from the span bounds taken
        // inwards (E ≥ +M, which implies both tests up to rounding) and then checked by the exact
        // predicate; an end that fails is moved inwards a little, and the run is dropped if it
        // still fails (its centres then go through the loop like the others).
        // Rows shorter than kMinRow skip it: finding and checking a run's ends costs about what
        // a few pixels of the loop do (a 131 k-triangle sphere at 512² got slower with every row).
        constexpr int kMinRow = 6;
        int ca = xb + 1, cb = xb;
        if (interiorSpans && !degenerateFixed && xb - xa + 1 >= kMinRow) {
            const auto certainAt = [&](int x) {
                const double cx = x + 0.5;
                for (std::size_t k = 0; k < 3; ++k) {
                    const std::int64_t here = fixedAt(k, x);
                    if (!(here > 0 || (here == 0 && eOwns[k]))) return false;
                    if (eErr[k] > 0 && !((rowTerm[k] - eDdy[k] * (cx - eDx0[k])) * eInvLen[k] > eErr[k]))
                        return false;
                }
                return true;
            };
            int ia = xa, ib = xb;
            for (std::size_t k = 0; k < 3 && ia <= ib; ++k) {
                const double rhs = rowTerm[k] - margin[k];
                if (std::isnan(rhs)) {
                    ib = ia - 1;
                } else if (eDdy[k] > 0) {
                    ib = std::min(ib, floorBound(rhs * eInvDdy[k] + eDx0[k] - 0.5, xa - 1, xb));
                } else if (eDdy[k] < 0) {
                    ia = std::max(ia, ceilBound(rhs * eInvDdy[k] + eDx0[k] - 0.5, xa, xb + 1));
                } else if (rhs < 0) {
                    ib = ia - 1;
                }
            }
            bool okA = ia <= ib && certainAt(ia);
            if (!okA && ia < ib) okA = certainAt(++ia);
            bool okB = okA && (ib == ia || certainAt(ib));
            if (okA && !okB && ia < ib - 1) okB = certainAt(--ib);
            if (okA && okB) {
                ca = ia;
                cb = ib;
            }
        }
        int x = xa;
        while (x <= xb) {
            if (x == ca) {
                InteriorSpan span;
                span.y = y;
                span.xBegin = ca;
                span.xEnd = cb;
                if (snappedPlanes) {
                    span.planes = InteriorSpan::Planes::snapped;
                    span.sx = sx;
                    span.sy = sy;
                    span.sq = sq;
                } else if (haveArea) {
                    span.planes = InteriorSpan::Planes::edges;
                    span.rowTerm = rowTerm;
                    span.ddy = eDdy;
                    span.dx0 = eDx0;
                    span.invArea = invArea;
                } else {
                    span.planes = InteriorSpan::Planes::none;
                }
                emitInterior(span);
                x = cb + 1;
                continue;
            }
            const int end = x < ca ? ca - 1 : xb;
            std::array<std::int64_t, 3> ef{};
            for (std::size_t k = 0; k < 3; ++k) ef[k] = fixedAt(k, x);
            for (; x <= end; ++x) {
                const double cx = x + 0.5;
                const std::array<std::int64_t, 3> at = ef;
                for (std::size_t k = 0; k < 3; ++k) ef[k] -= step[k];
                // First whether the centre is emitted at all (every edge's `m` below), with an exit at the
                // first edge that rules it out: for the smallest triangles (a 524 k-triangle sphere
                // at 512²) most centres the span bounds leave are outside: one in seven is
                // emitted. The same expressions as the classification's, so the same
                // decision; the classification then runs for the emitted centres alone.
                const auto ruledOut = [&](std::size_t k) {
                    if (at[k] > 0 || (at[k] == 0 && eOwns[k])) return false;
                    return !(eErr[k] > 0) || !((rowTerm[k] - eDdy[k] * (cx - eDx0[k])) * eInvLen[k] > -eErr[k]);
                };
                if (ruledOut(0) || ruledOut(1) || ruledOut(2)) continue;
                bool covered = !degenerateFixed, certain = !degenerateFixed;
                bool watertight = !degenerateFixed;
                int uncertainEdges = 0, lastUncertain = -1;
                std::array<double, 3> ed{};
                // All three edges, without an early exit (every one of them passed the test above):
                // the straight-line code is cheaper than the branch per edge. Unrolled, so that
                // ed and the constants stay in registers (-O2 kept them in memory).
#pragma GCC unroll 3
                for (std::size_t k = 0; k < 3; ++k) {
                    const std::int64_t here = at[k];
                    // The side of this edge is meaningful even when the snapped triangle has no area.
                    const bool inside = here > 0 || (here == 0 && eOwns[k]);
                    ed[k] = rowTerm[k] - eDdy[k] * (cx - eDx0[k]);
                    bool c = inside, m = inside;
                    if (eErr[k] > 0) {
                        const double dist = ed[k] * eInvLen[k];
                        c = inside && dist > eErr[k];
                        m = inside || dist > -eErr[k];
                    }
                    covered = covered && inside;
                    certain = certain && c;
                    watertight = watertight && (c || (internal[k] && m));
                    if (!c) {
                        ++uncertainEdges;
                        lastUncertain = int(k);
                    }
                }
                Fragment f;
                f.x = x;
                f.y = y;
                f.covered = covered;
                f.certain = certain;
                f.watertight = watertight && !certain;
                f.sharedEdge = f.watertight && uncertainEdges == 1 ? lastUncertain : -1;
                if (snappedPlanes) {
                    for (std::size_t k = 0; k < 3; ++k) f.lambda[k] = sx[k] * cx + sy[k] * (y + 0.5) + sq[k];
                } else if (haveArea) {
                    f.lambda = {ed[0] * invArea, ed[1] * invArea, ed[2] * invArea};
                } else {
                    f.lambda = {1.0 / 3, 1.0 / 3, 1.0 / 3};
                }
                emit(f);
            }
        }
    }
}

// triangle() without shared edges.
template <class Emit>
void triangle(const std::array<WindowVertex, 3>& v, const Grid& grid, const Window& window, Emit&& emit) {
    triangle(v, grid, window, std::array<bool, 3>{false, false, false}, std::forward<Emit>(emit));
}

// A point of size 1: GL covers the pixel whose centre lies in the unit square around the vertex,
// i.e. pixel (⌊x⌋, ⌊y⌋). Where x or y is within `err` of an integer the neighbour may be it instead.
template <class Emit> void point(const WindowVertex& v, const Window& window, Emit&& emit) {
    // The pixels below lie within one of (⌊x⌋, ⌊y⌋): a point farther than two pixels outside the
    // window touches none of it. Tested first, so that the int conversions stay in range (a point
    // far off-screen can be 1e300 pixels away); a NaN position draws nothing either.
    if (!(v.x >= window.xBegin - 2.0 && v.x < window.xEnd + 2.0 && v.y >= window.yBegin - 2.0 &&
          v.y < window.yEnd + 2.0))
        return;
    const int rx = int(std::floor(v.x)), ry = int(std::floor(v.y));
    auto nearBoundary = [&](double c) {
        const double d = std::abs(c - std::round(c));
        return d <= v.err || d == 0.0;
    };
    const bool ax = nearBoundary(v.x), ay = nearBoundary(v.y);
    const int cx = int(std::round(v.x)), cy = int(std::round(v.y));  // the boundary nearest
    for (int y = ay ? cy - 1 : ry; y <= (ay ? cy : ry); ++y) {
        if (y < window.yBegin || y >= window.yEnd) continue;
        for (int x = ax ? cx - 1 : rx; x <= (ax ? cx : rx); ++x) {
            if (x < window.xBegin || x >= window.xEnd) continue;
            Fragment f;
            f.x = x;
            f.y = y;
            f.covered = x == rx && y == ry;
            f.certain = !ax && !ay;
            f.lambda = {1.0, 0.0, 0.0};
            emit(f);
        }
    }
}

}  // namespace glint::raster
