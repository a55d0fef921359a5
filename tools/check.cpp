// glint check [SCENES|DIRS...]: the conformance run. One line per scene; evidence on failure.
#include "commands.h"

#include "glint/suite/check.h"
#include "glint/suite/image_diff.h"
#include "glint/suite/image_io.h"
#include "glint/suite/scene_loader.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <memory>

namespace glint::cli {
namespace fs = std::filesystem;
namespace {

struct CheckArgs {
    std::vector<std::string> paths{"scenes"};
    std::string backend = "osmesa", framebuffer, reportDir;
};

// Files as given; directories searched recursively for *.toml, sorted for a stable order.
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

std::string vec(const glm::vec4& v) { return fmt::format("({:.6g}, {:.6g}, {:.6g}, {:.6g})", v.r, v.g, v.b, v.a); }

std::string sceneLine(const std::string& path, const std::string& backend, const SceneDesc& scene,
                      const suite::SceneCheck& c) {
    const char* fb = scene.framebuffer == FramebufferFormat::rgba8 ? "rgba8" : "float";
    if (c.outcome == suite::Outcome::backendError)
        return fmt::format("{:<15} {} [{} {}]: {}", toString(c.outcome), path, backend, fb, c.error);
    const suite::CompareResult& r = c.result;
    const std::size_t covered = r.pixels.interior + r.pixels.ambiguous;
    std::string line = fmt::format("{:<15} {} [{} {}] max {:.3g} (tau {:.3g})  interior {}  ambiguous {} ({:.2f}%)  ref {:.1f} ms  gl {:.1f} ms",
        toString(c.outcome), path, backend, fb, r.maxError, r.tolerance,
        r.pixels.interior, r.pixels.ambiguous, covered ? 100.0 * double(r.pixels.ambiguous) / double(covered) : 0.0,
        c.referenceMs, c.glMs);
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

void writeEvidence(const std::string& dir, const std::string& scenePath, const suite::SceneCheck& c) {
    const std::string stem = fs::path(scenePath).parent_path().filename().string() + "." + fs::path(scenePath).stem().string();
    fs::create_directories(dir);
    const std::string base = (fs::path(dir) / stem).string();
    suite::writeImage(c.reference.color, base + ".ref.png");
    suite::writeImage(c.gl.color, base + ".gl.png");
    suite::writeImage(c.reference.color, base + ".ref.exr");
    suite::writeImage(c.gl.color, base + ".gl.exr");
    if (c.reference.color.width == c.gl.color.width && c.reference.color.height == c.gl.color.height)
        suite::writeImage(suite::heatmap(c.reference.color, c.gl.color, c.tolerance.abs), base + ".diff.png");
}

int runCheck(const CheckArgs& args) {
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
    const suite::Expectations expectations = suite::loadExpectations(suite::expectationsPath(args.backend));
    const Policy implementation = suite::implementationPolicy(args.backend);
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
        suite::SceneCheck c;
        try {
            c = suite::checkScene(scene, *backend, implementation, expectations);
        } catch (const suite::BackendUnavailable& e) {
            fmt::print("glint check: backend unavailable: {}\n", e.what());
            return kBackendUnavailable;
        }
        fmt::print("{}\n", sceneLine(path, args.backend, scene, c));
        if (suite::isSuccess(c.outcome)) {
            ++passes;
        } else {
            ++failures;
            if (!args.reportDir.empty()) {
                writeEvidence(args.reportDir, path, c);
                fmt::print("    evidence: {}/\n", args.reportDir);
            }
        }
    }
    fmt::print("{} passed, {} failed, {} input errors ({} scenes, backend {})\n", passes, failures,
               inputErrors, scenes.size(), args.backend);
    if (inputErrors) return kInputError;
    return failures ? kFail : kPass;
}

}  // namespace

void addCheckCommand(CLI::App& app, int& exitCode) {
    auto args = std::make_shared<CheckArgs>();
    CLI::App* cmd = app.add_subcommand("check", "Render scenes on the reference and on GL and compare them");
    cmd->add_option("SCENES", args->paths, "scene files or directories (default: scenes)");
    cmd->add_option("--backend", args->backend, "osmesa (llvmpipe) | osmesa-softpipe")
        ->check(CLI::IsMember({"osmesa", "osmesa-softpipe"}));
    cmd->add_option("--framebuffer", args->framebuffer, "override every scene's framebuffer: float | rgba8")
        ->check(CLI::IsMember({"float", "rgba8"}));
    cmd->add_option("--report", args->reportDir, "directory for the images of failing scenes");
    cmd->callback([args, &exitCode] { exitCode = runCheck(*args); });
}

}  // namespace glint::cli
