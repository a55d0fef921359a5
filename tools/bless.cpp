// glint bless [SCENES...]: renders each scene on the reference under goldenPolicy() and fills its
// missing golden (with --overwrite, replaces a changed one). glint golden [SCENES...]: the golden
// test, the same render compared with the stored golden within kGoldenUlps (golden.h says why).
//
// bless never deletes a golden: it writes through writeGolden (each file temporary + rename), and
// removes only its own stale temporaries (golden.h), which is what a killed bless leaves behind.
#include "commands.h"
#include "progress.h"

#include "glint/reference/render.h"
#include "glint/suite/format.h"
#include "glint/suite/golden.h"
#include "glint/suite/scene_loader.h"

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

namespace glint::cli {
namespace fs = std::filesystem;
namespace {

struct BlessArgs {
    std::vector<std::string> paths{"scenes"};
    std::string goldenDir = suite::defaultGoldenDir().string();
    bool overwrite = false, dryRun = false;
    int threads = 0;
    suite::SceneBudget budget;
};

// The command that (re)creates a golden, with --golden-dir only when it is not the default.
std::string blessCommand(const std::string& scene, const std::string& goldenDir, bool overwrite) {
    std::string s = "glint bless " + suite::shellQuote(scene);
    if (overwrite) s += " --overwrite";
    if (fs::weakly_canonical(goldenDir) != fs::weakly_canonical(suite::defaultGoldenDir()))
        s += " --golden-dir " + suite::shellQuote(goldenDir);
    return s;
}

// Each scene's key names its golden files, so a key must stay below the golden directory and
// belong to one scene file only: two files with one key (x/scenes/a.toml and y/scenes/a.toml)
// would read and overwrite each other's golden.
class SceneKeys {
public:
    // "" when `key` is usable for `path`; else the scene's input error.
    std::string problem(const std::string& path, const std::string& key) {
        if (const auto p = suite::sceneKeyProblem(key)) return fmt::format("{}: {}", path, *p);
        std::error_code ec;
        fs::path canonical = fs::weakly_canonical(path, ec);
        if (ec) canonical = fs::absolute(path).lexically_normal();
        const auto [it, inserted] = seen_.try_emplace(key, canonical, path);
        if (!inserted && it->second.first != canonical)
            return fmt::format("{}: expected one scene file per golden key, got key \"{}\" also from {}", path, key,
                               it->second.second);
        return {};
    }

private:
    std::map<std::string, std::pair<fs::path, std::string>> seen_;  // key → (canonical path, path as given)
};

int runBless(const BlessArgs& args) {
    const std::vector<std::string> scenes = collectScenes(args.paths);
    if (scenes.empty()) {
        fmt::print(stderr, "glint bless: no scenes found in {}\n", fmt::join(args.paths, ", "));
        return kInputError;
    }
    const fs::path dir = args.goldenDir;
    if (args.dryRun) {
        for (const fs::path& p : suite::staleTemporaries(dir)) fmt::print("stale temporary (would remove) {}\n", p.string());
    } else {
        for (const fs::path& p : suite::removeStaleTemporaries(dir)) fmt::print("removed stale temporary {}\n", p.string());
    }
    const Policy policy = suite::goldenPolicy();
    int added = 0, same = 0, changed = 0, kept = 0, repaired = 0, inputErrors = 0, writeErrors = 0;
    SceneKeys keys;
    Progress progress(scenes.size());
    for (std::size_t i = 0; i < scenes.size(); ++i) {
        const std::string& path = scenes[i];
        SceneDesc scene;
        try {
            scene = suite::loadScene(path, args.budget);
        } catch (const suite::SceneError& e) {
            progress.clear();
            fmt::print("{:<10} {}\n", "INPUT-ERROR", e.indented("    "));
            ++inputErrors;
            continue;
        }
        const std::string key = suite::sceneKey(path);
        if (const std::string problem = keys.problem(path, key); !problem.empty()) {
            progress.clear();
            fmt::print("{:<10} {}\n", "INPUT-ERROR", problem);
            ++inputErrors;
            continue;
        }
        progress.show(i, key);
        const Image image = render(scene, policy, RenderOptions{args.threads}).color;
        const suite::GoldenLookup old = suite::readGolden(dir, key);
        const char* would = args.dryRun ? " (dry run: not written)" : "";
        std::string line;
        bool write = false;
        // A golden image that differs from the render is kept unless --overwrite, whatever state
        // its sidecar is in: a missing or damaged sidecar says nothing about the image.
        const auto changedOrSame = [&](const Image& golden, const std::string& sidecarProblem) {
            const suite::GoldenDiff d = suite::diffGolden(image, golden);
            if (d.identical()) {
                if (sidecarProblem.empty()) {
                    line = fmt::format("{:<10} {}", "unchanged", key);
                    ++same;
                } else {
                    // The image is the render bit for bit: only the sidecar is rewritten.
                    line = fmt::format("{:<10} {}: {} (the image is unchanged){}", "repaired", key, sidecarProblem, would);
                    write = true;
                    ++repaired;
                }
                return;
            }
            const std::string how =
                d.sizeMatches ? fmt::format("max {:.3g} mean {:.3g} ({} ulps) worst ({}, {}) now {} was {}", d.maxError,
                                            d.meanError, d.maxUlps, d.worstX, d.worstY, suite::formatColor(d.worstRender),
                                            suite::formatColor(d.worstGolden))
                              : fmt::format("size {}x{} was {}x{}", image.width, image.height, golden.width, golden.height);
            write = args.overwrite;
            line = fmt::format("{:<10} {}: {}{}{}", "changed", key, how,
                               sidecarProblem.empty() ? std::string() : "; and " + sidecarProblem,
                               args.overwrite ? would : " (kept: pass --overwrite to replace it)");
            ++(args.overwrite ? changed : kept);
        };
        if (old.state == suite::GoldenState::missing) {
            line = fmt::format("{:<10} {} {}x{}{}", "new", key, image.width, image.height, would);
            write = true;
            ++added;
        } else if (old.state == suite::GoldenState::inconsistent && !old.golden) {
            // The image itself is unreadable: nothing whole to keep.
            line = fmt::format("{:<10} {}: {}{}", "repaired", key, old.problem, would);
            write = true;
            ++repaired;
        } else {
            changedOrSame(old.golden->image, old.state == suite::GoldenState::present ? std::string() : old.problem);
        }
        if (write && !args.dryRun) {
            try {
                suite::writeGolden(dir, key, image, policy.name);
            } catch (const std::exception& e) {
                // This scene's golden is not written (nothing is removed); the others go on.
                line = fmt::format("{:<10} {}: {}", "WRITE-ERROR", key, e.what());
                ++writeErrors;
            }
        }
        progress.clear();
        fmt::print("{}\n", line);
        std::fflush(stdout);  // each line as its scene is done, also into a pipe or a CI log
    }
    progress.clear();
    fmt::print("{} new, {} unchanged, {} changed{}, {} kept changed, {} repaired, {} input errors{} ({} scenes, {})\n",
               added, same, changed, args.overwrite ? " and replaced" : "", kept, repaired, inputErrors,
               writeErrors ? fmt::format(", {} write errors", writeErrors) : std::string(), scenes.size(), dir.string());
    if (inputErrors || writeErrors) return kInputError;
    return kept ? kFail : kPass;
}

struct GoldenArgs {
    std::vector<std::string> paths{"scenes"};
    std::string goldenDir = suite::defaultGoldenDir().string();
    int threads = 0;
    suite::SceneBudget budget;
};

int runGolden(const GoldenArgs& args) {
    const std::vector<std::string> scenes = collectScenes(args.paths);
    if (scenes.empty()) {
        fmt::print(stderr, "glint golden: no scenes found in {}\n", fmt::join(args.paths, ", "));
        return kInputError;
    }
    const Policy policy = suite::goldenPolicy();
    int failures = 0, inputErrors = 0;
    SceneKeys keys;
    for (const std::string& path : scenes) {
        SceneDesc scene;
        try {
            scene = suite::loadScene(path, args.budget);
        } catch (const suite::SceneError& e) {
            fmt::print("{:<11} {}\n", "INPUT-ERROR", e.indented("    "));
            ++inputErrors;
            continue;
        }
        const std::string key = suite::sceneKey(path);
        if (const std::string problem = keys.problem(path, key); !problem.empty()) {
            fmt::print("{:<11} {}\n", "INPUT-ERROR", problem);
            ++inputErrors;
            continue;
        }
        const suite::GoldenLookup g = suite::readGolden(args.goldenDir, key);
        if (g.state != suite::GoldenState::present) {
            fmt::print("{:<11} {}: {}\n    {}: {}\n", "FAIL", key, g.problem, g.state == suite::GoldenState::missing ? "create it with" : "rewrite it with", blessCommand(path, args.goldenDir, false));
            ++failures;
            continue;
        }
        const Image image = render(scene, policy, RenderOptions{args.threads}).color;
        const suite::GoldenDiff d = suite::diffGolden(image, g.golden->image);
        if (d.withinBound()) {
            fmt::print("{:<11} {} ({})\n", "PASS", key, d.identical() ? std::string("bit-exact") : fmt::format("{} ulps", d.maxUlps));
            continue;
        }
        ++failures;
        if (!d.sizeMatches) {
            fmt::print("{:<11} {}: the reference renders {}x{}, the golden is {}x{}\n", "FAIL", key, image.width, image.height,
                       g.golden->image.width, g.golden->image.height);
        } else {
            fmt::print(
                "{:<11} {}: {} ulps apart (bound {}), max {:.3g} mean {:.3g}; worst pixel ({}, {}) reference {} golden {}\n",
                "FAIL", key, d.maxUlps, suite::kGoldenUlps, d.maxError, d.meanError, d.worstX, d.worstY,
                suite::formatColor(d.worstRender), suite::formatColor(d.worstGolden));
        }
        fmt::print("    golden {} ({} under {}); if the change is intended: {}\n",
                   suite::goldenImagePath(args.goldenDir, key).string(), g.golden->meta.version, g.golden->meta.policy,
                   blessCommand(path, args.goldenDir, true));
    }
    if (inputErrors) return kInputError;
    return failures ? kFail : kPass;
}

}  // namespace

void addBlessCommand(CLI::App& app, int& exitCode) {
    auto args = std::make_shared<BlessArgs>();
    CLI::App* cmd = app.add_subcommand("bless", "Write the reference's renders as goldens (fills missing ones; never deletes)");
    cmd->add_option("SCENES", args->paths, "scene files or directories (default: scenes)");
    cmd->add_flag("--overwrite", args->overwrite, "replace goldens whose render changed");
    cmd->add_flag("--dry-run", args->dryRun, "say what would be written, write nothing");
    cmd->add_option("--golden-dir", args->goldenDir, "golden directory (default: the source tree's golden/)");
    cmd->add_option("--threads", args->threads, "reference render threads (0: all cores; at most 64, larger counts use 64)")->check(CLI::NonNegativeNumber);
    cmd->add_option("--max-primitives", args->budget.maxPrimitives, "the scene-wide budget: triangles and points all objects together may draw (default 4194304)")->check(CLI::PositiveNumber);
    cmd->callback([args, &exitCode] { exitCode = runBless(*args); });
}

void addGoldenCommand(CLI::App& app, int& exitCode) {
    auto args = std::make_shared<GoldenArgs>();
    CLI::App* cmd = app.add_subcommand("golden", "Compare the reference's renders with their goldens (the golden test)");
    cmd->add_option("SCENES", args->paths, "scene files or directories (default: scenes)");
    cmd->add_option("--golden-dir", args->goldenDir, "golden directory (default: the source tree's golden/)");
    cmd->add_option("--threads", args->threads, "reference render threads (0: all cores; at most 64, larger counts use 64)")->check(CLI::NonNegativeNumber);
    cmd->add_option("--max-primitives", args->budget.maxPrimitives, "the scene-wide budget: triangles and points all objects together may draw (default 4194304)")->check(CLI::PositiveNumber);
    cmd->callback([args, &exitCode] { exitCode = runGolden(*args); });
}

}  // namespace glint::cli
