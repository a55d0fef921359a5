// Policy::windowArithmetic: zink-swiftshader's window positions computed in float, as Mesa's vertex
// program and SwiftShader's vertex routine compute them, decide the snap of a vertex that lies
// within a float rounding of a tie (half a 1/16 px step), and change nothing anywhere else.
#include "glint/reference/render.h"

#include "render_helpers.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace glint;

namespace {

// One Gouraud triangle, unlit, in a 64 × 64 window under glOrtho(−1, 1, −1, 1, −1, 1) (exact in
// float): its apex at window y = 32·(apexY + 1).
SceneDesc apexScene(double apexY) {
    SceneDesc s;
    s.width = s.height = 64;
    s.lighting = false;
    s.depthTest = false;
    s.background = Color(0, 0, 0, 1);
    s.camera.projection = Camera::Projection::ortho;
    s.camera.params = {-1, 1, -1, 1, -1, 1};
    s.objects.push_back(test::object(Primitive::triangles, {{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0, apexY, 0}},
                                     {Color(1, 0, 0, 1), Color(0, 1, 0, 1), Color(0, 0, 1, 1)}));
    return s;
}

Policy exactWindows() {
    Policy p = *Policy::profile("zink-swiftshader");
    p.windowArithmetic = WindowArithmetic::exact;
    return p;
}

double maxDifference(const RefImage& a, const RefImage& b) {
    double worst = 0;
    for (std::size_t i = 0; i < a.color.pixels.size(); ++i)
        for (int c = 0; c < 4; ++c)
            worst = std::max(worst, double(std::abs(a.color.pixels[i][c] - b.color.pixels[i][c])));
    return worst;
}

}  // namespace

TEST_CASE("reference.policy.window_arithmetic.profiles", "[unit]") {
    CHECK(Policy::profile("zink-swiftshader")->windowArithmetic == WindowArithmetic::swiftshaderFloat);
    CHECK(Policy::profile("zink-lavapipe")->windowArithmetic == WindowArithmetic::exact);
    CHECK(Policy::profile("mesa-llvmpipe")->windowArithmetic == WindowArithmetic::exact);
    // An open choice of the implementation's arithmetic: the conformant policy keeps it.
    CHECK(Policy::conformant(*Policy::profile("zink-swiftshader")).windowArithmetic ==
          WindowArithmetic::swiftshaderFloat);
}

TEST_CASE("reference.policy.window_arithmetic.float_decides_a_vertex_near_a_tie", "[unit]") {
    // Apex y = 313/1024 + 1e-9: in double its window y is 41.78125 + 3.2e-8, 16·y = 668.5 + 5e-7,
    // which snaps up to 669. In float the 1e-9 is below half an ulp of y (3e-8), so y is 313/1024
    // exactly and SwiftShader's 504 + 512·y = 660.5 is a tie, rounded to even: 660, i.e. 16·y = 668.
    // The apex sits 1/16 px lower, and the planes through the snapped vertices move every colour.
    const SceneDesc s = apexScene(313.0 / 1024 + 1e-9);
    const RefImage modelled = render(s, *Policy::profile("zink-swiftshader"));
    const RefImage exact = render(s, exactWindows());
    CHECK(maxDifference(modelled, exact) > 1e-3);  // the control: the field is what moves them
}

TEST_CASE("reference.policy.window_arithmetic.no_tie_no_difference", "[unit]") {
    // Apex y = 0.3 + 1e-9: 16·y_window = 666.24…, far from a tie: both arithmetics snap alike.
    const SceneDesc s = apexScene(0.3 + 1e-9);
    CHECK(maxDifference(render(s, *Policy::profile("zink-swiftshader")), render(s, exactWindows())) == 0);
}
