// What checkScene makes of each kind of expectation, with a backend whose answer the test chooses:
// the reference's own image (the scene matches), that image tinted (it fails), or a GL error.
#include "glint/suite/check.h"
#include "glint/suite/scene_loader.h"

#include <catch2/catch.hpp>

#include <string>

using namespace glint;
using namespace glint::suite;

namespace {

// +0.25 red: far outside any derived tolerance.
constexpr float kTint = 0.25f;

struct ChosenBackend final : Backend {
    enum class Answer { match, tinted, glError } answer;
    int calls = 0;
    explicit ChosenBackend(Answer a) : answer(a) {}
    void render(const SceneDesc& scene, const ExpandedScene& expanded, GlImage& out) override {
        ++calls;
        if (answer == Answer::glError) throw BackendError("GL error GL_INVALID_ENUM after batch 0");
        RefImage ref;
        glint::render(scene, expanded, Policy::conformant(implementationPolicy("osmesa")), {}, ref);
        out.color = ref.color;
        if (answer == Answer::tinted)
            for (glm::vec4& p : out.color.pixels) p.r += kTint;
    }
    std::string name() const override { return "osmesa"; }
};

Expectations one(ExpectationKind kind) {
    Expectation x;
    x.kind = kind;
    x.scene = "lighting/diffuse.toml";
    x.reason = "the test's reason";
    x.where = "test.toml:1";
    Expectations e;
    e.entries.push_back(x);
    return e;
}

Outcome outcomeOf(ChosenBackend::Answer answer, const Expectations& expectations) {
    const SceneDesc scene = loadScene(std::string(GLINT_SOURCE_DIR) + "/scenes/lighting/diffuse.toml");
    ChosenBackend backend(answer);
    const SceneCheck c = checkScene(scene, backend, implementationPolicy("osmesa"), expectations);
    CAPTURE(toString(c.outcome), c.error);
    if (c.outcome != Outcome::skip) CHECK(backend.calls == 1);
    return c.outcome;
}

}  // namespace

TEST_CASE("suite.check.the_chosen_backend_passes_and_fails_without_expectations", "[unit]") {
    const Expectations none;
    CHECK(outcomeOf(ChosenBackend::Answer::match, none) == Outcome::pass);
    CHECK(outcomeOf(ChosenBackend::Answer::tinted, none) == Outcome::fail);
    CHECK(outcomeOf(ChosenBackend::Answer::glError, none) == Outcome::backendError);
}

TEST_CASE("suite.check.known_failure_is_xfail_and_a_pass_is_stale", "[unit]") {
    const Expectations fail = one(ExpectationKind::fail);
    CHECK(outcomeOf(ChosenBackend::Answer::tinted, fail) == Outcome::xfail);
    CHECK(outcomeOf(ChosenBackend::Answer::glError, fail) == Outcome::xfail);
    CHECK(outcomeOf(ChosenBackend::Answer::match, fail) == Outcome::xpass);
    CHECK(isSuccess(Outcome::xfail));
    CHECK_FALSE(isSuccess(Outcome::xpass));
    CHECK(std::string(toString(Outcome::xfail)) == "XFAIL");
}

TEST_CASE("suite.check.flake_accepts_either_outcome", "[unit]") {
    const Expectations flake = one(ExpectationKind::flake);
    CHECK(outcomeOf(ChosenBackend::Answer::tinted, flake) == Outcome::flake);
    CHECK(outcomeOf(ChosenBackend::Answer::glError, flake) == Outcome::flake);
    CHECK(outcomeOf(ChosenBackend::Answer::match, flake) == Outcome::pass);
    CHECK(isSuccess(Outcome::flake));
    CHECK(std::string(toString(Outcome::flake)) == "FLAKE");
}

TEST_CASE("suite.check.skip_renders_nothing", "[unit]") {
    const SceneDesc scene = loadScene(std::string(GLINT_SOURCE_DIR) + "/scenes/lighting/diffuse.toml");
    ChosenBackend backend(ChosenBackend::Answer::tinted);
    const Expectations skip = one(ExpectationKind::skip);
    const SceneCheck c = checkScene(scene, backend, implementationPolicy("osmesa"), skip);
    CHECK(c.outcome == Outcome::skip);
    CHECK(backend.calls == 0);
    CHECK(c.reference.color.pixels.empty());
    REQUIRE(c.expectation);
    CHECK(c.expectation->reason == "the test's reason");
    CHECK(isSuccess(Outcome::skip));
    CHECK(std::string(toString(Outcome::skip)) == "SKIP");
}

TEST_CASE("suite.check.an_entry_for_another_backend_does_not_apply", "[unit]") {
    Expectations fail = one(ExpectationKind::fail);
    fail.entries[0].backend = "osmesa-softpipe";
    CHECK(outcomeOf(ChosenBackend::Answer::tinted, fail) == Outcome::fail);
}
