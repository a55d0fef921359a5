#include "glint/suite/image_diff.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using glint::Image;
using namespace glint::suite;

namespace {
Image flat(int w, int h, glm::vec4 c) { return Image{w, h, std::vector<glm::vec4>(std::size_t(w * h), c)}; }
}  // namespace

TEST_CASE("suite.image_diff.statistics_match_hand_values", "[unit]") {
    // 2×2 images, one pixel's red channel off by 0.5: over 16 channel values the mean error is
    // 0.5/16 = 0.03125, the RMS is sqrt(0.25/16) = 0.125, PSNR = 20·log10(1/0.125) = 18.0618 dB.
    Image a = flat(2, 2, glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
    Image b = a;
    b.at(1, 0).r += 0.5f;
    const DiffStats s = diffImages(a, b, 0.1);
    CHECK(s.maxError == Approx(0.5));
    CHECK(s.meanError == Approx(0.03125));
    CHECK(s.rmsError == Approx(0.125));
    CHECK(s.psnr == Approx(18.0618).epsilon(1e-4));
    CHECK(s.countOver == 1);
    CHECK(s.pixels == 4);
    CHECK(s.worstB.r == Approx(0.75));
}

TEST_CASE("suite.image_diff.identical_images_have_infinite_psnr", "[unit]") {
    const Image a = flat(3, 3, glm::vec4(0.1f));
    const DiffStats s = diffImages(a, a, 0.0);
    CHECK(s.maxError == 0.0);
    CHECK(s.countOver == 0);
    CHECK(std::isinf(s.psnr));
}

TEST_CASE("suite.image_diff.nan_pixels_are_counted", "[unit]") {
    Image a = flat(2, 1, glm::vec4(0.0f));
    a.at(0, 0).g = std::numeric_limits<float>::quiet_NaN();
    a.at(1, 0).a = std::numeric_limits<float>::infinity();
    CHECK(nonFiniteCount(a) == 2);
}

TEST_CASE("suite.image_diff.heatmap_separates_within_from_far_out", "[unit]") {
    // Three pixels: no error (black), error exactly τ, error 50·τ. The last two must both be
    // coloured and differ from each other.
    const double tau = 1e-3;
    Image a = flat(3, 1, glm::vec4(0.5f));
    Image b = a;
    b.at(1, 0).r += float(tau);
    b.at(2, 0).r += float(50 * tau);
    const Image h = heatmap(a, b, tau);
    CHECK(h.at(0, 0) == glm::vec4(0, 0, 0, 1));
    CHECK(h.at(1, 0) != glm::vec4(0, 0, 0, 1));
    CHECK(h.at(2, 0) != h.at(1, 0));
}
