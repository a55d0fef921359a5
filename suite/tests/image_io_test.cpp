#include "glint/suite/image_io.h"

#include <catch2/catch.hpp>

#include <filesystem>

namespace fs = std::filesystem;
using glint::Image;

namespace {

Image gradient(int w, int h) {
    Image img{w, h, std::vector<glm::vec4>(std::size_t(w) * std::size_t(h))};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) img.at(x, y) = glm::vec4(float(x) / float(w), float(y) / float(h), 0.25f, 1.0f);
    return img;
}

fs::path scratch(const std::string& name) {
    fs::path dir = fs::temp_directory_path() / "glint-image-io-test";
    fs::create_directories(dir);
    return dir / name;
}

}  // namespace

TEST_CASE("suite.image_io.exr_round_trip_is_lossless_and_keeps_row_order", "[unit]") {
    const Image img = gradient(7, 5);  // odd sizes catch stride mistakes
    const fs::path p = scratch("rt.exr");
    glint::suite::writeImage(img, p.string());
    const Image back = glint::suite::readImage(p.string());
    REQUIRE(back.width == 7);
    REQUIRE(back.height == 5);
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 7; ++x) {
            INFO("pixel " << x << "," << y);
            REQUIRE(back.at(x, y) == img.at(x, y));
        }
}

TEST_CASE("suite.image_io.png_rounds_to_nearest_8_bit", "[unit]") {
    Image img{1, 1, {glm::vec4(0.5f, 1.0f / 255.0f * 0.49f, 1.0f / 255.0f * 0.51f, 1.0f)}};
    const fs::path p = scratch("rt.png");
    glint::suite::writeImage(img, p.string());
    const Image back = glint::suite::readImage(p.string());
    CHECK(back.at(0, 0).r == Approx(128.0 / 255.0));  // 127.5 rounds up
    CHECK(back.at(0, 0).g == 0.0f);
    CHECK(back.at(0, 0).b == Approx(1.0 / 255.0));
}

TEST_CASE("suite.image_io.missing_and_directory_are_distinct_errors", "[unit]") {
    CHECK_THROWS_WITH(glint::suite::readImage("/nonexistent/x.exr"), Catch::Contains("no such file"));
    CHECK_THROWS_WITH(glint::suite::readImage(fs::temp_directory_path().string()), Catch::Contains("is a directory"));
}

TEST_CASE("suite.image_io.write_leaves_no_temporary_file", "[unit]") {
    const fs::path p = scratch("clean.exr");
    glint::suite::writeImage(gradient(2, 2), p.string());
    for (const auto& e : fs::directory_iterator(p.parent_path()))
        CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
}
