// glint_render_bench: frame times of the reference renderer and of a GL backend on one scene
// (default: bench/sphere.toml, a 512×512 lit sphere of 64×64 segments with one positional light
// and specular) in flat, smooth (Gouraud) and Phong shading, and their ratio measured in the same
// run. Not a test: it prints what this machine measures.
//
// Both sides render what `glint check` renders: the reference under the conformant policy of the
// backend's driver, the GL side through the backend (context kept, glFinish and the copy into
// glint's image included). Both start from the same expanded scene and draw into images kept
// from frame to frame: what is timed is scene → pixels, not tessellation or the allocator.
//
// --ladder runs the scale ladder instead (the scene's sphere at 64², 256² and 512² segments, i.e.
// 8 k, 131 k and 524 k triangles, each at 512², 1024² and 2048² pixels), each rung and thread count
// in a process of its own, so that its peak RSS is its own; --json writes the results, and
// --plot turns such a file into the scaling plot (docs/scaling.svg).
#include "glint/reference/geometry.h"
#include "glint/reference/render.h"
#include "glint/suite/backend.h"
#include "glint/suite/check.h"
#include "glint/suite/scene_loader.h"
#include "glint/suite/timing.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

using namespace glint;

namespace {

ShadeModel shadeModelOf(const std::string& name) {
    return name == "flat" ? ShadeModel::flat : name == "smooth" ? ShadeModel::smooth : ShadeModel::phong;
}

double ambiguousPercent(const RefImage& ref) {
    const auto count = [&](Coverage c) { return std::count(ref.coverage.begin(), ref.coverage.end(), c); };
    const double drawn = double(count(Coverage::interior) + count(Coverage::ambiguous));
    return drawn > 0 ? 100.0 * double(count(Coverage::ambiguous)) / drawn : 0.0;
}

// The process's peak resident set so far (VmHWM), in MiB; 0 where /proc is missing.
double peakRssMiB() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line))
        if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
    return 0;
}

std::string loadAverage() {
    std::ifstream f("/proc/loadavg");
    double a = 0, b = 0, c = 0;
    if (!(f >> a >> b >> c)) return "unknown";
    return fmt::format("{:.2f} {:.2f} {:.2f}", a, b, c);
}

// --- Stage times ---------------------------------------------------------------------------------

// The stages of StageTimes, in frame order, with their column names.
constexpr std::array<std::pair<const char*, double StageTimes::*>, 11> kStages = {{
    {"vertex", &StageTimes::vertex},
    {"assembly", &StageTimes::assembly},
    {"edges", &StageTimes::sharedEdges},
    {"binning", &StageTimes::binning},
    {"bands", &StageTimes::bands},
    {"join", &StageTimes::join},
    {"decisions", &StageTimes::decisions},
    {"other", &StageTimes::other},
    {"total", &StageTimes::total},
    {"raster", &StageTimes::raster},
    {"resolve", &StageTimes::resolve},
}};

// One mode's stage times: each stage's median over the frames.
struct StageRow {
    std::string mode;
    std::array<double, kStages.size()> ms{};
};

StageRow stageMedians(const std::string& mode, const std::vector<StageTimes>& frames) {
    StageRow row{mode, {}};
    for (std::size_t k = 0; k < kStages.size(); ++k) {
        std::vector<double> v;
        for (const StageTimes& f : frames) v.push_back(f.*kStages[k].second);
        row.ms[k] = suite::summarize(v).median;
    }
    return row;
}

void printStages(const std::vector<StageRow>& rows) {
    fmt::print("\nreference stages, wall ms (median per stage; raster and resolve: thread time summed, within bands)\n");
    fmt::print("{:<7}", "mode");
    for (const auto& [name, member] : kStages) fmt::print(" {:>9}", name);
    fmt::print("\n");
    for (const StageRow& row : rows) {
        fmt::print("{:<7}", row.mode);
        for (const double ms : row.ms) fmt::print(" {:>9.2f}", ms);
        fmt::print("\n");
    }
}

// --- The ladder ----------------------------------------------------------------------------------

struct LadderArgs {
    std::vector<int> segments{64, 256, 512};
    std::vector<int> sizes{512, 1024, 2048};
    std::vector<int> threads{1, 2};
    int maxRuns = 9, minRuns = 3;
    double budgetMs = 3000;  // per mode and method: the runs are as many as fit, within the bounds
};

// One mode of one rung: alternating pairs (ratio: median of the pairs' ratios) and sequential
// (each side's median after a warm-up of its own; ratio of the medians).
struct ModeResult {
    suite::Timing ref, gl, ratio;
    double refSeq = 0, glSeq = 0, ratioSeq = 0;
    double ambiguous = 0;
    int runs = 0;
};
// What a rung's process sends back (trivially copyable: written to a pipe as it is).
struct RungResult {
    int segments = 0, size = 0, threads = 0;
    long triangles = 0;
    std::array<ModeResult, 3> modes{};
    double refPeakMiB = 0;  // after the reference's frames, before GL is started
    double peakMiB = 0;     // the whole process, GL included
    bool ok = false;
};
static_assert(std::is_trivially_copyable_v<RungResult>);

// The triangles a batch draws (a quad is two).
long trianglesOf(const DrawBatch& b) {
    const long n = long(b.vertices.size());
    switch (b.primitive) {
    case Primitive::points: return 0;
    case Primitive::triangles: return n / 3;
    case Primitive::triangleStrip:
    case Primitive::triangleFan:
    case Primitive::polygon: return std::max(n - 2, 0L);
    case Primitive::quads: return n / 4 * 2;
    case Primitive::quadStrip: return std::max(n / 2 - 1, 0L) * 2;
    }
    return 0;
}

constexpr std::array<const char*, 3> kModes = {"flat", "smooth", "phong"};

SceneDesc rungScene(SceneDesc scene, int segments, int size) {
    scene.width = scene.height = size;
    for (ObjectDesc& o : scene.objects)
        if (o.surface) o.surface->segments = {segments, segments};
    return scene;
}

RungResult runRung(const SceneDesc& base, const std::string& backendName, const LadderArgs& args, int segments,
                   int size, int threads) {
    RungResult r;
    r.segments = segments;
    r.size = size;
    r.threads = threads;
    // llvmpipe gets as many threads as the reference; it reads the variable when its screen is made.
    setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
    SceneDesc scene = rungScene(base, segments, size);
    const Policy policy = Policy::conformant(suite::implementationPolicy(backendName));
    Renderer renderer;
    RefImage ref;  // one image for every mode, as a window has one
    // One mode's scene and its expansion at a time: three expansions of a 524 k-triangle sphere
    // held together would be a third of the rung's peak.
    auto sceneOf = [&](std::size_t m) {
        SceneDesc s = scene;
        s.shadeModel = shadeModelOf(kModes[m]);
        return s;
    };
    {
        const ExpandedScene e = expandScene(sceneOf(0));
        for (const DrawBatch& b : e.batches) r.triangles += trianglesOf(b);
    }
    // The reference alone first, so that its peak is measured before GL's memory joins in.
    for (std::size_t m = 0; m < kModes.size(); ++m) {
        const SceneDesc s = sceneOf(m);
        renderer.render(s, expandScene(s), policy, {threads}, ref);
    }
    r.refPeakMiB = peakRssMiB();
    const std::unique_ptr<suite::Backend> backend = suite::makeBackend(backendName);
    for (std::size_t m = 0; m < kModes.size(); ++m) {
        const SceneDesc s = sceneOf(m);
        const ExpandedScene expanded = expandScene(s);
        suite::GlImage gl;
        auto reference = [&] { renderer.render(s, expanded, policy, {threads}, ref); };
        auto drawGl = [&] { backend->render(s, expanded, gl); };
        // The warm-up pair tells how many runs fit the budget.
        const double once = suite::elapsedMs(reference) + suite::elapsedMs(drawGl);
        const int runs = std::clamp(int(args.budgetMs / std::max(once, 1e-3)), args.minRuns, args.maxRuns);
        ModeResult& res = r.modes[m];
        res.runs = runs;
        std::vector<double> ta, tb, ratio;
        for (int i = 0; i < runs; ++i) {
            ta.push_back(suite::elapsedMs(reference));
            tb.push_back(suite::elapsedMs(drawGl));
            ratio.push_back(ta.back() / tb.back());
        }
        res.ref = suite::summarize(ta);
        res.gl = suite::summarize(tb);
        res.ratio = suite::summarize(ratio);
        res.refSeq = suite::timeIt(runs, reference).median;
        res.glSeq = suite::timeIt(runs, drawGl).median;
        res.ratioSeq = res.refSeq / res.glSeq;
        res.ambiguous = ambiguousPercent(ref);
    }
    r.peakMiB = peakRssMiB();
    r.ok = true;
    return r;
}

// Runs one rung in a child process (forked before this process made any thread or GL context),
// so that the child's peak RSS is the rung's alone.
RungResult runRungInChild(const SceneDesc& base, const std::string& backendName, const LadderArgs& args,
                          int segments, int size, int threads) {
    std::fflush(nullptr);  // else the child's exit writes what this process has buffered a second time
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
        close(fds[0]);
        RungResult r;
        int code = 0;
        try {
            r = runRung(base, backendName, args, segments, size, threads);
        } catch (const suite::BackendUnavailable& e) {
            fmt::print(stderr, "glint_render_bench: backend unavailable: {}\n", e.what());
            code = 3;
        } catch (const std::exception& e) {
            fmt::print(stderr, "glint_render_bench: {}\n", e.what());
            code = 2;
        }
        const char* p = reinterpret_cast<const char*>(&r);
        for (std::size_t done = 0; done < sizeof r;) {
            const ssize_t n = write(fds[1], p + done, sizeof r - done);
            if (n <= 0) break;
            done += std::size_t(n);
        }
        close(fds[1]);
        std::fflush(nullptr);
        _exit(code);
    }
    close(fds[1]);
    RungResult r;
    char* p = reinterpret_cast<char*>(&r);
    std::size_t done = 0;
    while (done < sizeof r) {
        const ssize_t n = read(fds[0], p + done, sizeof r - done);
        if (n <= 0) break;
        done += std::size_t(n);
    }
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (done != sizeof r || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw std::runtime_error(fmt::format("the rung {}² segments × {}² pixels, {} threads failed", segments, size,
                                             threads));
    return r;
}

std::string ladderJson(const std::vector<RungResult>& rs, const std::string& backendName, const std::string& scenePath,
                       const std::string& loadBefore, const std::string& loadAfter) {
    std::string s = "{\n";
    s += fmt::format("  \"scene\": \"{}\",\n  \"backend\": \"{}\",\n  \"cores\": {},\n", scenePath, backendName,
                     std::max(1u, std::thread::hardware_concurrency()));
    s += fmt::format("  \"load_average_before\": \"{}\",\n  \"load_average_after\": \"{}\",\n", loadBefore, loadAfter);
    s += "  \"rungs\": [\n";
    bool first = true;
    for (const RungResult& r : rs) {
        for (std::size_t m = 0; m < kModes.size(); ++m) {
            const ModeResult& x = r.modes[m];
            s += first ? "" : ",\n";
            first = false;
            s += fmt::format(
                "    {{\"triangles\": {}, \"segments\": {}, \"pixels\": {}, \"size\": {}, \"threads\": {}, "
                "\"mode\": \"{}\", \"runs\": {}, \"ref_ms\": {:.3f}, \"gl_ms\": {:.3f}, \"ratio\": {:.4f}, "
                "\"ratio_min\": {:.4f}, \"ratio_max\": {:.4f}, \"ref_seq_ms\": {:.3f}, \"gl_seq_ms\": {:.3f}, "
                "\"ratio_seq\": {:.4f}, \"ambiguous_percent\": {:.4f}, \"ref_peak_rss_mib\": {:.1f}, "
                "\"peak_rss_mib\": {:.1f}}}",
                r.triangles, r.segments, long(r.size) * r.size, r.size, r.threads, kModes[m], x.runs, x.ref.median,
                x.gl.median, x.ratio.median, x.ratio.min, x.ratio.max, x.refSeq, x.glSeq, x.ratioSeq, x.ambiguous,
                r.refPeakMiB, r.peakMiB);
        }
    }
    s += "\n  ]\n}\n";
    return s;
}

int runLadder(const SceneDesc& base, const std::string& scenePath, const std::string& backendName,
              const LadderArgs& args, const std::string& jsonPath) {
    const std::string loadBefore = loadAverage();
    fmt::print("{}: the ladder, GL {} with LP_NUM_THREADS = the reference's threads; per mode {}–{} runs after a "
               "warm-up pair (as many as fit {:.0f} ms); load average {}\n",
               scenePath, backendName, args.minRuns, args.maxRuns, args.budgetMs, loadBefore);
    fmt::print("ref / GL: median of the alternating pairs' ratios (min–max); seq: ratio of the medians of one side "
               "after the other. Peak RSS per rung: the reference alone, then with GL.\n");
    fmt::print("{:>9} {:>6} {:>3} {:<7} {:>10} {:>10} {:>19} {:>6} {:>4} {:>9} {:>9}\n", "triangles", "pixels", "thr",
               "mode", "ref ms", "GL ms", "ref / GL", "seq", "runs", "ref MiB", "all MiB");
    std::vector<RungResult> results;
    for (const int segments : args.segments) {
        for (const int size : args.sizes) {
            for (const int threads : args.threads) {
                const RungResult r = runRungInChild(base, backendName, args, segments, size, threads);
                for (std::size_t m = 0; m < kModes.size(); ++m) {
                    const ModeResult& x = r.modes[m];
                    fmt::print("{:>9} {:>5}² {:>3} {:<7} {:>10.2f} {:>10.2f} {:>19} {:>6.2f} {:>4} {:>9.1f} {:>9.1f}\n",
                               r.triangles, r.size, r.threads, kModes[m], x.ref.median, x.gl.median,
                               fmt::format("{:.2f} ({:.2f}–{:.2f})", x.ratio.median, x.ratio.min, x.ratio.max),
                               x.ratioSeq, x.runs, r.refPeakMiB, r.peakMiB);
                }
                std::fflush(stdout);
                results.push_back(r);
            }
        }
    }
    const std::string loadAfter = loadAverage();
    fmt::print("load average after: {}\n", loadAfter);
    if (!jsonPath.empty()) {
        std::ofstream out(jsonPath);
        out << ladderJson(results, backendName, scenePath, loadBefore, loadAfter);
        if (!out) throw std::runtime_error("cannot write " + jsonPath);
    }
    return 0;
}

// --- The scaling plot ----------------------------------------------------------------------------

// A rung record of a --json file, as ladderJson writes it (one record per line).
struct Record {
    std::map<std::string, std::string> fields;
    [[nodiscard]] double number(const std::string& k) const {
        const auto it = fields.find(k);
        if (it == fields.end()) throw std::runtime_error("ladder json: a rung without \"" + k + "\"");
        return std::stod(it->second);
    }
    [[nodiscard]] std::string text(const std::string& k) const {
        const auto it = fields.find(k);
        if (it == fields.end()) throw std::runtime_error("ladder json: a rung without \"" + k + "\"");
        return it->second;
    }
};

std::vector<Record> readLadderJson(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read " + path);
    const std::regex field("\"([a-z_]+)\": (\"([^\"]*)\"|[-+0-9.eE]+)");
    std::vector<Record> rs;
    std::string line;
    while (std::getline(in, line)) {
        if (line.find("\"triangles\"") == std::string::npos) continue;
        Record r;
        for (auto it = std::sregex_iterator(line.begin(), line.end(), field); it != std::sregex_iterator(); ++it)
            r.fields[(*it)[1]] = (*it)[3].matched ? std::string((*it)[3]) : std::string((*it)[2]);
        rs.push_back(std::move(r));
    }
    if (rs.empty()) throw std::runtime_error(path + ": no rungs (not a glint_render_bench --ladder --json file?)");
    return rs;
}

// Two log–log panels: time against triangles at the largest pixel count, and against pixels at
// the largest triangle count, for the reference (solid) and GL (dashed), one colour per mode, at
// the file's largest thread count.
std::string scalingSvg(const std::vector<Record>& rs, const std::string& glName) {
    double threads = 0, maxPixels = 0, maxTriangles = 0;
    for (const Record& r : rs) {
        threads = std::max(threads, r.number("threads"));
        maxPixels = std::max(maxPixels, r.number("pixels"));
        maxTriangles = std::max(maxTriangles, r.number("triangles"));
    }
    const double W = 960, H = 460, panelW = 360, panelH = 300, top = 60, left0 = 80, gap = 120;
    const std::map<std::string, std::string> colour = {{"flat", "#1b9e77"}, {"smooth", "#d95f02"}, {"phong", "#7570b3"}};
    double tMin = 1e300, tMax = 0;
    for (const Record& r : rs) {
        if (r.number("threads") != threads) continue;
        for (const char* k : {"ref_ms", "gl_ms"}) {
            tMin = std::min(tMin, r.number(k));
            tMax = std::max(tMax, r.number(k));
        }
    }
    const double lt0 = std::floor(std::log10(tMin)), lt1 = std::ceil(std::log10(tMax));
    std::string s = fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" "
        "font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
        W, H);
    s += fmt::format("<text x=\"{}\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">Frame time of the reference "
                     "and of {}, {} thread{} each (glint_render_bench --ladder)</text>\n",
                     W / 2, glName, threads, threads == 1 ? "" : "s");
    struct Panel {
        std::string xKey, fixedKey, xLabel;
        double fixed;
    };
    const std::array<Panel, 2> panels = {
        Panel{"triangles", "pixels", fmt::format("triangles (log), at {:.0f}² pixels", std::sqrt(maxPixels)),
              maxPixels},
        Panel{"pixels", "triangles", fmt::format("pixels (log), at {:.0f} triangles", maxTriangles), maxTriangles}};
    for (std::size_t pi = 0; pi < panels.size(); ++pi) {
        const Panel& panel = panels[pi];
        const double x0 = left0 + double(pi) * (panelW + gap), y0 = top;
        double xMin = 1e300, xMax = 0;
        for (const Record& r : rs) {
            xMin = std::min(xMin, r.number(panel.xKey));
            xMax = std::max(xMax, r.number(panel.xKey));
        }
        const double lx0 = std::log10(xMin) - 0.1, lx1 = std::log10(xMax) + 0.1;
        auto px = [&](double v) { return x0 + (std::log10(v) - lx0) / (lx1 - lx0) * panelW; };
        auto py = [&](double t) { return y0 + panelH - (std::log10(t) - lt0) / (lt1 - lt0) * panelH; };
        s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#444\"/>\n", x0, y0,
                         panelW, panelH);
        for (double e = lt0; e <= lt1; ++e) {
            const double y = py(std::pow(10.0, e));
            s += fmt::format("<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>\n", x0, y,
                             x0 + panelW, y);
            s += fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{:g} ms</text>\n", x0 - 6, y + 4,
                             std::pow(10.0, e));
        }
        std::vector<double> xs;
        for (const Record& r : rs)
            if (std::find(xs.begin(), xs.end(), r.number(panel.xKey)) == xs.end()) xs.push_back(r.number(panel.xKey));
        std::sort(xs.begin(), xs.end());
        for (const double v : xs) {
            const std::string label = panel.xKey == "pixels" ? fmt::format("{:.0f}²", std::sqrt(v))
                                                             : fmt::format("{:.0f} k", v / 1000);
            s += fmt::format("<line x1=\"{:.1f}\" y1=\"{}\" x2=\"{:.1f}\" y2=\"{}\" stroke=\"#ddd\"/>\n", px(v), y0,
                             px(v), y0 + panelH);
            s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", px(v), y0 + panelH + 16,
                             label);
        }
        s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", x0 + panelW / 2,
                         y0 + panelH + 36, panel.xLabel);
        s += fmt::format("<text transform=\"translate({},{}) rotate(-90)\" text-anchor=\"middle\">frame time (ms, "
                         "log)</text>\n",
                         x0 - 58, y0 + panelH / 2);
        for (const char* mode : kModes) {
            for (const char* side : {"ref_ms", "gl_ms"}) {
                std::vector<std::pair<double, double>> pts;
                for (const Record& r : rs)
                    if (r.number("threads") == threads && r.text("mode") == mode &&
                        r.number(panel.fixedKey) == panel.fixed)
                        pts.emplace_back(r.number(panel.xKey), r.number(side));
                std::sort(pts.begin(), pts.end());
                std::string path;
                for (const auto& [x, t] : pts) path += fmt::format("{}{:.1f},{:.1f}", path.empty() ? "M" : " L", px(x), py(t));
                const bool ref = std::string(side) == "ref_ms";
                s += fmt::format("<path d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"{}/>\n", path,
                                 colour.at(mode), ref ? "" : " stroke-dasharray=\"6,4\"");
                for (const auto& [x, t] : pts)
                    s += ref ? fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3.5\" fill=\"{}\"/>\n", px(x), py(t),
                                           colour.at(mode))
                             : fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"7\" height=\"7\" fill=\"white\" "
                                           "stroke=\"{}\" stroke-width=\"1.5\"/>\n",
                                           px(x) - 3.5, py(t) - 3.5, colour.at(mode));
            }
        }
    }
    // The legend, inside the picture, under the panels.
    double lx = left0, ly = top + panelH + 70;
    for (const char* mode : kModes) {
        s += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"2\"/>\n", lx, ly,
                         lx + 24, ly, colour.at(mode));
        s += fmt::format("<text x=\"{}\" y=\"{}\">{}</text>\n", lx + 30, ly + 4, mode);
        lx += 110;
    }
    s += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"3.5\" fill=\"#444\"/><line x1=\"{}\" y1=\"{}\" x2=\"{}\" "
                     "y2=\"{}\" stroke=\"#444\" stroke-width=\"2\"/><text x=\"{}\" y=\"{}\">reference</text>\n",
                     lx + 12, ly, lx, ly, lx + 24, ly, lx + 30, ly + 4);
    lx += 120;
    s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"7\" height=\"7\" fill=\"white\" stroke=\"#444\"/><line x1=\"{}\" "
                     "y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#444\" stroke-width=\"2\" stroke-dasharray=\"6,4\"/>"
                     "<text x=\"{}\" y=\"{}\">{}</text>\n",
                     lx + 8.5, ly - 3.5, lx, ly, lx + 24, ly, lx + 30, ly + 4, glName);
    s += "</svg>\n";
    return s;
}

}  // namespace

int main(int argc, char** argv) {
    std::string scenePath = std::string(GLINT_SOURCE_DIR) + "/bench/sphere.toml";
    int runs = 9, threads = 0;
    std::string backendName = "osmesa";
    std::vector<std::string> modes = {"flat", "smooth", "phong"};
    CLI::App app{"Frame times of the reference and of GL on one scene, per shading mode"};
    app.add_option("SCENE", scenePath, "scene file (default: bench/sphere.toml)");
    app.add_option("--runs", runs, "timed runs per measurement, after one warm-up (--ladder: at most)")
        ->check(CLI::Range(1, 1000));
    app.add_option("--threads", threads, "reference threads (0: all cores)")->check(CLI::NonNegativeNumber);
    app.add_option("--backend", backendName, "osmesa | osmesa-softpipe | egl | … | none (reference only)")->check(CLI::IsMember([] { auto n = suite::backendNames(); n.push_back("none"); return n; }()));
    app.add_option("--modes", modes, "shading modes to time")->check(CLI::IsMember({"flat", "smooth", "phong"}));
    bool sequential = false;
    app.add_flag("--sequential", sequential,
                 "time all reference frames, then all GL frames (each side with warm caches; ref / GL is then the "
                 "ratio of the medians) instead of alternating them");
    bool stages = false;
    app.add_flag("--stages", stages,
                 "also time the reference's stages (vertex stage, assembly, shared edges, binning, bands with their "
                 "raster and resolve thread time, join, decision frames): per mode the medians of --runs more frames");
    bool ladder = false;
    LadderArgs ladderArgs;
    std::string jsonPath, plotPath, svgPath = std::string(GLINT_SOURCE_DIR) + "/docs/scaling.svg";
    app.add_flag("--ladder", ladder,
                 "the scale ladder: the scene's surfaces at each --segments, each at --sizes pixels, on each of "
                 "--ladder-threads (GL with as many), alternating and sequential, all modes; one process per rung");
    app.add_option("--segments", ladderArgs.segments, "--ladder: segments per axis (64 256 512)");
    app.add_option("--sizes", ladderArgs.sizes, "--ladder: image sizes (512 1024 2048)")->check(CLI::Range(1, 16384));
    app.add_option("--ladder-threads", ladderArgs.threads, "--ladder: thread counts (1 2)")->check(CLI::Range(1, 64));
    app.add_option("--budget-ms", ladderArgs.budgetMs,
                   "--ladder: time per mode and method that sets the runs (at least 3, at most --runs)");
    app.add_option("--json", jsonPath, "--ladder: write the results to this file");
    app.add_option("--plot", plotPath, "draw the scaling plot from a --ladder --json file, then exit");
    app.add_option("--svg", svgPath, "--plot: where to write it (default docs/scaling.svg)");
    CLI11_PARSE(app, argc, argv);

    try {
        if (!plotPath.empty()) {
            const std::vector<Record> rs = readLadderJson(plotPath);
            std::string gl = "GL";
            {
                std::ifstream in(plotPath);
                std::stringstream all;
                all << in.rdbuf();
                std::smatch m;
                const std::string text = all.str();
                if (std::regex_search(text, m, std::regex("\"backend\": \"([^\"]*)\"")))
                    gl = m[1] == "osmesa" ? std::string("llvmpipe (osmesa)") : std::string(m[1]);
            }
            std::ofstream out(svgPath);
            out << scalingSvg(rs, gl);
            if (!out) throw std::runtime_error("cannot write " + svgPath);
            fmt::print("{}: {} rungs → {}\n", plotPath, rs.size(), svgPath);
            return 0;
        }
        SceneDesc scene = suite::loadScene(scenePath);
        if (ladder) {
            if (backendName == "none") throw std::runtime_error("--ladder needs a GL backend");
            ladderArgs.maxRuns = std::max(runs, ladderArgs.minRuns);
            return runLadder(scene, scenePath, backendName, ladderArgs, jsonPath);
        }
        const bool withGl = backendName != "none";
        std::unique_ptr<suite::Backend> backend;
        if (withGl) backend = suite::makeBackend(backendName);
        const Policy policy = Policy::conformant(suite::implementationPolicy(withGl ? backendName : "osmesa"));
        const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
        const char* lpThreads = std::getenv("LP_NUM_THREADS");
        fmt::print("{}: {}×{}, reference policy {}, reference threads {}", scenePath, scene.width, scene.height,
                   policy.name, threads > 0 ? unsigned(threads) : cores);
        if (withGl) fmt::print(", GL {} (LP_NUM_THREADS {})", backendName, lpThreads ? lpThreads : "unset: one per core");
        fmt::print(", median of {} runs after a warm-up (min–max); {}\n", runs,
                   sequential ? "one side after the other, ref / GL is the ratio of the medians"
                              : "the two sides alternate, ref / GL is the median of the pairs' ratios");
        fmt::print("{:<7} {:>26} {:>26} {:>20} {:>10}\n", "mode", "reference ms", "GL ms", "ref / GL", "ambiguous");
        auto cell = [](const suite::Timing& t, const char* format) {
            return fmt::format(fmt::runtime(format), t.median, t.min, t.max);
        };
        // The reference keeps its threads and working memory from frame to frame, as a GL context
        // does: neither side allocates or starts threads per timed frame.
        Renderer renderer;
        std::vector<StageRow> stageRows;
        for (const std::string& name : modes) {
            scene.shadeModel = shadeModelOf(name);
            // Both sides draw into images kept from frame to frame, as into a window: what is timed
            // is the rendering, not the allocator (this machine's page faults cost ~10 µs each,
            // and a fresh 4 MB image per frame had doubled llvmpipe's time in one run of three).
            RefImage ref;
            suite::GlImage gl;
            // Both sides start from the expanded scene (tessellated, transforms composed), as a GL
            // application hands GL its vertices: tessellation is timed by neither.
            const ExpandedScene expanded = expandScene(scene);
            auto reference = [&] { renderer.render(scene, expanded, policy, {threads}, ref); };
            suite::PairTiming t;
            if (withGl) {
                auto drawGl = [&] { backend->render(scene, expanded, gl); };
                if (sequential) {
                    t.a = suite::timeIt(runs, reference);
                    t.b = suite::timeIt(runs, drawGl);
                    t.ratio.median = t.a.median / t.b.median;
                } else {
                    t = suite::timePair(runs, reference, drawGl);
                }
            } else {
                t.a = suite::timeIt(runs, reference);
            }
            fmt::print("{:<7} {:>26} {:>26} {:>20} {:>8.3f} %\n", name, cell(t.a, "{:.2f} ({:.2f}–{:.2f})"),
                       withGl ? cell(t.b, "{:.2f} ({:.2f}–{:.2f})") : "-",
                       withGl ? cell(t.ratio, sequential ? "{:.2f}" : "{:.2f} ({:.2f}–{:.2f})") : "-",
                       ambiguousPercent(ref));
            if (stages) {
                std::vector<StageTimes> frames(static_cast<std::size_t>(runs));
                for (StageTimes& f : frames) renderer.render(scene, expanded, policy, {threads, false, &f}, ref);
                stageRows.push_back(stageMedians(name, frames));
            }
        }
        if (stages) printStages(stageRows);
    } catch (const suite::SceneError& e) {
        fmt::print(stderr, "glint_render_bench: {}\n", e.what());
        return 2;
    } catch (const suite::BackendUnavailable& e) {
        fmt::print(stderr, "glint_render_bench: backend unavailable: {}\n", e.what());
        return 3;
    } catch (const std::exception& e) {
        fmt::print(stderr, "glint_render_bench: {}\n", e.what());
        return 2;
    }
    return 0;
}
