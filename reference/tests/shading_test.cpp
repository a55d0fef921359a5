// Shading: constant lighting, Gouraud barycentrics, perspective correction, the scanline method's
// lack of rotation invariance, Phong convergence against an analytic sphere.
#include "glint/reference/render.h"

#include "glint/reference/geometry.h"
#include "render_helpers.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace glint;

TEST_CASE("reference.shading.flat_plane_directional_light_is_uniform", "[unit]") {
    // Plane z = 0 facing +z, directional light towards (1, 2, 2)/3 (so n·VP = 2/3), light ambient
    // 0, model ambient 0.2, material ambient 0.2 and diffuse (0.8, 0.6, 0.4), no specular:
    // c = 0.2·0.2 + (2/3)·d_cm = (0.04 + 0.5333…, 0.04 + 0.4, 0.04 + 0.2666…) for every pixel and
    // every shading model.
    const glm::vec4 expected(0.04f + 0.8f * 2 / 3, 0.04f + 0.6f * 2 / 3, 0.04f + 0.4f * 2 / 3, 1.0f);
    SceneDesc s;
    s.width = s.height = 32;
    LightDesc l;
    l.light = Light::defaults(0);
    l.position = {1, 2, 2, 0};
    s.lights.push_back(l);
    s.frontMaterial.diffuse = Color(0.8, 0.6, 0.4, 1);
    s.objects.push_back(test::object(Primitive::quads, {{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}}));
    for (ShadeModel m : {ShadeModel::flat, ShadeModel::smooth, ShadeModel::phong}) {
        s.shadeModel = m;
        const RefImage img = render(s, Policy{});
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 32; ++x) {
                INFO("model " << int(m) << " pixel " << x << "," << y);
                const glm::vec4 c = img.color.at(x, y);
                CAPTURE(c.r, c.g, c.b, expected.r, expected.g, expected.b);
                REQUIRE(img.coverage[test::index(img, x, y)] == Coverage::interior);
                for (int k = 0; k < 4; ++k) REQUIRE(c[k] == Approx(expected[k]).margin(1e-6));
            }
    }
}

TEST_CASE("reference.shading.gouraud_triangle_is_barycentric", "[unit]") {
    // v0 (0,0) red, v1 (16,0) green, v2 (0,16) blue; at centre (x, y): λ1 = x/16, λ2 = y/16,
    // λ0 = 1 − λ1 − λ2. (3.5, 5.5): (0.4375, 0.21875, 0.34375); (10.5, 2.5): (0.1875, 0.65625, 0.15625).
    SceneDesc s = test::windowScene(16, 16);
    s.objects.push_back(test::object(Primitive::triangles, {{0, 0, 0}, {16, 0, 0}, {0, 16, 0}},
                                     {Color(1, 0, 0, 1), Color(0, 1, 0, 1), Color(0, 0, 1, 1)}));
    const RefImage img = render(s, Policy{});
    struct Expect {
        int x, y;
        glm::vec3 rgb;
    };
    for (const Expect& e : {Expect{3, 5, {0.4375f, 0.21875f, 0.34375f}}, Expect{10, 2, {0.1875f, 0.65625f, 0.15625f}}}) {
        const glm::vec4 c = img.color.at(e.x, e.y);
        INFO("pixel " << e.x << "," << e.y);
        CAPTURE(c.r, c.g, c.b);
        for (int k = 0; k < 3; ++k) REQUIRE(c[k] == Approx(e.rgb[k]).margin(1e-6));
    }
}

namespace {

// A plane receding from z = −2 (y = −1) to z = −6 (y = 1), red 0 at the near edge and 1 at the far
// one, seen through glFrustum(−1, 1, −1, 1, 1, 10).
SceneDesc recedingQuad(Camera::Projection projection) {
    SceneDesc s = test::windowScene(32, 32);
    s.camera.projection = projection;
    s.camera.params = projection == Camera::Projection::frustum ? std::array<double, 6>{-1, 1, -1, 1, 1, 10}
                                                                : std::array<double, 6>{-1, 1, -1, 1, -10, 10};
    s.objects.push_back(test::object(Primitive::quads, {{-1, -1, -2}, {1, -1, -2}, {1, 1, -6}, {-1, 1, -6}},
                                     {Color(0, 0, 0, 1), Color(0, 0, 0, 1), Color(1, 0, 0, 1), Color(1, 0, 0, 1)}));
    return s;
}

}  // namespace

TEST_CASE("reference.shading.perspective_correct_differs_from_linear_where_it_must", "[unit]") {
    // Truth: the eye ray through centre (x_n, y_n) in NDC is s·(x_n, y_n, −1); the plane is
    // z = −4 − 2y, so s = 4/(1 − 2·y_n), y = s·y_n and red = (y + 1)/2.
    const SceneDesc s = recedingQuad(Camera::Projection::frustum);
    Policy perspective, linear;
    linear.colorInterpolation = Interpolation::linear;
    const RefImage p = render(s, perspective), l = render(s, linear);
    double worstPerspective = 0, worstLinear = 0;
    int checked = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            if (p.coverage[test::index(p, x, y)] != Coverage::interior) continue;
            const double yn = (y + 0.5) / 16 - 1;
            const double t = (4 / (1 - 2 * yn) * yn + 1) / 2;
            worstPerspective = std::max(worstPerspective, std::abs(p.color.at(x, y).r - t));
            worstLinear = std::max(worstLinear, std::abs(l.color.at(x, y).r - t));
            ++checked;
        }
    CAPTURE(worstPerspective, worstLinear, checked);
    REQUIRE(checked > 100);
    REQUIRE(worstPerspective < 1e-5);
    REQUIRE(worstLinear > 0.02);
}

TEST_CASE("reference.shading.perspective_and_linear_agree_under_ortho", "[unit]") {
    // With w = 1 everywhere, dividing by w changes nothing.
    const SceneDesc s = recedingQuad(Camera::Projection::ortho);
    Policy perspective, linear;
    linear.colorInterpolation = Interpolation::linear;
    const RefImage p = render(s, perspective), l = render(s, linear);
    double worst = 0;
    for (std::size_t i = 0; i < p.color.pixels.size(); ++i)
        for (int k = 0; k < 4; ++k) worst = std::max(worst, double(std::abs(p.color.pixels[i][k] - l.color.pixels[i][k])));
    CAPTURE(worst);
    REQUIRE(worst < 1e-6);
}

TEST_CASE("reference.shading.scanline_polygon_is_not_rotation_invariant", "[unit]") {
    // A square polygon (±0.7) with red only at v2 = (0.7, 0.7); u, v ∈ [0, 1] its object-space
    // coordinates. The fan from v0 interpolates red = min(u, v) (v below the diagonal v0–v2, u
    // above), whatever the rotation. The scanline-trapezoid method on the axis-aligned square gives
    // the bilinear u·v (edges: 0 on the left, v on the right; span: u·v), but once the square is
    // rotated its scanlines cut it differently: the result is then neither.
    SceneDesc s;
    s.width = s.height = 32;
    s.lighting = false;
    s.depthTest = false;
    s.objects.push_back(test::object(Primitive::polygon, {{-0.7, -0.7, 0}, {0.7, -0.7, 0}, {0.7, 0.7, 0}, {-0.7, 0.7, 0}},
                                     {Color(0, 0, 0, 1), Color(0, 0, 0, 1), Color(1, 0, 0, 1), Color(0, 0, 0, 1)}));
    auto worstAgainst = [&](PolygonMode mode, double angleDeg, auto&& truth) {
        SceneDesc r = s;
        r.objects[0].transform = {TransformOp{TransformOp::Kind::rotate, {0, 0, 1}, angleDeg}};
        Policy p;
        p.polygonMode = mode;
        const RefImage img = render(r, p);
        const double c = std::cos(angleDeg * 3.14159265358979323846 / 180), sn = std::sin(angleDeg * 3.14159265358979323846 / 180);
        double worst = 0;
        int n = 0;
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 32; ++x) {
                if (img.coverage[test::index(img, x, y)] != Coverage::interior) continue;
                const double wx = (x + 0.5) / 16 - 1, wy = (y + 0.5) / 16 - 1;
                const double ox = c * wx + sn * wy, oy = -sn * wx + c * wy;  // inverse rotation
                const double u = (ox + 0.7) / 1.4, v = (oy + 0.7) / 1.4;
                worst = std::max(worst, std::abs(img.color.at(x, y).r - truth(u, v)));
                ++n;
            }
        REQUIRE(n > 300);
        return worst;
    };
    auto bilinear = [](double u, double v) { return u * v; };
    auto fan = [](double u, double v) { return std::min(u, v); };
    const double fan0 = worstAgainst(PolygonMode::fanFromV0, 0, fan);
    const double fan30 = worstAgainst(PolygonMode::fanFromV0, 30, fan);
    const double scan0 = worstAgainst(PolygonMode::scanlineTrapezoid, 0, bilinear);
    const double scan30 = worstAgainst(PolygonMode::scanlineTrapezoid, 30, bilinear);
    const double scan30fan = worstAgainst(PolygonMode::scanlineTrapezoid, 30, fan);
    CAPTURE(fan0, fan30, scan0, scan30, scan30fan);
    CHECK(fan0 < 1e-5);
    CHECK(fan30 < 1e-5);
    CHECK(scan0 < 1e-5);
    CHECK(scan30 > 0.01);
    CHECK(scan30fan > 0.01);
}

TEST_CASE("reference.shading.phong_converges_to_the_analytic_sphere", "[unit]") {
    // Truth per pixel: the eye ray (ortho: straight down −z) meets the unit sphere at
    // z = √(1 − x² − y²) with normal (x, y, z); diffuse from a directional light (0, 0, 1) is n_z·0.8
    // plus 0.04 ambient. The tessellated sphere's Phong render approaches it as segments double:
    // the mean error falls by well over 2 per doubling (chord error is O(h²)).
    SceneDesc s;
    s.width = s.height = 64;
    s.shadeModel = ShadeModel::phong;
    s.camera.params = {-1.25, 1.25, -1.25, 1.25, -10, 10};
    LightDesc l;
    l.light = Light::defaults(0);
    s.lights.push_back(l);
    std::vector<double> errors;
    for (int segments : {8, 16, 32}) {
        s.objects = {test::uvSphere(1.0, 2 * segments, segments)};
        const RefImage img = render(s, Policy{});
        double sum = 0;
        int n = 0;
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x) {
                const double wx = ((x + 0.5) / 32 - 1) * 1.25, wy = ((y + 0.5) / 32 - 1) * 1.25;
                const double r2 = wx * wx + wy * wy;
                if (r2 > 0.8 || img.coverage[test::index(img, x, y)] != Coverage::interior) continue;
                const double truth = 0.04 + 0.8 * std::sqrt(1 - r2);
                sum += std::abs(img.color.at(x, y).r - truth);
                ++n;
            }
        errors.push_back(sum / n);
    }
    CAPTURE(errors[0], errors[1], errors[2]);
    REQUIRE(errors[1] < errors[0] / 2.5);
    REQUIRE(errors[2] < errors[1] / 2.5);
}

TEST_CASE("reference.shading.phong_converges_on_the_tessellated_sphere_surface", "[unit]") {
    // The same analytic truth as above, now through expandScene's tessellate() (surface = sphere,
    // parametric normals): the mean error of the Phong render falls by well over 2 per doubling.
    SceneDesc s;
    s.width = s.height = 64;
    s.shadeModel = ShadeModel::phong;
    s.camera.params = {-1.25, 1.25, -1.25, 1.25, -10, 10};
    LightDesc l;
    l.light = Light::defaults(0);
    s.lights.push_back(l);
    std::vector<double> errors;
    for (int segments : {8, 16, 32}) {
        ObjectDesc o;
        SurfaceDesc sphere;
        sphere.kind = SurfaceKind::sphere;
        sphere.radius = 1.0;
        sphere.segments = {2 * segments, segments};
        o.surface = sphere;
        o.normalSource = NormalSource::parametric;
        s.objects = {o};
        const RefImage img = render(s, Policy{});
        double sum = 0;
        int n = 0;
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x) {
                const double wx = ((x + 0.5) / 32 - 1) * 1.25, wy = ((y + 0.5) / 32 - 1) * 1.25;
                const double r2 = wx * wx + wy * wy;
                if (r2 > 0.8 || img.coverage[test::index(img, x, y)] != Coverage::interior) continue;
                sum += std::abs(img.color.at(x, y).r - (0.04 + 0.8 * std::sqrt(1 - r2)));
                ++n;
            }
        REQUIRE(n > 1000);
        errors.push_back(sum / n);
    }
    CAPTURE(errors[0], errors[1], errors[2]);
    REQUIRE(errors[1] < errors[0] / 2.5);
    REQUIRE(errors[2] < errors[1] / 2.5);
}
