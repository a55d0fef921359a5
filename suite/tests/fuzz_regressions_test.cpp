// Every input the fuzzers found (fuzz/regressions/) stays handled: it loads and renders, or the
// loader rejects it with a positioned SceneError — never another exception or a crash.
#include "glint/reference/render.h"
#include "glint/suite/scene_loader.h"

#include <catch2/catch.hpp>

#include <filesystem>

namespace fs = std::filesystem;

TEST_CASE("suite.fuzz.regressions_load_and_render_or_fail_with_a_scene_error", "[unit]") {
    const fs::path dir = fs::path(GLINT_SOURCE_DIR) / "fuzz" / "regressions";
    int count = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        if (e.path().extension() != ".toml") continue;
        ++count;
        INFO(e.path().string());
        try {
            const glint::SceneDesc scene = glint::suite::loadScene(e.path().string());
            const glint::RefImage image = glint::render(scene, glint::Policy{});
            CHECK(image.color.pixels.size() == std::size_t(scene.width) * std::size_t(scene.height));
        } catch (const glint::suite::SceneError& err) {
            // A rejection must say where: file:line:col.
            CHECK_THAT(std::string(err.what()), Catch::StartsWith(e.path().string() + ":"));
            CHECK(err.line() > 0);
        }
    }
    CHECK(count >= 1);
}
