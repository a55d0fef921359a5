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
#include <memory>

namespace glint::cli {
namespace fs = std::filesystem;
namespace {

struct BlessArgs {
    std::vector<std::string> paths{"scenes"};
    std::string goldenDir = suite::defaultGoldenDir().string();
    bool overwrite = false, dryRun = false;
    int threads = 0;
};

// The command that (re)creates a golden, with --golden-dir only when it is not the default.
std::string blessCommand(const std::string& scene, const std::string& goldenDir, bool overwrite) {
    std::string s = "glint bless " + suite::shellQuote(scene);
    if (overwrite) s += " --overwrite";
    if (fs::weakly_canonical(goldenDir) != fs::weakly_canonical(suite::defaultGoldenDir()))
        s += " --golden-dir " + suite::shellQuote(goldenDir);
    return s;
}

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
    int added = 0, same = 0, changed = 0, kept = 0, repaired = 0, inputErrors = 0;
    Progress progress(scenes.size());
    for (std::size_t i = 0; i < scenes.size(); ++i) {
        const std::string& path = scenes[i];
        SceneDesc scene;
        try {
            scene = suite::loadScene(path);
        } catch (const suite::SceneError& e) {
            progress.clear();
            fmt::print("{:<10} {}\n", "INPUT-ERROR", e.what());
            ++inputErrors;
            continue;
        }
        const std::string key = suite::sceneKey(path);
        progress.show(i, key);
        const Image image = render(scene, policy, RenderOptions{args.threads}).color;
        const suite::GoldenLookup old = suite::readGolden(dir, key);
        const char* would = args.dryRun ? " (dry run: not written)" : "";
        std::string line;
        bool write = false;
        if (old.state == suite::GoldenState::missing) {
            line = fmt::format("{:<10} {} {}x{}{}", "new", key, image.width, image.height, would);
            write = true;
            ++added;
        } else if (old.state == suite::GoldenState::inconsistent) {
            // An interrupted bless (new image, old sidecar) or a damaged file: nothing whole to keep.
            line = fmt::format("{:<10} {}: {}{}", "repaired", key, old.problem, would);
            write = true;
            ++repaired;
        } else {
            const suite::GoldenDiff d = suite::diffGolden(image, old.golden->image);
            if (d.identical()) {
                line = fmt::format("{:<10} {}", "unchanged", key);
                ++same;
            } else {
                const std::string how =
                    d.sizeMatches ? fmt::format("max {:.3g} mean {:.3g} ({} ulps) worst ({}, {}) now {} was {}",
                                                d.maxError, d.meanError, d.maxUlps, d.worstX, d.worstY,
                                                suite::formatColor(d.worstRender), suite::formatColor(d.worstGolden))
                                  : fmt::format("size {}x{} was {}x{}", image.width, image.height,
                                                old.golden->image.width, old.golden->image.height);
                write = args.overwrite;
                line = fmt::format("{:<10} {}: {}{}", "changed", key, how,
                                   args.overwrite ? would : " (kept: pass --overwrite to replace it)");
                ++(args.overwrite ? changed : kept);
            }
        }
        if (write && !args.dryRun) suite::writeGolden(dir, key, image, policy.name);
        progress.clear();
        fmt::print("{}\n", line);
        std::fflush(stdout);  // each line as its scene is done, also into a pipe or a CI log
    }
    progress.clear();
    fmt::print("{} new, {} unchanged, {} changed{}, {} kept changed, {} repaired, {} input errors ({} scenes, {})\n", added,
               same, changed, args.overwrite ? " and replaced" : "", kept, repaired, inputErrors, scenes.size(), dir.string());
    if (inputErrors) return kInputError;
    return kept ? kFail : kPass;
}

struct GoldenArgs {
    std::vector<std::string> paths{"scenes"};
    std::string goldenDir = suite::defaultGoldenDir().string();
    int threads = 0;
};

int runGolden(const GoldenArgs& args) {
    const std::vector<std::string> scenes = collectScenes(args.paths);
    if (scenes.empty()) {
        fmt::print(stderr, "glint golden: no scenes found in {}\n", fmt::join(args.paths, ", "));
        return kInputError;
    }
    const Policy policy = suite::goldenPolicy();
    int failures = 0, inputErrors = 0;
    for (const std::string& path : scenes) {
        SceneDesc scene;
        try {
            scene = suite::loadScene(path);
        } catch (const suite::SceneError& e) {
            fmt::print("{:<11} {}\n", "INPUT-ERROR", e.what());
            ++inputErrors;
            continue;
        }
        const std::string key = suite::sceneKey(path);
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
    cmd->add_option("--threads", args->threads, "reference render threads (0: all cores)")->check(CLI::NonNegativeNumber);
    cmd->callback([args, &exitCode] { exitCode = runBless(*args); });
}

void addGoldenCommand(CLI::App& app, int& exitCode) {
    auto args = std::make_shared<GoldenArgs>();
    CLI::App* cmd = app.add_subcommand("golden", "Compare the reference's renders with their goldens (the golden test)");
    cmd->add_option("SCENES", args->paths, "scene files or directories (default: scenes)");
    cmd->add_option("--golden-dir", args->goldenDir, "golden directory (default: the source tree's golden/)");
    cmd->add_option("--threads", args->threads, "reference render threads (0: all cores)")->check(CLI::NonNegativeNumber);
    cmd->callback([args, &exitCode] { exitCode = runGolden(*args); });
}

}  // namespace glint::cli
