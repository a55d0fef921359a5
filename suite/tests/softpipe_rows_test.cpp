// Which way softpipe's window rows run (policy.h, WindowRows), measured on the driver itself: the
// tolerance model anchors softpipe's planes at the vertex lowest in the driver's own y (vmin), so
// the profile must name the way its rows run. Smooth, unlit triangles of random float colours are
// drawn through the driver under an orthographic projection whose window positions are exact (on
// the 1/16 grid of a 64-pixel window), and every channel of every pixel well inside each one is
// compared bit for bit with an emulation of softpipe's float set-up and evaluation
// (reference/tests/softpipe_emulation.h) taken each way up: the way the profile declares must
// reproduce the driver exactly, and the other way must not (its vmin, and so a0's rounding,
// differs). Each backend is a driver of its own process: hidden from the all-tests run, registered
// by CMake as entries of their own ("[softpipe]", "[egl-softpipe]").
#include "glint/suite/backend.h"
#include "glint/suite/check.h"
#include "softpipe_emulation.h"

#include <catch2/catch.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <array>
#include <cmath>
#include <cstring>
#include <random>

using namespace glint;
using namespace glint::suite;

namespace {

constexpr int kSize = 64;

struct RowsTally {
    long samples = 0;         // channels of pixels well inside a triangle
    long discriminating = 0;  // of them, where the two ways up emulate to different floats
    long matchBottomUp = 0, matchTopDown = 0;
};

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

RowsTally measureRows(const std::string& backendName) {
    std::unique_ptr<Backend> gl;
    try {
        gl = makeBackend(backendName);
    } catch (const BackendUnavailable& e) {
        FAIL("run [" << backendName << "] tests in their own process (ctest does), with the driver installed: "
                     << e.what());
    }
    SceneDesc scene;
    scene.width = scene.height = kSize;
    scene.lighting = false;
    scene.shadeModel = ShadeModel::smooth;
    scene.background = Color(0, 0, 0, 1);
    ExpandedScene expanded;
    // Object coordinates are window coordinates: x/32 − 1 and then ×32 + 32 are exact on the grid.
    expanded.projection = glm::ortho(0.0, double(kSize), 0.0, double(kSize), -1.0, 1.0);
    std::mt19937 rng(1414);
    std::uniform_int_distribution<int> grid(4 * 16, (kSize - 4) * 16);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    RowsTally t;
    for (int n = 0; n < 40; ++n) {
        std::array<glm::dvec2, 3> p;
        for (glm::dvec2& q : p) q = glm::dvec2(grid(rng), grid(rng)) / 16.0;
        const double det = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[1].y - p[0].y);
        if (std::abs(det) < 64 || p[0].y == p[1].y || p[1].y == p[2].y || p[0].y == p[2].y) continue;
        std::array<Color, 3> colour;
        for (Color& c : colour) c = Color(unit(rng), unit(rng), unit(rng), 1.0);
        DrawBatch batch;
        batch.primitive = Primitive::triangles;
        batch.perVertexColor = true;
        for (std::size_t i = 0; i < 3; ++i) batch.vertices.push_back(Vertex{{p[i].x, p[i].y, 0.0}, {0, 0, 1}, colour[i]});
        expanded.batches.assign(1, batch);
        const GlImage out = gl->render(scene, expanded);
        REQUIRE(out.color.width == kSize);
        // The driver's window each way up, and its planes per channel.
        using test::SoftpipeSetup, test::SoftpipeVertex, test::SoftpipePlane;
        const auto vertices = [&](bool topDown) {
            std::array<SoftpipeVertex, 3> v{};
            for (std::size_t i = 0; i < 3; ++i)
                v[i] = {float(p[i].x), topDown ? float(kSize - p[i].y) : float(p[i].y)};
            return v;
        };
        const SoftpipeSetup bottomUp(vertices(false)), topDown(vertices(true));
        std::array<SoftpipePlane, 3> planeUp{}, planeDown{};
        for (int c = 0; c < 3; ++c) {
            const std::array<float, 3> v{float(colour[0][c]), float(colour[1][c]), float(colour[2][c])};
            planeUp[std::size_t(c)] = bottomUp.plane(v);
            planeDown[std::size_t(c)] = topDown.plane(v);
        }
        for (int y = 0; y < kSize; ++y)
            for (int x = 0; x < kSize; ++x) {
                // Well inside (every barycentric ≥ 0.02): no fill rule decides the pixel.
                const double cx = x + 0.5, cy = y + 0.5;
                const double l1 = ((cx - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (cy - p[0].y)) / det;
                const double l2 = ((p[1].x - p[0].x) * (cy - p[0].y) - (cx - p[0].x) * (p[1].y - p[0].y)) / det;
                if (l1 < 0.02 || l2 < 0.02 || 1 - l1 - l2 < 0.02) continue;
                const glm::vec4 got = out.color.at(x, y);
                for (int c = 0; c < 3; ++c) {
                    const float up = planeUp[std::size_t(c)].at(x, y);
                    const float down = planeDown[std::size_t(c)].at(x, kSize - 1 - y);
                    ++t.samples;
                    if (!sameBits(up, down)) ++t.discriminating;
                    if (sameBits(got[c], up)) ++t.matchBottomUp;
                    if (sameBits(got[c], down)) ++t.matchTopDown;
                }
            }
    }
    WARN(backendName << ": " << t.samples << " channel samples, " << t.discriminating
                     << " where the two ways up differ; the driver matches the emulation bottom-up on "
                     << t.matchBottomUp << ", top-down on " << t.matchTopDown);
    return t;
}

// The declared way reproduces the driver on every sample; the other way misses where they differ.
// Measured on Mesa 22.3.6, 28 311 samples, 21 505 discriminating: OSMesa's softpipe matches the
// top-down emulation on all 28 311 and the bottom-up one on 6 806; through a framebuffer object
// (EGL) the other way round.
void checkRows(const std::string& backendName, WindowRows declared) {
    REQUIRE(implementationPolicy(backendName).windowRows == declared);
    const RowsTally t = measureRows(backendName);
    REQUIRE(t.samples > 10000);
    REQUIRE(t.discriminating > 100);
    const bool topDown = declared == WindowRows::topDown;
    CHECK((topDown ? t.matchTopDown : t.matchBottomUp) == t.samples);
    CHECK((topDown ? t.matchBottomUp : t.matchTopDown) <= t.samples - t.discriminating / 2);
}

}  // namespace

TEST_CASE("suite.osmesa_softpipe.rows_run_top_down_as_the_profile_declares", "[.][softpipe][unit]") {
    checkRows("osmesa-softpipe", WindowRows::topDown);
}

TEST_CASE("suite.egl_softpipe.rows_run_bottom_up_as_the_profile_declares", "[.][egl-softpipe][unit]") {
    checkRows("egl-softpipe", WindowRows::bottomUp);
}
