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

// Deltas (suite/expectations/mesa-25/): a base file, [[removed]] tables that name its entries, and
// entries of the delta's own.
namespace {

// The base every delta test applies to: four entries of three kinds, lines 1, 7, 12 and 16.
const char* const kBase = R"([[deviation]]
scene = "spot/cutoff_90.toml"
policy = "mesa-llvmpipe"
reason = "base deviation"
source = "s"

[[fail]]
scene = "lighting/diffuse.toml"
draw_path = "vbo"
reason = "base fail vbo"

[[fail]]
scene = "lighting/emission.toml"
reason = "base fail any path"

[[flake]]
scene = "lighting/emission.toml"
framebuffer = "rgba8"
reason = "base flake rgba8"
)";

SceneDesc sceneDrawn(const std::string& path, DrawPath drawPath,
                     FramebufferFormat framebuffer = FramebufferFormat::float32) {
    SceneDesc s = sceneAt(path, framebuffer);
    s.drawPath = drawPath;
    return s;
}

// The reason of the entry that applies, or "" for none.
std::string reasonFor(const Expectations& e, const SceneDesc& s) {
    const Expectation* x = e.find(s, "osmesa");
    return x ? x->reason : std::string();
}

}  // namespace

TEST_CASE("suite.expectations.delta_is_its_entries_then_the_base_less_the_removed", "[unit]") {
    const std::string base = writeTemp("delta-base.toml", kBase);
    const std::string delta = writeTemp("delta.toml", R"(base = "delta-base.toml"

[[removed]]
kind = "fail"
scene = "lighting/diffuse.toml"
draw_path = "vbo"
reason = "fixed"
source = "the fix"

[[skip]]
scene = "lighting/diffuse.toml"
draw_path = "elements"
reason = "delta skip elements"

[[fail]]
scene = "lighting/emission.toml"
draw_path = "immediate"
reason = "delta fail immediate"
)");
    const Expectations e = loadExpectations(delta);
    CHECK(e.base == base);
    REQUIRE(e.files.size() == 2);
    CHECK(e.files[0] == delta);
    CHECK(e.files[1] == base);
    // The delta's two, then the base's four less one, each where its file has it.
    REQUIRE(e.entries.size() == 5);
    CHECK(e.entries[0].where == delta + ":15");
    CHECK(e.entries[1].where == delta + ":10");
    CHECK(e.entries[2].where == base + ":1");
    CHECK(e.entries[3].where == base + ":12");
    CHECK(e.entries[4].where == base + ":16");

    const std::string diffuse = kSceneDir + "lighting/diffuse.toml", emission = kSceneDir + "lighting/emission.toml",
                      cutoff = kSceneDir + "spot/cutoff_90.toml";
    CHECK(reasonFor(e, sceneDrawn(diffuse, DrawPath::vbo)).empty());  // removed
    CHECK(reasonFor(e, sceneDrawn(diffuse, DrawPath::elements)) == "delta skip elements");
    CHECK(reasonFor(e, sceneDrawn(diffuse, DrawPath::arrays)).empty());
    CHECK(reasonFor(e, sceneDrawn(cutoff, DrawPath::arrays)) == "base deviation");  // kept
    // Of two fails that cover the immediate path, the delta's; elsewhere the base's.
    CHECK(reasonFor(e, sceneDrawn(emission, DrawPath::immediate)) == "delta fail immediate");
    CHECK(reasonFor(e, sceneDrawn(emission, DrawPath::vbo)) == "base fail any path");
    CHECK(reasonFor(e, sceneDrawn(emission, DrawPath::vbo, FramebufferFormat::rgba8)) == "base fail any path");

    // A delta that removes nothing and adds nothing is its base.
    const Expectations same = loadExpectations(writeTemp("delta-empty.toml", "base = \"delta-base.toml\"\n"));
    const Expectations plain = loadExpectations(base);
    REQUIRE(same.entries.size() == plain.entries.size());
    for (std::size_t i = 0; i < plain.entries.size(); ++i) CHECK(same.entries[i].where == plain.entries[i].where);
    CHECK(plain.base.empty());

    // To change an entry: remove it, add the new one with its scope.
    const Expectations changed = loadExpectations(writeTemp("delta-change.toml", R"(base = "delta-base.toml"

[[removed]]
kind = "fail"
scene = "lighting/emission.toml"
reason = "restated"
source = "measured"

[[fail]]
scene = "lighting/emission.toml"
reason = "the new wording"
)"));
    CHECK(changed.entries.size() == 4);
    CHECK(reasonFor(changed, sceneDrawn(emission, DrawPath::vbo)) == "the new wording");
}

TEST_CASE("suite.expectations.a_delta_that_does_not_apply_to_its_base_is_a_positioned_error", "[unit]") {
    const std::string base = writeTemp("bad-delta-base.toml", kBase);
    const auto delta = [](const std::string& name, const std::string& body) {
        return writeTemp(name, "base = \"bad-delta-base.toml\"\n\n" + body);
    };
    const std::string removal = "reason = \"r\"\nsource = \"s\"\n";

    // A removal whose draw path is not the base entry's: the entries the base has for the scene.
    const std::string wrongPath =
        delta("d1.toml", "[[removed]]\nkind = \"fail\"\nscene = \"lighting/diffuse.toml\"\ndraw_path = \"arrays\"\n" + removal);
    CHECK_THROWS_WITH(loadExpectations(wrongPath),
                      Catch::StartsWith(wrongPath + ":3:1: removed[0]: expected an entry of the base " + base) &&
                          Catch::Contains("got [[fail]] scene = \"lighting/diffuse.toml\", draw_path = \"arrays\", "
                                          "which it does not have") &&
                          Catch::Contains("its entries for that scene: line 7: [[fail]] scene = "
                                          "\"lighting/diffuse.toml\", draw_path = \"vbo\""));
    // Nor does a scope narrower than the entry's: the scope is the whole of it.
    const std::string narrower = delta(
        "d2.toml", "[[removed]]\nkind = \"fail\"\nscene = \"lighting/emission.toml\"\nframebuffer = \"float\"\n" + removal);
    CHECK_THROWS_WITH(loadExpectations(narrower), Catch::StartsWith(narrower + ":3:1: removed[0]: expected an entry"));
    // The wrong kind.
    const std::string wrongKind =
        delta("d3.toml", "[[removed]]\nkind = \"deviation\"\nscene = \"lighting/diffuse.toml\"\ndraw_path = \"vbo\"\n" + removal);
    CHECK_THROWS_WITH(loadExpectations(wrongKind),
                      Catch::StartsWith(wrongKind + ":3:1: removed[0]") && Catch::Contains("got [[deviation]]"));
    // A scene the base has nothing for.
    const std::string noScene =
        delta("d4.toml", "[[removed]]\nkind = \"skip\"\nscene = \"lighting/ambient.toml\"\n" + removal);
    CHECK_THROWS_WITH(loadExpectations(noScene), Catch::StartsWith(noScene + ":3:1: removed[0]") &&
                                                     Catch::Contains("it has no entry for that scene"));
    // The same entry twice.
    const std::string twice = delta("d5.toml", "[[removed]]\nkind = \"flake\"\nscene = \"lighting/emission.toml\"\n"
                                               "framebuffer = \"rgba8\"\n" + removal +
                                                   "\n[[removed]]\nkind = \"flake\"\nscene = \"lighting/emission.toml\"\n"
                                                   "framebuffer = \"rgba8\"\n" + removal);
    CHECK_THROWS_WITH(loadExpectations(twice), Catch::StartsWith(twice + ":10:1: removed[1]") &&
                                                   Catch::Contains("removed already by removed[0] at " + twice + ":3"));
    // A removal without its reason, source or kind; an unknown key; an unknown kind.
    const std::string noSource = delta("d6.toml", "[[removed]]\nkind = \"fail\"\nscene = \"lighting/emission.toml\"\nreason = \"r\"\n");
    CHECK_THROWS_WITH(loadExpectations(noSource),
                      Catch::StartsWith(noSource + ":3:1: removed[0].source: expected a string, key is missing"));
    const std::string noKind = delta("d7.toml", "[[removed]]\nscene = \"lighting/emission.toml\"\n" + removal);
    CHECK_THROWS_WITH(loadExpectations(noKind), Catch::StartsWith(noKind + ":3:1: removed[0].kind: expected one of "
                                                                           "deviation, fail, flake, skip"));
    const std::string badKind = delta("d8.toml", "[[removed]]\nkind = \"xfail\"\nscene = \"lighting/emission.toml\"\n" + removal);
    CHECK_THROWS_WITH(loadExpectations(badKind), Catch::StartsWith(badKind + ":4:") && Catch::Contains("removed[0].kind"));
    const std::string policyKey = delta(
        "d9.toml", "[[removed]]\nkind = \"fail\"\nscene = \"lighting/emission.toml\"\npolicy = \"spec\"\n" + removal);
    CHECK_THROWS_WITH(loadExpectations(policyKey),
                      Catch::StartsWith(policyKey + ":6:") && Catch::Contains("removed[0].policy: unknown key"));

    // An entry of the delta with the scope of a base entry it does not remove, of the same kind or another.
    const std::string duplicate =
        delta("d10.toml", "[[fail]]\nscene = \"lighting/diffuse.toml\"\ndraw_path = \"vbo\"\nreason = \"again\"\n");
    CHECK_THROWS_WITH(loadExpectations(duplicate),
                      Catch::StartsWith(duplicate + ":3:1: fail[0]: expected a scope that no entry of the base has, got "
                                                    "[[fail]] scene = \"lighting/diffuse.toml\", draw_path = \"vbo\", the "
                                                    "scope of " + base + ":7") &&
                          Catch::Contains("name it in a [[removed]] table too"));
    const std::string otherKind = delta("d11.toml", "[[skip]]\nscene = \"lighting/emission.toml\"\nreason = \"skip\"\n");
    CHECK_THROWS_WITH(loadExpectations(otherKind),
                      Catch::StartsWith(otherKind + ":3:1: skip[0]: expected a scope that no entry of the base has") &&
                          Catch::Contains(base + ":12 ([[fail]] scene = \"lighting/emission.toml\")"));

    // The base: a file that is not there, a delta itself, a malformed one (its own position).
    const std::string noBase = writeTemp("d12.toml", "# a delta\nbase = \"absent.toml\"\n");
    CHECK_THROWS_WITH(loadExpectations(noBase),
                      Catch::StartsWith(noBase + ":2:8: base: expected an expectations file") &&
                          Catch::Contains("got \"absent.toml\""));
    const std::string chained = writeTemp("d13.toml", "base = \"d10.toml\"\n");
    CHECK_THROWS_WITH(loadExpectations(chained),
                      Catch::StartsWith(chained + ":1:8: base: expected a full expectations file, got \"d10.toml\", "
                                                  "itself a delta"));
    const std::string badBase = writeTemp("bad-base2.toml", "[[fail]]\nscene = \"lighting/difuse.toml\"\nreason = \"r\"\n");
    const std::string overBad = writeTemp("d14.toml", "base = \"bad-base2.toml\"\n");
    CHECK_THROWS_WITH(loadExpectations(overBad), Catch::StartsWith(badBase + ":2:") && Catch::Contains("fail[0].scene"));
    const std::string notString = writeTemp("d15.toml", "base = 3\n");
    CHECK_THROWS_WITH(loadExpectations(notString), Catch::StartsWith(notString + ":1:8: base: expected the path"));
    // [[removed]] and base belong to deltas only.
    const std::string removedInFull = writeTemp("full-removed.toml", "[[removed]]\nkind = \"fail\"\nscene = \"a.toml\"\n");
    CHECK_THROWS_WITH(loadExpectations(removedInFull),
                      Catch::StartsWith(removedInFull + ":1:") && Catch::Contains("removed: unknown key") &&
                          Catch::Contains("only in a delta"));
}

// The Mesa 25.0.7 set (tools/mesa_next.sh): a delta per backend over the 22.3.6 file of the same
// name, each of which applies (every removal names a base entry, no entry repeats one's scope).
TEST_CASE("suite.expectations.the_mesa_25_deltas_apply_to_the_mesa_22_3_files", "[unit]") {
    const fs::path dir = fs::path(GLINT_SOURCE_DIR) / "suite/expectations/mesa-25";
    int deltas = 0;
    for (const fs::directory_entry& f : fs::directory_iterator(dir)) {
        if (f.path().extension() != ".toml") continue;
        CAPTURE(f.path().string());
        const fs::path basePath = (dir / ".." / f.path().filename()).lexically_normal();
        const Expectations e = loadExpectations(f.path().string());
        CHECK(e.base == basePath.string());
        const Expectations base = loadExpectations(basePath.string());
        // A delta that changes nothing would be a leftover; each one here removes the back-material entries.
        std::size_t fromBase = 0;
        for (const Expectation& x : e.entries)
            if (x.where.rfind(basePath.string() + ":", 0) == 0) ++fromBase;
        CHECK(fromBase < base.entries.size());
        ++deltas;
    }
    CHECK(deltas == 5);
}
