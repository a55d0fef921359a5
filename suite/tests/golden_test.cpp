// The golden store: hash, ulp distance, scene keys, the sidecar round trip, the states a golden
// can be in, the stale-temporary cleanup that makes a killed bless recoverable, and the judgement
// of which side moved. The
// bless-under-SIGKILL fault test is bless_test.cpp.
#include "glint/reference/render.h"
#include "glint/suite/golden.h"

#include "glint/suite/format.h"
#include "glint/suite/image_io.h"
#include "glint/suite/scene_loader.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using glint::Image;
namespace gs = glint::suite;

namespace {

fs::path freshDir(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / fmt::format("glint-golden-test-{}-{}", name, getpid());
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

Image ramp(int w, int h) {
    Image img{w, h, std::vector<glm::vec4>(std::size_t(w) * std::size_t(h))};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) img.at(x, y) = glm::vec4(float(x) / float(w), float(y) / float(h), 0.125f, 1.0f);
    return img;
}

float ulpsAbove(float v, int n) {
    for (int i = 0; i < n; ++i) v = std::nextafter(v, 2 * v + 1);
    return v;
}

}  // namespace

TEST_CASE("suite.golden.hash_is_fnv1a64_of_size_and_float_bits", "[unit][golden]") {
    // Expected values from an independent implementation (Python):
    //   fnv(struct.pack('<II', 1, 1) + struct.pack('<4f', 1, 0.5, 0, 1))            = 0x2be19ebafe58b968
    //   fnv(struct.pack('<II', 2, 1) + struct.pack('<4f', .25, .5, .75, 1)
    //                                + struct.pack('<4f', -0.0, 2, 0.001, 0))        = 0x4c09569292af94f9
    // with fnv = FNV-1a 64 (offset 0xcbf29ce484222325, prime 0x100000001b3), which gives the
    // published test vector fnv(b"a") = 0xaf63dc4c8601ec8c.
    const Image one{1, 1, {glm::vec4(1.0f, 0.5f, 0.0f, 1.0f)}};
    CHECK(gs::hashHex(gs::goldenHash(one)) == "2be19ebafe58b968");
    const Image two{2, 1, {glm::vec4(0.25f, 0.5f, 0.75f, 1.0f), glm::vec4(-0.0f, 2.0f, 0.001f, 0.0f)}};
    CHECK(gs::hashHex(gs::goldenHash(two)) == "4c09569292af94f9");
    // −0 and +0 compare equal but are different bits: the hash sees the bits.
    const Image plusZero{2, 1, {two.pixels[0], glm::vec4(0.0f, 2.0f, 0.001f, 0.0f)}};
    CHECK(gs::goldenHash(plusZero) != gs::goldenHash(two));
    // The same pixels as 1×2 instead of 2×1 hash differently: the size is part of the hash.
    const Image tall{1, 2, two.pixels};
    CHECK(gs::goldenHash(tall) != gs::goldenHash(two));
}

TEST_CASE("suite.golden.ulp_distance_counts_representable_floats", "[unit][golden]") {
    CHECK(gs::ulpDistance(1.0f, 1.0f) == 0);
    CHECK(gs::ulpDistance(1.0f, std::nextafter(1.0f, 2.0f)) == 1);
    CHECK(gs::ulpDistance(ulpsAbove(0.3f, 4), 0.3f) == 4);
    CHECK(gs::ulpDistance(0.0f, -0.0f) == 0);
    const float tiny = std::numeric_limits<float>::denorm_min();
    CHECK(gs::ulpDistance(tiny, -tiny) == 2);  // −tiny, −0 = +0, tiny
    // Across the exponent boundary at 1: the float below 1 is 2^-24 away, the one above 2^-23,
    // yet each is one ulp step.
    CHECK(gs::ulpDistance(std::nextafter(1.0f, 0.0f), std::nextafter(1.0f, 2.0f)) == 2);
    CHECK(gs::ulpDistance(std::nanf(""), 1.0f) == std::numeric_limits<std::int64_t>::max());
}

TEST_CASE("suite.golden.scene_key_mirrors_the_scenes_tree", "[unit][golden]") {
    CHECK(gs::sceneKey("scenes/lighting/diffuse.toml") == "lighting/diffuse");
    CHECK(gs::sceneKey("/abs/path/scenes/spot/cutoff_90.toml") == "spot/cutoff_90");
    CHECK(gs::sceneKey("./scenes/./spot/../spot/x.toml") == "spot/x");
    // The nearest "scenes" ancestor wins (a copy of the tree inside another scenes directory).
    CHECK(gs::sceneKey("/tmp/scenes/copy/scenes/normals/a.toml") == "normals/a");
    CHECK(gs::sceneKey("/elsewhere/extra/z.toml") == "extra/z");
    CHECK(gs::goldenImagePath("golden", "lighting/diffuse") == fs::path("golden/lighting/diffuse.exr"));
    CHECK(gs::goldenMetaPath("golden", "lighting/diffuse") == fs::path("golden/lighting/diffuse.json"));
}

TEST_CASE("suite.golden.write_then_read_is_present_and_lossless", "[unit][golden]") {
    const fs::path dir = freshDir("rt");
    const Image img = ramp(7, 5);
    // readGolden checks the recorded policy against goldenPolicy(): a golden of another is inconsistent.
    gs::writeGolden(dir, "group/scene", img, gs::goldenPolicy().name);
    const gs::GoldenLookup g = gs::readGolden(dir, "group/scene");
    INFO(g.problem);
    REQUIRE(g.state == gs::GoldenState::present);
    CHECK(g.golden->meta.scene == "group/scene");
    CHECK(g.golden->meta.policy == gs::goldenPolicy().name);
    CHECK(g.golden->meta.version == GLINT_VERSION);
    CHECK(g.golden->meta.width == 7);
    CHECK(g.golden->meta.height == 5);
    CHECK(g.golden->meta.hash == gs::hashHex(gs::goldenHash(img)));
    CHECK(gs::diffGolden(img, g.golden->image).identical());
    fs::remove_all(dir);
}

TEST_CASE("suite.golden.missing_and_inconsistent_are_told_apart", "[unit][golden]") {
    const fs::path dir = freshDir("states");
    CHECK(gs::readGolden(dir, "a/b").state == gs::GoldenState::missing);

    const Image oldImg = ramp(4, 4);
    gs::writeGolden(dir, "a/b", oldImg, gs::goldenPolicy().name);
    gs::GoldenMeta oldMeta = gs::readGoldenMeta(gs::goldenMetaPath(dir, "a/b"));
    // What a bless killed between its two renames leaves: the new image beside the old sidecar.
    Image newImg = oldImg;
    newImg.at(1, 1).g += 0.25f;
    glint::suite::writeImage(newImg, gs::goldenImagePath(dir, "a/b").string());
    gs::GoldenLookup g = gs::readGolden(dir, "a/b");
    CHECK(g.state == gs::GoldenState::inconsistent);
    CHECK_THAT(g.problem, Catch::Contains("hash"));
    REQUIRE(g.golden);
    CHECK(gs::diffGolden(newImg, g.golden->image).identical());

    gs::writeGoldenMeta(gs::goldenMetaPath(dir, "a/b"), oldMeta);  // unchanged: still inconsistent
    CHECK(gs::readGolden(dir, "a/b").state == gs::GoldenState::inconsistent);
    { std::ofstream(gs::goldenMetaPath(dir, "a/b")) << "{\"scene\": \"a/b\", \"version\": "; }  // truncated
    g = gs::readGolden(dir, "a/b");
    CHECK(g.state == gs::GoldenState::inconsistent);
    fs::remove(gs::goldenMetaPath(dir, "a/b"));
    g = gs::readGolden(dir, "a/b");
    CHECK(g.state == gs::GoldenState::inconsistent);
    CHECK_THAT(g.problem, Catch::Contains("no sidecar"));
    fs::remove_all(dir);
}

TEST_CASE("suite.golden.only_dead_writers_temporaries_are_stale", "[unit][golden]") {
    const fs::path dir = freshDir("stale");
    fs::create_directories(dir / "sub");
    // A pid that ran and is gone: a reaped child of ours.
    const pid_t child = fork();
    if (child == 0) _exit(0);
    REQUIRE(child > 0);
    int status = 0;
    waitpid(child, &status, 0);
    const auto touch = [](const fs::path& p) { std::ofstream(p) << "x"; };
    const fs::path deadExr = dir / "sub" / fmt::format(".scene.tmp{}.exr", child);
    const fs::path deadJson = dir / fmt::format(".scene.tmp{}.json", child);
    const fs::path alive = dir / fmt::format(".scene.tmp{}.json", getpid());  // our own: in progress
    const fs::path notOurs1 = dir / fmt::format("scene.tmp{}.json", child);    // no leading dot
    const fs::path notOurs2 = dir / fmt::format(".scene.tmp{}.png", child);    // not exr/json
    const fs::path golden = dir / "scene.exr";
    for (const fs::path& p : {deadExr, deadJson, alive, notOurs1, notOurs2, golden}) touch(p);

    const std::vector<fs::path> expected{deadJson, deadExr};  // sorted: "/.scene..." < "/sub/..."
    CHECK(gs::staleTemporaries(dir) == expected);
    CHECK(gs::removeStaleTemporaries(dir) == expected);
    CHECK_FALSE(fs::exists(deadExr));
    CHECK_FALSE(fs::exists(deadJson));
    for (const fs::path& p : {alive, notOurs1, notOurs2, golden}) CHECK(fs::exists(p));
    fs::remove_all(dir);
}

TEST_CASE("suite.golden.diff_bound_is_kGoldenUlps", "[unit][golden]") {
    const Image g = ramp(8, 8);
    Image within = g, beyond = g;
    within.at(3, 5).b = ulpsAbove(g.at(3, 5).b, gs::kGoldenUlps);
    beyond.at(6, 2).r = ulpsAbove(g.at(6, 2).r, gs::kGoldenUlps + 1);
    const gs::GoldenDiff dw = gs::diffGolden(within, g), db = gs::diffGolden(beyond, g);
    CHECK(dw.withinBound());
    CHECK_FALSE(dw.identical());
    CHECK(dw.maxUlps == gs::kGoldenUlps);
    CHECK_FALSE(db.withinBound());
    CHECK(db.maxUlps == gs::kGoldenUlps + 1);
    CHECK(db.worstX == 6);
    CHECK(db.worstY == 2);
    CHECK_FALSE(gs::diffGolden(ramp(8, 7), g).withinBound());  // a size change is never within
}

// The judgement a failed check prints, on each of its three answers: no golden (with the bless
// command), the reference equal to its golden (GL moved), the reference away from it.
TEST_CASE("suite.golden.judgement_tells_which_side_moved", "[unit][golden]") {
    const fs::path dir = freshDir("judge");
    const fs::path goldenDir = dir / "golden";
    const std::string path = (dir / "scenes" / "t" / "quad.toml").string();
    const glint::SceneDesc scene = gs::parseScene(
        "size = [16, 8]\nlighting = false\n"
        "[[object]]\ncolor = [0.25, 0.5, 0.75]\n"
        "vertices = [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]]\n"
        "primitive = \"quads\"\n",
        path);
    const std::string key = gs::sceneKey(path);
    REQUIRE(key == "t/quad");

    const gs::GoldenJudgement none = gs::judgeGolden(scene, goldenDir);
    CHECK(none.side == gs::MovedSide::noGolden);
    CHECK(none.detail.find("create it with: glint bless " + path) != std::string::npos);

    const Image reference = glint::render(scene, gs::goldenPolicy()).color;
    REQUIRE(reference.width == 16);
    gs::writeGolden(goldenDir, key, reference, gs::goldenPolicy().name);
    const gs::GoldenJudgement same = gs::judgeGolden(scene, goldenDir);
    CHECK(same.side == gs::MovedSide::gl);
    CHECK(same.diff.identical());
    CHECK(same.detail.find("still equals its golden") != std::string::npos);

    constexpr int kTintX = 5, kTintY = 3;
    Image tinted = reference;
    tinted.at(kTintX, kTintY).r += 0.25f;
    gs::writeGolden(goldenDir, key, tinted, gs::goldenPolicy().name);
    const gs::GoldenJudgement moved = gs::judgeGolden(scene, goldenDir);
    INFO(moved.detail);
    CHECK(moved.side == gs::MovedSide::reference);
    CHECK(moved.diff.worstX == kTintX);
    CHECK(moved.diff.worstY == kTintY);
    CHECK(moved.detail.find(fmt::format("at ({}, {}): ref {} golden {}", kTintX, kTintY,
                                        gs::formatColor(reference.at(kTintX, kTintY)),
                                        gs::formatColor(tinted.at(kTintX, kTintY)))) != std::string::npos);
    fs::remove_all(dir);
}
