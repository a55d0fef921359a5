// glint_render_bench: frame times of the reference renderer and of a GL backend on one scene
// (default: bench/sphere.toml, a 512×512 lit sphere of 64×64 segments with one positional light
// and specular) in flat, smooth (Gouraud) and Phong shading, and their ratio measured in the same
// run. Not a test: it prints what this machine measures.
//
// Both sides render what `glint check` renders: the reference under the conformant policy of the
// backend's driver, the GL side through the backend (context kept, glFinish and the copy into
// glint's image included). Both start from the same expanded scene and draw into images kept
// from frame to frame: what is timed is scene → pixels, not tessellation or the allocator.
#include "glint/reference/geometry.h"
#include "glint/reference/render.h"
#include "glint/suite/backend.h"
#include "glint/suite/check.h"
#include "glint/suite/scene_loader.h"
#include "glint/suite/timing.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <thread>
#include <vector>

using namespace glint;

int main(int argc, char** argv) {
    std::string scenePath = std::string(GLINT_SOURCE_DIR) + "/bench/sphere.toml";
    int runs = 9, threads = 0;
    std::string backendName = "osmesa";
    std::vector<std::string> modes = {"flat", "smooth", "phong"};
    CLI::App app{"Frame times of the reference and of GL on one scene, per shading mode"};
    app.add_option("SCENE", scenePath, "scene file (default: bench/sphere.toml)");
    app.add_option("--runs", runs, "timed runs per measurement, after one warm-up")->check(CLI::Range(1, 1000));
    app.add_option("--threads", threads, "reference threads (0: all cores)")->check(CLI::NonNegativeNumber);
    app.add_option("--backend", backendName, "osmesa | osmesa-softpipe | egl | … | none (reference only)")->check(CLI::IsMember([] { auto n = suite::backendNames(); n.push_back("none"); return n; }()));
    app.add_option("--modes", modes, "shading modes to time")->check(CLI::IsMember({"flat", "smooth", "phong"}));
    bool sequential = false;
    app.add_flag("--sequential", sequential,
                 "time all reference frames, then all GL frames (each side with warm caches; ref / GL is then the "
                 "ratio of the medians) instead of alternating them");
    CLI11_PARSE(app, argc, argv);

    try {
        SceneDesc scene = suite::loadScene(scenePath);
        const bool withGl = backendName != "none";
        std::unique_ptr<suite::Backend> backend;
        if (withGl) backend = suite::makeBackend(backendName);
        const Policy policy = Policy::conformant(suite::implementationPolicy(withGl ? backendName : "osmesa"));
        const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
        const char* lpThreads = std::getenv("LP_NUM_THREADS");
        fmt::print("{}: {}×{}, reference policy {}, reference threads {}", scenePath, scene.width, scene.height,
                   policy.name, threads > 0 ? unsigned(threads) : cores);
        if (withGl) fmt::print(", GL {} (LP_NUM_THREADS {})", backendName, lpThreads ? lpThreads : "unset: one per core");
        fmt::print(", median of {} runs after a warm-up (min–max); {}\n", runs,
                   sequential ? "one side after the other, ref / GL is the ratio of the medians"
                              : "the two sides alternate, ref / GL is the median of the pairs' ratios");
        fmt::print("{:<7} {:>26} {:>26} {:>20} {:>10}\n", "mode", "reference ms", "GL ms", "ref / GL", "ambiguous");
        auto cell = [](const suite::Timing& t, const char* format) {
            return fmt::format(fmt::runtime(format), t.median, t.min, t.max);
        };
        // The reference keeps its threads and working memory from frame to frame, as a GL context
        // does: neither side allocates or starts threads per timed frame.
        Renderer renderer;
        for (const std::string& name : modes) {
            scene.shadeModel = name == "flat" ? ShadeModel::flat : name == "smooth" ? ShadeModel::smooth : ShadeModel::phong;
            // Both sides draw into images kept from frame to frame, as into a window: what is timed
            // is the rendering, not the allocator (this machine's page faults cost ~10 µs each,
            // and a fresh 4 MB image per frame had doubled llvmpipe's time in one run of three).
            RefImage ref;
            suite::GlImage gl;
            // Both sides start from the expanded scene (tessellated, transforms composed), as a GL
            // application hands GL its vertices: tessellation is timed by neither.
            const ExpandedScene expanded = expandScene(scene);
            auto reference = [&] { renderer.render(scene, expanded, policy, {threads}, ref); };
            suite::PairTiming t;
            if (withGl) {
                auto drawGl = [&] { backend->render(scene, expanded, gl); };
                if (sequential) {
                    t.a = suite::timeIt(runs, reference);
                    t.b = suite::timeIt(runs, drawGl);
                    t.ratio.median = t.a.median / t.b.median;
                } else {
                    t = suite::timePair(runs, reference, drawGl);
                }
            } else {
                t.a = suite::timeIt(runs, reference);
            }
            const auto count = [&](Coverage c) { return std::count(ref.coverage.begin(), ref.coverage.end(), c); };
            const double drawn = double(count(Coverage::interior) + count(Coverage::ambiguous));
            fmt::print("{:<7} {:>26} {:>26} {:>20} {:>8.3f} %\n", name, cell(t.a, "{:.2f} ({:.2f}–{:.2f})"),
                       withGl ? cell(t.b, "{:.2f} ({:.2f}–{:.2f})") : "-",
                       withGl ? cell(t.ratio, sequential ? "{:.2f}" : "{:.2f} ({:.2f}–{:.2f})") : "-",
                       drawn > 0 ? 100.0 * double(count(Coverage::ambiguous)) / drawn : 0.0);
        }
    } catch (const suite::SceneError& e) {
        fmt::print(stderr, "glint_render_bench: {}\n", e.what());
        return 2;
    } catch (const suite::BackendUnavailable& e) {
        fmt::print(stderr, "glint_render_bench: backend unavailable: {}\n", e.what());
        return 3;
    } catch (const std::exception& e) {
        fmt::print(stderr, "glint_render_bench: {}\n", e.what());
        return 2;
    }
    return 0;
}
