// Determinism. The reference promises (render.h) the same result for every thread count: checked
// byte for byte over the whole catalogue. llvmpipe, with its thread count fixed (LP_NUM_THREADS),
// must repeat itself within a process and across processes, or no failure could be reproduced.
#include "subprocess.h"

#include "glint/reference/geometry.h"
#include "glint/reference/policy.h"
#include "glint/reference/render.h"
#include "glint/suite/backend.h"
#include "glint/suite/image_io.h"
#include "glint/suite/scene_loader.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace glint;

namespace {

const fs::path kSourceDir = GLINT_SOURCE_DIR;

template <class T> bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool sameBytes(const Image& a, const Image& b) {
    return a.width == b.width && a.height == b.height && sameBytes(a.pixels, b.pixels);
}

std::vector<fs::path> catalogue() {
    std::vector<fs::path> out;
    for (const auto& e : fs::recursive_directory_iterator(kSourceDir / "scenes"))
        if (e.path().extension() == ".toml") out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

// The thread count llvmpipe is pinned to. Read by gallium when the first context is created, so it
// must be in the environment before makeBackend; each ctest entry is a process of its own.
constexpr const char* kLpThreads = "2";

}  // namespace

TEST_CASE("reference.render.identical_bytes_for_1_2_and_8_threads_over_the_catalogue", "[unit]") {
    const std::vector<fs::path> scenes = catalogue();
    REQUIRE(scenes.size() >= 10);
    const Policy policy = *Policy::profile("spec");
    for (const fs::path& p : scenes) {
        INFO(p.string());
        const SceneDesc scene = suite::loadScene(p.string());
        const RefImage one = render(scene, policy, RenderOptions{1});
        for (const int threads : {2, 8}) {
            const RefImage many = render(scene, policy, RenderOptions{threads});
            CAPTURE(threads);
            CHECK(sameBytes(one.color, many.color));
            CHECK(sameBytes(one.coverage, many.coverage));
            CHECK(sameBytes(one.candidateBegin, many.candidateBegin));
            CHECK(sameBytes(one.candidates, many.candidates));
        }
    }
}

namespace {

// A few scenes that reach llvmpipe's different paths: fixed-function Gouraud, the Phong program,
// flat shading with a provoking vertex, a positional light with attenuation.
std::vector<fs::path> llvmpipeScenes() {
    return {kSourceDir / "scenes" / "shading" / "gouraud_sphere.toml",
            kSourceDir / "scenes" / "shading" / "phong_spot.toml",
            kSourceDir / "scenes" / "shading" / "flat_triangle_strip_last.toml",
            kSourceDir / "scenes" / "lighting" / "attenuation.toml"};
}

}  // namespace

TEST_CASE("suite.osmesa.llvmpipe_repeats_its_bytes_within_a_process", "[unit]") {
    setenv("LP_NUM_THREADS", kLpThreads, 0);
    std::unique_ptr<suite::Backend> gl;
    try {
        gl = suite::makeBackend("osmesa");
    } catch (const suite::BackendUnavailable& e) {
        FAIL("OSMesa is installed here, so its context must be created: " << e.what());
    }
    const SceneDesc other = suite::loadScene(llvmpipeScenes().back().string());
    const ExpandedScene otherExpanded = expandScene(other);
    for (const fs::path& p : llvmpipeScenes()) {
        for (const auto fb : {FramebufferFormat::float32, FramebufferFormat::rgba8}) {
            INFO(p.string() << (fb == FramebufferFormat::rgba8 ? " rgba8" : " float"));
            SceneDesc scene = suite::loadScene(p.string());
            scene.framebuffer = fb;
            const ExpandedScene expanded = expandScene(scene);
            const Image first = gl->render(scene, expanded).color;
            // Another scene in between, so the second render does not start from the first's state.
            (void)gl->render(other, otherExpanded);
            const Image second = gl->render(scene, expanded).color;
            CHECK(sameBytes(first, second));
            // And not a blank image repeated: something was drawn.
            CHECK(std::any_of(first.pixels.begin(), first.pixels.end(),
                              [&](const glm::vec4& c) { return c != first.pixels.front(); }));
        }
    }
}

TEST_CASE("suite.osmesa.llvmpipe_repeats_its_bytes_across_processes", "[unit]") {
    const fs::path dir = fs::temp_directory_path() / ("glint-determinism-" + std::to_string(getpid()));
    fs::create_directories(dir);
    for (const fs::path& p : llvmpipeScenes()) {
        INFO(p.string());
        std::vector<Image> runs;
        for (int run = 0; run < 2; ++run) {
            // EXR holds the float framebuffer exactly (and an rgba8 one as k/255, also exact).
            const fs::path out = dir / (p.stem().string() + "." + std::to_string(run) + ".exr");
            const test::ProcessResult r = test::runGlint(
                {"render", p.string(), "--backend", "osmesa", "-o", out.string()},
                {std::string("LP_NUM_THREADS=") + kLpThreads});
            CAPTURE(r.exitCode, r.err);
            REQUIRE(r.exitCode == 0);
            runs.push_back(suite::readImage(out.string()));
        }
        CHECK(sameBytes(runs[0], runs[1]));
    }
    fs::remove_all(dir);
}
