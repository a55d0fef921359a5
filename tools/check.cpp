// glint check [SCENES|DIRS...]: the conformance run. One line per scene, quiet on success; a
// failure names its worst pixel, which side moved (reference against its golden, or GL) and, with
// --report, the report page that shows it. --report DIR writes DIR/index.html with every scene;
// --json FILE the same data (schema: suite/report/README.md).
#include "commands.h"

#include "glint/reference/geometry.h"
#include "glint/suite/check.h"
#include "glint/suite/golden.h"
#include "glint/suite/image_io.h"
#include "glint/suite/report.h"
#include "glint/suite/scene_loader.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

namespace glint::cli {
namespace fs = std::filesystem;

std::vector<std::string> collectScenes(const std::vector<std::string>& paths) {
    std::vector<std::string> out;
    for (const std::string& p : paths) {
        if (fs::is_directory(p)) {
            std::vector<std::string> found;
            for (const auto& e : fs::recursive_directory_iterator(p))
                if (e.is_regular_file() && e.path().extension() == ".toml") found.push_back(e.path().string());
            std::sort(found.begin(), found.end());
            out.insert(out.end(), found.begin(), found.end());
        } else {
            out.push_back(p);  // a missing file is reported by the loader, with its name
        }
    }
    return out;
}

std::string shellQuote(const std::string& arg) {
    if (!arg.empty() && arg.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_./=+:,") == std::string::npos)
        return arg;
    std::string q = "'";
    for (const char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

namespace {

struct CheckArgs {
    std::vector<std::string> paths{"scenes"};
    std::string backend = "osmesa", framebuffer, reportDir, jsonFile, goldenDir = suite::defaultGoldenDir().string();
    std::string perturbScene;  // test hook, hidden: see PerturbedBackend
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

std::string vec(const glm::vec4& v) { return fmt::format("({:.6g}, {:.6g}, {:.6g}, {:.6g})", v.r, v.g, v.b, v.a); }
const char* fbName(FramebufferFormat f) { return f == FramebufferFormat::rgba8 ? "rgba8" : "float"; }

std::string anchorOf(const std::string& key, const std::string& backend, const char* fb) {
    std::string a = key + "." + backend + "." + fb;
    std::replace(a.begin(), a.end(), '/', '.');
    return a;
}

// On a failure: is the reference still what its golden says? The golden is the scene as written
// (its own framebuffer) under goldenPolicy(), whatever backend or override this run uses, so the
// reference is rendered once more that way.
suite::GoldenJudgement judge(const std::string& path, const fs::path& goldenDir) {
    suite::GoldenJudgement j;
    const std::string key = suite::sceneKey(path);
    const suite::GoldenLookup g = suite::readGolden(goldenDir, key);
    if (g.state != suite::GoldenState::present) {
        j.side = suite::MovedSide::noGolden;
        j.detail = fmt::format("{}; create it with: glint bless {}", g.problem, shellQuote(path));
        return j;
    }
    const SceneDesc asWritten = suite::loadScene(path);
    j.diff = suite::diffGolden(render(asWritten, suite::goldenPolicy()).color, g.golden->image);
    if (j.diff.withinBound()) {
        j.side = suite::MovedSide::gl;
        j.detail = fmt::format("the reference still equals its golden {} ({} ulps apart at most), so GL's output changed",
                               suite::goldenImagePath(goldenDir, key).string(), j.diff.maxUlps);
    } else {
        j.side = suite::MovedSide::reference;
        j.detail = !j.diff.sizeMatches
            ? fmt::format("the reference's size differs from its golden {}", suite::goldenImagePath(goldenDir, key).string())
            : fmt::format("the reference differs from its golden {} by up to {:.3g} ({} ulps) at ({}, {}): ref {} golden {}",
                          suite::goldenImagePath(goldenDir, key).string(), j.diff.maxError, j.diff.maxUlps, j.diff.worstX,
                          j.diff.worstY, vec(j.diff.worstRender), vec(j.diff.worstGolden));
    }
    return j;
}

std::string sceneLine(const std::string& path, const std::string& backend, const SceneDesc& scene,
                      const suite::SceneCheck& c, const std::string& reportRef) {
    const char* fb = fbName(scene.framebuffer);
    if (c.outcome == suite::Outcome::backendError)
        return fmt::format("{:<15} {} [{} {}]: {}", toString(c.outcome), path, backend, fb, c.error);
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
        line += fmt::format("\n    worst pixel ({}, {}) {}: ref {} gl {} allowed [{} .. {}]; failing interior {} ambiguous {} background {}",
            r.worst->x, r.worst->y, suite::toString(r.worst->coverage), vec(r.worst->ref), vec(r.worst->gl),
            vec(r.worst->allowedLow), vec(r.worst->allowedHigh), r.failing.interior, r.failing.ambiguous, r.failing.background);
    if (c.deviation)
        line += fmt::format("\n    expectation ({}): {} [{}]", c.deviation->policy, c.deviation->reason, c.deviation->source);
    if (c.outcome == suite::Outcome::xpass)
        line += "\n    the recorded deviation no longer reproduces: the scene matches the spec policy; remove the expectation";
    line += fmt::format("\n    tolerance: {}", r.reason);
    return line;
}

std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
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
    for (const std::string& p : a.paths) s += " " + shellQuote(p);
    s += " --backend " + a.backend;
    if (!a.framebuffer.empty()) s += " --framebuffer " + a.framebuffer;
    if (!a.reportDir.empty()) s += " --report " + shellQuote(a.reportDir);
    if (!a.jsonFile.empty()) s += " --json " + shellQuote(a.jsonFile);
    if (!a.perturbScene.empty()) s += " --perturb-gl " + shellQuote(a.perturbScene);
    return s;
}

int runCheck(const CheckArgs& args) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<std::string> scenes = collectScenes(args.paths);
    if (scenes.empty()) {
        fmt::print(stderr, "glint check: no scenes found in {}\n", fmt::join(args.paths, ", "));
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
    const suite::Expectations expectations = suite::loadExpectations(suite::expectationsPath(args.backend));
    const Policy implementation = suite::implementationPolicy(args.backend);
    const bool reporting = !args.reportDir.empty() || !args.jsonFile.empty();
    suite::Report report;
    report.glStack = kGlStack;
    report.invocation = invocation(args);
    report.started = utcNow();
    const std::string indexFile = args.reportDir.empty() ? std::string() : (fs::path(args.reportDir) / "index.html").string();
    int inputErrors = 0, failures = 0, passes = 0;
    for (const std::string& path : scenes) {
        SceneDesc scene;
        try {
            scene = suite::loadScene(path);
        } catch (const suite::SceneError& e) {
            fmt::print("{:<15} {}\n", "INPUT-ERROR", e.what());
            ++inputErrors;
            continue;
        }
        if (args.framebuffer == "float") scene.framebuffer = FramebufferFormat::float32;
        if (args.framebuffer == "rgba8") scene.framebuffer = FramebufferFormat::rgba8;
        // A backend lost mid-run is this scene's BACKEND-ERROR (checkScene); the run goes on.
        const suite::SceneCheck c = suite::checkScene(scene, *backend, implementation, expectations);
        const bool ok = suite::isSuccess(c.outcome);
        const std::string key = suite::sceneKey(path);
        const char* fb = fbName(scene.framebuffer);
        suite::ReportEntry e;
        if (!ok && c.outcome != suite::Outcome::backendError) e.golden = judge(path, args.goldenDir);
        const std::string reportRef = indexFile.empty() ? std::string() : indexFile + "#" + anchorOf(key, args.backend, fb);
        const std::string line = sceneLine(path, args.backend, scene, c, reportRef);
        // Quiet on success: a pass is its one line; anything else keeps its evidence lines.
        fmt::print("{}\n", c.outcome == suite::Outcome::pass ? line.substr(0, line.find('\n')) : line);
        if (e.golden.side != suite::MovedSide::notJudged)
            fmt::print("    which side moved: {}: {}\n", toString(e.golden.side), e.golden.detail);
        ++(ok ? passes : failures);
        if (!reporting) continue;
        e.scenePath = path;
        e.sceneKey = key;
        e.description = scene.description;
        e.sceneText = readText(path);
        e.backend = args.backend;
        e.framebuffer = fb;
        e.outcome = c.outcome;
        e.result = c.result;
        e.tolerance = c.tolerance;
        e.policy = c.policy.name;
        e.deviationResult = c.deviationResult;
        if (c.deviation) {
            e.deviationPolicy = c.deviation->policy;
            e.deviationReason = c.deviation->reason;
            e.deviationSource = c.deviation->source;
        }
        e.error = c.error;
        e.renderer = c.gl.renderer;
        e.glVersion = c.gl.version;
        e.subpixelBits = c.gl.subpixelBits;
        e.referenceMs = c.referenceMs;
        e.glMs = c.glMs;
        e.command = fmt::format("glint check {} --backend {} --framebuffer {}", shellQuote(path), args.backend, fb);
        if (!args.reportDir.empty()) suite::writeReportImages(args.reportDir, c, e);
        report.entries.push_back(std::move(e));
    }
    report.totalMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!args.reportDir.empty()) suite::writeHtmlReport(args.reportDir, report);
    if (!args.jsonFile.empty()) suite::writeJsonReport(args.jsonFile, report);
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
    cmd->add_option("--golden-dir", args->goldenDir, "goldens, to tell which side moved on a failure (default: the source tree's golden/)");
    cmd->add_option("--perturb-gl", args->perturbScene, "test hook: tint one scene's GL image")->group("");
    cmd->callback([args, &exitCode] { exitCode = runCheck(*args); });
}

}  // namespace glint::cli
