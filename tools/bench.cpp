// glint bench: what accuracy costs in time (the accuracy study against the ray-cast truth) and,
// with --effects, what the pipeline specialized to a scene's effects saves over the general one.
//
// Times are wall-clock medians of repeated single-threaded runs after one warm-up run, with the
// minimum and maximum shown; they are measurements of this machine, never asserted by a test.
// The accuracy study prints two tables: each knob alone against a truth that differs from it in
// that knob only (accuracy.h's KnobStudy), and every configuration end to end against the ray-cast
// truth; --plot draws both (accuracy_plot.h).
#include "accuracy_plot.h"
#include "commands.h"
#include "progress.h"

#include "glint/reference/accuracy.h"
#include "glint/reference/effects.h"
#include "glint/reference/render.h"
#include "glint/reference/truth.h"
#include "glint/suite/scene_loader.h"
#include "glint/suite/timing.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace glint::cli {
namespace {

namespace fs = std::filesystem;

struct BenchArgs {
    int reps = 3;
    int size = 512;
    bool sizeGiven = false;  // --effects renders each scene at its own size unless --size is given
    std::string scene;  // substring filter on study scene names (or catalogue paths with --effects)
    bool json = false;
    std::string plot;
    bool effects = false;
    std::string scenesDir = std::string(GLINT_SOURCE_DIR) + "/scenes";
};

using suite::Timing;
using suite::timeIt;

// One row of either table: its time (the configuration's frame time) and its error, over scenes.
struct Row {
    std::string name, family;
    std::string timedConfig;  // the studyConfigs() name whose frame time prices the row
    std::string truth;        // what the error is measured against
    Timing time;              // mean over scenes of each scene's median / min / max
    double nsPerPixel = 0;    // per covered pixel of the truth
    ErrorStats error;         // max of max, mean of means and of fractions over scenes
    std::vector<std::pair<std::string, ErrorStats>> perScene;
    bool pareto = false;
};

void addScene(Row& r, const std::string& scene, const ErrorStats& e, double scenes) {
    r.perScene.emplace_back(scene, e);
    r.error.maxLsb = std::max(r.error.maxLsb, e.maxLsb);
    r.error.maxRelative = std::max(r.error.maxRelative, e.maxRelative);
    r.error.meanLsb += e.meanLsb / scenes;
    r.error.meanRelative += e.meanRelative / scenes;
    r.error.fractionOver1Lsb += e.fractionOver1Lsb / scenes;
    r.error.compared += e.compared;
    r.error.coverageMismatch += e.coverageMismatch;
}

// A row is on the front when no other is both faster and more accurate (mean error); with
// `withinFamily`, no other of its family (the isolated rows: their errors are of different knobs,
// so only a family's rows are alternatives to each other).
void markPareto(std::vector<Row>& rs, bool withinFamily = false) {
    for (Row& a : rs) {
        a.pareto = std::none_of(rs.begin(), rs.end(), [&](const Row& b) {
            return &a != &b && (!withinFamily || a.family == b.family) && b.time.median <= a.time.median &&
                   b.error.meanLsb <= a.error.meanLsb &&
                   (b.time.median < a.time.median || b.error.meanLsb < a.error.meanLsb);
        });
    }
}

std::string truthName(KnobTruth t) {
    switch (t) {
        case KnobTruth::extended: return "extended";
        case KnobTruth::rayCast: return "ray-cast";
        case KnobTruth::mesh: return "mesh";
    }
    return "";
}

std::string jsonRows(const std::vector<Row>& rows) {
    std::string j;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const Row& r = rows[i];
        j += fmt::format("    {{\"name\": \"{}\", \"family\": \"{}\", \"timed_config\": \"{}\", \"truth\": \"{}\", \"ms_median\": {:.4f}, "
                         "\"ms_min\": {:.4f}, \"ms_max\": {:.4f}, \"ns_per_pixel\": {:.3f}, \"max_lsb\": {:.6g}, \"mean_lsb\": {:.6g}, "
                         "\"max_relative\": {:.6g}, \"mean_relative\": {:.6g}, \"fraction_over_1_lsb\": {:.6g}, \"pareto\": {}, \"per_scene\": [",
                         r.name, r.family, r.timedConfig, r.truth, r.time.median, r.time.min, r.time.max, r.nsPerPixel, r.error.maxLsb,
                         r.error.meanLsb, r.error.maxRelative, r.error.meanRelative, r.error.fractionOver1Lsb, r.pareto);
        for (std::size_t k = 0; k < r.perScene.size(); ++k) {
            const auto& [name, e] = r.perScene[k];
            j += fmt::format("{}{{\"scene\": \"{}\", \"max_lsb\": {:.6g}, \"mean_lsb\": {:.6g}, \"max_relative\": {:.6g}, "
                             "\"mean_relative\": {:.6g}, \"fraction_over_1_lsb\": {:.6g}, \"compared\": {}, \"coverage_mismatch\": {}}}",
                             k ? ", " : "", name, e.maxLsb, e.meanLsb, e.maxRelative, e.meanRelative, e.fractionOver1Lsb, e.compared,
                             e.coverageMismatch);
        }
        j += fmt::format("]}}{}\n", i + 1 < rows.size() ? "," : "");
    }
    return j;
}

void printRows(const std::vector<Row>& rows, bool withTruth) {
    fmt::print("{:<14} {:<44} {:>9} {:>19} {:>7} {:>10} {:>10} {:>10} {:>10} {:>8}{}  {}\n", "family", "configuration", "ms/frame",
               "min-max", "ns/px", "max LSB", "mean LSB", "max rel", "mean rel", ">1 LSB", withTruth ? "  truth   " : "", "pareto");
    for (const Row& r : rows)
        fmt::print("{:<14} {:<44} {:>9.2f} {:>8.2f} - {:>8.2f} {:>7.1f} {:>10.3g} {:>10.3g} {:>10.3g} {:>10.3g} {:>7.2f}%{}  {}\n", r.family,
                   r.name, r.time.median, r.time.min, r.time.max, r.nsPerPixel, r.error.maxLsb, r.error.meanLsb, r.error.maxRelative,
                   r.error.meanRelative, 100 * r.error.fractionOver1Lsb, withTruth ? fmt::format("  {:<8}", r.truth) : "",
                   r.pareto ? "*" : "");
}

int runAccuracy(const BenchArgs& a) {
    std::vector<StudySceneSpec> specs;
    for (const StudySceneSpec& s : studyScenes(a.size))
        if (a.scene.empty() || studySceneName(s).find(a.scene) != std::string::npos) specs.push_back(s);
    if (specs.empty()) {
        fmt::print(stderr, "glint bench: --scene '{}' matches no study scene\n", a.scene);
        return kInputError;
    }
    const std::vector<AccuracyConfig> configs = studyConfigs();
    const std::vector<IsolatedKnob> knobs = isolatedKnobs();
    // The family of an end-to-end configuration: that of the knob it varies, "combination" for
    // the rest; the baseline is counted with precision (float).
    auto familyOf = [&](const std::string& config) -> std::string {
        for (const IsolatedKnob& k : knobs)
            if (k.config.name == config) return k.family;
        return "combination";
    };
    std::vector<Row> endToEnd, isolated;
    for (const AccuracyConfig& c : configs) endToEnd.push_back({c.name, familyOf(c.name), c.name, "ray-cast", {}, 0, {}, {}, false});
    for (const IsolatedKnob& k : knobs) isolated.push_back({k.name, k.family, k.config.name, truthName(k.truth), {}, 0, {}, {}, false});
    // Minutes of work before the tables: one step per scene and configuration or knob, on stderr.
    Progress progress(specs.size() * (configs.size() + knobs.size() + 1), Progress::Logged::yes, "glint bench: ");
    std::size_t step = 0;
    const double n = double(specs.size());
    for (const StudySceneSpec& spec : specs) {
        const std::string sceneName = studySceneName(spec);
        const SceneDesc scene = studyScene(spec);
        progress.show(step++, sceneName + " truths");
        const KnobStudy study(scene);
        const LitImage& truth = study.rayCastTruth();
        const double covered = double(std::count(truth.covered.begin(), truth.covered.end(), 1));
        // Each configuration's error, and its warm-up run; then the timed runs in rounds, every
        // configuration once per round, so that a machine whose speed drifts slows all alike.
        for (std::size_t i = 0; i < configs.size(); ++i) {
            progress.show(step++, sceneName + " " + configs[i].name);
            addScene(endToEnd[i], sceneName, compareToTruth(renderStudy(scene, configs[i]), truth), n);
        }
        std::vector<std::vector<double>> ms(configs.size());
        for (int rep = 0; rep < a.reps; ++rep)
            for (std::size_t i = 0; i < configs.size(); ++i)
                ms[i].push_back(suite::elapsedMs([&] { (void)renderStudy(scene, configs[i]); }));
        for (std::size_t i = 0; i < configs.size(); ++i) {
            const Timing t = suite::summarize(ms[i]);
            Row& r = endToEnd[i];
            r.time.median += t.median / n;
            r.time.min += t.min / n;
            r.time.max += t.max / n;
            r.nsPerPixel += t.median * 1e6 / std::max(covered, 1.0) / n;
        }
        for (std::size_t k = 0; k < knobs.size(); ++k) {
            progress.show(step++, sceneName + " alone: " + knobs[k].name);
            addScene(isolated[k], sceneName, study.error(knobs[k]), n);
        }
    }
    progress.clear();
    for (Row& r : isolated) {
        const auto it = std::find_if(endToEnd.begin(), endToEnd.end(), [&](const Row& e) { return e.name == r.timedConfig; });
        r.time = it->time;
        r.nsPerPixel = it->nsPerPixel;
    }
    markPareto(endToEnd);
    markPareto(isolated, true);
    const std::string title = fmt::format("glint accuracy study: {} scene(s) at {}x{}, {} timed rounds", specs.size(), a.size, a.size, a.reps);
    if (a.json) {
        std::string j = "{\n  \"scenes\": [";
        for (std::size_t i = 0; i < specs.size(); ++i) j += fmt::format("{}\"{}\"", i ? ", " : "", studySceneName(specs[i]));
        j += fmt::format("],\n  \"size\": {},\n  \"repetitions\": {},\n  \"isolated\": [\n", a.size, a.reps);
        j += jsonRows(isolated);
        j += "  ],\n  \"configurations\": [\n";
        j += jsonRows(endToEnd);
        j += "  ]\n}\n";
        fmt::print("{}", j);
    } else {
        fmt::print("{}\n", title);
        fmt::print("time: each configuration's frame time (float unless it says otherwise, 1 thread), median of the rounds, mean over scenes\n"
                   "error: per pixel, worst channel, in rgba8 LSBs (x255) and relative to the truth; max over scenes, mean of the scenes' means\n\n");
        fmt::print("1. Each knob alone, against a truth that differs from it in that knob only:\n"
                   "   extended: the ray-cast hit points and normals shaded in __float128; precision rows shade them in their precision,\n"
                   "             pow and normalize rows in long double with the approximation\n"
                   "   ray-cast: the mesh rendered in long double against the exact surface (silhouette pixels only one covers excluded)\n"
                   "   mesh:     the mesh rendered in long double against the baseline's mesh in long double (Phong, perspective,\n"
                   "             local viewer, per-pixel vectors, renormalized); the time is the knob's in the float baseline\n");
        printRows(isolated, true);
        fmt::print("\n2. End to end, every configuration against the ray-cast truth (tessellation and every other error together):\n");
        printRows(endToEnd, false);
    }
    if (!a.plot.empty()) {
        std::vector<std::string> families;
        for (const IsolatedKnob& k : knobs)
            if (std::find(families.begin(), families.end(), k.family) == families.end()) families.push_back(k.family);
        families.push_back("combination");
        auto points = [](const std::vector<Row>& rows) {
            std::vector<PlotPoint> out;
            for (const Row& r : rows) out.push_back({r.name, r.family, r.time.median, r.error.meanLsb, r.pareto});
            return out;
        };
        const std::vector<PlotPanel> panels = {
            {"isolated", "1. Each knob alone (its own error)", "mean error of the knob alone, rgba8 LSB (log scale)", points(isolated), false},
            {"end-to-end", "2. End to end (all errors together)", "mean error vs ray-cast truth, rgba8 LSB (log scale)", points(endToEnd), true}};
        std::ofstream f(a.plot);
        f << accuracyPlotSvg(panels, families, title);
        if (!f) {
            fmt::print(stderr, "glint bench: cannot write {}\n", a.plot);
            return kInputError;
        }
    }
    return kPass;
}

int runEffects(const BenchArgs& a) {
    std::vector<fs::path> paths;
    for (const auto& e : fs::recursive_directory_iterator(a.scenesDir))
        if (e.is_regular_file() && e.path().extension() == ".toml" &&
            (a.scene.empty() || e.path().string().find(a.scene) != std::string::npos))
            paths.push_back(e.path());
    std::sort(paths.begin(), paths.end());
    const Policy policy = *Policy::profile("mesa-llvmpipe");
    if (!a.json) {
        fmt::print("mesa-llvmpipe policy, 1 thread, {}; general and specialized alternate, {} pairs after a warm-up; "
                   "speed-up: the median of the pairs' ratios (min–max)\n",
                   a.sizeGiven ? fmt::format("every scene at {}x{}", a.size, a.size) : std::string("each scene at its own size"), a.reps);
        fmt::print("{:<40} {:>10} {:>10} {:>22}  {}\n", "scene", "general", "special", "speed-up", "effects");
    }
    std::string j = "[\n";
    // The table's rows come as they are measured; the progress line says which scene is next.
    Progress progress(paths.size(), Progress::Logged::yes, "glint bench: ");
    for (std::size_t i = 0; i < paths.size(); ++i) {
        progress.show(i, fs::relative(paths[i], a.scenesDir).string());
        SceneDesc s;
        try {
            s = suite::loadScene(paths[i].string());
        } catch (const suite::SceneError& e) {
            fmt::print(stderr, "{}\n", e.what());
            return kInputError;
        }
        if (a.sizeGiven) s.width = s.height = a.size;
        RenderOptions general{1, true}, special{1, false};
        const suite::PairTiming t = suite::timePair(a.reps, [&] { (void)render(s, policy, general); },
                                                    [&] { (void)render(s, policy, special); });
        const Timing& tg = t.a;
        const Timing& ts = t.b;
        const std::string rel = fs::relative(paths[i], a.scenesDir).string();
        const std::vector<std::string> names = deriveEffects(s).names();
        progress.clear();
        if (a.json) {
            j += fmt::format("  {{\"scene\": \"{}\", \"size\": [{}, {}], \"general_ms\": {:.4f}, \"specialized_ms\": {:.4f}, \"speedup\": {:.3f}, \"speedup_min\": {:.3f}, \"speedup_max\": {:.3f}, \"effects\": [{}]}}{}\n",
                             rel, s.width, s.height, tg.median, ts.median, t.ratio.median, t.ratio.min, t.ratio.max,
                             fmt::format("\"{}\"", fmt::join(names, "\", \"")), i + 1 < paths.size() ? "," : "");
        } else {
            fmt::print("{:<40} {:>8.3f}ms {:>8.3f}ms {:>22}  {}\n", rel, tg.median, ts.median,
                       fmt::format("{:.2f}x ({:.2f}-{:.2f})", t.ratio.median, t.ratio.min, t.ratio.max), fmt::join(names, " "));
        }
    }
    if (a.json) fmt::print("{}]\n", j);
    return kPass;
}

}  // namespace

void addBenchCommand(CLI::App& app, int& exitCode) {
    auto args = std::make_shared<BenchArgs>();
    CLI::App* cmd = app.add_subcommand("bench", "accuracy against time (the accuracy study), or --effects: specialized vs general pipeline");
    cmd->add_option("--reps", args->reps, "timed repetitions per configuration (after one warm-up)")->check(CLI::Range(1, 1000));
    CLI::Option* size = cmd->add_option("--size", args->size, "study image width and height; with --effects, render every scene at this size instead of its own")
                            ->check(CLI::Range(8, 4096));
    cmd->add_option("--scene", args->scene, "only study scenes (or, with --effects, catalogue paths) containing this text");
    cmd->add_flag("--json", args->json, "print JSON instead of the table");
    cmd->add_option("--plot", args->plot, "write error against time as an SVG");
    cmd->add_flag("--effects", args->effects, "time the specialized against the general pipeline on each catalogue scene");
    cmd->add_option("--scenes", args->scenesDir, "catalogue directory for --effects");
    cmd->callback([args, size, &exitCode] {
        args->sizeGiven = size->count() > 0;
        exitCode = args->effects ? runEffects(*args) : runAccuracy(*args);
    });
}

}  // namespace glint::cli
