// glint compare: two runs' JSON reports, written by the report writer itself, read back and set
// side by side; and the command's exit codes.
#include "subprocess.h"

#include "glint/suite/report.h"
#include "glint/suite/run_compare.h"

#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace fs = std::filesystem;
namespace gs = glint::suite;
using glint::test::runGlint;

namespace {

fs::path scratch(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / fmt::format("glint-run-compare-{}-{}", getpid(), name);
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

gs::ReportEntry entry(const std::string& key, gs::Outcome outcome, float maxError) {
    gs::ReportEntry e;
    e.sceneKey = key;
    e.scenePath = "scenes/" + key + ".toml";
    e.backend = "osmesa";
    e.framebuffer = "float";
    e.outcome = outcome;
    e.result.maxError = maxError;
    e.tolerance.abs = 0.01f;
    return e;
}

fs::path writeRun(const fs::path& dir, const std::string& name, std::vector<gs::ReportEntry> entries) {
    gs::Report r;
    r.invocation = "glint check " + name;
    r.entries = std::move(entries);
    const fs::path file = dir / (name + ".json");
    gs::writeJsonReport(file, r);
    return file;
}

// Before and after, with one check of each kind of change and one unchanged.
std::pair<fs::path, fs::path> twoRuns(const fs::path& dir) {
    using O = gs::Outcome;
    const fs::path before = writeRun(
        dir, "old",
        {entry("a/regressed", O::pass, 0.001f), entry("a/fixed", O::fail, 0.5f), entry("a/same", O::pass, 0.002f),
         entry("b/removed", O::pass, 0.f), entry("b/moved", O::pass, 0.003f)});
    const fs::path after =
        writeRun(dir, "new",
                 {entry("a/regressed", O::fail, 0.25f), entry("a/fixed", O::pass, 0.001f),
                  entry("a/same", O::pass, 0.002f), entry("b/moved", O::pass, 0.004f), entry("b/added", O::skip, 0.f)});
    return {before, after};
}

}  // namespace

TEST_CASE("suite.run_compare.each_change_is_found_and_the_same_is_left_out", "[unit]") {
    const fs::path dir = scratch("groups");
    const auto [beforeFile, afterFile] = twoRuns(dir);
    const gs::Run before = gs::readRun(beforeFile), after = gs::readRun(afterFile);
    REQUIRE(before.checks.size() == 5);
    CHECK(before.invocation == "glint check old");
    CHECK(before.checks[0].scene == "a/regressed");
    CHECK(before.checks[0].success);
    REQUIRE(before.checks[0].maxError);
    CHECK(*before.checks[0].maxError == Approx(0.001));
    CHECK(before.checks[0].tolerance == Approx(0.01));

    const std::vector<gs::CheckChange> changes = gs::compareRuns(before, after);
    REQUIRE(changes.size() == 5);
    CHECK(changes[0].change == gs::RunChange::regression);
    CHECK(changes[0].after->scene == "a/regressed");
    CHECK(changes[1].change == gs::RunChange::fix);
    CHECK(changes[1].after->scene == "a/fixed");
    CHECK(changes[2].change == gs::RunChange::added);
    CHECK(changes[2].after->scene == "b/added");
    CHECK_FALSE(changes[2].before);
    CHECK(changes[3].change == gs::RunChange::removed);
    CHECK(changes[3].before->scene == "b/removed");
    CHECK_FALSE(changes[3].after);
    CHECK(changes[4].change == gs::RunChange::changed);
    CHECK(changes[4].after->scene == "b/moved");

    const std::string text = gs::describeChanges(before, after, changes);
    INFO(text);
    CHECK(
        text.find("regression:\n  a/regressed [osmesa float]  PASS max 0.001 (tau 0.01, 0.10 tau) -> FAIL max 0.25") !=
        std::string::npos);
    CHECK(text.find("new:\n  b/added [osmesa float]  (absent) -> SKIP\n") != std::string::npos);
    CHECK(text.find("1 regressions, 1 fixes, 1 new, 1 removed, 1 changed") != std::string::npos);
    CHECK(text.find("a/same") == std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("cli.compare.exit_1_on_a_regression_0_without_2_on_a_bad_report", "[unit]") {
    const fs::path dir = scratch("cli");
    const auto [before, after] = twoRuns(dir);
    glint::test::ProcessResult r =
        runGlint({"compare", before.string(), after.string(), "--html", (dir / "html").string()});
    CAPTURE(r.exitCode, r.out, r.err);
    CHECK(r.exitCode == 1);
    CHECK(r.out.find("1 regressions") != std::string::npos);
    const std::string page = glint::test::slurp(dir / "html" / "index.html");
    CHECK(page.find("<h2 id=regression class=regression>regression: 1</h2>") != std::string::npos);
    CHECK(page.find("<td>a/regressed</td>") != std::string::npos);

    r = runGlint({"compare", after.string(), after.string()});
    CHECK(r.exitCode == 0);
    CHECK(r.out.find("0 regressions, 0 fixes, 0 new, 0 removed, 0 changed") != std::string::npos);

    const fs::path bad = dir / "bad.json";
    std::ofstream(bad) << "{\"schema\": 1, \"scenes\": [{\"scene\": 3}]}";
    r = runGlint({"compare", bad.string(), after.string()});
    CHECK(r.exitCode == 2);
    CHECK(r.err.find(bad.string() + ": scenes[0].scene: expected a string") != std::string::npos);
    r = runGlint({"compare", (dir / "absent.json").string(), after.string()});
    CHECK(r.exitCode == 2);
    fs::remove_all(dir);
}
