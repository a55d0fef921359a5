// The tolerance model's softpipe plane rounding (fragment.cpp: planeError; texture.h:
// softpipePlaneRounding, softpipeGradientError) against an emulation of softpipe's own float
// arithmetic, operation by operation as Mesa 22.3.6 writes it: sp_setup.c (setup_sort_vertices,
// tri_linear_coeff, tri_persp_coeff), sp_fs_exec.c (setup_pos_vector, the quad's 1/w) and
// tgsi_exec.c (eval_linear_coef, eval_perspective_coef). The truth is the exact plane (or the exact
// perspective-correct interpolation) through the same float vertices, in double, at each covered
// pixel centre. softpipe's window y runs either way up against GL's (policy.h: WindowRows): each
// triangle is checked against the bound taken as GL's y, softpipe's rows bottom-up, and as the
// other way up, softpipe's rows top-down; the bound for the wrong way is a negative control.
#include "pipeline/pipeline.h"
#include "pipeline/texture.h"
#include "softpipe_emulation.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>

namespace {

using glint::pipeline::RasterPrimitive;

constexpr double kU = 0x1p-24;
constexpr int kHeight = 1024;
constexpr int kSubpixelBits = 4;  // softpipe's

// A vertex in softpipe's own window coordinates: v the attribute, q = 1/w (1: no perspective).
struct Vertex {
    float x, y, v, q;
};

// What the emulation changes for a negative control.
enum class Control {
    none,
    withoutOffsets,  // a quad's four pixels all take its corner's value
    noPixelOffset,   // a0 at the window origin without the half-pixel offset (pixel_offset = 0)
};

// The largest |emulated − exact| over the pixel centres inside the triangle; −1 when none is.
// `perW`, perspective-correct: the largest (|emulated − exact| − 3u·max|v|)·(1/w) at a pixel, its
// error beyond the division's scaled to w = 1 (the bound at a pixel of w is w times the planes'
// part, fragment.cpp: gouraudSensitivityAt).
double softpipeError(const std::array<Vertex, 3>& in, bool perspective, Control control = Control::none,
                     double* perW = nullptr) {
    const glint::test::SoftpipeSetup setup({glint::test::SoftpipeVertex{in[0].x, in[0].y}, {in[1].x, in[1].y},
                                            {in[2].x, in[2].y}});
    const float offset = control == Control::noPixelOffset ? 0.0f : 0.5f;
    // tri_persp_coeff premultiplies by 1/w, then is tri_linear_coeff.
    const glint::test::SoftpipePlane c =
        perspective ? setup.plane({in[0].v * in[0].q, in[1].v * in[1].q, in[2].v * in[2].q}, offset)
                    : setup.plane({in[0].v, in[1].v, in[2].v}, offset);
    const glint::test::SoftpipePlane w = setup.plane({in[0].q, in[1].q, in[2].q}, offset);
    // The exact interpolation through the float vertices.
    const double x1 = double(in[1].x) - in[0].x, y1 = double(in[1].y) - in[0].y;
    const double x2 = double(in[2].x) - in[0].x, y2 = double(in[2].y) - in[0].y;
    const double det = x1 * y2 - x2 * y1;
    double worst = -1;
    const double vMax = std::max({std::abs(in[0].v), std::abs(in[1].v), std::abs(in[2].v)});
    if (perW) *perW = -1;
    const int xLo = int(std::floor(std::min({in[0].x, in[1].x, in[2].x}))),
              xHi = int(std::ceil(std::max({in[0].x, in[1].x, in[2].x})));
    const int yLo = int(std::floor(std::min({in[0].y, in[1].y, in[2].y}))),
              yHi = int(std::ceil(std::max({in[0].y, in[1].y, in[2].y})));
    for (int py = yLo; py <= yHi; ++py)
        for (int px = xLo; px <= xHi; ++px) {
            const double cx = px + 0.5, cy = py + 0.5;
            const double l1 = ((cx - in[0].x) * y2 - x2 * (cy - in[0].y)) / det;
            const double l2 = (x1 * (cy - in[0].y) - (cx - in[0].x) * y1) / det;
            const double l0 = 1 - l1 - l2;
            if (l1 < 0 || l2 < 0 || l0 < 0) continue;
            const bool offsets = control != Control::withoutOffsets;
            const float value =
                perspective ? c.at(px, py, offsets) / w.at(px, py, offsets) : c.at(px, py, offsets);
            const double qs = l0 * in[0].q + l1 * in[1].q + l2 * in[2].q;
            const double exact = perspective ? (l0 * double(in[0].v) * in[0].q + l1 * double(in[1].v) * in[1].q +
                                                l2 * double(in[2].v) * in[2].q) / qs
                                             : l0 * in[0].v + l1 * in[1].v + l2 * in[2].v;
            worst = std::max(worst, std::abs(double(value) - exact));
            if (perW) *perW = std::max(*perW, (std::abs(double(value) - exact) - 3 * kU * vMax) * qs);
        }
    return worst;
}

// The bound, as fragment.cpp's attributeMagnitude combines planeError: linear, the plane of v;
// perspective-correct, w_max·(R(v/w) + max|v|·R(1/w)) + 3u·max|v| (the division and the float
// 1/w_i). Its vertices are softpipe's, taken as GL's window y (`flipped` false: softpipe's rows
// bottom-up) or the other way up (its rows top-down, y_GL = H − y); `wrongWay` takes its rows the
// other way than they run.
double derivedBound(const std::array<Vertex, 3>& v, bool perspective, bool flipped, bool wrongWay = false,
                    bool atUnitW = false) {
    using glint::WindowRows;
    const WindowRows rows = flipped != wrongWay ? WindowRows::topDown : WindowRows::bottomUp;
    RasterPrimitive prim;
    std::array<double, 3> f{}, fq{}, q{};
    double fMax = 0, qMin = 1e300;
    for (std::size_t i = 0; i < 3; ++i) {
        prim.window[i] = {double(v[i].x), flipped ? kHeight - double(v[i].y) : double(v[i].y), 0.0};
        f[i] = v[i].v;
        q[i] = v[i].q;
        fq[i] = double(v[i].v) * v[i].q;
        fMax = std::max(fMax, std::abs(f[i]));
        qMin = std::min(qMin, q[i]);
    }
    using glint::pipeline::softpipePlaneRounding;
    if (!perspective) return kU * softpipePlaneRounding(prim, f, kHeight, kSubpixelBits, false, rows);
    const double planes = softpipePlaneRounding(prim, fq, kHeight, kSubpixelBits, true, rows) +
                          fMax * softpipePlaneRounding(prim, q, kHeight, kSubpixelBits, false, rows);
    // At unit w, the planes' part only (what the bound at a pixel of w multiplies by w).
    if (atUnitW) return kU * planes;
    return kU * (planes / qMin + 3 * fMax);
}

struct Tally {
    int tested = 0, caughtWithoutOffsets = 0, caughtNoPixelOffset = 0, caughtWrongWay = 0;
    double worstOfBound = 0, worstPerWOfBound = 0;
};

void check(const std::array<Vertex, 3>& v, bool perspective, Tally& tally) {
    double perW = -1;
    const double error = softpipeError(v, perspective, Control::none, &perW);
    if (error < 0) return;  // no pixel centre inside
    ++tally.tested;
    const double asGL = derivedBound(v, perspective, false), flipped = derivedBound(v, perspective, true);
    INFO("(" << v[0].x << ", " << v[0].y << ") (" << v[1].x << ", " << v[1].y << ") (" << v[2].x << ", " << v[2].y
             << "), values " << v[0].v << " " << v[1].v << " " << v[2].v << ", 1/w " << v[0].q << " " << v[1].q << " "
             << v[2].q << ": error " << error << ", bound " << asGL << " as GL's y, " << flipped << " flipped");
    CHECK(error <= asGL);
    CHECK(error <= flipped);
    const double bound = std::min(asGL, flipped);
    if (error > std::min(derivedBound(v, perspective, false, true), derivedBound(v, perspective, true, true)))
        ++tally.caughtWrongWay;
    if (perspective) {
        // Pixel by pixel, at each one's own w (the bound a perspective Gouraud fragment takes).
        const double unitW = std::min(derivedBound(v, true, false, false, true), derivedBound(v, true, true, false, true));
        CHECK(perW <= derivedBound(v, true, false, false, true));
        CHECK(perW <= derivedBound(v, true, true, false, true));
        if (unitW > 0) tally.worstPerWOfBound = std::max(tally.worstPerWOfBound, perW / unitW);
    }
    tally.worstOfBound = std::max(tally.worstOfBound, error / bound);
    if (softpipeError(v, perspective, Control::withoutOffsets) > bound) ++tally.caughtWithoutOffsets;
    if (softpipeError(v, perspective, Control::noPixelOffset) > bound) ++tally.caughtNoPixelOffset;
}

}  // namespace

TEST_CASE("reference.interpolation.softpipe_plane_rounding_within_its_derived_bound", "[reference]") {
    // Triangles of 2 to 60 px anywhere in a 1024-px window (a0 at the window origin is then up to
    // 2·1024·|∂f/∂x| in magnitude), colours in [0, 1]: the catalogue's range; linear and
    // perspective-correct (w from 1 to 20).
    std::mt19937 rng(14);
    std::uniform_real_distribution<float> pos(0.0f, 1024.0f), size(2.0f, 60.0f), unit(0.0f, 1.0f), turn(-1.0f, 1.0f),
        invW(0.05f, 1.0f);
    for (const bool perspective : {false, true}) {
        Tally tally;
        for (int n = 0; n < 3000; ++n) {
            const float cx = pos(rng), cy = pos(rng), r = size(rng);
            std::array<Vertex, 3> v{};
            for (Vertex& p : v) p = {cx + r * turn(rng), cy + r * turn(rng), unit(rng), perspective ? invW(rng) : 1.0f};
            check(v, perspective, tally);
        }
        WARN("softpipe emulation, " << (perspective ? "perspective-correct" : "linear") << ", over " << tally.tested
                                    << " triangles: worst error / derived bound " << tally.worstOfBound
                                    << "; the wrong way up broken by " << tally.caughtWrongWay
                                    << "; per pixel at its own w, worst " << tally.worstPerWOfBound);
        // The negative control: a plane evaluated without the quad's pixel offsets (one pixel's
        // gradient off) breaks the bound on almost every triangle.
        CHECK(tally.caughtWithoutOffsets > tally.tested / 2);
        // Which way the rows run matters: the bound taken the wrong way up breaks on some
        // triangles (measured: 101 of 2 948 linear, 26 of 2 950 perspective-correct).
        CHECK(tally.caughtWrongWay > 0);
        // Sharp, not only sound: some triangle's error reaches a quarter of its bound, and under
        // perspective so does some pixel's at its own w (measured 0.39).
        CHECK(tally.worstOfBound > 0.25);
        if (perspective) CHECK(tally.worstPerWOfBound > 0.25);
    }
}

TEST_CASE("reference.interpolation.softpipe_plane_rounding_on_slivers", "[reference]") {
    // Slivers 10 to 60 px long and 0.002 to 0.8 px high at any angle, the apex anywhere along the
    // base (obtuse ones have κ ≫ 1), and hard/slivers' own shape (a vertical edge); the colour
    // varies along the sliver or across it. Softpipe's vmin is the lowest vertex, and the bound
    // charges the gradients' error from there (or from the highest, y the other way up) only.
    std::mt19937 rng(1414);
    std::uniform_real_distribution<float> pos(64.0f, 960.0f), length(10.0f, 60.0f), unit(0.0f, 1.0f),
        angle(0.0f, float(2 * std::numbers::pi)), invW(0.05f, 1.0f);
    std::uniform_real_distribution<double> logHeight(std::log(0.002), std::log(0.8));
    for (const bool perspective : {false, true}) {
        Tally tally;
        for (int n = 0; n < 20000 && tally.tested < 3000; ++n) {
            const float ax = pos(rng), ay = pos(rng), len = length(rng), h = float(std::exp(logHeight(rng)));
            const bool vertical = n % 4 == 0;
            const float th = vertical ? 0.0f : angle(rng), t = vertical ? 0.0f : unit(rng);
            const float dx = std::cos(th), dy = std::sin(th);
            std::array<Vertex, 3> v{};
            const float q = perspective ? invW(rng) : 1.0f;
            v[0] = {ax, ay, unit(rng), q};
            v[1] = {ax + len * dx, ay + len * dy, unit(rng), perspective ? invW(rng) : 1.0f};
            v[2] = vertical ? Vertex{ax, ay + h, v[0].v, q}
                            : Vertex{ax + t * len * dx - h * dy, ay + t * len * dy + h * dx, unit(rng),
                                     perspective ? invW(rng) : 1.0f};
            if (vertical) v[1].y = ay + h / 2;
            check(v, perspective, tally);
        }
        WARN("softpipe emulation on slivers, " << (perspective ? "perspective-correct" : "linear") << ", over "
                                               << tally.tested << ": worst error / derived bound "
                                               << tally.worstOfBound << "; the wrong way up broken by "
                                               << tally.caughtWrongWay);
        CHECK(tally.tested >= 1000);
        // The negative controls: the quad's offsets left out, and a0 without the half-pixel
        // offset (the plane half a pixel off), each break the bound on most slivers.
        CHECK(tally.caughtWithoutOffsets > tally.tested / 2);
        CHECK(tally.caughtNoPixelOffset > tally.tested / 2);
        // The wrong way up (measured: 31 of 3 000 linear, 6 of 3 000 perspective-correct).
        CHECK(tally.caughtWrongWay > 0);
        // Sharp, not only sound: some sliver's error reaches a quarter of its bound.
        CHECK(tally.worstOfBound > 0.25);
    }
}
