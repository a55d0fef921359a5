// Faults in the backend mid-run: a GL error or a context refused for one scene marks that scene
// BACKEND-ERROR with what the backend said, and the run goes on with the others.
#include "subprocess.h"

#include "glint/suite/check.h"
#include "glint/suite/scene_loader.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace glint;
using namespace glint::suite;

namespace {

const fs::path kSourceDir = GLINT_SOURCE_DIR;

// A backend that fails in a chosen way. It never returns an image: the tests below are about
// what checkScene does with the failure, not about pixels.
struct FailingBackend final : Backend {
    enum class Mode { glError, contextRefused } mode;
    explicit FailingBackend(Mode m) : mode(m) {}
    void render(const SceneDesc& scene, const ExpandedScene&, GlImage&) override {
        if (mode == Mode::glError) throw BackendError("GL error GL_OUT_OF_MEMORY after batch 0 in " + scene.path);
        throw BackendUnavailable("OSMesaCreateContextExt refused for " + scene.path);
    }
    std::string name() const override { return "failing"; }
};

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

}  // namespace

TEST_CASE("suite.check.backend_failure_is_the_scenes_outcome_with_the_backends_words", "[unit]") {
    const SceneDesc scene = loadScene((kSourceDir / "scenes" / "lighting" / "diffuse.toml").string());
    const Policy implementation = implementationPolicy("osmesa");
    const Expectations none;

    FailingBackend glError(FailingBackend::Mode::glError);
    SceneCheck c;
    REQUIRE_NOTHROW(c = checkScene(scene, glError, implementation, none));
    CHECK(c.outcome == Outcome::backendError);
    CHECK_FALSE(isSuccess(c.outcome));
    CHECK(c.error == "GL error GL_OUT_OF_MEMORY after batch 0 in " + scene.path);
    CHECK(std::string(toString(c.outcome)) == "BACKEND-ERROR");

    // A context refused mid-run (the backend was created, so it once worked) is the same outcome,
    // not an exception that ends the run.
    FailingBackend refused(FailingBackend::Mode::contextRefused);
    REQUIRE_NOTHROW(c = checkScene(scene, refused, implementation, none));
    CHECK(c.outcome == Outcome::backendError);
    CHECK(c.error == "backend unavailable: OSMesaCreateContextExt refused for " + scene.path);
}

TEST_CASE("cli.check.injected_gl_error_marks_one_scene_and_checks_the_rest", "[unit]") {
    // Three scenes that pass on llvmpipe (the catalogue's conformance tests say so); the middle one
    // gets a real GL_INVALID_ENUM in state setup, from glint_fault_cli, the test build of the CLI
    // whose backend wraps one GL entry point when GLINT_TEST_INJECT_GL_ERROR names a scene
    // (support/cli_gl_error_injection.cpp).
    const std::vector<std::string> scenes = {
        (kSourceDir / "scenes" / "lighting" / "diffuse.toml").string(),
        (kSourceDir / "scenes" / "lighting" / "emission.toml").string(),
        (kSourceDir / "scenes" / "shading" / "gouraud_sphere.toml").string(),
    };
    std::vector<std::string> args{"check"};
    args.insert(args.end(), scenes.begin(), scenes.end());

    const test::ProcessResult r = test::runGlint(args, {"GLINT_TEST_INJECT_GL_ERROR=lighting/emission.toml"}, GLINT_FAULT_CLI);
    CAPTURE(r.exitCode, r.out, r.err);
    const std::vector<std::string> out = lines(r.out);
    std::vector<std::string> sceneLines;  // the first line of each scene's report, before the closing list
    for (const std::string& l : out) {
        if (l == "failures:") break;
        for (const std::string& s : scenes)
            if (l.find(" " + s + " [") != std::string::npos) sceneLines.push_back(l);
    }
    REQUIRE(sceneLines.size() == 3);
    CHECK_THAT(sceneLines[0], Catch::StartsWith("PASS "));
    CHECK_THAT(sceneLines[1], Catch::StartsWith("BACKEND-ERROR ") && Catch::Contains("GL_INVALID_ENUM") &&
                                  Catch::Contains("after state setup"));
    CHECK_THAT(sceneLines[2], Catch::StartsWith("PASS "));
    CHECK_THAT(r.out, Catch::Contains("2 passed, 1 failed, 0 input errors (3 scenes, backend osmesa)"));
    CHECK(r.exitCode == 1);

    // The controls: without the variable the same test build passes the same run, so the failure
    // above is the injection's; and the production `glint` ignores the variable.
    const test::ProcessResult clean = test::runGlint(args, {"GLINT_TEST_INJECT_GL_ERROR="}, GLINT_FAULT_CLI);
    CAPTURE(clean.out);
    CHECK(clean.exitCode == 0);
    CHECK_THAT(clean.out, Catch::Contains("3 passed, 0 failed"));
    const test::ProcessResult production = test::runGlint(args, {"GLINT_TEST_INJECT_GL_ERROR=lighting/emission.toml"});
    CAPTURE(production.out);
    CHECK(production.exitCode == 0);
    CHECK_THAT(production.out, Catch::Contains("3 passed, 0 failed"));
}
