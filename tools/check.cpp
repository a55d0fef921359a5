// glint check [SCENES|DIRS...]: the conformance run. One line per scene, quiet on success; a
// failure names its worst pixel, which side moved (reference against its golden, or GL) and, with
// --report, the report page that shows it. --report DIR writes DIR/index.html with every scene;
// --json FILE the same data (schema: suite/report/README.md); --junit FILE JUnit XML for CI.
#include "check_run.h"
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
#include <thread>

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

// --draw: the paths each scene is drawn by on GL, each its own check against the same reference.
// A path other than immediate shows in the backend's label ("osmesa/vbo").
std::vector<std::pair<DrawPath, std::string>> drawPaths(const std::string& draw) {
    const std::vector<std::pair<DrawPath, std::string>> all{
        {DrawPath::immediate, "immediate"}, {DrawPath::arrays, "arrays"}, {DrawPath::elements, "elements"}, {DrawPath::vbo, "vbo"}};
    if (draw == "all") return all;
    for (const auto& p : all)
        if (p.second == draw) return {p};
    return {};
}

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

// The framebuffer a scene is checked with, as far as the run alone says (before it is loaded).
std::string framebufferOverride(const CheckArgs& a) { return a.framebuffer.empty() ? std::string("as written") : a.framebuffer; }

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
    if (!a.expectationsDir.empty()) s += " --expectations-dir " + suite::shellQuote(a.expectationsDir);
    for (const std::string& f : a.expectationFiles) s += " --expectations " + suite::shellQuote(f);
    if (!a.perturbScene.empty()) s += " --perturb-gl " + suite::shellQuote(a.perturbScene);
    if (a.draw != "immediate") s += " --draw " + a.draw;
    s += fmt::format(" --jobs {} --timeout {}", a.jobs, a.timeoutSeconds);
    return s;
}

// Tallies the scenes' outcomes as they come, in scene order, and prints each.
struct RunTally {
    int inputErrors = 0, failures = 0, passes = 0;
    std::vector<std::string> failed;  // the first line of each, repeated at the end
};

int runCheck(const CheckArgs& args) {
    const auto t0 = std::chrono::steady_clock::now();
    CheckSetup setup;
    setup.args = args;
    // The backend's own file (in --expectations-dir, which must exist, instead of
    // suite/expectations/), then each --expectations file (which must exist).
    try {
        if (!args.expectationsDir.empty() && !fs::is_directory(args.expectationsDir)) {
            fmt::print(stderr, "glint check: {}: expected an expectations directory, got no such directory\n",
                       args.expectationsDir);
            return kInputError;
        }
        setup.expectations = suite::loadExpectations(
            args.expectationsDir.empty() ? suite::expectationsPath(args.backend)
                                         : (fs::path(args.expectationsDir) / (args.backend + ".toml")).string());
        for (const std::string& file : args.expectationFiles) {
            if (!fs::is_regular_file(file)) {
                fmt::print(stderr, "glint check: {}: expected an expectations file, got no such file\n", file);
                return kInputError;
            }
            suite::Expectations more = suite::loadExpectations(file);
            // A delta's base is a backend's whole set: added beside the backend's own, it would repeat it.
            if (!more.base.empty()) {
                fmt::print(stderr,
                           "glint check: {}: expected a file of entries, got a delta over {}; name its directory "
                           "with --expectations-dir\n",
                           file, more.base);
                return kInputError;
            }
            setup.expectations.add(more);
        }
    } catch (const suite::ExpectationsError& e) {
        fmt::print(stderr, "glint check: {}\n", e.what());
        return kInputError;
    }
    setup.implementation = suite::implementationPolicy(args.backend);
    setup.reporting = !args.reportDir.empty() || !args.jsonFile.empty() || !args.junitFile.empty();
    setup.indexFile = args.reportDir.empty() ? std::string() : (fs::path(args.reportDir) / "index.html").string();
    // The report is written into a staging directory and put in place whole at the end (staging.h).
    // What an earlier run wrote there may be replaced: the page, its images, and --json / --junit
    // files kept inside the report directory.
    std::vector<std::string> reportFiles{"index.html", "legend.png", "images"};
    for (const std::string& f : {args.jsonFile, args.junitFile})
        if (!f.empty()) reportFiles.push_back(fs::path(f).filename().string());
    const std::vector<std::string> scenes = collectScenes(args.paths);
    if (scenes.empty()) {
        fmt::print(stderr, "glint check: no scenes found in {}\n", fmt::join(args.paths, ", "));
        return kInputError;
    }

    suite::Report report;
    report.glStack = kGlStack;
    report.invocation = invocation(args);
    report.started = utcNow();
    const fs::path reportStage = args.reportDir.empty() ? fs::path() : suite::makeStagingDirectory(args.reportDir, reportFiles);
    setup.reportStage = reportStage.string();
    std::vector<CheckItem> items;
    for (const std::string& path : scenes)
        for (const auto& [draw, name] : drawPaths(args.draw)) items.push_back({path, draw});
    report.partial = true;
    report.checksPlanned = items.size();
    RunTally tally;
    Progress progress(items.size());
    const auto emit = [&](std::size_t i, SceneOutcome&& o) {
        progress.clear();
        if (!o.diagnostics.empty()) fmt::print(stderr, "{}{}", o.diagnostics, o.diagnostics.back() == '\n' ? "" : "\n");
        fmt::print("{}\n", o.text);
        std::fflush(stdout);
        if (o.inputError) ++tally.inputErrors;
        else ++(suite::isSuccess(o.outcome) ? tally.passes : tally.failures);
        if (o.inputError || !suite::isSuccess(o.outcome)) tally.failed.push_back(o.text.substr(0, o.text.find('\n')));
        if (o.entry) report.entries.push_back(std::move(*o.entry));
        // The staged report grows with the run (its images are already there): a run killed now
        // leaves the old report whole and, in the staging directory, this one marked partial.
        if (!reportStage.empty()) {
            report.checksDone = i + 1;
            report.totalMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
            suite::writeHtmlReport(reportStage, report);
        }
        if (i + 1 < items.size()) progress.show(i + 1, suite::sceneKey(items[i + 1].path));
    };
    progress.show(0, suite::sceneKey(items[0].path));
    std::string renderer, glVersion;
    if (args.jobs == 0) {
        // In this process, unisolated: for a debugger, or a platform without workers.
        std::unique_ptr<suite::Backend> backend;
        try {
            backend = makeCheckBackend(args);
        } catch (const suite::BackendUnavailable& e) {
            progress.clear();
            fmt::print("glint check: backend unavailable: {}\n", e.what());
            return kBackendUnavailable;
        }
        // A backend lost mid-run is this scene's BACKEND-ERROR (checkScene); the run goes on.
        for (std::size_t i = 0; i < items.size(); ++i) emit(i, checkOneScene(items[i], setup, *backend));
        renderer = backend->renderer();
        glVersion = backend->glVersion();
    } else {
        const WorkerRun run = checkInWorkers(items, setup, emit);
        progress.clear();
        if (run.exitCode != 0) return run.exitCode;
        renderer = run.renderer;
        glVersion = run.glVersion;
    }
    report.partial = false;
    report.totalMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!args.reportDir.empty()) {
        suite::writeHtmlReport(reportStage, report);
        suite::commitStagingDirectory(reportStage, args.reportDir);
    }
    if (!args.jsonFile.empty()) suite::writeJsonReport(args.jsonFile, report);
    if (!args.junitFile.empty()) suite::writeJunitReport(args.junitFile, report);
    progress.clear();
    // The run's failures once more, together, when they are among other scenes' lines.
    if (!tally.failed.empty() && scenes.size() > 1) {
        fmt::print("failures:\n");
        for (const std::string& f : tally.failed) fmt::print("  {}\n", f);
    }
    const bool summary = tally.failures || tally.inputErrors || scenes.size() > 1;
    if (summary)
        fmt::print("{} passed, {} failed, {} input errors ({} scenes, backend {}){}\n", tally.passes, tally.failures,
                   tally.inputErrors, scenes.size(), args.backend, setup.indexFile.empty() ? "" : "; report " + setup.indexFile);
    if (summary) fmt::print("GL_RENDERER {} | GL_VERSION {}\n", renderer, glVersion);
    if (tally.inputErrors) return kInputError;
    return tally.failures ? kFail : kPass;
}

}  // namespace

std::unique_ptr<suite::Backend> makeCheckBackend(const CheckArgs& args) {
    std::unique_ptr<suite::Backend> backend = suite::makeBackend(args.backend);
    if (!args.perturbScene.empty()) backend = std::make_unique<PerturbedBackend>(std::move(backend), args.perturbScene);
    return backend;
}

std::string backendLabel(const std::string& backend, DrawPath draw) {
    for (const auto& [path, name] : drawPaths("all"))
        if (path == draw && draw != DrawPath::immediate) return backend + "/" + name;
    return backend;
}

SceneOutcome checkOneScene(const CheckItem& item, const CheckSetup& setup, suite::Backend& backend,
                           const std::function<void(const suite::ReportEntry&)>& loaded) {
    const CheckArgs& args = setup.args;
    const std::string& path = item.path;
    const std::string label = backendLabel(args.backend, item.draw);
    SceneOutcome o;
    SceneDesc asWritten;
    try {
        asWritten = suite::loadScene(path, args.budget);
    } catch (const suite::SceneError& e) {
        o.inputError = true;
        o.text = fmt::format("{:<15} {}", "INPUT-ERROR", e.indented("    "));
        return o;
    }
    SceneDesc scene = asWritten;
    if (args.framebuffer == "float") scene.framebuffer = FramebufferFormat::float32;
    if (args.framebuffer == "rgba8") scene.framebuffer = FramebufferFormat::rgba8;
    scene.drawPath = item.draw;
    if (loaded) {
        suite::SceneCheck early;
        early.outcome = suite::Outcome::crash;
        early.policy = Policy::conformant(setup.implementation);
        early.tolerance = suite::deriveTolerance(scene, early.policy);
        early.expectation = setup.expectations.find(scene, backend.name());
        loaded(suite::makeReportEntry(scene, label, early));
    }
    const suite::SceneCheck c = suite::checkScene(scene, backend, setup.implementation, setup.expectations);
    o.outcome = c.outcome;
    const bool ok = suite::isSuccess(c.outcome);
    suite::ReportEntry e = suite::makeReportEntry(scene, label, c);
    if (!ok && c.outcome != suite::Outcome::backendError) e.golden = suite::judgeGolden(asWritten, args.goldenDir);
    const std::string reportRef = setup.indexFile.empty() ? std::string() : setup.indexFile + "#" + suite::reportAnchor(e);
    const std::string line = sceneLine(path, label, scene, c, reportRef);
    // Quiet on success: a pass is its one line; anything else keeps its evidence lines.
    o.text = c.outcome == suite::Outcome::pass ? line.substr(0, line.find('\n')) : line;
    if (e.golden.side != suite::MovedSide::notJudged)
        o.text += fmt::format("\n    which side moved: {}: {}", toString(e.golden.side), e.golden.detail);
    if (!setup.reporting) return o;
    if (!args.reportDir.empty()) suite::writeReportImages(setup.reportStage, c, e);
    o.entry = std::move(e);
    return o;
}

SceneOutcome lostScene(const CheckItem& item, const CheckSetup& setup, suite::Outcome lost, const std::string& what,
                       const std::string& stderrTail, std::optional<suite::ReportEntry> loaded) {
    SceneOutcome o;
    const std::string kind = loaded ? loaded->expectationKind : std::string();
    o.outcome = suite::lostProcessOutcome(lost, kind);
    const std::string framebuffer = loaded ? loaded->framebuffer : framebufferOverride(setup.args);
    o.text = fmt::format("{:<15} {} [{} {}]: {}", toString(o.outcome), item.path,
                         backendLabel(setup.args.backend, item.draw), framebuffer, what);
    if (o.outcome != lost) o.text += fmt::format("\n    {} under its expectation ([[{}]] at {}): {}", toString(lost), kind,
                                                 loaded->expectationWhere, loaded->deviationReason);
    std::string error = what;
    if (!stderrTail.empty()) {
        o.text += "\n    its last lines on stderr:";
        error += "\nits last lines on stderr:";
        std::size_t from = 0;
        while (from < stderrTail.size()) {
            const std::size_t to = std::min(stderrTail.find('\n', from), stderrTail.size());
            o.text += "\n    | " + stderrTail.substr(from, to - from);
            error += "\n" + stderrTail.substr(from, to - from);
            from = to + 1;
        }
    }
    const std::string& path = item.path;
    o.text += fmt::format("\n    reproduce in one process, for a debugger: glint check {} --backend {}{} --jobs 0",
                          suite::shellQuote(path), setup.args.backend,
                          item.draw == DrawPath::immediate ? "" : " --draw " + backendLabel("", item.draw).substr(1));
    if (!setup.reporting) return o;
    suite::ReportEntry e;
    if (loaded) {
        e = std::move(*loaded);
    } else {
        e.scenePath = path;
        e.sceneKey = suite::sceneKey(path);
        e.backend = backendLabel(setup.args.backend, item.draw);
        e.framebuffer = framebuffer;
        e.command = fmt::format("glint check {} --backend {}", suite::shellQuote(path), setup.args.backend);
    }
    e.outcome = o.outcome;
    e.error = error;
    o.entry = std::move(e);
    return o;
}

void addCheckCommand(CLI::App& app, int& exitCode) {
    auto args = std::make_shared<CheckArgs>();
    args->goldenDir = suite::defaultGoldenDir().string();
    args->jobs = int(std::max(1u, std::thread::hardware_concurrency()));
    CLI::App* cmd = app.add_subcommand("check", "Render scenes on the reference and on GL and compare them");
    cmd->add_option("SCENES", args->paths, "scene files or directories (default: scenes)");
    cmd->add_option("--backend", args->backend, "osmesa (llvmpipe, the default) | osmesa-softpipe | egl (your driver) | …")
        ->check(CLI::IsMember(suite::backendNames()));
    cmd->add_option("--framebuffer", args->framebuffer, "override every scene's framebuffer: float | rgba8")
        ->check(CLI::IsMember({"float", "rgba8"}));
    cmd->add_option("--report", args->reportDir,
                    "write an HTML report of every scene to DIR/index.html; it grows, page rewritten after each scene, "
                    "in .DIR.tmp<pid>-* beside DIR and replaces DIR when the run ends, so a killed run leaves DIR as "
                    "it was and its partial page there");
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
    cmd->add_option("--expectations-dir", args->expectationsDir,
                    "read the backend's file as DIR/<backend>.toml instead of suite/expectations/<backend>.toml "
                    "(another Mesa's set: suite/expectations/mesa-25/, which tools/run mesa-next uses; a file "
                    "there may be a delta over its base, README.md \"Mesa 25.0.7\")");
    cmd->add_option("--draw", args->draw,
                    "how GL is handed the geometry: immediate (glBegin/glEnd, the default) | arrays (glDrawArrays) | "
                    "elements (glDrawElements on shared vertices) | vbo (buffer objects, glDrawRangeElements) | all, "
                    "each path its own check against the same reference")
        ->check(CLI::IsMember({"immediate", "arrays", "elements", "vbo", "all"}));
    cmd->add_option("--jobs,-j", args->jobs,
                    "check scenes in N worker processes (default: the number of cores), each keeping one GL context; "
                    "a worker that dies gives its scene CRASH (with the signal and its last stderr lines) and a fresh "
                    "worker goes on; output and outcomes are in scene order, the same for every N. "
                    "0: in this process, unisolated (for a debugger)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--timeout", args->timeoutSeconds,
                    "a scene whose worker gives no result within SECONDS (default 60) is TIMEOUT; its worker is killed")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--max-primitives", args->budget.maxPrimitives, "the scene-wide budget: triangles and points all objects together may draw (default 4194304)")->check(CLI::PositiveNumber);
    cmd->add_option("--perturb-gl", args->perturbScene, "test hook: tint one scene's GL image")->group("");
    cmd->callback([args, &exitCode] { exitCode = runCheck(*args); });
}

}  // namespace glint::cli
