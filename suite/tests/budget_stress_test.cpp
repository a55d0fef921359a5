// Stress test of the loader's scene-wide budget (scene_loader.h, SceneBudget): a scene exactly at
// the default budget loads and renders, and the same scene with one more triangle is refused at
// that triangle's [[object]] line. The accepted scene is the largest the default budget admits
// (two 1024 × 1024-segment spheres, 4 194 304 triangles by the count), so this is also where the
// README's peak-memory figure comes from. Hidden from the unit run ([.]): it takes gigabytes and
// tens of seconds; ctest label `stress`.
#include "glint/reference/render.h"
#include "glint/suite/scene_loader.h"

#include <catch2/catch.hpp>

#include <string>

namespace gs = glint::suite;

namespace {

std::string spheres(int count, bool oneMoreTriangle) {
    std::string text = "size = [64, 64]\n[[light]]\nposition = [0, 0, 1, 0]\n";
    for (int i = 0; i < count; ++i)
        text += "\n[[object]]\nsurface = \"sphere\"\nradius = 0.8\nsegments = [1024, 1024]\nnormal = \"parametric\"\n";
    if (oneMoreTriangle) text += "\n[[object]]\nvertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nnormal = \"face\"\n";
    return text;
}

}  // namespace

TEST_CASE("suite.budget.a_scene_at_the_budget_renders_and_one_triangle_more_is_refused", "[.][stress]") {
    const std::string atBudget = spheres(2, false);
    const glint::SceneDesc scene = gs::parseScene(atBudget, "at_budget.toml");
    std::int64_t total = 0;
    for (const auto& o : scene.objects) total += gs::primitiveCount(o);
    CHECK(total == gs::kDefaultMaxScenePrimitives);
    const glint::RefImage image = glint::render(scene, glint::Policy{});
    // The sphere covers the centre, lit from the eye: not the black background.
    CHECK(image.color.at(32, 32).r > 0.1f);

    try {
        (void)gs::parseScene(spheres(2, true), "over_budget.toml");
        FAIL("accepted a scene over the budget");
    } catch (const gs::SceneError& e) {
        INFO(e.what());
        CHECK(e.key() == "object[2]");
        CHECK(e.line() == 17);
        CHECK_THAT(e.message(), Catch::Contains("at most 4194304") && Catch::Contains("got 4194305"));
    }
}
