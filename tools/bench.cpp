// glint bench: what accuracy costs in time (the accuracy study against the ray-cast truth) and,
// with --effects, what the pipeline specialized to a scene's effects saves over the general one.
//
// Times are wall-clock medians of repeated single-threaded runs after one warm-up run, with the
// minimum and maximum shown; they are measurements of this machine, never asserted by a test.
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

struct ConfigResult {
    std::string name;
    Timing time;          // mean over scenes of each scene's median / min / max
    double nsPerPixel = 0;  // per covered pixel of the truth
    ErrorStats error;     // max of max, mean of means and of fractions over scenes
    std::vector<std::pair<std::string, ErrorStats>> perScene;
    std::vector<std::pair<std::string, Timing>> perSceneTime;
    bool pareto = false;
};

void markPareto(std::vector<ConfigResult>& rs) {
    // A configuration is on the front when no other is both faster and more accurate (mean error).
    for (ConfigResult& a : rs) {
        a.pareto = std::none_of(rs.begin(), rs.end(), [&](const ConfigResult& b) {
            return &a != &b && b.time.median <= a.time.median && b.error.meanLsb <= a.error.meanLsb &&
                   (b.time.median < a.time.median || b.error.meanLsb < a.error.meanLsb);
        });
    }
}

std::string escapeXml(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c == '&') o += "&amp;";
        else if (c == '<') o += "&lt;";
        else if (c == '>') o += "&gt;";
        else o += c;
    }
    return o;
}

// Mean error (log) against time per frame (log), one point per configuration, the Pareto front
// joined and labelled.
std::string plotSvg(const std::vector<ConfigResult>& rs, const std::string& title) {
    const double W = 900, H = 600, L = 80, R = 260, T = 40, B = 60;
    double tMin = 1e300, tMax = 0, eMin = 1e300, eMax = 0;
    for (const ConfigResult& r : rs) {
        tMin = std::min(tMin, r.time.median);
        tMax = std::max(tMax, r.time.median);
        const double e = std::max(r.error.meanLsb, 1e-6);
        eMin = std::min(eMin, e);
        eMax = std::max(eMax, e);
    }
    const double lt0 = std::floor(std::log10(tMin)), lt1 = std::ceil(std::log10(tMax));
    const double le0 = std::floor(std::log10(eMin)), le1 = std::max(le0 + 1, std::ceil(std::log10(eMax)));
    auto px = [&](double t) { return L + (std::log10(t) - lt0) / (lt1 - lt0) * (W - L - R); };
    auto py = [&](double e) { return H - B - (std::log10(std::max(e, 1e-6)) - le0) / (le1 - le0) * (H - T - B); };
    std::string s = fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" font-size=\"11\">\n"
        "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
        "<text x=\"{}\" y=\"22\" font-size=\"14\">{}</text>\n",
        W, H, L, escapeXml(title));
    for (double d = lt0; d <= lt1; ++d) {
        s += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#ddd\"/><text x=\"{0}\" y=\"{3}\" text-anchor=\"middle\">{4:g} ms</text>\n",
                         px(std::pow(10, d)), T, H - B, H - B + 16, std::pow(10, d));
    }
    for (double d = le0; d <= le1; ++d) {
        s += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"#ddd\"/><text x=\"{3}\" y=\"{4}\" text-anchor=\"end\">{5:g}</text>\n",
                         L, py(std::pow(10, d)), W - R, L - 6, py(std::pow(10, d)) + 4, std::pow(10, d));
    }
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">time per frame (median, log)</text>\n", (L + W - R) / 2, H - 18);
    s += fmt::format("<text transform=\"translate(20,{}) rotate(-90)\" text-anchor=\"middle\">mean |error| vs ray-cast truth, rgba8 LSBs (log)</text>\n", (T + H - B) / 2);
    std::vector<const ConfigResult*> front;
    for (const ConfigResult& r : rs)
        if (r.pareto) front.push_back(&r);
    std::sort(front.begin(), front.end(), [](auto a, auto b) { return a->time.median < b->time.median; });
    std::string pts;
    for (const ConfigResult* r : front) pts += fmt::format("{:.1f},{:.1f} ", px(r->time.median), py(r->error.meanLsb));
    s += fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"#c33\" stroke-width=\"1.5\"/>\n", pts);
    for (const ConfigResult& r : rs) {
        const double x = px(r.time.median), y = py(r.error.meanLsb);
        s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" fill=\"{}\"/>\n", x, y, r.pareto ? "#c33" : "#36c");
        if (r.pareto) s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" fill=\"#c33\">{}</text>\n", x + 6, y - 4, escapeXml(r.name));
    }
    // Every configuration in a legend, numbered as in the table.
    for (std::size_t i = 0; i < rs.size(); ++i) {
        const double y = T + 14 * double(i);
        s += fmt::format("<text x=\"{}\" y=\"{}\" fill=\"{}\">{:.2g} LSB  {:.3g} ms  {}</text>\n", W - R + 10, y,
                         rs[i].pareto ? "#c33" : "#36c", rs[i].error.meanLsb, rs[i].time.median, escapeXml(rs[i].name));
    }
    s += fmt::format("<text x=\"{}\" y=\"{}\" fill=\"#c33\">red: the Pareto front (nothing both faster and more accurate)</text>\n", L, T + 4);
    s += "</svg>\n";
    return s;
}

int runAccuracy(const BenchArgs& a) {
    std::vector<StudySceneSpec> specs;
    for (const StudySceneSpec& s : studyScenes(a.size))
        if (a.scene.empty() || studySceneName(s).find(a.scene) != std::string::npos) specs.push_back(s);
    if (specs.empty()) {
        fmt::print(stderr, "glint bench: --scene '{}' matches no study scene\n", a.scene);
        return kInputError;
    }
    std::vector<ConfigResult> results;
    for (const AccuracyConfig& c : studyConfigs()) results.push_back({c.name, {}, 0, {}, {}, {}, false});
    const std::vector<AccuracyConfig> configs = studyConfigs();
    // Minutes of work before the table: one step per scene and configuration, on stderr.
    Progress progress(specs.size() * configs.size(), Progress::Logged::yes, "glint bench: ");
    std::size_t step = 0;
    for (const StudySceneSpec& spec : specs) {
        const SceneDesc scene = studyScene(spec);
        const LitImage truth = renderTruth(scene);
        const double covered = double(std::count(truth.covered.begin(), truth.covered.end(), 1));
        for (std::size_t i = 0; i < configs.size(); ++i) {
            progress.show(step++, studySceneName(spec) + " " + configs[i].name);
            LitImage img;
            const Timing t = timeIt(a.reps, [&] { img = renderStudy(scene, configs[i]); });
            const ErrorStats e = compareToTruth(img, truth);
            ConfigResult& r = results[i];
            r.perScene.emplace_back(studySceneName(spec), e);
            r.perSceneTime.emplace_back(studySceneName(spec), t);
            const double n = double(specs.size());
            r.time.median += t.median / n;
            r.time.min += t.min / n;
            r.time.max += t.max / n;
            r.nsPerPixel += t.median * 1e6 / std::max(covered, 1.0) / n;
            r.error.maxLsb = std::max(r.error.maxLsb, e.maxLsb);
            r.error.meanLsb += e.meanLsb / n;
            r.error.fractionOver1Lsb += e.fractionOver1Lsb / n;
            r.error.compared += e.compared;
            r.error.coverageMismatch += e.coverageMismatch;
        }
    }
    progress.clear();
    markPareto(results);
    const std::string title = fmt::format("glint accuracy study: {} scene(s) at {}x{}, {} repetitions", specs.size(), a.size, a.size, a.reps);
    if (a.json) {
        std::string j = "{\n  \"scenes\": [";
        for (std::size_t i = 0; i < specs.size(); ++i) j += fmt::format("{}\"{}\"", i ? ", " : "", studySceneName(specs[i]));
        j += fmt::format("],\n  \"size\": {},\n  \"repetitions\": {},\n  \"configurations\": [\n", a.size, a.reps);
        for (std::size_t i = 0; i < results.size(); ++i) {
            const ConfigResult& r = results[i];
            j += fmt::format("    {{\"name\": \"{}\", \"ms_median\": {:.4f}, \"ms_min\": {:.4f}, \"ms_max\": {:.4f}, \"ns_per_pixel\": {:.3f}, "
                             "\"max_lsb\": {:.6g}, \"mean_lsb\": {:.6g}, \"fraction_over_1_lsb\": {:.6g}, \"pareto\": {}, \"per_scene\": [",
                             r.name, r.time.median, r.time.min, r.time.max, r.nsPerPixel, r.error.maxLsb, r.error.meanLsb,
                             r.error.fractionOver1Lsb, r.pareto);
            for (std::size_t k = 0; k < r.perScene.size(); ++k) {
                const auto& [name, e] = r.perScene[k];
                j += fmt::format("{}{{\"scene\": \"{}\", \"ms_median\": {:.4f}, \"max_lsb\": {:.6g}, \"mean_lsb\": {:.6g}, "
                                 "\"fraction_over_1_lsb\": {:.6g}, \"compared\": {}, \"coverage_mismatch\": {}}}",
                                 k ? ", " : "", name, r.perSceneTime[k].second.median, e.maxLsb, e.meanLsb, e.fractionOver1Lsb,
                                 e.compared, e.coverageMismatch);
            }
            j += fmt::format("]}}{}\n", i + 1 < results.size() ? "," : "");
        }
        j += "  ]\n}\n";
        fmt::print("{}", j);
    } else {
        fmt::print("{}\n", title);
        fmt::print("error: against the ray-cast exact surface lit in long double; per pixel, worst channel, in rgba8 LSBs\n");
        fmt::print("{:<44} {:>9} {:>19} {:>8} {:>9} {:>9} {:>8}  {}\n", "configuration", "ms/frame", "min-max", "ns/px",
                   "max LSB", "mean LSB", ">1 LSB", "pareto");
        for (const ConfigResult& r : results)
            fmt::print("{:<44} {:>9.2f} {:>8.2f} - {:>8.2f} {:>8.1f} {:>9.3f} {:>9.4f} {:>7.2f}%  {}\n", r.name, r.time.median,
                       r.time.min, r.time.max, r.nsPerPixel, r.error.maxLsb, r.error.meanLsb, 100 * r.error.fractionOver1Lsb,
                       r.pareto ? "*" : "");
    }
    if (!a.plot.empty()) {
        std::ofstream f(a.plot);
        f << plotSvg(results, title);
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
