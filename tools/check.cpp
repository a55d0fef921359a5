// glint check [SCENES|DIRS...]: the conformance run. One line per scene, quiet on success; a
// failure names its worst pixel, which side moved (reference against its golden, or GL) and, with
// --report, the report page that shows it. --report DIR writes DIR/index.html with every scene;
// --json FILE the same data (schema: suite/report/README.md); --junit FILE JUnit XML for CI.
#include "commands.h"
#include "progress.h"

#include "glint/suite/check.h"
#include "glint/suite/format.h"
#include "glint/suite/golden.h"
#include "glint/suite/report.h"
#include "glint/suite/scene_loader.h"
#include "glint/suite/staging.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <memory>

namespace glint::cli {
namespace fs = std::filesystem;

std::vector<std::string> collectScenes(const std::vector<std::string>& paths) {
    std::vector<std::string> out;
    for (const std::string& p : paths) {
        if (fs::is_directory(p)) {
            std::vector<std::string> found;
            // With error codes, so that a directory that cannot be read is named (the throwing
            // iterator's increment error names none): the last entry seen is the one it tried to enter.
            std::error_code ec;
            fs::path last = p;
            for (fs::recursive_directory_iterator it(p, ec), end; !ec && it != end; it.increment(ec)) {
                last = it->path();
                std::error_code statError;  // a dangling link is no scene, not a read error
                if (it->is_regular_file(statError) && it->path().extension() == ".toml") found.push_back(it->path().string());
            }
            if (ec) throw std::runtime_error(fmt::format("{}: cannot read the directory: {}", last.string(), ec.message()));
            std::sort(found.begin(), found.end());
            out.insert(out.end(), found.begin(), found.end());
        } else {
            out.push_back(p);  // a missing file is reported by the loader, with its name
        }
    }
    return out;
}

namespace {

struct CheckArgs {
    std::vector<std::string> paths{"scenes"};
    std::string backend = "osmesa", framebuffer, reportDir, jsonFile, junitFile,
                goldenDir = suite::defaultGoldenDir().string();
    std::vector<std::string> expectationFiles;  // --expectations, beside the backend's own file
    std::string perturbScene;                   // test hook, hidden: see PerturbedBackend
    suite::SceneBudget budget;
};

// Test hook for the report test (--perturb-gl KEY, hidden from --help): adds 2/255 to the red
// channel of the central quarter of one scene's GL image, so that a run has a real failure that
// goes through checkScene, compare and the report like any other (DESIGN's +2/255 tint control).
class PerturbedBackend final : public suite::Backend {
public:
    PerturbedBackend(std::unique_ptr<suite::Backend> inner, std::string key) : inner_(std::move(inner)), key_(std::move(key)) {}
    void render(const SceneDesc& scene, const ExpandedScene& expanded, suite::GlImage& out) override {
        inner_->render(scene, expanded, out);
        if (suite::sceneKey(scene.path) != key_) return;
        Image& c = out.color;
        for (int y = c.height / 4; y < 3 * c.height / 4; ++y)
            for (int x = c.width / 4; x < 3 * c.width / 4; ++x) c.at(x, y).r += 2.0f / 255.0f;
    }
    std::string name() const override { return inner_->name(); }
    std::string renderer() const override { return inner_->renderer(); }
    std::string glVersion() const override { return inner_->glVersion(); }

private:
    std::unique_ptr<suite::Backend> inner_;
    std::string key_;
};

std::string sceneLine(const std::string& path, const std::string& backend, const SceneDesc& scene,
                      const suite::SceneCheck& c, const std::string& reportRef) {
    const char* fb = suite::framebufferName(scene.framebuffer);
    if (c.outcome == suite::Outcome::backendError)
        return fmt::format("{:<15} {} [{} {}]: {}", toString(c.outcome), path, backend, fb, c.error);
    if (c.outcome == suite::Outcome::skip)
        return fmt::format("{:<15} {} [{} {}]: {} [{}]", toString(c.outcome), path, backend, fb, c.expectation->reason,
                           c.expectation->where);
    const suite::CompareResult& r = c.result;
    const std::size_t covered = r.pixels.interior + r.pixels.ambiguous;
    std::string line = fmt::format("{:<15} {} [{} {}] max {:.3g} (tau {:.3g})  interior {}  ambiguous {} ({:.2f}%)  ref {:.1f} ms  gl {:.1f} ms",
        toString(c.outcome), path, backend, fb, r.maxError, r.tolerance,
        r.pixels.interior, r.pixels.ambiguous, covered ? 100.0 * double(r.pixels.ambiguous) / double(covered) : 0.0,
        c.referenceMs, c.glMs);
    if (!suite::isSuccess(c.outcome)) {
        if (r.worst) line += fmt::format("  worst ({}, {})", r.worst->x, r.worst->y);
        line += reportRef.empty() ? std::string("  (rerun with --report DIR for images)") : "  report " + reportRef;
    }
    if (c.outcome == suite::Outcome::fail && r.verdict == suite::Verdict::sizeMismatch)
        line += fmt::format("\n    size mismatch: reference {}x{}, GL {}x{}", r.refWidth, r.refHeight, r.glWidth, r.glHeight);
    if (c.outcome == suite::Outcome::fail && r.worst)
        line += fmt::format(
            "\n    worst pixel ({}, {}) {}: ref {} gl {} allowed [{} .. {}]; failing interior {} ambiguous {} background {}",
            r.worst->x, r.worst->y, suite::toString(r.worst->coverage), suite::formatColor(r.worst->ref),
            suite::formatColor(r.worst->gl), suite::formatColor(r.worst->allowedLow),
            suite::formatColor(r.worst->allowedHigh), r.failing.interior, r.failing.ambiguous, r.failing.background);
    if (!c.error.empty()) line += fmt::format("\n    backend error: {}", c.error);
    const suite::Expectation* x = c.expectation;
    if (x && x->kind == suite::ExpectationKind::deviation)
        line += fmt::format("\n    expectation ({}): {} [{}]", x->policy, x->reason, x->source);
    else if (x) line += fmt::format("\n    expectation ([[{}]] at {}): {}", toString(x->kind), x->where, x->reason);
    if (c.outcome == suite::Outcome::xpass)
        line +=
            x->kind == suite::ExpectationKind::deviation
                ? "\n    the recorded deviation no longer reproduces: the scene matches the spec policy; remove the expectation"
                : "\n    the known failure no longer reproduces: the scene passes; remove the expectation";
    line += fmt::format("\n    tolerance: {}", r.reason);
    return line;
}

std::string utcNow() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

std::string invocation(const CheckArgs& a) {
    std::string s = "glint check";
    for (const std::string& p : a.paths) s += " " + suite::shellQuote(p);
    s += " --backend " + a.backend;
    if (!a.framebuffer.empty()) s += " --framebuffer " + a.framebuffer;
    if (!a.reportDir.empty()) s += " --report " + suite::shellQuote(a.reportDir);
    if (!a.jsonFile.empty()) s += " --json " + suite::shellQuote(a.jsonFile);
    if (!a.junitFile.empty()) s += " --junit " + suite::shellQuote(a.junitFile);
    for (const std::string& f : a.expectationFiles) s += " --expectations " + suite::shellQuote(f);
    if (!a.perturbScene.empty()) s += " --perturb-gl " + suite::shellQuote(a.perturbScene);
    return s;
}

int runCheck(const CheckArgs& args) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<std::string> scenes = collectScenes(args.paths);
    if (scenes.empty()) {
        fmt::print(stderr, "glint check: no scenes found in {}\n", fmt::join(args.paths, ", "));
        return kInputError;
    }
    // The backend's own file, then each --expectations file (which must exist).
    suite::Expectations expectations;
    try {
        expectations = suite::loadExpectations(suite::expectationsPath(args.backend));
        for (const std::string& file : args.expectationFiles) {
            if (!fs::is_regular_file(file)) {
                fmt::print(stderr, "glint check: {}: expected an expectations file, got no such file\n", file);
                return kInputError;
            }
            expectations.add(suite::loadExpectations(file));
        }
    } catch (const suite::ExpectationsError& e) {
        fmt::print(stderr, "glint check: {}\n", e.what());
        return kInputError;
    }
    std::unique_ptr<suite::Backend> backend;
    try {
        backend = suite::makeBackend(args.backend);
    } catch (const suite::BackendUnavailable& e) {
        fmt::print("glint check: backend unavailable: {}\n", e.what());
        return kBackendUnavailable;
    }
    if (!args.perturbScene.empty()) backend = std::make_unique<PerturbedBackend>(std::move(backend), args.perturbScene);
    const Policy implementation = suite::implementationPolicy(args.backend);
    const bool reporting = !args.reportDir.empty() || !args.jsonFile.empty() || !args.junitFile.empty();
    suite::Report report;
    report.glStack = kGlStack;
    report.invocation = invocation(args);
    report.started = utcNow();
    const std::string indexFile = args.reportDir.empty() ? std::string() : (fs::path(args.reportDir) / "index.html").string();
    // The report is written into a staging directory and put in place whole at the end (staging.h).
    // What an earlier run wrote there may be replaced: the page, its images, and --json / --junit
    // files kept inside the report directory.
    std::vector<std::string> reportFiles{"index.html", "legend.png", "images"};
    for (const std::string& f : {args.jsonFile, args.junitFile})
        if (!f.empty()) reportFiles.push_back(fs::path(f).filename().string());
    const fs::path reportStage = args.reportDir.empty() ? fs::path() : suite::makeStagingDirectory(args.reportDir, reportFiles);
    int inputErrors = 0, failures = 0, passes = 0;
    std::vector<std::string> failed;  // the first line of each, repeated at the end
    Progress progress(scenes.size());
    for (std::size_t i = 0; i < scenes.size(); ++i) {
        const std::string& path = scenes[i];
        progress.show(i, suite::sceneKey(path));
        SceneDesc asWritten;
        try {
            asWritten = suite::loadScene(path, args.budget);
        } catch (const suite::SceneError& e) {
            progress.clear();
            fmt::print("{:<15} {}\n", "INPUT-ERROR", e.what());
            failed.push_back(fmt::format("{:<15} {}", "INPUT-ERROR", e.what()));
            ++inputErrors;
            continue;
        }
        SceneDesc scene = asWritten;
        if (args.framebuffer == "float") scene.framebuffer = FramebufferFormat::float32;
        if (args.framebuffer == "rgba8") scene.framebuffer = FramebufferFormat::rgba8;
        // A backend lost mid-run is this scene's BACKEND-ERROR (checkScene); the run goes on.
        const suite::SceneCheck c = suite::checkScene(scene, *backend, implementation, expectations);
        const bool ok = suite::isSuccess(c.outcome);
        suite::ReportEntry e = suite::makeReportEntry(scene, args.backend, c);
        if (!ok && c.outcome != suite::Outcome::backendError) e.golden = suite::judgeGolden(asWritten, args.goldenDir);
        const std::string reportRef = indexFile.empty() ? std::string() : indexFile + "#" + suite::reportAnchor(e);
        const std::string line = sceneLine(path, args.backend, scene, c, reportRef);
        // Quiet on success: a pass is its one line; anything else keeps its evidence lines.
        progress.clear();
        if (!ok) failed.push_back(line.substr(0, line.find('\n')));
        fmt::print("{}\n", c.outcome == suite::Outcome::pass ? line.substr(0, line.find('\n')) : line);
        if (e.golden.side != suite::MovedSide::notJudged)
            fmt::print("    which side moved: {}: {}\n", toString(e.golden.side), e.golden.detail);
        ++(ok ? passes : failures);
        if (!reporting) continue;
        if (!args.reportDir.empty()) suite::writeReportImages(reportStage, c, e);
        report.entries.push_back(std::move(e));
    }
    report.totalMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!args.reportDir.empty()) {
        suite::writeHtmlReport(reportStage, report);
        suite::commitStagingDirectory(reportStage, args.reportDir);
    }
    if (!args.jsonFile.empty()) suite::writeJsonReport(args.jsonFile, report);
    if (!args.junitFile.empty()) suite::writeJunitReport(args.junitFile, report);
    progress.clear();
    // The run's failures once more, together, when they are among other scenes' lines.
    if (!failed.empty() && scenes.size() > 1) {
        fmt::print("failures:\n");
        for (const std::string& f : failed) fmt::print("  {}\n", f);
    }
    if (failures || inputErrors || scenes.size() > 1)
        fmt::print("{} passed, {} failed, {} input errors ({} scenes, backend {}){}\n", passes, failures, inputErrors,
                   scenes.size(), args.backend, indexFile.empty() ? "" : "; report " + indexFile);
    if (failures || inputErrors || scenes.size() > 1)
        fmt::print("GL_RENDERER {} | GL_VERSION {}\n", backend->renderer(), backend->glVersion());
    if (inputErrors) return kInputError;
    return failures ? kFail : kPass;
}

}  // namespace

void addCheckCommand(CLI::App& app, int& exitCode) {
    auto args = std::make_shared<CheckArgs>();
    CLI::App* cmd = app.add_subcommand("check", "Render scenes on the reference and on GL and compare them");
    cmd->add_option("SCENES", args->paths, "scene files or directories (default: scenes)");
    cmd->add_option("--backend", args->backend, "osmesa (llvmpipe, the default) | osmesa-softpipe | egl (your driver) | …")
        ->check(CLI::IsMember(suite::backendNames()));
    cmd->add_option("--framebuffer", args->framebuffer, "override every scene's framebuffer: float | rgba8")
        ->check(CLI::IsMember({"float", "rgba8"}));
    cmd->add_option("--report", args->reportDir, "write an HTML report of every scene to DIR/index.html");
    cmd->add_option("--json", args->jsonFile, "write the report's data as JSON to FILE (schema: suite/report/README.md)");
    cmd->add_option(
        "--junit", args->junitFile,
        "write JUnit XML to FILE: a testsuite per category, testcase classname "
        "glint.<backend>.<framebuffer>.<category>, FAIL as <failure> with the worst pixel, SKIP as <skipped>");
    cmd->add_option("--golden-dir", args->goldenDir, "goldens, to tell which side moved on a failure (default: the source tree's golden/)");
    cmd->add_option("--expectations", args->expectationFiles,
                    "add the entries of FILE (repeatable) to the backend's suite/expectations/<backend>.toml: "
                    "[[deviation]], [[fail]] (XFAIL; XPASS-stale fails the run), [[flake]] (FLAKE), [[skip]] (SKIP)")
        ->allow_extra_args(false);
    cmd->add_option("--max-primitives", args->budget.maxPrimitives, "the scene-wide budget: triangles and points all objects together may draw (default 4194304)")->check(CLI::PositiveNumber);
    cmd->add_option("--perturb-gl", args->perturbScene, "test hook: tint one scene's GL image")->group("");
    cmd->callback([args, &exitCode] { exitCode = runCheck(*args); });
}

}  // namespace glint::cli
