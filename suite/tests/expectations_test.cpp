// Expectation files: the four kinds of entry, their optional scope, which entry a check gets, and
// the positioned errors for an unknown key, kind or scene.
#include "glint/suite/expectations.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace glint;
using namespace glint::suite;

namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
    const fs::path dir = fs::temp_directory_path() / "glint-expectations-test";
    fs::create_directories(dir);
    const fs::path p = dir / name;
    std::ofstream(p) << text;
    return p.string();
}

SceneDesc sceneAt(const std::string& path, FramebufferFormat framebuffer = FramebufferFormat::float32,
                  DrawMode draw = DrawMode::triangles) {
    SceneDesc s;
    s.path = path;
    s.framebuffer = framebuffer;
    s.objects.emplace_back().draw = draw;
    return s;
}

const std::string kSceneDir = std::string(GLINT_SOURCE_DIR) + "/scenes/";

}  // namespace

TEST_CASE("suite.expectations.entries_are_found_by_scene_path_suffix", "[unit]") {
    const std::string p = writeTemp("ok.toml", R"([[deviation]]
scene = "spot/cutoff_90.toml"
policy = "mesa-llvmpipe"
reason = "strict spot boundary"
source = "mesa: src/mesa/main/ffvertex_prog.c"
)");
    const Expectations e = loadExpectations(p);
    REQUIRE(e.entries.size() == 1);
    CHECK(e.entries[0].kind == ExpectationKind::deviation);
    CHECK(e.entries[0].where == p + ":1");
    CHECK(e.find(sceneAt("/abs/glint/scenes/spot/cutoff_90.toml"), "osmesa") != nullptr);
    CHECK(e.find(sceneAt("spot/cutoff_90.toml"), "osmesa") != nullptr);
    CHECK(e.find(sceneAt("/abs/glint/scenes/xspot/cutoff_90.toml"), "osmesa") == nullptr);  // a whole component
    CHECK(e.find(sceneAt("spot/cutoff_15.toml"), "osmesa") == nullptr);
}

TEST_CASE("suite.expectations.malformed_entries_name_the_position_and_key", "[unit]") {
    const std::string unknownPolicy = writeTemp("bad1.toml", "[[deviation]]\nscene = \"a.toml\"\npolicy = \"mesa\"\nreason = \"r\"\nsource = \"s\"\n");
    CHECK_THROWS_WITH(loadExpectations(unknownPolicy), Catch::Contains(":3:") && Catch::Contains("deviation[0].policy"));
    const std::string missingReason = writeTemp("bad2.toml", "[[deviation]]\nscene = \"a.toml\"\npolicy = \"spec\"\nsource = \"s\"\n");
    CHECK_THROWS_WITH(loadExpectations(missingReason), Catch::Contains("deviation[0].reason"));
    const std::string unknownKey = writeTemp("bad3.toml", "[[deviation]]\nscene = \"a.toml\"\npolicy = \"spec\"\nreason = \"r\"\nsource = \"s\"\nwhy = 1\n");
    CHECK_THROWS_WITH(loadExpectations(unknownKey), Catch::Contains(":6:") && Catch::Contains("deviation[0].why"));
}

TEST_CASE("suite.expectations.absent_file_means_none", "[unit]") {
    CHECK(loadExpectations("/nonexistent/glint.toml").entries.empty());
}

TEST_CASE("suite.expectations.fail_flake_skip_are_read_with_their_scope", "[unit]") {
    const std::string p = writeTemp("kinds.toml", R"([[fail]]
scene = "lighting/diffuse.toml"
reason = "a known failure"
framebuffer = "rgba8"

[[flake]]
scene = "lighting/emission.toml"
reason = "sometimes"
backend = "osmesa-softpipe"

[[skip]]
scene = "spot/cutoff_90.toml"
reason = "too slow"
draw = "points"
)");
    const Expectations e = loadExpectations(p);
    REQUIRE(e.entries.size() == 3);
    const auto byKind = [&](ExpectationKind k) {
        for (const Expectation& x : e.entries)
            if (x.kind == k) return x;
        FAIL("no entry of kind " << toString(k));
        return Expectation{};
    };
    const Expectation fail = byKind(ExpectationKind::fail), flake = byKind(ExpectationKind::flake),
                      skip = byKind(ExpectationKind::skip);
    CHECK(fail.where == p + ":1");
    CHECK(fail.reason == "a known failure");
    CHECK(fail.framebuffer == FramebufferFormat::rgba8);
    CHECK(flake.backend == "osmesa-softpipe");
    CHECK(skip.draw == DrawMode::points);
    CHECK(skip.where == p + ":11");

    // Each applies only within its scope.
    const std::string diffuse = kSceneDir + "lighting/diffuse.toml", emission = kSceneDir + "lighting/emission.toml",
                      cutoff = kSceneDir + "spot/cutoff_90.toml";
    CHECK(e.find(sceneAt(diffuse, FramebufferFormat::rgba8), "osmesa") != nullptr);
    CHECK(e.find(sceneAt(diffuse, FramebufferFormat::float32), "osmesa") == nullptr);
    CHECK(e.find(sceneAt(emission), "osmesa-softpipe") != nullptr);
    CHECK(e.find(sceneAt(emission), "osmesa") == nullptr);
    CHECK(e.find(sceneAt(cutoff, FramebufferFormat::float32, DrawMode::points), "osmesa") != nullptr);
    CHECK(e.find(sceneAt(cutoff), "osmesa") == nullptr);
}

TEST_CASE("suite.expectations.skip_then_deviation_then_fail_then_flake", "[unit]") {
    Expectations e;
    e.add(loadExpectations(writeTemp("order.toml", R"([[flake]]
scene = "spot/cutoff_90.toml"
reason = "flake"

[[fail]]
scene = "spot/cutoff_90.toml"
reason = "fail"

[[deviation]]
scene = "spot/cutoff_90.toml"
policy = "mesa-llvmpipe"
reason = "deviation"
source = "s"
)")));
    const SceneDesc s = sceneAt(kSceneDir + "spot/cutoff_90.toml");
    REQUIRE(e.find(s, "osmesa"));
    CHECK(e.find(s, "osmesa")->kind == ExpectationKind::deviation);
    e.add(loadExpectations(writeTemp("order2.toml", "[[skip]]\nscene = \"spot/cutoff_90.toml\"\nreason = \"skip\"\n")));
    CHECK(e.files.size() == 2);
    CHECK(e.find(s, "osmesa")->kind == ExpectationKind::skip);
}

TEST_CASE("suite.expectations.unknown_scene_key_or_kind_is_a_positioned_error", "[unit]") {
    const std::string noScene =
        writeTemp("noscene.toml", "[[fail]]\nreason = \"r\"\nscene = \"lighting/difuse.toml\"\n");
    CHECK_THROWS_WITH(loadExpectations(noScene), Catch::StartsWith(noScene + ":3:") &&
                                                     Catch::Contains("fail[0].scene") &&
                                                     Catch::Contains("\"lighting/difuse.toml\", which is not one"));
    const std::string policyOnFail = writeTemp(
        "policyonfail.toml", "[[fail]]\nscene = \"lighting/diffuse.toml\"\nreason = \"r\"\npolicy = \"spec\"\n");
    CHECK_THROWS_WITH(loadExpectations(policyOnFail),
                      Catch::StartsWith(policyOnFail + ":4:") && Catch::Contains("fail[0].policy: unknown key"));
    const std::string badKind =
        writeTemp("badkind.toml", "[[xfail]]\nscene = \"lighting/diffuse.toml\"\nreason = \"r\"\n");
    CHECK_THROWS_WITH(loadExpectations(badKind),
                      Catch::StartsWith(badKind + ":1:") && Catch::Contains("xfail: unknown key"));
    const std::string badFramebuffer = writeTemp(
        "badfb.toml", "[[skip]]\nscene = \"lighting/diffuse.toml\"\nreason = \"r\"\nframebuffer = \"rgb8\"\n");
    CHECK_THROWS_WITH(loadExpectations(badFramebuffer),
                      Catch::StartsWith(badFramebuffer + ":4:") &&
                          Catch::Contains("skip[0].framebuffer: expected one of float, rgba8"));
    const std::string badBackend = writeTemp(
        "badbackend.toml", "[[flake]]\nscene = \"lighting/diffuse.toml\"\nreason = \"r\"\nbackend = \"swrast\"\n");
    CHECK_THROWS_WITH(loadExpectations(badBackend),
                      Catch::Contains("flake[0].backend: expected one of osmesa, osmesa-softpipe"));
    const std::string notTables = writeTemp("nottables.toml", "fail = \"lighting/diffuse.toml\"\n");
    CHECK_THROWS_WITH(loadExpectations(notTables), Catch::Contains("fail: expected an array of tables ([[fail]])"));
}
