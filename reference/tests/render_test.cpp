// Primitive assembly (provoking vertex, quad split), depth ties, thread determinism, band width,
// shared edges.
#include "glint/reference/render.h"

#include "render_helpers.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

using namespace glint;

namespace {

// Distinct, exactly representable colours: vertex k is (k/16, 1 − k/16, 1/2, 1).
Color vertexColor(std::size_t k) { return Color(double(k) / 16, 1 - double(k) / 16, 0.5, 1); }

struct Probe {
    int x, y;
    std::size_t last, first;  // the vertex whose colour the pixel must have under each convention
};

struct TableRow {
    std::string name;
    Primitive primitive;
    std::vector<glm::dvec3> vertices;
    std::vector<Probe> probes;
};

// GL 2.1 Table 2.12 (last) and ARB_provoking_vertex (first), with vertices numbered from 0:
// triangle i: 3i+2 | 3i; strip i: i+2 | i; fan i: i+2 | i+1; quad i: 4i+3 | 4i;
// quad strip i: 2i+3 | 2i; polygon: 0 | 0. Each probe is a pixel well inside one triangle.
std::vector<TableRow> table() {
    return {
        {"triangles", Primitive::triangles,
         {{2, 2, 0}, {14, 2, 0}, {2, 14, 0}, {20, 2, 0}, {32, 2, 0}, {20, 14, 0}},
         {{5, 5, 2, 0}, {23, 5, 5, 3}}},
        {"triangle_strip", Primitive::triangleStrip,
         {{0, 0, 0}, {0, 16, 0}, {16, 0, 0}, {16, 16, 0}, {32, 0, 0}, {32, 16, 0}},
         {{4, 4, 2, 0}, {11, 11, 3, 1}, {20, 4, 4, 2}, {28, 12, 5, 3}}},
        {"triangle_fan", Primitive::triangleFan,
         {{16, 16, 0}, {30, 16, 0}, {30, 30, 0}, {2, 30, 0}, {2, 2, 0}},
         {{25, 20, 2, 1}, {16, 26, 3, 2}, {6, 16, 4, 3}}},
        {"quads", Primitive::quads,
         {{2, 2, 0}, {14, 2, 0}, {14, 14, 0}, {2, 14, 0}, {18, 2, 0}, {30, 2, 0}, {30, 14, 0}, {18, 14, 0}},
         {{4, 4, 3, 0}, {12, 12, 3, 0}, {20, 4, 7, 4}, {28, 12, 7, 4}}},
        {"quad_strip", Primitive::quadStrip,
         {{2, 2, 0}, {2, 14, 0}, {14, 2, 0}, {14, 14, 0}, {26, 2, 0}, {26, 14, 0}},
         {{4, 4, 3, 0}, {12, 12, 3, 0}, {4, 12, 3, 0}, {12, 4, 3, 0}, {16, 4, 5, 2}, {24, 12, 5, 2}}},
        {"polygon", Primitive::polygon,
         {{16, 2, 0}, {30, 12, 0}, {24, 30, 0}, {8, 30, 0}, {2, 12, 0}},
         {{16, 16, 0, 0}, {16, 5, 0, 0}, {25, 14, 0, 0}, {8, 25, 0, 0}}},
    };
}

glm::vec4 f4(const Color& c) { return glm::vec4(c); }

}  // namespace

TEST_CASE("reference.render.provoking_vertex_table", "[unit]") {
    for (const TableRow& row : table()) {
        for (ProvokingVertex pv : {ProvokingVertex::last, ProvokingVertex::first}) {
            SceneDesc s = test::windowScene(32, 32);
            s.shadeModel = ShadeModel::flat;
            s.provokingVertex = pv;
            std::vector<Color> colors;
            for (std::size_t k = 0; k < row.vertices.size(); ++k) colors.push_back(vertexColor(k));
            s.objects.push_back(test::object(row.primitive, row.vertices, colors));
            const RefImage img = render(s, Policy{});
            for (const Probe& p : row.probes) {
                const std::size_t expected = pv == ProvokingVertex::last ? p.last : p.first;
                INFO(row.name << (pv == ProvokingVertex::last ? " last" : " first") << " pixel " << p.x << ","
                              << p.y << " expects vertex " << expected);
                CAPTURE(img.color.at(p.x, p.y).r, f4(vertexColor(expected)).r);
                REQUIRE(img.coverage[test::index(img, p.x, p.y)] == Coverage::interior);
                REQUIRE(img.color.at(p.x, p.y) == f4(vertexColor(expected)));
            }
        }
    }
}

TEST_CASE("reference.render.quads_not_following_the_convention_use_the_last_vertex", "[unit]") {
    // Policy::quadsFollowProvokingVertex = false (Mesa's gallium drivers): quads and quad strips
    // keep the last-vertex rule under glProvokingVertex(FIRST); triangles still follow it.
    Policy p;
    p.quadsFollowProvokingVertex = false;
    for (const TableRow& row : table()) {
        if (row.primitive != Primitive::quads && row.primitive != Primitive::quadStrip) continue;
        SceneDesc s = test::windowScene(32, 32);
        s.shadeModel = ShadeModel::flat;
        s.provokingVertex = ProvokingVertex::first;
        std::vector<Color> colors;
        for (std::size_t k = 0; k < row.vertices.size(); ++k) colors.push_back(vertexColor(k));
        s.objects.push_back(test::object(row.primitive, row.vertices, colors));
        const RefImage img = render(s, p);
        for (const Probe& pr : row.probes) {
            INFO(row.name << " pixel " << pr.x << "," << pr.y);
            REQUIRE(img.color.at(pr.x, pr.y) == f4(vertexColor(pr.last)));
        }
    }
}

TEST_CASE("reference.render.quad_split_mesa_differs_from_fan", "[unit]") {
    // The viewport-filling quad v0 (0,0), v1 (16,0), v2 (16,16), v3 (0,16), red only at v2.
    // Mesa's split (v0,v1,v3),(v1,v2,v3) has the diagonal v1–v3: red = (x + y − 16)/16 where
    // x + y > 16, else 0. The fan (v0,v1,v2),(v0,v2,v3) has the diagonal v0–v2: red = y/16 below
    // it, x/16 above. At centre (13.5, 4.5): mesa 2/16 = 0.125, fan 4.5/16 = 0.28125. At (2.5, 10.5):
    // mesa 0, fan 2.5/16 = 0.15625.
    SceneDesc s = test::windowScene(16, 16);
    s.objects.push_back(test::object(Primitive::quads, {{0, 0, 0}, {16, 0, 0}, {16, 16, 0}, {0, 16, 0}},
                                     {Color(0, 0, 0, 1), Color(0, 0, 0, 1), Color(1, 0, 0, 1), Color(0, 0, 0, 1)}));
    Policy mesa, fan;
    mesa.quadSplit = QuadSplit::mesa;
    fan.quadSplit = QuadSplit::fan;
    const RefImage a = render(s, mesa), b = render(s, fan);
    CHECK(a.color.at(13, 4).r == Approx(0.125).margin(1e-6));
    CHECK(b.color.at(13, 4).r == Approx(0.28125).margin(1e-6));
    CHECK(a.color.at(2, 10).r == Approx(0.0).margin(1e-6));
    CHECK(b.color.at(2, 10).r == Approx(0.15625).margin(1e-6));
}

TEST_CASE("reference.render.coplanar_depth_tie_is_ambiguous", "[unit]") {
    // Two quads in the same plane z = 0, red then green, GL_LESS: the second fails exactly in
    // exact arithmetic, but GL's float depths may differ by rounding, so every overlapped pixel
    // may be either.
    SceneDesc s = test::windowScene(16, 16);
    s.depthTest = true;
    ObjectDesc red = test::object(Primitive::quads, {{0, 0, 0}, {12, 0, 0}, {12, 16, 0}, {0, 16, 0}});
    red.color = Color(1, 0, 0, 1);
    ObjectDesc green = test::object(Primitive::quads, {{4, 0, 0}, {16, 0, 0}, {16, 16, 0}, {4, 16, 0}});
    green.color = Color(0, 1, 0, 1);
    ObjectDesc blue = test::object(Primitive::quads, {{0, 12, -0.5}, {16, 12, -0.5}, {16, 16, -0.5}, {0, 16, -0.5}});
    blue.color = Color(0, 0, 1, 1);
    // glOrtho(…, −1, 1)'s z row is −2/(f − n) = −1: object z = −0.5 → z_ndc = 0.5 → window depth
    // 0.75, *behind* the others (0.5): it must lose, unambiguously, everywhere it overlaps them.
    s.objects = {red, green, blue};
    const RefImage img = render(s, Policy{});
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            INFO("pixel " << x << "," << y);
            const Coverage c = img.coverage[test::index(img, x, y)];
            if (x >= 5 && x <= 10) {  // both quads cover the centre with margin
                REQUIRE(c == Coverage::ambiguous);
                const auto cand = test::candidatesOf(img, x, y);
                REQUIRE(cand.size() == 2);
                REQUIRE(img.color.at(x, y) == glm::vec4(1, 0, 0, 1));  // the reference: GL_LESS fails
            } else if (x <= 2) {
                REQUIRE(c == Coverage::interior);
                REQUIRE(img.color.at(x, y) == glm::vec4(1, 0, 0, 1));
            } else if (x >= 13) {
                REQUIRE(c == Coverage::interior);
                REQUIRE(img.color.at(x, y) == glm::vec4(0, 1, 0, 1));
            }
        }
}

TEST_CASE("reference.render.deterministic_for_any_thread_count", "[unit]") {
    // A lit, Phong-shaded sphere in perspective plus a Gouraud strip behind it: rows are shared
    // between threads differently for 1, 2 and 8 threads, and the bytes must not change.
    SceneDesc s;
    s.width = 96;
    s.height = 80;
    s.shadeModel = ShadeModel::phong;
    s.camera.projection = Camera::Projection::perspective;
    s.camera.params = {40, 1, 10, 0, 0, 0};
    s.camera.lookAt = true;
    s.camera.eye = {0.3, 0.4, 3};
    s.camera.center = {0, 0, 0};
    LightDesc l;
    l.light = Light::defaults(0);
    l.position = {1, 2, 3, 1};
    l.space = LightSpace::world;
    s.lights.push_back(l);
    s.frontMaterial.specular = Color(0.5, 0.5, 0.5, 1);
    s.frontMaterial.shininess = Exponent(20);
    s.objects.push_back(test::uvSphere(0.8, 24, 12));
    ObjectDesc strip = test::object(Primitive::triangleStrip,
                                    {{-2, -1, -1}, {-2, 1, -1.5}, {0, -1, -1.2}, {0, 1, -1.7}, {2, -1, -1}, {2, 1, -1.5}});
    s.objects.push_back(strip);
    const RefImage one = render(s, Policy{}, {1});
    for (int threads : {2, 8}) {
        INFO("threads " << threads);
        const RefImage other = render(s, Policy{}, {threads});
        REQUIRE(one.color.pixels.size() == other.color.pixels.size());
        REQUIRE(std::memcmp(one.color.pixels.data(), other.color.pixels.data(),
                            one.color.pixels.size() * sizeof(glm::vec4)) == 0);
        REQUIRE(one.coverage == other.coverage);
        REQUIRE(one.candidateBegin == other.candidateBegin);
        REQUIRE(one.candidates.size() == other.candidates.size());
        REQUIRE(std::memcmp(one.candidates.data(), other.candidates.data(),
                            one.candidates.size() * sizeof(glm::vec4)) == 0);
    }
}

TEST_CASE("reference.render.stage_times_add_up_to_the_frame_and_change_nothing", "[unit]") {
    // A Gouraud sphere over a strip, on 2 threads: timing the stages leaves the image as it is,
    // the stages and `other` add up to the frame (each is a lap of one clock), and the raster and
    // resolve thread time fits in the bands' wall time on both threads.
    SceneDesc s;
    s.width = 96;
    s.height = 80;
    s.shadeModel = ShadeModel::smooth;
    LightDesc l;
    l.light = Light::defaults(0);
    l.position = {1, 2, 3, 1};
    s.lights.push_back(l);
    s.frontMaterial.specular = Color(0.5, 0.5, 0.5, 1);
    s.frontMaterial.shininess = Exponent(20);
    s.objects.push_back(test::uvSphere(0.8, 24, 12));
    s.objects.push_back(test::object(Primitive::triangleStrip, {{-2, -1, -0.5}, {-2, 1, -0.5}, {2, -1, -0.5}, {2, 1, -0.5}}));
    const RefImage plain = render(s, Policy{}, {2});
    StageTimes t;
    t.vertex = -1;  // overwritten
    const RefImage timed = render(s, Policy{}, {2, false, &t});
    REQUIRE(std::memcmp(plain.color.pixels.data(), timed.color.pixels.data(), plain.color.pixels.size() * sizeof(glm::vec4)) == 0);
    REQUIRE(plain.coverage == timed.coverage);
    REQUIRE(plain.candidateBegin == timed.candidateBegin);
    const std::vector<double> wall = {t.vertex, t.assembly, t.sharedEdges, t.binning, t.bands, t.join, t.decisions, t.other};
    double sum = 0;
    for (const double ms : wall) {
        CHECK(ms >= 0);
        sum += ms;
    }
    CHECK(t.total > 0);
    CHECK(sum == Approx(t.total).epsilon(1e-9));
    CHECK(t.raster > 0);
    CHECK(t.resolve > 0);
    CHECK(t.raster + t.resolve <= 2 * t.bands);
}

TEST_CASE("reference.render.sphere_ambiguous_band_is_thin", "[unit]") {
    // A lit 64×32 sphere filling most of a 256×256 image: the ambiguous pixels are those within
    // about 0.003 px of a mesh edge (silhouette and shared edges with differing values) and must
    // stay well under 1% of the covered ones.
    SceneDesc s;
    s.width = 256;
    s.height = 256;
    s.camera.projection = Camera::Projection::perspective;
    s.camera.params = {40, 1, 10, 0, 0, 0};
    s.camera.lookAt = true;
    s.camera.eye = {0, 0, 3};
    s.camera.center = {0, 0, 0};
    LightDesc l;
    l.light = Light::defaults(0);
    l.position = {1, 1, 1, 0};
    s.lights.push_back(l);
    s.frontMaterial.specular = Color(1, 1, 1, 1);
    s.frontMaterial.shininess = Exponent(30);
    s.objects.push_back(test::uvSphere(1.0, 64, 32));
    for (ShadeModel m : {ShadeModel::flat, ShadeModel::smooth, ShadeModel::phong}) {
        s.shadeModel = m;
        const RefImage img = render(s, Policy{});
        const auto ambiguous = std::count(img.coverage.begin(), img.coverage.end(), Coverage::ambiguous);
        const auto interior = std::count(img.coverage.begin(), img.coverage.end(), Coverage::interior);
        CAPTURE(int(m), ambiguous, interior);
        REQUIRE(interior > 20000);
        REQUIRE(double(ambiguous) < 0.01 * double(ambiguous + interior));
    }
}

TEST_CASE("reference.render.shared_edges_are_matched_by_object_position", "[unit]") {
    // Two triangles of a square share its diagonal y = x, which passes exactly through the pixel
    // centres (i + ½, i + ½). The corners are not exact in float (0.1), so each centre on the
    // diagonal is within the vertex error of it for both triangles: GL covers it with one or the
    // other, never neither, because both snap the diagonal's ends identically. The second
    // triangle's copies of the ends have other colours (so the vertex stage shades them apart),
    // but the same positions, and that makes the edge shared.
    SceneDesc s = test::windowScene(64, 64);
    s.background = Color(0, 0, 1, 1);
    const double lo = 0.1, hi = 64.1;
    const Color red(1, 0, 0, 1), green(0, 1, 0, 1);
    auto render2 = [&](double shiftX) {
        SceneDesc scene = s;
        scene.objects.push_back(test::object(Primitive::triangles,
                                             {{lo, lo, 0}, {hi, lo, 0}, {hi, hi, 0},             // below the diagonal
                                              {lo + shiftX, lo, 0}, {hi, hi, 0}, {lo, hi, 0}},   // above it
                                             {red, red, red, green, green, green}));
        return render(scene, Policy{});
    };
    const glm::vec4 background(s.background);
    auto backgroundPossibleOnDiagonal = [&](const RefImage& img) {
        int count = 0;
        for (int i = 0; i < 64; ++i) {
            const std::vector<glm::vec4> c = test::candidatesOf(img, i, i);
            count += std::find(c.begin(), c.end(), background) != c.end() ? 1 : 0;
        }
        return count;
    };
    const RefImage shared = render2(0.0);
    for (int i = 0; i < 64; ++i) {
        CAPTURE(i);
        // Either triangle may own the centre: two candidates, neither the background.
        REQUIRE(shared.coverage[test::index(shared, i, i)] == Coverage::ambiguous);
        REQUIRE(test::candidatesOf(shared, i, i).size() == 2);
    }
    REQUIRE(backgroundPossibleOnDiagonal(shared) == 0);

    // Negative control: one end moved by 1e-12 in the second triangle. The two edges are no
    // longer the same vertices, GL may leave a crack between them, and the background becomes
    // possible along the diagonal.
    const RefImage apart = render2(1e-12);
    REQUIRE(backgroundPossibleOnDiagonal(apart) > 32);
}
