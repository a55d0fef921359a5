// Hard cases of rasterization and interpolation (raster.h, render.h): slivers, pixel centres on an
// edge, a vertex at w ≈ 0 whose window position is ~1e8 pixels away, and perspective-correct
// interpolation across w from 1e-3 to 1e3. The rasterizer decides in double and int64 (double
// column only); the renderer's colours are float (float column only).
#include "stability_support.h"

#include "../render_helpers.h"
#include "glint/reference/raster.h"
#include "glint/reference/render.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

namespace glint::stability {
namespace {

using raster::Fragment;
using raster::WindowVertex;

constexpr raster::Grid kGrid{8, FillConvention::topLeft};

std::vector<Fragment> fragmentsOf(const std::array<WindowVertex, 3>& v, int width, int height) {
    std::vector<Fragment> out;
    raster::triangle(v, kGrid, raster::Window{width, height, 0, height}, [&](const Fragment& f) { out.push_back(f); });
    return out;
}

// Twice the signed area of (a, b, p) in long double: exact for the double inputs used here (their
// products fit a 64-bit significand only approximately, but the sign is what is used, far from 0).
long double orient(long double ax, long double ay, long double bx, long double by, long double px, long double py) {
    return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
}

// Slivers: triangles of area 1e-3 … 1e-9 pixel² (height h = 2e-4 … 2e-10 over a base of 7.5 px),
// off the subpixel grid so that the snapped triangle is degenerate. Every emitted fragment must
// have finite barycentrics summing to 1 up to rounding, which for λ_k = ed_k/A is
// 4ε_double·Σ|ed_k|/|A| (the edge functions are each off by ~2ε of their terms, A by 2ε); no
// fragment may be covered by the reference when the snapped triangle has no area (GL draws none).
// Oracle: Σλ = 1 exactly. Error: max |Σλ − 1| over fragments, in units of its bound.
Measure sliver() {
    double worstRatio = 0;
    int fragments = 0;
    for (double h : {2e-4, 2e-6, 2e-8, 2e-10}) {
        // err 0.3 px (a transformed vertex's bound): the fragments within it are emitted as
        // "maybe", which is what exercises the barycentrics of a near-zero area.
        const std::array<WindowVertex, 3> v{{{0.3, 2.3, 0.3}, {7.8, 2.3, 0.3}, {7.8, 2.3 + h, 0.3}}};
        const long double area = 7.5L * h;
        for (const Fragment& f : fragmentsOf(v, 8, 4)) {
            const double sum = f.lambda[0] + f.lambda[1] + f.lambda[2];
            const double magnitude = (std::abs(f.lambda[0]) + std::abs(f.lambda[1]) + std::abs(f.lambda[2]));
            const double bound = 4 * eps<double> * magnitude + 4 * eps<double>;
            CAPTURE(h, f.x, f.y, f.lambda[0], f.lambda[1], f.lambda[2], double(area));
            CHECK(std::isfinite(sum));
            CHECK_FALSE(f.covered);
            ++fragments;
            worstRatio = std::max(worstRatio, std::abs(sum - 1) / bound);
        }
    }
    CHECK(fragments > 0);
    return {worstRatio, 1.0};
}

TEST_CASE("stability.raster.sliver_triangle", "[stability]") {
    record("stability.raster.sliver_triangle", std::nullopt, sliver());
}

// A fan of 256 triangles round (16.3, 15.7), radius 12: the rim triangles are slivers 0.29 px wide.
// Watertightness: every pixel centre strictly inside the (snapped) 256-gon is covered by exactly
// one triangle, every centre strictly outside by none — the fill convention decides shared edges.
// Oracle: point-in-convex-polygon on the snapped vertices in long double (centres within 1e-9 of
// the rim are skipped: there either answer is legal). Error: the number of wrong pixels; bound 0.
Measure sliverFan() {
    constexpr int n = 256, size = 32;
    const double cx = 16.3, cy = 15.7, r = 12;
    std::vector<WindowVertex> rim;
    for (int i = 0; i < n; ++i) {
        const double a = 2 * std::numbers::pi * i / n;
        rim.push_back({cx + r * std::cos(a), cy + r * std::sin(a), 0});
    }
    std::vector<int> count(size * size, 0);
    for (int i = 0; i < n; ++i) {
        const std::array<WindowVertex, 3> v{{{cx, cy, 0}, rim[std::size_t(i)], rim[std::size_t((i + 1) % n)]}};
        for (const Fragment& f : fragmentsOf(v, size, size))
            if (f.covered) ++count[std::size_t(f.y * size + f.x)];
    }
    const auto snapped = [](double c) { return static_cast<long double>(raster::snap(c, kGrid.subpixelBits)) / 256.0L; };
    int wrong = 0;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            long double minSide = std::numeric_limits<long double>::max();
            for (int i = 0; i < n; ++i) {
                const WindowVertex& a = rim[std::size_t(i)];
                const WindowVertex& b = rim[std::size_t((i + 1) % n)];
                const long double ax = snapped(a.x), ay = snapped(a.y), bx = snapped(b.x), by = snapped(b.y);
                const long double len = std::hypot(bx - ax, by - ay);
                minSide = std::min(minSide, orient(ax, ay, bx, by, x + 0.5L, y + 0.5L) / len);
            }
            if (std::abs(minSide) < 1e-9L) continue;
            const int expected = minSide > 0 ? 1 : 0;
            if (count[std::size_t(y * size + x)] != expected) {
                ++wrong;
                UNSCOPED_INFO("pixel (" << x << ", " << y << ") covered " << count[std::size_t(y * size + x)] << " times");
            }
        }
    return {double(wrong), 0.0};
}

TEST_CASE("stability.raster.sliver_fan_watertight", "[stability]") {
    record("stability.raster.sliver_fan_watertight", std::nullopt, sliverFan());
}

// Pixel centres exactly on an edge: the square [0,4]² split along x + y = 4 into (0,0),(4,0),(0,4)
// and (4,0),(4,4),(0,4). Centres (0.5,3.5), (1.5,2.5), (2.5,1.5), (3.5,0.5) lie on the diagonal.
// Oracle: each is covered by exactly one of the two triangles, and the first triangle's
// barycentrics there are exactly (0, x/4, y/4) (edge functions of small binary fractions are exact
// in double). Error: max |λ − exact| plus the number of centres not covered exactly once; bound 0.
Measure onEdge() {
    const std::array<WindowVertex, 3> t1{{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}};
    const std::array<WindowVertex, 3> t2{{{4, 0, 0}, {4, 4, 0}, {0, 4, 0}}};
    std::vector<int> count(16, 0);
    double err = 0;
    for (const Fragment& f : fragmentsOf(t1, 4, 4)) {
        if (f.covered) ++count[std::size_t(f.y * 4 + f.x)];
        const double px = f.x + 0.5, py = f.y + 0.5;
        if (px + py == 4) {
            err = std::max({err, std::abs(f.lambda[0]), std::abs(f.lambda[1] - px / 4), std::abs(f.lambda[2] - py / 4)});
        }
    }
    for (const Fragment& f : fragmentsOf(t2, 4, 4))
        if (f.covered) ++count[std::size_t(f.y * 4 + f.x)];
    for (int c : count) err += std::abs(c - 1);
    return {err, 0.0};
}

TEST_CASE("stability.raster.barycentric_on_edge", "[stability]") {
    record("stability.raster.barycentric_on_edge", std::nullopt, onEdge());
}

// A frustum camera (l, r, b, t = ±n, so x_ndc = x/−z), 32×32, no lighting; the colours are the
// vertex colours. `vertices` in eye space.
SceneDesc frustumScene(double n, double f, std::vector<glm::dvec3> vertices, Interpolation) {
    SceneDesc s = test::windowScene(32, 32);
    s.camera.projection = Camera::Projection::frustum;
    s.camera.params = {-n, n, -n, n, n, f};
    ObjectDesc o = test::object(Primitive::triangles, std::move(vertices),
                                {Color(1, 0, 0, 1), Color(0, 1, 0, 1), Color(0, 0, 1, 1)});
    s.objects.push_back(o);
    return s;
}

// The window position of an eye-space point under frustumScene's camera, in long double.
glm::dvec2 windowOf(long double x, long double y, long double z) {
    return glm::dvec2(double((x / -z + 1) * 16), double((y / -z + 1) * 16));
}

// A vertex at z = −1e-9 (w = 1e-9) whose window y is 3e8·16 pixels away (and at w = 1e-30, 5e30
// pixels: past int and int64, so any cast of it before clipping would be undefined), the other
// two at z = −1;
// near plane 0.1. GL clips at the near plane first, so the huge coordinates never reach the
// rasterizer. Oracle: the triangle clipped against z ≤ −0.1 in long double, projected, and each
// pixel centre tested against it (centres within 1e-6 px of the outline skipped).
struct NearZeroW {
    int wrong = 0;           // the reference's own decision (covered or not) against the oracle, or non-finite
    int ambiguousFar = 0;    // pixels more than 1 px outside the outline that the reference calls ambiguous
};

NearZeroW nearZeroW(double wTiny) {
    using V = Vec3<long double>;
    const std::vector<V> tri{{-0.5L, -0.5L, -1}, {0.5L, -0.5L, -1}, {0, 0.3L, -static_cast<long double>(wTiny)}};
    const SceneDesc s = frustumScene(0.1, 10, {{-0.5, -0.5, -1}, {0.5, -0.5, -1}, {0, 0.3, -wTiny}}, Interpolation::perspective);
    const RefImage img = render(s, Policy{});
    // Sutherland–Hodgman against z ≤ −0.1.
    std::vector<V> poly;
    for (std::size_t i = 0; i < 3; ++i) {
        const V a = tri[i], b = tri[(i + 1) % 3];
        const long double da = -0.1L - a.z, db = -0.1L - b.z;  // ≥ 0 inside
        if (da >= 0) poly.push_back(a);
        if ((da >= 0) != (db >= 0)) poly.push_back(a + (b - a) * (da / (da - db)));
    }
    std::vector<glm::dvec2> w;
    for (const V& p : poly) w.push_back(windowOf(p.x, p.y, p.z));
    NearZeroW out;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            const glm::vec4 c = img.color.at(x, y);
            if (!std::isfinite(c.r + c.g + c.b + c.a)) { ++out.wrong; continue; }
            long double minSide = std::numeric_limits<long double>::max();
            for (std::size_t i = 0; i < w.size(); ++i) {
                const glm::dvec2 a = w[i], b = w[(i + 1) % w.size()];
                const long double len = std::hypot(b.x - a.x, b.y - a.y);
                minSide = std::min(minSide, orient(a.x, a.y, b.x, b.y, x + 0.5L, y + 0.5L) / len);
            }
            const Coverage cov = img.coverage[test::index(img, x, y)];
            if (minSide < -1 && cov == Coverage::ambiguous) ++out.ambiguousFar;
            if (std::abs(minSide) < 1e-6L) continue;
            const bool covered = c != glm::vec4(0, 0, 0, 1);
            if (covered != (minSide > 0)) {
                ++out.wrong;
                UNSCOPED_INFO("pixel (" << x << ", " << y << "): inside margin " << double(minSide) << ", colour "
                              << c.r << " " << c.g << " " << c.b);
            }
        }
    return out;
}

// Error: pixels whose reference colour disagrees with the oracle's coverage, plus non-finite ones;
// bound 0.
TEST_CASE("stability.raster.near_zero_w", "[stability]") {
    int wrong = 0;
    for (double w : {1e-9, 1e-30}) {
        const NearZeroW r = nearZeroW(w);
        std::cout << "  w = " << w << ": " << r.wrong << " wrong pixels, " << r.ambiguousFar
                  << " pixels more than 1 px outside marked ambiguous\n";
        wrong += r.wrong;
    }
    record("stability.raster.near_zero_w", Measure{double(wrong), 0.0}, std::nullopt);
}

// The same scene's tolerance: no pixel more than 1 px outside the clipped outline may be left to
// GL's choice (the vertices the clipper creates lie on the near plane, w = 0.1, where float clip
// coordinates are good to ~1e-6 px). The clipper once gave a created vertex its parents' window
// error, and the parent at w = 1e-9 has one of order ε·16/w ≈ 2e3 px, so the whole image was
// "ambiguous" and any GL output there was accepted; it now propagates the parents' clip-space
// errors through t (assembly.cpp: clipPolygon).
TEST_CASE("stability.raster.near_zero_w_tolerance", "[stability]") {
    for (double w : {1e-9, 1e-30}) {
        const NearZeroW r = nearZeroW(w);
        INFO("w = " << w << ": " << r.ambiguousFar << " pixels more than 1 px outside the outline are ambiguous");
        CHECK(r.ambiguousFar == 0);
    }
}

// Perspective-correct colour across w = 1e-3 … 1e3: A = 1e-3·(−0.5, −0.5, −1), B = 1e3·(0.5, −0.5,
// −1), C = (0, 0.5, −1), near 1e-3, far 2e3, colours red, green, blue. Oracle: for each interior
// pixel, the eye ray through its centre, (x_ndc, y_ndc, −1)·t, meets the triangle's plane at a
// point whose 3D barycentrics are the colour (§3.5.1 eq. 3.6 is exactly this), in long double.
// Bound: the clip-space barycentrics are formed in double (relative error ~10ε_double, amplified
// by at most the w ratio 1e6: ~1e-9), then rounded to float: ε_float/2 per channel; 2ε_float.
// Screen-linear interpolation (softpipe's Interpolation::linear, the naive formula) is shown to
// miss by far more.
double perspectiveError(Interpolation interpolation) {
    using V = Vec3<long double>;
    const V a(-0.5e-3L, -0.5e-3L, -1e-3L), b(0.5e3L, -0.5e3L, -1e3L), c(0, 0.5L, -1);
    SceneDesc s = frustumScene(1e-3, 2e3, {{-0.5e-3, -0.5e-3, -1e-3}, {0.5e3, -0.5e3, -1e3}, {0, 0.5, -1}}, interpolation);
    Policy p;
    p.colorInterpolation = interpolation;
    const RefImage img = render(s, p);
    const V nrm = glm::cross(b - a, c - a);
    double worst = 0;
    int interior = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            if (img.coverage[test::index(img, x, y)] != Coverage::interior) continue;
            const glm::vec4 got = img.color.at(x, y);
            if (got == glm::vec4(0, 0, 0, 1)) continue;  // background interior pixel
            ++interior;
            const V dir((x + 0.5L) / 16 - 1, (y + 0.5L) / 16 - 1, -1);
            const long double t = glm::dot(nrm, a) / glm::dot(nrm, dir);
            const V q = t * dir;
            // Barycentrics of q by sub-triangle areas (signed, along the plane normal).
            const long double area = glm::dot(nrm, nrm);
            const long double la = glm::dot(nrm, glm::cross(b - q, c - q)) / area;
            const long double lb = glm::dot(nrm, glm::cross(c - q, a - q)) / area;
            const long double lc = 1 - la - lb;
            worst = std::max({worst, double(std::abs(got.r - la)), double(std::abs(got.g - lb)),
                              double(std::abs(got.b - lc))});
        }
    CHECK(interior > 50);
    return worst;
}

TEST_CASE("stability.raster.perspective_w_range", "[stability]") {
    const double correct = perspectiveError(Interpolation::perspective);
    const double linear = perspectiveError(Interpolation::linear);
    std::cout << "  screen-linear interpolation error " << linear << "\n";
    CHECK(linear > 2 * eps<float>);
    record("stability.raster.perspective_w_range", Measure{correct, 2 * eps<float>}, std::nullopt);
}

}  // namespace
}  // namespace glint::stability
