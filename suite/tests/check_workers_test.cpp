// glint check's worker processes: a scene that crashes the backend's process or hangs in it costs
// that scene alone (CRASH, TIMEOUT), a fresh worker checks the rest, and the outcomes and their
// order are the same for every --jobs. The faults are glint_fault_cli's (the test build of the CLI,
// support/cli_gl_error_injection.cpp): GLINT_TEST_CRASH_SCENE aborts while drawing a scene,
// GLINT_TEST_HANG_SCENE never returns from drawing one.
#include "subprocess.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path kSourceDir = GLINT_SOURCE_DIR;

std::string scene(const char* relative) { return (kSourceDir / "scenes" / relative).string(); }

// Each scene's first line, by scene, in the order printed (before the closing failure list).
std::vector<std::pair<std::string, std::string>> outcomes(const std::string& out, const std::vector<std::string>& scenes) {
    std::vector<std::pair<std::string, std::string>> found;
    std::istringstream in(out);
    for (std::string l; std::getline(in, l);) {
        if (l == "failures:") break;
        for (const std::string& s : scenes)
            if (l.find(" " + s + " [") != std::string::npos) found.emplace_back(s, l.substr(0, l.find(' ')));
    }
    return found;
}

}  // namespace

TEST_CASE("cli.check.crash_and_hang_cost_their_scenes_alone_for_every_jobs", "[unit]") {
    const std::vector<std::string> scenes = {scene("lighting/diffuse.toml"), scene("lighting/emission.toml"),
                                             scene("shading/gouraud_sphere.toml"), scene("lighting/positional.toml"),
                                             scene("lighting/shininess_10.toml")};
    const std::vector<std::string> faults = {"GLINT_TEST_CRASH_SCENE=lighting/emission.toml",
                                             "GLINT_TEST_HANG_SCENE=shading/gouraud_sphere.toml"};
    const std::vector<std::pair<std::string, std::string>> expected = {
        {scenes[0], "PASS"}, {scenes[1], "CRASH"}, {scenes[2], "TIMEOUT"}, {scenes[3], "PASS"}, {scenes[4], "PASS"}};
    const fs::path dir = fs::temp_directory_path() / ("glint-workers-" + std::to_string(getpid()));
    fs::remove_all(dir);

    for (const char* jobs : {"1", "2"}) {
        DYNAMIC_SECTION("--jobs " << jobs) {
            const fs::path out = dir / jobs;
            std::vector<std::string> args{"check"};
            args.insert(args.end(), scenes.begin(), scenes.end());
            for (const std::string& a : {std::string("--jobs"), std::string(jobs), std::string("--timeout"), std::string("5"),
                                         std::string("--json"), (out / "run.json").string(), std::string("--junit"),
                                         (out / "run.xml").string(), std::string("--report"), (out / "report").string()})
                args.push_back(a);
            const glint::test::ProcessResult r = glint::test::runGlint(args, faults, GLINT_FAULT_CLI);
            CAPTURE(r.exitCode, r.out, r.err);
            // In scene order, whichever worker finished first; with --jobs 1 the scenes after the
            // crash and the hang pass, so a fresh worker took over each time.
            CHECK(outcomes(r.out, scenes) == expected);
            CHECK(r.exitCode == 1);
            CHECK_THAT(r.out, Catch::Contains("3 passed, 2 failed, 0 input errors (5 scenes, backend osmesa)"));
            // The crash names its signal and the worker's last stderr line; the hang its limit.
            CHECK_THAT(r.out, Catch::Contains("worker killed by signal 6 (SIGABRT"));
            CHECK_THAT(r.out, Catch::Contains("| test backend: injected abort while drawing " + scenes[1]));
            CHECK_THAT(r.out, Catch::Contains("no result within 5 s (--timeout); worker killed"));
            // The reports carry them.
            const std::string json = glint::test::slurp(out / "run.json");
            CHECK_THAT(json, Catch::Contains("\"outcome\": \"CRASH\"") && Catch::Contains("\"outcome\": \"TIMEOUT\"") &&
                                 Catch::Contains("\"CRASH\": 1") && Catch::Contains("\"TIMEOUT\": 1"));
            const std::string junit = glint::test::slurp(out / "run.xml");
            CHECK_THAT(junit, Catch::Contains("<error type=\"CRASH\" message=\"worker killed by signal 6 (SIGABRT") &&
                                  Catch::Contains("<error type=\"TIMEOUT\" message=\"no result within 5 s"));
            const std::string html = glint::test::slurp(out / "report" / "index.html");
            CHECK_THAT(html, Catch::Contains("data-verdict=crash") && Catch::Contains("data-verdict=timeout"));
        }
    }

    SECTION("controls") {
        // Without the faults the same test build passes the same scenes: the failures above are
        // the injections'.
        std::vector<std::string> args{"check"};
        args.insert(args.end(), scenes.begin(), scenes.end());
        args.push_back("--jobs");
        args.push_back("2");
        const glint::test::ProcessResult clean = glint::test::runGlint(args, {}, GLINT_FAULT_CLI);
        CAPTURE(clean.out, clean.err);
        CHECK(clean.exitCode == 0);
        CHECK_THAT(clean.out, Catch::Contains("5 passed, 0 failed"));
        // In one process (--jobs 0) nothing isolates the abort: the run itself dies with it.
        std::vector<std::string> inProcess{"check", scenes[0], scenes[1], scenes[3], "--jobs", "0"};
        const glint::test::ProcessResult died = glint::test::runGlint(inProcess, {faults[0]}, GLINT_FAULT_CLI);
        CAPTURE(died.out, died.err);
        CHECK(died.exitCode == 128 + 6);
        CHECK_THAT(died.out, !Catch::Contains(scenes[3]));
        const glint::test::ProcessResult help = glint::test::runGlint({"check", "--help"});
        CHECK_THAT(help.out, Catch::Contains("--jobs") && Catch::Contains("CRASH") && Catch::Contains("--timeout") &&
                                 Catch::Contains("TIMEOUT"));
    }
    fs::remove_all(dir);
}
