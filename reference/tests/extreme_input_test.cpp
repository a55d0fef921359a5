// Valid scenes with extreme magnitudes: points far off-screen, a projection that maps the scene's
// unit square to ~1e300 window pixels, clip coordinates that overflow double. Each must render
// without undefined behaviour (run them under the asan preset, which traps it) and give the image
// the geometry implies.
#include "glint/reference/render.h"

#include "render_helpers.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <vector>

using namespace glint;

namespace {

const glm::vec4 kWhite(1.0f), kBlack(0.0f, 0.0f, 0.0f, 1.0f);

SceneDesc unitScene(int size) {
    SceneDesc s;
    s.width = s.height = size;
    s.lighting = false;
    s.depthTest = false;
    s.background = Color(0, 0, 0, 1);
    s.camera.projection = Camera::Projection::ortho;
    s.camera.params = {-1, 1, -1, 1, -1, 1};
    return s;
}

}  // namespace

TEST_CASE("reference.extreme.points_far_off_screen_touch_no_pixel", "[unit]") {
    // Window y = 16·(1e12 + 1) and x = 16·(3e9 + 1): beyond int's range. One point on screen at
    // window (16.5, 16.5), exactly, shows the point path still draws.
    SceneDesc s = unitScene(32);
    ObjectDesc o = test::object(Primitive::points, {{0, 1e12, 0}, {3e9, 0, 0}, {-1e15, -1e15, 0}, {1e300, 0, 0},
                                                    {0.03125, 0.03125, 0}});
    o.color = Color(1, 1, 1, 1);
    s.objects.push_back(o);
    const RefImage img = render(s, Policy{});
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            INFO("pixel " << x << "," << y);
            const bool drawn = x == 16 && y == 16;
            REQUIRE(img.coverage[test::index(img, x, y)] == (drawn ? Coverage::interior : Coverage::background));
            REQUIRE(img.color.at(x, y) == (drawn ? kWhite : kBlack));
        }
}

TEST_CASE("reference.extreme.tiny_ortho_extent_keeps_the_triangle_around_the_origin_possible_everywhere", "[unit]") {
    // glOrtho(±1e-300): the triangle's vertices land ~1e300 pixels away, the origin inside it at
    // the window's centre, so the triangle covers every pixel. Its vertices' error bounds are as
    // large (and the clipper's intersections, computed next to 1e300, are off by as much), so no
    // pixel is certain; but the triangle's colour must be possible at every one, and the points
    // drawn at the same vertices (all off-screen) nowhere.
    SceneDesc s = unitScene(16);
    s.camera.params = {-1e-300, 1e-300, -1e-300, 1e-300, -1, 1};
    ObjectDesc tri = test::object(Primitive::triangles, {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}});
    tri.color = Color(1, 1, 1, 1);
    s.objects.push_back(tri);
    ObjectDesc points = test::object(Primitive::points, {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}});
    points.color = Color(1, 0, 0, 1);
    s.objects.push_back(points);
    const RefImage img = render(s, Policy{});
    const glm::vec4 red(1.0f, 0.0f, 0.0f, 1.0f);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            INFO("pixel " << x << "," << y);
            const std::vector<glm::vec4> c = test::candidatesOf(img, x, y);
            const bool whitePossible = img.color.at(x, y) == kWhite || std::find(c.begin(), c.end(), kWhite) != c.end();
            REQUIRE(whitePossible);
            REQUIRE(img.color.at(x, y) != red);
            REQUIRE(std::find(c.begin(), c.end(), red) == c.end());
        }
}

TEST_CASE("reference.extreme.clip_coordinates_overflowing_double_draw_nothing", "[unit]") {
    // glOrtho(±1e-300) with vertices at 1e10: their clip coordinates are 1e310, infinite in double
    // (and in GL's float), and the clipper's intersections with them NaN. The reference draws
    // nothing of such a triangle (raster::triangle) instead of converting NaN to int64; the point
    // beside it is off-screen.
    SceneDesc s = unitScene(16);
    s.camera.params = {-1e-300, 1e-300, -1e-300, 1e-300, -1, 1};
    ObjectDesc tri = test::object(Primitive::triangles, {{-1e10, -1, 0}, {1e10, -1, 0}, {0, 1e10, 0}});
    tri.color = Color(1, 1, 1, 1);
    s.objects.push_back(tri);
    ObjectDesc points = test::object(Primitive::points, {{1e10, 0, 0}});
    s.objects.push_back(points);
    const RefImage img = render(s, Policy{});
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            INFO("pixel " << x << "," << y);
            REQUIRE(img.coverage[test::index(img, x, y)] == Coverage::background);
        }
}
