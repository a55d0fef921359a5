// The tolerance model's softpipe plane rounding (fragment.cpp: planeError; texture.h:
// softpipeGradientError) against an emulation of softpipe's own float arithmetic, operation by
// operation as Mesa 22.3.6 writes it: sp_setup.c (setup_sort_vertices, tri_linear_coeff) and
// tgsi_exec.c (eval_linear_coef). The truth is the exact plane through the same float vertices,
// in double, at each covered pixel centre.
#include "pipeline/pipeline.h"
#include "pipeline/texture.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

namespace {

using glint::pipeline::RasterPrimitive;

struct Vertex {
    float x, y, v;
};

// The largest |emulated − exact| over the pixel centres inside the triangle.
// `withoutOffsets`: the negative control, a plane evaluated at the quad's corner for all four pixels.
double softpipeLinearError(const std::array<Vertex, 3>& in, bool withoutOffsets = false) {
    std::array<Vertex, 3> s = in;  // setup_sort_vertices: by y
    std::sort(s.begin(), s.end(), [](const Vertex& a, const Vertex& b) { return a.y < b.y; });
    const Vertex &vmin = s[0], &vmid = s[1], &vmax = s[2];
    const float ebotDx = vmid.x - vmin.x, ebotDy = vmid.y - vmin.y;
    const float emajDx = vmax.x - vmin.x, emajDy = vmax.y - vmin.y;
    const float area = emajDx * ebotDy - ebotDx * emajDy;
    const float oneOverArea = 1.0f / area;
    const float botda = vmid.v - vmin.v, majda = vmax.v - vmin.v;
    const float a = ebotDy * majda - botda * emajDy;
    const float b = emajDx * botda - majda * ebotDx;
    const float dadx = a * oneOverArea, dady = b * oneOverArea;
    const float a0 = vmin.v - (dadx * (vmin.x - 0.5f) + dady * (vmin.y - 0.5f));
    // The exact plane through the float vertices.
    const double x1 = double(in[1].x) - in[0].x, y1 = double(in[1].y) - in[0].y;
    const double x2 = double(in[2].x) - in[0].x, y2 = double(in[2].y) - in[0].y;
    const double det = x1 * y2 - x2 * y1;
    const double f1 = double(in[1].v) - in[0].v, f2 = double(in[2].v) - in[0].v;
    const double gx = (f1 * y2 - f2 * y1) / det, gy = (x1 * f2 - x2 * f1) / det;
    double worst = 0;
    const int xLo = int(std::floor(std::min({in[0].x, in[1].x, in[2].x}))),
              xHi = int(std::ceil(std::max({in[0].x, in[1].x, in[2].x})));
    const int yLo = int(std::floor(std::min({in[0].y, in[1].y, in[2].y}))),
              yHi = int(std::ceil(std::max({in[0].y, in[1].y, in[2].y})));
    for (int py = yLo; py <= yHi; ++py)
        for (int px = xLo; px <= xHi; ++px) {
            const double cx = px + 0.5, cy = py + 0.5;
            const double l1 = ((cx - in[0].x) * y2 - x2 * (cy - in[0].y)) / det;
            const double l2 = (x1 * (cy - in[0].y) - (cx - in[0].x) * y1) / det;
            if (l1 < 0 || l2 < 0 || l1 + l2 > 1) continue;
            // eval_linear_coef: the quad's corner, then + dadx, + dady.
            const float qx = float(px & ~1), qy = float(py & ~1);
            float value = a0 + dadx * qx + dady * qy;
            if ((px & 1) && !withoutOffsets) value = value + dadx;
            if ((py & 1) && !withoutOffsets) value = value + dady;
            const double exact = in[0].v + gx * (cx - in[0].x) + gy * (cy - in[0].y);
            worst = std::max(worst, std::abs(double(value) - exact));
        }
    return worst;
}

}  // namespace

TEST_CASE("reference.interpolation.softpipe_plane_rounding_within_its_derived_bound", "[reference]") {
    // Triangles of 2 to 60 px anywhere in a 1024-px window (a0 at the window origin is then up to
    // 2·1024·|∂f/∂x| in magnitude), colours in [0, 1]: the catalogue's range.
    std::mt19937 rng(14);
    std::uniform_real_distribution<float> pos(0.0f, 1024.0f), size(2.0f, 60.0f), unit(0.0f, 1.0f), turn(-1.0f, 1.0f);
    constexpr double u = 0x1p-24;
    constexpr int kHeight = 1024;
    double worstOfBound = 0, worstOfLlvmpipeBudget = 0;
    int caughtWithoutOffsets = 0, tested = 0;
    for (int n = 0; n < 3000; ++n) {
        const float cx = pos(rng), cy = pos(rng), r = size(rng);
        std::array<Vertex, 3> v{};
        for (Vertex& p : v) p = {cx + r * turn(rng), cy + r * turn(rng), unit(rng)};
        RasterPrimitive prim;
        double X = 0, Y = 0, fMax = 0;
        for (std::size_t i = 0; i < 3; ++i) {
            prim.window[i] = {double(v[i].x), double(v[i].y), 0.0};
            X = std::max(X, std::abs(double(v[i].x)) + 1);
            Y = std::max(Y, std::max(std::abs(double(v[i].y)), std::abs(kHeight - double(v[i].y))) + 1);
            fMax = std::max(fMax, double(v[i].v));
        }
        const double x1 = double(v[1].x) - v[0].x, y1 = double(v[1].y) - v[0].y;
        const double x2 = double(v[2].x) - v[0].x, y2 = double(v[2].y) - v[0].y;
        const double det = x1 * y2 - x2 * y1;
        if (std::abs(det) < 1.0) continue;  // under half a pixel of area: hardly a pixel to test
        ++tested;
        const double f1 = double(v[1].v) - v[0].v, f2 = double(v[2].v) - v[0].v;
        const double gx = std::abs(f1 * y2 - f2 * y1) / std::abs(det), gy = std::abs(x1 * f2 - x2 * f1) / std::abs(det);
        const double magnitude = fMax + 2 * (gx * X + gy * Y);  // fragment.cpp: planeMagnitude
        const double bound = u * (8 * magnitude + glint::pipeline::softpipeGradientError(
                                                      prim, {double(v[0].v), double(v[1].v), double(v[2].v)}));
        const double error = softpipeLinearError(v);
        INFO("triangle " << n << ": (" << v[0].x << ", " << v[0].y << ") (" << v[1].x << ", " << v[1].y << ") ("
                         << v[2].x << ", " << v[2].y << "), error " << error << ", bound " << bound);
        CHECK(error <= bound);
        worstOfBound = std::max(worstOfBound, error / bound);
        worstOfLlvmpipeBudget = std::max(worstOfLlvmpipeBudget, error / (3 * u * magnitude));
        if (softpipeLinearError(v, true) > bound) ++caughtWithoutOffsets;
    }
    // Printed: how much of the bound the worst triangle used, and of llvmpipe's 3·2^-24·P (the
    // emulated linear case stays inside both: the bound takes every rounding at its worst sign).
    WARN("softpipe emulation over " << tested << " triangles: worst error / derived bound " << worstOfBound
                                    << ", / llvmpipe's 3·2^-24·P " << worstOfLlvmpipeBudget);
    // The negative control: a plane evaluated without the quad's pixel offsets (one pixel's
    // gradient off) breaks the bound on almost every triangle.
    CHECK(caughtWithoutOffsets > tested / 2);
}
