// Rasterization rules: watertight tiling, the fill convention, near-plane clipping, ambiguity.
#include "glint/reference/raster.h"

#include "render_helpers.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <utility>
#include <vector>

using namespace glint;

namespace {

constexpr int kSize = 32;

// Counts, per pixel, how many of the triangles the reference itself covers it with.
std::vector<int> hits(const std::vector<std::array<raster::WindowVertex, 3>>& tris, FillConvention fill) {
    std::vector<int> count(kSize * kSize, 0);
    const raster::Grid grid{8, fill};
    const raster::Window window{kSize, kSize, 0, kSize};
    for (const auto& t : tris)
        raster::triangle(t, grid, window, [&](const raster::Fragment& f) {
            if (f.covered) ++count[std::size_t(f.y * kSize + f.x)];
        });
    return count;
}

void requireEachPixelOnce(const std::vector<int>& count) {
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            INFO("pixel " << x << "," << y);
            REQUIRE(count[std::size_t(y * kSize + x)] == 1);
        }
}

}  // namespace

TEST_CASE("reference.raster.fan_tiles_viewport_once", "[unit]") {
    // A fan around an interior centre whose rim runs along the viewport's border; the centre and
    // several rim vertices sit exactly on pixel centres, so shared edges pass through centres.
    const raster::WindowVertex c{13.5, 17.5, 0};
    const std::vector<raster::WindowVertex> rim = {
        {0, 0, 0},  {9.5, 0, 0},  {32, 0, 0},    {32, 11.5, 0}, {32, 32, 0},
        {20.25, 32, 0}, {0, 32, 0}, {0, 17.5, 0}, {0, 0, 0}};
    std::vector<std::array<raster::WindowVertex, 3>> tris;
    for (std::size_t i = 0; i + 1 < rim.size(); ++i) tris.push_back({c, rim[i], rim[i + 1]});
    for (FillConvention fill : {FillConvention::topLeft, FillConvention::bottomLeft}) {
        INFO("fill " << int(fill));
        requireEachPixelOnce(hits(tris, fill));
    }
}

TEST_CASE("reference.raster.strip_tiles_viewport_once", "[unit]") {
    // A zigzag strip over the full viewport: bottom vertices on y = 0, top on y = 32, with x at
    // off-grid and on-centre positions; consecutive triangles alternate winding, as in a strip.
    const std::vector<double> bottomX = {0, 5.5, 11.3, 16.5, 24.0, 32};
    const std::vector<double> topX = {0, 3.7, 10.5, 19.5, 27.25, 32};
    std::vector<raster::WindowVertex> strip;
    for (std::size_t i = 0; i < bottomX.size(); ++i) {
        strip.push_back({bottomX[i], 0, 0});
        strip.push_back({topX[i], 32, 0});
    }
    std::vector<std::array<raster::WindowVertex, 3>> tris;
    for (std::size_t i = 0; i + 2 < strip.size(); ++i) tris.push_back({strip[i], strip[i + 1], strip[i + 2]});
    for (FillConvention fill : {FillConvention::topLeft, FillConvention::bottomLeft}) {
        INFO("fill " << int(fill));
        requireEachPixelOnce(hits(tris, fill));
    }
}

TEST_CASE("reference.raster.fill_convention_decides_centres_on_edges", "[unit]") {
    // Two 4×4 squares stacked, [2.5, 6.5] × [2.5, 6.5] and [2.5, 6.5] × [6.5, 10.5], every edge
    // through a row or column of pixel centres. Left edges own their centres under both rules,
    // right edges never; the horizontal edge at y = 6.5 (row 6) belongs to the square below it
    // under topLeft (it is that square's top edge) and to the square above under bottomLeft.
    auto square = [](double y0) {
        const raster::WindowVertex a{2.5, y0, 0}, b{6.5, y0, 0}, c{6.5, y0 + 4, 0}, d{2.5, y0 + 4, 0};
        return std::vector<std::array<raster::WindowVertex, 3>>{{a, b, c}, {a, c, d}};
    };
    struct Case {
        FillConvention fill;
        int lowRows[2], highRows[2];  // inclusive row ranges each square covers
    };
    for (const Case& k : {Case{FillConvention::topLeft, {3, 6}, {7, 10}},
                          Case{FillConvention::bottomLeft, {2, 5}, {6, 9}}}) {
        const std::vector<int> low = hits(square(2.5), k.fill), high = hits(square(6.5), k.fill);
        for (int y = 0; y < kSize; ++y)
            for (int x = 0; x < kSize; ++x) {
                const bool col = x >= 2 && x <= 5;
                const int expectLow = col && y >= k.lowRows[0] && y <= k.lowRows[1];
                const int expectHigh = col && y >= k.highRows[0] && y <= k.highRows[1];
                INFO("fill " << int(k.fill) << " pixel " << x << "," << y);
                REQUIRE(low[std::size_t(y * kSize + x)] == expectLow);
                REQUIRE(high[std::size_t(y * kSize + x)] == expectHigh);
            }
    }
}

TEST_CASE("reference.raster.exact_edges_are_not_ambiguous", "[unit]") {
    // The same square through render(): vertices on the grid, an ortho camera that maps object to
    // window coordinates exactly in float: every pixel is interior or background, none ambiguous,
    // and the covered set follows the fill convention.
    SceneDesc s = test::windowScene(16, 16);
    s.objects.push_back(test::object(Primitive::quads, {{2.5, 2.5, 0}, {6.5, 2.5, 0}, {6.5, 6.5, 0}, {2.5, 6.5, 0}}));
    for (FillConvention fill : {FillConvention::topLeft, FillConvention::bottomLeft}) {
        Policy p;
        p.fillConvention = fill;
        const RefImage img = render(s, p);
        const int rowLo = fill == FillConvention::topLeft ? 3 : 2;
        for (int y = 0; y < 16; ++y)
            for (int x = 0; x < 16; ++x) {
                const bool in = x >= 2 && x <= 5 && y >= rowLo && y <= rowLo + 3;
                INFO("pixel " << x << "," << y);
                REQUIRE(img.coverage[test::index(img, x, y)] == (in ? Coverage::interior : Coverage::background));
            }
    }
}

TEST_CASE("reference.raster.inexact_edges_are_ambiguous_with_both_values", "[unit]") {
    // A triangle whose vertices are off the float-exact lattice (ortho over [0, 3]): GL's float
    // transform may move its edges by a few 1e-6 px plus the snapping. Pixels with a centre within
    // that band carry the triangle's colour and the background; all others are decided.
    SceneDesc s = test::windowScene(48, 48);
    s.camera.params = {0, 3, 0, 3, -1, 1};
    s.background = Color(0, 0, 0, 1);
    ObjectDesc o = test::object(Primitive::triangles, {{0.1, 0.2, 0}, {2.9, 0.4, 0}, {1.3, 2.8, 0}});
    o.color = Color(1, 0.5, 0.25, 1);
    s.objects.push_back(o);
    const RefImage img = render(s, Policy{});
    int ambiguous = 0, covered = 0;
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 48; ++x) {
            const Coverage c = img.coverage[test::index(img, x, y)];
            if (c == Coverage::interior) ++covered;
            if (c != Coverage::ambiguous) continue;
            ++ambiguous;
            const auto cand = test::candidatesOf(img, x, y);
            INFO("pixel " << x << "," << y);
            REQUIRE(cand.size() == 2);
            REQUIRE(std::find(cand.begin(), cand.end(), glm::vec4(1, 0.5f, 0.25f, 1)) != cand.end());
            REQUIRE(std::find(cand.begin(), cand.end(), glm::vec4(0, 0, 0, 1)) != cand.end());
        }
    CAPTURE(ambiguous, covered);
    // The band is about 2·0.003 px wide along a perimeter of about 130 px: a handful of centres.
    REQUIRE(ambiguous <= 8);
    REQUIRE(covered > 500);

    // An edge 0.0005 px right of a column of centres (x = 5.5005, off the 1/256 grid): well inside
    // the band, so the whole column along it is ambiguous, and the column beyond it is interior.
    SceneDesc t = test::windowScene(16, 16);
    ObjectDesc e = test::object(Primitive::triangles, {{5.5005, 1, 0}, {12, 1, 0}, {5.5005, 12, 0}});
    e.color = Color(1, 1, 1, 1);
    t.objects.push_back(e);
    const RefImage edge = render(t, Policy{});
    for (int y = 3; y <= 7; ++y) {
        INFO("row " << y);
        REQUIRE(edge.coverage[test::index(edge, 5, y)] == Coverage::ambiguous);
        REQUIRE(test::candidatesOf(edge, 5, y).size() == 2);
        REQUIRE(edge.coverage[test::index(edge, 6, y)] == Coverage::interior);
        REQUIRE(edge.coverage[test::index(edge, 4, y)] == Coverage::background);
    }
}

TEST_CASE("reference.raster.near_plane_clipping_matches_the_clipped_triangle", "[unit]") {
    // A floor triangle y = −0.5 from z = −4 to z = +1 (behind the eye), frustum n = 1: clipped at
    // z = −1 it is, in NDC, (0, −1/8), (−0.6, −1/2), (0.6, −1/2): on AB, t = (−1 + 4)/(1 + 4) = 3/5
    // gives x = −0.6, and y_ndc = y/−z = −0.5 at z = −1, −0.125 at z = −4.
    SceneDesc s = test::windowScene(64, 64);
    s.camera.projection = Camera::Projection::frustum;
    s.camera.params = {-1, 1, -1, 1, 1, 100};
    s.background = Color(0, 0, 0, 1);
    ObjectDesc o = test::object(Primitive::triangles, {{0, -0.5, -4}, {-1, -0.5, 1}, {1, -0.5, 1}});
    o.color = Color(1, 1, 1, 1);
    s.objects.push_back(o);
    const RefImage img = render(s, Policy{});
    const std::array<glm::dvec2, 3> ndc = {glm::dvec2(0, -0.125), glm::dvec2(-0.6, -0.5), glm::dvec2(0.6, -0.5)};
    std::array<glm::dvec2, 3> w{};
    for (std::size_t i = 0; i < 3; ++i) w[i] = (ndc[i] + 1.0) * 32.0;
    auto signedDistance = [&](glm::dvec2 p, std::size_t i) {  // positive inside (counter-clockwise)
        const glm::dvec2 a = w[(i + 1) % 3], b = w[(i + 2) % 3], d = b - a;
        return (d.x * (p.y - a.y) - d.y * (p.x - a.x)) / glm::length(d);
    };
    const double area = 0.5 * 1.2 * 0.375 * 32 * 32;  // 230.4 px²
    int count = 0, nearEdge = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const glm::dvec2 p(x + 0.5, y + 0.5);
            const double d = std::min({signedDistance(p, 0), signedDistance(p, 1), signedDistance(p, 2)});
            const bool lit = img.color.at(x, y).r > 0.5f;
            count += lit;
            if (std::abs(d) < 0.01) {
                ++nearEdge;
                continue;
            }
            INFO("pixel " << x << "," << y << " distance " << d);
            REQUIRE(lit == (d > 0));
        }
    CAPTURE(count, area, nearEdge);
    REQUIRE(std::abs(count - area) < 30);  // centres against area: about perimeter/4 at most here
}

TEST_CASE("reference.raster.span_traversal_visits_what_the_bounding_box_does", "[unit]") {
    // The per-row span bounds only skip centres that fail some edge's test: over random triangles
    // (large, thin, tiny, degenerate after snapping; exact and inexact vertices; both fills, both
    // grids, a band window) both traversals emit the same fragments, field for field.
    std::mt19937_64 rng(20261213);
    std::uniform_real_distribution<double> pos(-8.0, 40.0), jitter(-0.02, 0.02), unit(0.0, 1.0);
    const raster::Window window{kSize, kSize, 5, 27};
    auto collect = [&](const std::array<raster::WindowVertex, 3>& t, const raster::Grid& grid,
                       const std::array<bool, 3>& internal, raster::Traversal traversal) {
        std::vector<raster::Fragment> out;
        raster::triangle(t, grid, window, internal, [&](const raster::Fragment& f) { out.push_back(f); }, traversal);
        return out;
    };
    std::size_t fragments = 0, trianglesWithFragments = 0;
    for (int i = 0; i < 4000; ++i) {
        std::array<raster::WindowVertex, 3> t{};
        const int shape = i % 4;
        for (std::size_t k = 0; k < 3; ++k) {
            t[k].x = pos(rng);
            t[k].y = pos(rng);
            if (shape == 1 && k > 0) t[k] = {t[0].x + 30 * jitter(rng), t[0].y + 30 * jitter(rng), 0};  // tiny
            if (shape == 2 && k == 2) {  // a sliver: the third vertex near the first edge
                const double u = unit(rng);
                t[2] = {t[0].x + u * (t[1].x - t[0].x) + jitter(rng), t[0].y + u * (t[1].y - t[0].y) + jitter(rng), 0};
            }
            if (shape == 3) {  // on the grid of pixel centres and edges
                t[k].x = std::round(2 * t[k].x) / 2;
                t[k].y = std::round(2 * t[k].y) / 2;
            }
            t[k].err = unit(rng) < 0.3 ? 0.0 : std::pow(10.0, -4 + 4 * unit(rng));
        }
        const raster::Grid grid{i % 3 == 0 ? 4 : 8, i % 2 == 0 ? FillConvention::topLeft : FillConvention::bottomLeft};
        const std::array<bool, 3> internal{unit(rng) < 0.5, unit(rng) < 0.5, unit(rng) < 0.5};
        const auto spans = collect(t, grid, internal, raster::Traversal::spans);
        const auto box = collect(t, grid, internal, raster::Traversal::boundingBox);
        INFO("triangle " << i << ": (" << t[0].x << "," << t[0].y << ") (" << t[1].x << "," << t[1].y << ") ("
                         << t[2].x << "," << t[2].y << ")");
        REQUIRE(spans.size() == box.size());
        for (std::size_t f = 0; f < box.size(); ++f) {
            REQUIRE(spans[f].x == box[f].x);
            REQUIRE(spans[f].y == box[f].y);
            REQUIRE(spans[f].covered == box[f].covered);
            REQUIRE(spans[f].certain == box[f].certain);
            REQUIRE(spans[f].watertight == box[f].watertight);
            REQUIRE(spans[f].sharedEdge == box[f].sharedEdge);
            REQUIRE(spans[f].lambda == box[f].lambda);
        }
        fragments += box.size();
        trianglesWithFragments += box.empty() ? 0 : 1;
    }
    // The comparison saw real work: most triangles reach the window.
    CHECK(trianglesWithFragments > 2000);
    CHECK(fragments > 100000);
}

TEST_CASE("reference.raster.snap_scaled_rounds_as_nearbyint", "[unit]") {
    // snapScaled's add-and-subtract rounding against nearbyint: ties both ways (k + 1/2 on the
    // grid rounds to the even neighbour), negative values, values near the 2^51 switch-over.
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-3e6, 3e6);
    for (int bits : {4, 8, 16}) {
        const double scale = std::ldexp(1.0, bits);
        std::vector<double> values = {0.0, -0.0, 0.5 / scale, 1.5 / scale, 2.5 / scale, -0.5 / scale, -2.5 / scale,
                                      std::ldexp(1.0, 51 - bits) - 1, -std::ldexp(1.0, 51 - bits), std::ldexp(1.0, 52 - bits)};
        for (int i = 0; i < 20000; ++i) values.push_back(i % 2 ? u(rng) : std::round(u(rng) * 2 * scale) / (2 * scale));
        for (double v : values) {
            INFO("v " << v << " bits " << bits);
            REQUIRE(raster::snapScaled(v, scale) == raster::snap(v, bits));
        }
    }
}

TEST_CASE("reference.raster.floor_and_ceil_bounds_match_the_libm_ones", "[unit]") {
    // floorBound/ceilBound (the span bounds' clamped rounding without a libm call) against
    // pixelBound of std::floor/std::ceil: integers, halves, values just beside integers, negative
    // values above and below the lower bound, values past both bounds, infinities and NaN.
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-40, 600);
    std::vector<double> values = {0.0, -0.0, 0.5, -0.5, -1.0, -1.5, 511.0, 511.5, 512.0, 1e300, -1e300,
                                  std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                                  std::numeric_limits<double>::quiet_NaN()};
    for (int k = -3; k < 520; ++k) {
        values.push_back(k);
        values.push_back(std::nextafter(double(k), -1e9));
        values.push_back(std::nextafter(double(k), 1e9));
    }
    for (int i = 0; i < 20000; ++i) values.push_back(u(rng));
    for (const auto& [lo, hi] : {std::pair{-1, 511}, std::pair{0, 512}, std::pair{37, 41}, std::pair{5, 5}}) {
        for (double v : values) {
            INFO("v " << v << " in [" << lo << ", " << hi << "]");
            REQUIRE(raster::floorBound(v, lo, hi) == raster::pixelBound(std::floor(v), lo, hi));
            REQUIRE(raster::ceilBound(v, lo, hi) == raster::pixelBound(std::ceil(v), lo, hi));
        }
    }
}

TEST_CASE("reference.raster.interior_spans_are_the_certain_runs_of_the_pixel_loop", "[unit]") {
    // triangleSpans hands a row's surely covered run to its second callback whole; expanded with
    // InteriorSpan::fragment, the fragments, in order, are the bounding-box loop's field for field
    // (large triangles, so that most fragments are in runs; exact and inexact vertices, both fills
    // and grids, snapped planes). Negative control: each run widened by one pixel at one end
    // reaches a centre the loop does not call certain (or emit), which the comparison catches.
    std::mt19937_64 rng(20261215);
    std::uniform_real_distribution<double> pos(-20.0, 220.0), unit(0.0, 1.0);
    const raster::Window window{200, 200, 13, 187};
    std::size_t inRuns = 0, fragments = 0, widenedCaught = 0, widenedTried = 0;
    for (int i = 0; i < 600; ++i) {
        std::array<raster::WindowVertex, 3> t{};
        for (std::size_t k = 0; k < 3; ++k) {
            t[k].x = pos(rng);
            t[k].y = pos(rng);
            if (i % 5 == 4) {  // on the grid of pixel centres and edges
                t[k].x = std::round(2 * t[k].x) / 2;
                t[k].y = std::round(2 * t[k].y) / 2;
            }
            t[k].err = unit(rng) < 0.3 ? 0.0 : std::pow(10.0, -4 + 3.5 * unit(rng));
        }
        const raster::Grid grid{i % 3 == 0 ? 4 : 8, i % 2 == 0 ? FillConvention::topLeft : FillConvention::bottomLeft,
                                i % 4 == 1};
        const std::array<bool, 3> internal{unit(rng) < 0.5, unit(rng) < 0.5, unit(rng) < 0.5};
        const std::size_t inRunsBefore = inRuns;
        std::vector<raster::Fragment> box, spans, widened;
        int skipX = -1, skipY = -1;  // the centre a widened run took over from the loop
        raster::triangle(t, grid, window, internal, [&](const raster::Fragment& f) { box.push_back(f); },
                         raster::Traversal::boundingBox);
        raster::triangleSpans(
            t, grid, window, internal,
            [&](const raster::Fragment& f) {
                spans.push_back(f);
                if (f.x != skipX || f.y != skipY) widened.push_back(f);
            },
            [&](const raster::InteriorSpan& run) {
                REQUIRE(run.xBegin <= run.xEnd);
                for (int x = run.xBegin; x <= run.xEnd; ++x) spans.push_back(run.fragment(x));
                inRuns += std::size_t(run.xEnd - run.xBegin + 1);
                // The widened run: one more centre on the right, as if it were certain too.
                for (int x = run.xBegin; x <= run.xEnd + 1; ++x) widened.push_back(run.fragment(x));
                skipX = run.xEnd + 1;
                skipY = run.y;
            });
        INFO("triangle " << i << ": (" << t[0].x << "," << t[0].y << ") (" << t[1].x << "," << t[1].y << ") ("
                         << t[2].x << "," << t[2].y << ")");
        const auto same = [](const std::vector<raster::Fragment>& a, const std::vector<raster::Fragment>& b) {
            if (a.size() != b.size()) return false;
            for (std::size_t f = 0; f < a.size(); ++f)
                if (a[f].x != b[f].x || a[f].y != b[f].y || a[f].covered != b[f].covered ||
                    a[f].certain != b[f].certain || a[f].watertight != b[f].watertight ||
                    a[f].sharedEdge != b[f].sharedEdge || a[f].lambda != b[f].lambda)
                    return false;
            return true;
        };
        REQUIRE(same(spans, box));
        if (inRunsBefore != inRuns) {
            ++widenedTried;
            if (!same(widened, box)) ++widenedCaught;
        }
        fragments += box.size();
    }
    CAPTURE(inRuns, fragments, widenedTried, widenedCaught);
    CHECK(fragments > 1000000);
    CHECK(inRuns > fragments * 8 / 10);  // the runs are the common case
    CHECK(widenedTried > 300);
    // Not every widening is caught: a run may stop short of the last certain centre (its ends
    // are estimated conservatively), and then the widened run is still right.
    CHECK(widenedCaught > widenedTried / 2);
}

TEST_CASE("reference.raster.interior_span_pairs_are_its_fragments_bit_for_bit", "[unit]") {
    // InteriorSpan::lambdaPairAs(x) holds, lane by lane, lambdaAt(x) and lambdaAt(x + 1) with
    // every bit (signed zeros included): the renderer's interior runs take a pair's barycentrics
    // from it and must compute what the fragment-by-fragment loop did. Over random large triangles
    // with both kinds of planes (edge functions; planes through the snapped vertices), and a run
    // without area (1/3 each). Negative control: lane 1 against x's own barycentrics differs
    // wherever they vary along the row, so the comparison sees which lane is which.
    std::mt19937_64 rng(20261225);
    std::uniform_real_distribution<double> pos(-20.0, 220.0), unit(0.0, 1.0);
    const raster::Window window{200, 200, 0, 200};
    using Planes = raster::InteriorSpan::Planes;
    std::size_t pairs = 0, snappedPairs = 0, laneSwapsCaught = 0;
    const auto pairAt = [](const raster::InteriorSpan& run, int x) {
        switch (run.planes) {
        case Planes::edges: return run.lambdaPairAs<Planes::edges>(x);
        case Planes::snapped: return run.lambdaPairAs<Planes::snapped>(x);
        case Planes::none: break;
        }
        return run.lambdaPairAs<Planes::none>(x);
    };
    const auto check = [&](const raster::InteriorSpan& run) {
        for (int x = run.xBegin; x + 1 <= run.xEnd; x += 2) {
            const auto pair = pairAt(run, x);
            for (int lane = 0; lane < 2; ++lane) {
                const std::array<double, 3> scalar = run.lambdaAt(x + lane);
                for (std::size_t k = 0; k < 3; ++k) {
                    const double v = pair[k][lane];
                    INFO("row " << run.y << " x " << x + lane << " k " << k << ": pair " << v << ", scalar "
                                << scalar[k]);
                    REQUIRE(std::memcmp(&v, &scalar[k], sizeof v) == 0);
                }
            }
            const double swapped = pair[0][1], own = run.lambdaAt(x)[0];
            if (std::memcmp(&swapped, &own, sizeof own) != 0) ++laneSwapsCaught;
            ++pairs;
            if (run.planes == Planes::snapped) ++snappedPairs;
        }
    };
    for (int i = 0; i < 300; ++i) {
        std::array<raster::WindowVertex, 3> t{};
        for (std::size_t k = 0; k < 3; ++k) {
            t[k].x = pos(rng);
            t[k].y = pos(rng);
            t[k].err = unit(rng) < 0.3 ? 0.0 : std::pow(10.0, -4 + 3.5 * unit(rng));
        }
        const raster::Grid grid{i % 3 == 0 ? 4 : 8, FillConvention::topLeft, i % 2 == 1};
        raster::triangleSpans(t, grid, window, {false, false, false}, [](const raster::Fragment&) {}, check);
    }
    raster::InteriorSpan none;
    none.planes = Planes::none;
    none.y = 7;
    none.xBegin = 3;
    none.xEnd = 10;
    check(none);
    CAPTURE(pairs, snappedPairs, laneSwapsCaught);
    CHECK(pairs > 100000);
    CHECK(snappedPairs > pairs / 4);
    CHECK(laneSwapsCaught > pairs * 9 / 10);
}

TEST_CASE("reference.raster.triangle_rows_bound_every_fragment", "[unit]") {
    // The renderer lists a triangle only in the bands of rows raster::triangleRows gives: over
    // random triangles (small and large, far outside the window and beyond the ±2^21 band, with
    // errors from none to huge, non-finite vertices), triangle() emits no fragment in any other row
    // of the whole window, and none at all where the bounds are empty. The bounds are tight too:
    // the bounded rows' centres lie just outside the triangle's box, so a fragment of most
    // triangles with small errors lies within a row of one of them.
    std::mt19937_64 rng(20261225);
    std::uniform_real_distribution<double> pos(-12.0, 44.0), unit(0.0, 1.0);
    const raster::Window window{kSize, kSize, 0, kSize};
    std::size_t withFragments = 0, onBoundRow = 0, emptyBounds = 0;
    for (int i = 0; i < 6000; ++i) {
        std::array<raster::WindowVertex, 3> t{};
        const int shape = i % 5;
        for (std::size_t k = 0; k < 3; ++k) {
            t[k].x = pos(rng);
            t[k].y = pos(rng);
            if (shape == 1 && k > 0) t[k] = {t[0].x + 3 * (unit(rng) - 0.5), t[0].y + 3 * (unit(rng) - 0.5), 0};
            if (shape == 2 && k == 2) t[k] = {unit(rng) < 0.5 ? 3e6 : -5e6, pos(rng), 0};  // beyond the band
            t[k].err = unit(rng) < 0.3 ? 0.0 : std::pow(10.0, -4 + 5 * unit(rng));
        }
        if (shape == 3) t[1].err = 1e30 * unit(rng);  // a clipper-made vertex's bound can be huge
        if (shape == 4 && i % 20 == 4) t[2].y = std::numeric_limits<double>::quiet_NaN();
        const raster::RowBounds rows = raster::triangleRows(t, window.width, window.height);
        const raster::PixelBox box = raster::trianglePixels(t, window.width, window.height);
        REQUIRE(box.yMin == rows.yMin);
        REQUIRE(box.yMax == rows.yMax);
        const raster::Grid grid{8, FillConvention::topLeft};
        bool any = false, onBound = false;
        raster::triangle(t, grid, window, [&](const raster::Fragment& f) {
            INFO("triangle " << i << ": (" << t[0].x << "," << t[0].y << "," << t[0].err << ") (" << t[1].x << ","
                             << t[1].y << "," << t[1].err << ") (" << t[2].x << "," << t[2].y << "," << t[2].err
                             << ") rows [" << rows.yMin << ", " << rows.yMax << "], columns [" << box.xMin << ", "
                             << box.xMax << "], fragment " << f.x << "," << f.y);
            REQUIRE(f.y >= rows.yMin);
            REQUIRE(f.y <= rows.yMax);
            REQUIRE(f.x >= box.xMin);
            REQUIRE(f.x <= box.xMax);
            any = true;
            onBound = onBound || f.y <= rows.yMin + 1 || f.y >= rows.yMax - 1;
        });
        const bool smallErrors = std::max({t[0].err, t[1].err, t[2].err}) < 0.05;
        withFragments += any && smallErrors ? 1 : 0;
        onBoundRow += onBound && smallErrors ? 1 : 0;
        emptyBounds += rows.yMax < rows.yMin ? 1 : 0;
    }
    CHECK(withFragments > 500);
    CHECK(onBoundRow > withFragments * 9 / 10);
    CHECK(emptyBounds > 0);
}

TEST_CASE("reference.raster.a_narrowed_window_draws_the_whole_rows_fragments_in_its_columns", "[unit]") {
    // The decision frames draw windows narrowed to some columns: over random triangles (exact and
    // inexact, small and large, reaching past the picture's sides) and points, triangleSpans in a
    // window of columns [a, b) emits, in order and field for field, exactly the fragments the
    // whole rows' call emits in those columns, interior runs expanded; pointPixels' columns bound
    // every fragment of a point. Negative control: the fragments of the whole rows are not those
    // of the narrowed window (most triangles reach outside it).
    std::mt19937_64 rng(20261225);
    std::uniform_real_distribution<double> pos(-30.0, 130.0), unit(0.0, 1.0);
    const raster::Window whole{100, 60, 7, 53};
    const auto same = [](const std::vector<raster::Fragment>& a, const std::vector<raster::Fragment>& b) {
        if (a.size() != b.size()) return false;
        for (std::size_t f = 0; f < a.size(); ++f)
            if (a[f].x != b[f].x || a[f].y != b[f].y || a[f].covered != b[f].covered || a[f].certain != b[f].certain ||
                a[f].watertight != b[f].watertight || a[f].sharedEdge != b[f].sharedEdge || a[f].lambda != b[f].lambda)
                return false;
        return true;
    };
    std::size_t compared = 0, differentWhole = 0, withFragments = 0;
    for (int i = 0; i < 2000; ++i) {
        std::array<raster::WindowVertex, 3> t{};
        for (std::size_t k = 0; k < 3; ++k) {
            t[k] = {pos(rng), pos(rng) * 0.6, unit(rng) < 0.3 ? 0.0 : std::pow(10.0, -4 + 4 * unit(rng))};
            if (i % 3 == 1 && k > 0) t[k] = {t[0].x + 8 * (unit(rng) - 0.5), t[0].y + 8 * (unit(rng) - 0.5), t[k].err};
        }
        const raster::Grid grid{i % 3 == 0 ? 4 : 8, i % 2 == 0 ? FillConvention::topLeft : FillConvention::bottomLeft,
                                i % 4 == 1};
        const std::array<bool, 3> internal{unit(rng) < 0.5, unit(rng) < 0.5, unit(rng) < 0.5};
        raster::Window narrow = whole;
        narrow.xBegin = int(unit(rng) * 80);
        narrow.xEnd = narrow.xBegin + 1 + int(unit(rng) * 20);
        const auto draw = [&](const raster::Window& window) {
            std::vector<raster::Fragment> out;
            raster::triangleSpans(
                t, grid, window, internal, [&](const raster::Fragment& f) { out.push_back(f); },
                [&](const raster::InteriorSpan& run) {
                    for (int x = run.xBegin; x <= run.xEnd; ++x) out.push_back(run.fragment(x));
                });
            return out;
        };
        const std::vector<raster::Fragment> all = draw(whole), inside = draw(narrow);
        std::vector<raster::Fragment> expected;
        for (const raster::Fragment& f : all)
            if (f.x >= narrow.xBegin && f.x < narrow.xEnd) expected.push_back(f);
        INFO("triangle " << i << ", columns [" << narrow.xBegin << ", " << narrow.xEnd << ")");
        REQUIRE(same(inside, expected));
        ++compared;
        withFragments += inside.empty() ? 0 : 1;
        differentWhole += same(all, inside) ? 0 : 1;

        const raster::WindowVertex point{pos(rng), pos(rng) * 0.6, i % 2 == 0 ? 0.0 : 0.3 * unit(rng)};
        const raster::PixelBox box = raster::pointPixels(point, whole.width, whole.height);
        std::vector<raster::Fragment> pointAll, pointInside;
        raster::point(point, whole, [&](const raster::Fragment& f) {
            REQUIRE(f.x >= box.xMin);
            REQUIRE(f.x <= box.xMax);
            REQUIRE(f.y >= box.yMin);
            REQUIRE(f.y <= box.yMax);
            if (f.x >= narrow.xBegin && f.x < narrow.xEnd) pointAll.push_back(f);
        });
        raster::point(point, narrow, [&](const raster::Fragment& f) { pointInside.push_back(f); });
        REQUIRE(same(pointInside, pointAll));
    }
    CHECK(compared == 2000);
    CHECK(withFragments > 500);
    CHECK(differentWhole > 1000);
}
