// The per-pixel candidate store (src/pipeline/band_pixels.h): candidates of one colour are one
// value, so that N coplanar copies of a triangle leave one candidate, not N (each fragment scans
// the list: N of them made a pixel's cost quadratic).
#include "pipeline/band_pixels.h"

#include <catch2/catch.hpp>

using namespace glint;
using glint::pipeline::BandPixels;
using glint::pipeline::Candidate;
using glint::pipeline::PixelState;

TEST_CASE("reference.band_pixels.equal_colours_merge_into_one_candidate_at_the_nearest_depth", "[unit]") {
    BandPixels band;
    band.reset(1);
    PixelState& px = band[0];
    const glm::vec4 white(1.0f), red(1.0f, 0.0f, 0.0f, 1.0f);
    for (int i = 0; i < 1000; ++i) band.push(px, {white, 0.5 - 0.0001 * (i % 7)});
    band.push(px, {red, 0.25});
    band.push(px, {white, 0.75});
    band.push(px, {red, 0.125});
    REQUIRE(band.candidateCount(px) == 2);
    CHECK(band.candidate(px, 0).color == white);
    CHECK(band.candidate(px, 0).zNear == 0.5 - 0.0001 * 6);
    CHECK(band.candidate(px, 1).color == red);
    CHECK(band.candidate(px, 1).zNear == 0.125);
    // Erasing what lies surely behind z = 0.3 removes white (nearest 0.4994) and keeps red.
    band.eraseIf(px, [](const Candidate& c) { return c.zNear > 0.3; });
    REQUIRE(band.candidateCount(px) == 1);
    CHECK(band.candidate(px, 0).color == red);
}

TEST_CASE("reference.band_pixels.distinct_colours_stay_separate_candidates", "[unit]") {
    BandPixels band;
    band.reset(1);
    PixelState& px = band[0];
    for (int i = 0; i < 10; ++i) band.push(px, {glm::vec4(float(i) / 16, 0.0f, 0.0f, 1.0f), 0.5});
    REQUIRE(band.candidateCount(px) == 10);
    for (std::size_t i = 0; i < 10; ++i) CHECK(band.candidate(px, i).color.r == float(i) / 16);
}
