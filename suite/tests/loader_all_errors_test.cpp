// The loader reports every independent error of a scene file, not only the first (issue 17,
// point 6): in file order, each with the position, key and message it has alone, at most
// kMaxListedErrors of them and then a count; errors that follow from another (a vertex count
// when a vertex is unreadable, a surface's keys when its kind is unknown) are not reported. The
// files are suite/tests/multi_error_scenes/*.toml, each opening with one `# expect: ` line per
// error, as suite/tests/bad_scenes/ has one.
#include "subprocess.h"

#include "glint/suite/scene_loader.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using glint::suite::loadScene;
using glint::suite::parseScene;
using glint::suite::SceneError;

namespace {

const fs::path kDir = fs::path(GLINT_SOURCE_DIR) / "suite" / "tests" / "multi_error_scenes";

std::vector<fs::path> files() {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(kDir))
        if (e.path().extension() == ".toml") out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

// The file's `# expect: ` lines, each prefixed with the file's path: the lines what() must be.
std::vector<std::string> expectedLines(const fs::path& file) {
    std::ifstream in(file);
    std::vector<std::string> out;
    const std::string marker = "# expect: ";
    for (std::string line; std::getline(in, line) && line.rfind(marker, 0) == 0;)
        out.push_back(file.string() + line.substr(marker.size()));
    return out;
}

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

SceneError failure(const std::string& text) {
    try {
        (void)parseScene(text, "t.toml");
    } catch (const SceneError& e) {
        return e;
    }
    FAIL("the scene loaded");
    throw;
}

}  // namespace

TEST_CASE("suite.scene_loader.every_independent_error_is_reported_in_file_order", "[unit]") {
    const std::vector<fs::path> all = files();
    REQUIRE(all.size() >= 2);
    for (const fs::path& file : all) {
        const std::vector<std::string> expected = expectedLines(file);
        INFO(file.string());
        REQUIRE(expected.size() >= 2);
        std::string message;
        std::size_t count = 0;
        std::vector<SceneError> each;
        try {
            (void)loadScene(file.string());
        } catch (const SceneError& e) {
            message = e.what();
            count = e.errorCount();
            each = e.errors();
        }
        CAPTURE(message);
        CHECK(lines(message) == expected);
        CHECK(count == expected.size());
        // Each error on its own carries its position, key and message, the first being the error's own.
        REQUIRE(each.size() == expected.size());
        for (std::size_t i = 0; i < each.size(); ++i) {
            CHECK(each[i].what() == expected[i]);
            CHECK(each[i].errorCount() == 1);
            if (i > 0) CHECK((each[i - 1].line() < each[i].line() ||
                              (each[i - 1].line() == each[i].line() && each[i - 1].column() <= each[i].column())));
        }
    }
}

TEST_CASE("suite.scene_loader.one_error_is_one_line", "[unit]") {
    // The single-error form is unchanged: what() is its line, with no newline.
    const SceneError e = failure("size = [64, 64]\n[material]\nshininess = 300\n");
    CHECK(std::string(e.what()) == "t.toml:3:13: material.shininess: expected GL_SHININESS in [0, 128], got 300");
    CHECK(e.errorCount() == 1);
    CHECK(e.errors().size() == 1);
}

TEST_CASE("suite.scene_loader.errors_beyond_twenty_are_counted_not_listed", "[unit]") {
    // 30 unknown keys in one table, each its own error.
    std::string text = "size = [8, 8]\n[light_model]\n";
    for (int i = 0; i < 30; ++i) text += "k" + std::to_string(100 + i) + " = 1\n";
    const SceneError e = failure(text);
    const std::vector<std::string> shown = lines(e.what());
    CAPTURE(e.what());
    REQUIRE(shown.size() == glint::suite::kMaxListedErrors + 1);
    CHECK(shown[0] == "t.toml:3:1: light_model.k100: expected a key of [light_model], got unknown key `k100` (admitted: "
                      "`ambient`, `local_viewer`, `two_side`, `color_control`)");
    CHECK(shown[19].rfind("t.toml:22:1: light_model.k119: ", 0) == 0);
    CHECK(shown[20] == "t.toml: and 10 more errors");
    CHECK(e.errorCount() == 30);
    CHECK(e.errors().size() == 30);
    // 21 errors: the last line counts one.
    std::string one = "size = [8, 8]\n[light_model]\n";
    for (int i = 0; i < 21; ++i) one += "k" + std::to_string(100 + i) + " = 1\n";
    CHECK(lines(failure(one).what()).back() == "t.toml: and 1 more error");
}

TEST_CASE("suite.scene_loader.a_syntax_error_stops_at_itself", "[unit]") {
    // toml++ stops at the first syntax error: what follows it is not a document, so a wrong key
    // after it is not reported.
    const SceneError e = failure("size = [8, 8\nshininess_of_nothing = 1\n[material\n");
    CHECK(e.errorCount() == 1);
    CHECK_THAT(e.what(), Catch::StartsWith("t.toml:") && Catch::Contains(": TOML syntax: "));
    CHECK(std::string(e.what()).find('\n') == std::string::npos);
}

TEST_CASE("suite.scene_loader.budget_and_effects_wait_for_a_file_without_errors", "[unit]") {
    // Both need the whole scene: an error elsewhere is reported alone, not with an effects
    // mismatch that a half-read scene would show.
    const SceneError e = failure("size = [8, 8]\nlighting = false\neffects = [\"spot\"]\nbackground = [2, 0, 0]\n"
                                 "[[object]]\nvertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\n");
    CHECK(std::string(e.what()) == "t.toml:4:15: background[0]: expected a colour component in [0, 1], got 2");
}

TEST_CASE("cli.render.a_file_with_several_errors_prints_each_and_writes_nothing", "[unit]") {
    const fs::path dir = fs::temp_directory_path() / ("glint-all-errors-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path file = kDir / "independent_errors.toml";
    const std::vector<std::string> expected = expectedLines(file);

    const glint::test::ProcessResult render = glint::test::runGlint({"render", file.string(), "-o", (dir / "out.png").string()});
    CAPTURE(render.out, render.err);
    CHECK(render.exitCode == 2);
    CHECK(lines(render.err) == expected);
    CHECK(fs::is_empty(dir));

    // glint check: the first error on the INPUT-ERROR line, the others indented below it, exit 2.
    const glint::test::ProcessResult check =
        glint::test::runGlint({"check", file.string(), "--jobs", "0", "--report", (dir / "report").string()});
    CAPTURE(check.out, check.err);
    CHECK(check.exitCode == 2);
    std::vector<std::string> printed = lines(check.out);
    REQUIRE(printed.size() >= expected.size());
    CHECK(printed[0] == "INPUT-ERROR     " + expected[0]);
    for (std::size_t i = 1; i < expected.size(); ++i) CHECK(printed[i] == "    " + expected[i]);
    CHECK_THAT(check.out, Catch::Contains("0 passed, 0 failed, 1 input errors"));
    fs::remove_all(dir);
}
