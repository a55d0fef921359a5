// The per-pixel candidate store (src/pipeline/band_pixels.h): candidates of one colour are one
// value, so that N coplanar copies of a triangle leave one candidate, not N (each fragment scans
// the list: N of them made a pixel's cost quadratic); each candidate carries the sensitivity of the
// fragments that gave it, and loses it with them.
#include "pipeline/band_pixels.h"

#include <catch2/catch.hpp>

using namespace glint;
using glint::pipeline::BandPixels;
using glint::pipeline::Candidate;
using glint::pipeline::PixelState;

namespace {
PixelSensitivity interpolation(float v) {
    PixelSensitivity s;
    s.interpolation = v;
    return s;
}
}  // namespace

TEST_CASE("reference.band_pixels.equal_colours_merge_into_one_candidate_at_the_nearest_depth", "[unit]") {
    BandPixels band;
    band.reset(1);
    PixelState& px = band[0];
    const glm::vec4 white(1.0f), red(1.0f, 0.0f, 0.0f, 1.0f);
    for (int i = 0; i < 1000; ++i) band.push(px, {white, 0.5 - 0.0001 * (i % 7)}, interpolation(float(i)));
    band.push(px, {red, 0.25}, interpolation(7));
    band.push(px, {white, 0.75}, interpolation(5));
    band.push(px, {red, 0.125}, interpolation(3));
    REQUIRE(band.candidateCount(px) == 2);
    CHECK(band.candidate(px, 0).color == white);
    CHECK(band.candidate(px, 0).zNear == 0.5 - 0.0001 * 6);
    CHECK(band.candidate(px, 1).color == red);
    CHECK(band.candidate(px, 1).zNear == 0.125);
    // Merged candidates keep the largest sensitivity of the fragments that gave them.
    CHECK(band.moreSensitivity(px, 1).interpolation == 7);
    // Erasing what lies surely behind z = 0.3 removes white (nearest 0.4994) and keeps red, which
    // moves to the front with its own sensitivity: white's 999 goes with white.
    band.eraseIf(px, [](const Candidate& c) { return c.zNear > 0.3; });
    REQUIRE(band.candidateCount(px) == 1);
    CHECK(band.candidate(px, 0).color == red);
    PixelSensitivity first;
    (void)band.take(0, first);
    CHECK(first.interpolation == 7);
}

TEST_CASE("reference.band_pixels.distinct_colours_stay_separate_candidates", "[unit]") {
    BandPixels band;
    band.reset(1);
    PixelState& px = band[0];
    for (int i = 0; i < 10; ++i)
        band.push(px, {glm::vec4(float(i) / 16, 0.0f, 0.0f, 1.0f), 0.5}, interpolation(float(10 * i)));
    REQUIRE(band.candidateCount(px) == 10);
    for (std::size_t i = 0; i < 10; ++i) CHECK(band.candidate(px, i).color.r == float(i) / 16);
    for (std::size_t i = 1; i < 10; ++i) CHECK(band.moreSensitivity(px, i).interpolation == float(10 * i));
    // Erasing the odd ones compacts the list; every survivor keeps its own sensitivity.
    band.eraseIf(px, [](const Candidate& c) { return int(c.color.r * 16) % 2 == 1; });
    REQUIRE(band.candidateCount(px) == 5);
    for (std::size_t i = 1; i < 5; ++i) CHECK(band.moreSensitivity(px, i).interpolation == float(20 * i));
    // The first's is take()'s; the pixel is left in its initial state.
    PixelSensitivity first;
    (void)band.take(0, first);
    CHECK(first.interpolation == 0);
    CHECK(band.candidateCount(band[0]) == 0);
}

TEST_CASE("reference.band_pixels.a_deferred_fragment_is_made_only_for_what_still_wants_it", "[unit]") {
    // fragment.cpp defers a Phong first candidate's bound (pushDeferred), and with it the colour of
    // a fragment that is also the pixel's own (pushDeferredOwn); settle() makes what is pending:
    // once at most, never for a candidate erased before or an own colour written over, and as if
    // the fragment had been pushed with it. Negative control: with nothing pending (not deferred,
    // or already made), settle() makes nothing.
    using glint::pipeline::DeferredFragment;
    BandPixels band;
    band.reset(4);
    int made = 0;
    struct Made {
        glm::vec4 color;
        PixelSensitivity sensitivity;
    };
    const auto make = [&](const DeferredFragment& d) {
        ++made;
        return Made{glm::vec4(float(d.primitive) / 16), interpolation(float(d.primitive))};
    };
    const glm::vec4 white(1.0f), red(1.0f, 0.0f, 0.0f, 1.0f);
    // Pixel 0: its bound deferred, then surely hidden: never made.
    band.pushDeferred(band[0], {white, 0.9}, {.primitive = 4, .lambda = {0.2, 0.3, 0.5}});
    band.eraseIf(band[0], [](const Candidate& c) { return c.zNear > 0.5; });
    band.push(band[0], {red, 0.4}, interpolation(2));
    band.settle(band[0], make);
    CHECK(made == 0);
    // Pixel 1: its bound deferred and kept: made once, however often it is settled.
    band.pushDeferred(band[1], {white, 0.3}, {.primitive = 7, .lambda = {1, 0, 0}});
    REQUIRE(band.deferring());
    band.settle(band[1], make);
    band.settle(band[1], make);
    CHECK(made == 1);
    // A second candidate of the same colour merges with the made one: the nearer depth stays.
    band.push(band[1], {white, 0.2}, interpolation(5));
    band.push(band[1], {red, 0.25}, interpolation(1));
    REQUIRE(band.candidateCount(band[1]) == 2);
    CHECK(band.candidate(band[1], 0).zNear == 0.2);
    // Pixel 2: nothing deferred.
    band.push(band[2], {red, 0.5}, interpolation(3));
    band.settle(band[2], make);
    CHECK(made == 1);
    // Pixel 3: its own colour and first candidate deferred; the own colour written over by a
    // nearer fragment, the candidate kept: only the candidate's parts are made into it.
    PixelState& px = band[3];
    px.refSet = true;
    band.pushDeferredOwn(px, 0.6, {.primitive = 8, .lambda = {0, 1, 0}});
    px.refColor = red;
    band.ownColorWritten(px);
    band.settle(px, make);
    CHECK(made == 2);
    CHECK(px.refColor == red);
    CHECK(band.candidate(px, 0).color == glm::vec4(0.5f));
    CHECK(band.candidate(px, 0).zNear == 0.6);
    PixelSensitivity s0, s1, s2, s3;
    (void)band.take(0, s0);
    (void)band.take(1, s1);
    (void)band.take(2, s2);
    (void)band.take(3, s3);
    CHECK(s0.interpolation == 2);
    CHECK(s1.interpolation == 7);
    CHECK(s2.interpolation == 3);
    CHECK(s3.interpolation == 8);
}

TEST_CASE("reference.band_pixels.a_deferred_own_colour_is_made_when_its_candidate_is_hidden", "[unit]") {
    // The reverse: the deferred fragment's candidate erased, its own colour still the pixel's:
    // settle() makes the colour alone.
    using glint::pipeline::DeferredFragment;
    BandPixels band;
    band.reset(1);
    PixelState& px = band[0];
    px.refSet = true;
    band.pushDeferredOwn(px, 0.6, {.primitive = 12, .lambda = {0, 0, 1}});
    band.eraseIf(px, [](const Candidate&) { return true; });
    int made = 0, sensitivities = 0;
    band.settle(px, [&](const DeferredFragment& d) {
        ++made;
        sensitivities += d.firstSensitivity ? 1 : 0;
        return std::pair{glm::vec4(float(d.primitive) / 16), PixelSensitivity{}};
    });
    CHECK(made == 1);
    CHECK(sensitivities == 0);
    CHECK(px.refColor == glm::vec4(0.75f));
    CHECK(band.candidateCount(px) == 0);
}
