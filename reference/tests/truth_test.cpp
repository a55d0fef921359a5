// The ray-cast truth of the accuracy study: hits against hand-derived distances, and a smoke run
// of the study's code path (one repetition, 32×32) checking properties, not timings.
#include "glint/reference/accuracy.h"
#include "glint/reference/truth.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace glint;

TEST_CASE("reference.truth.ray_sphere_closed_form", "[unit]") {
    // From (0,0,3) down −z onto the sphere r = 0.9: the near hit is z = 0.9, t = 3 − 0.9 = 2.1.
    const auto t = raySphere({0, 0, 3}, {0, 0, -1}, 0.9L);
    REQUIRE(t.has_value());
    CHECK(std::abs(*t - 2.1L) < 1e-15L);
    // Offset by 1 > r sideways: a miss.
    CHECK_FALSE(raySphere({1, 0, 3}, {0, 0, -1}, 0.9L).has_value());
    // From inside (the origin): the exit at t = r.
    CHECK(std::abs(*raySphere({0, 0, 0}, {1, 0, 0}, 0.9L) - 0.9L) < 1e-15L);
}

TEST_CASE("reference.truth.ray_torus_hand_derived", "[unit]") {
    const long double R = 0.65L, r = 0.3L;
    // Down the axis through the hole (radius R − r = 0.35): no hit.
    CHECK_FALSE(rayTorus({0, 0, 3}, {0, 0, -1}, R, r).has_value());
    // Above the centre circle (x = R): the top of the tube, z = r, so t = 3 − 0.3 = 2.7.
    const auto top = rayTorus({0.65, 0, 3}, {0, 0, -1}, R, r);
    REQUIRE(top.has_value());
    CHECK(std::abs(*top - 2.7L) < 1e-12L);
    // Along −x in the plane z = 0 from x = 5: the outer equator x = R + r = 0.95, t = 4.05; the
    // direction's length (2) divides t.
    const auto outer = rayTorus({5, 0, 0}, {-2, 0, 0}, R, r);
    REQUIRE(outer.has_value());
    CHECK(std::abs(*outer - 4.05L / 2) < 1e-12L);
}

TEST_CASE("reference.truth.study_smoke", "[unit]") {
    const SceneDesc scene = studyScene({SurfaceKind::sphere, 1, 128, 32});
    const LitImage truth = renderTruth(scene);
    const ErrorStats self = compareToTruth(truth, truth);
    CHECK(self.compared > 0);
    CHECK(self.maxLsb == 0);
    CHECK(self.coverageMismatch == 0);

    // The study converges to the truth: each doubling of the segments cuts the mean error (the
    // tessellation error is O(h²)). Float against long double is not a usable property end to
    // end: at 256 segments both are within 3e-6 LSB of each other under a 5.5e-3 LSB tessellation
    // error, in either order; accuracy_isolation_test.cpp orders them on the isolated truth.
    double previous = 1e300;
    for (int segments : {16, 32, 64}) {
        AccuracyConfig c;
        c.segments = segments;
        const ErrorStats e = compareToTruth(renderStudy(scene, c), truth);
        CAPTURE(segments, e.meanLsb, previous);
        CHECK(e.compared > 0);
        CHECK(e.meanLsb < previous);
        previous = e.meanLsb;
    }
}
