// glint diff A B: any two images OpenImageIO reads, compared channel by channel, with idiff's
// verdicts: a pixel fails when a channel differs by more than --abs (idiff's --fail) and warns
// when by more than --warn; the images are DIFFERENT when more than --failpercent of the pixels
// fail, else WARNING when more than --warnpercent warn, else EQUAL.
#include "commands.h"

#include "glint/suite/image_diff.h"
#include "glint/suite/image_io.h"

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <optional>
#include <utility>

namespace glint::cli {
namespace {

struct DiffArgs {
    std::string a, b, heatmapPath;
    double abs = 0.0;
    std::optional<double> warn;  // absent: no warning stage
    double failPercent = 0.0, warnPercent = 0.0;
    std::optional<double> heatmapScale;  // the error at the heat map's mark; default --abs
    bool json = false;
};

constexpr const char* kCoordinates = "GL window coordinates: x right, y up from the bottom row";

int runDiff(const DiffArgs& args) {
    int channelsA = 0, channelsB = 0;
    Image a, b;
    try {
        a = suite::readImage(args.a, &channelsA);
        b = suite::readImage(args.b, &channelsB);
    } catch (const suite::ImageError& e) {
        fmt::print(stderr, "glint diff: {}\n", e.what());
        return kInputError;
    }
    if (a.width != b.width || a.height != b.height) {
        fmt::print(stderr, "glint diff: size mismatch: {} is {}x{}, {} is {}x{}\n", args.a, a.width,
                   a.height, args.b, b.width, b.height);
        return kInputError;
    }
    if (channelsA != channelsB) {
        fmt::print(stderr, "glint diff: channel mismatch: {} has {} channels, {} has {}\n", args.a,
                   channelsA, args.b, channelsB);
        return kInputError;
    }
    for (const auto& [img, name] : {std::pair{&a, &args.a}, std::pair{&b, &args.b}}) {
        if (const long long n = suite::nonFiniteCount(*img); n > 0) {
            fmt::print(stderr, "glint diff: {}: {} channel values are NaN or infinite\n", *name, n);
            return kInputError;
        }
    }
    const suite::DiffStats s = suite::diffImages(a, b, args.abs);
    const long long warned = args.warn ? suite::diffImages(a, b, *args.warn).countOver : 0;
    const auto percent = [&](long long n) { return s.pixels ? 100.0 * double(n) / double(s.pixels) : 0.0; };
    const bool different = percent(s.countOver) > args.failPercent;
    const bool warning = !different && args.warn && percent(warned) > args.warnPercent;
    const char* verdict = different ? "DIFFERENT" : warning ? "WARNING" : "EQUAL";
    const double scale = args.heatmapScale.value_or(args.abs);
    if (!args.heatmapPath.empty()) suite::writeImage(suite::heatmap(a, b, scale), args.heatmapPath);
    if (args.json) {
        fmt::print("{{\"verdict\": \"{}\", \"equal\": {}, \"threshold\": {}, \"fail_percent\": {}, \"warn\": {}, "
                   "\"warn_percent\": {}, \"count_warn\": {}, \"max\": {}, \"mean\": {}, \"rms\": {}, "
                   "\"psnr\": {}, \"count_over\": {}, \"pixels\": {}, \"coordinates\": \"{}\", \"worst\": {{\"x\": {}, \"y\": {}, "
                   "\"a\": [{}, {}, {}, {}], \"b\": [{}, {}, {}, {}]}}}}\n",
                   verdict, !different, args.abs, args.failPercent, args.warn ? fmt::format("{}", *args.warn) : "null",
                   args.warnPercent, warned, s.maxError, s.meanError, s.rmsError,
                   std::isfinite(s.psnr) ? fmt::format("{:.3f}", s.psnr) : "null", s.countOver,
                   s.pixels, kCoordinates, s.worstX, s.worstY, s.worstA.r, s.worstA.g, s.worstA.b, s.worstA.a,
                   s.worstB.r, s.worstB.g, s.worstB.b, s.worstB.a);
    } else {
        fmt::print("{}: max {:.3g}, mean {:.3g}, RMS {:.3g}, PSNR {} dB, {} of {} pixels ({:.3g}%) over {:g} (allowed {:g}%)\n",
                   verdict, s.maxError, s.meanError, s.rmsError,
                   std::isfinite(s.psnr) ? fmt::format("{:.2f}", s.psnr) : "inf", s.countOver,
                   s.pixels, percent(s.countOver), args.abs, args.failPercent);
        if (args.warn)
            fmt::print("warn: {} pixels ({:.3g}%) over {:g} (allowed {:g}%)\n", warned, percent(warned), *args.warn,
                       args.warnPercent);
        if (s.maxError > 0)
            fmt::print("worst pixel ({}, {}) [{}]: A ({:.6g}, {:.6g}, {:.6g}, {:.6g})  B ({:.6g}, {:.6g}, {:.6g}, {:.6g})\n",
                       s.worstX, s.worstY, kCoordinates, s.worstA.r, s.worstA.g, s.worstA.b, s.worstA.a,
                       s.worstB.r, s.worstB.g, s.worstB.b, s.worstB.a);
        if (!args.heatmapPath.empty())
            fmt::print("heat map {}: max-channel error, log scale, inferno (brighter is larger): black <= {:g}, "
                       "{:g} at {:.0f}% of the scale, brightest >= {:g}\n",
                       args.heatmapPath, scale * std::pow(10.0, -suite::kHeatmapDecadesBelow), scale,
                       100 * suite::kHeatmapToleranceMark, scale * std::pow(10.0, suite::kHeatmapDecadesAbove));
    }
    return different ? kFail : kPass;
}

}  // namespace

void addDiffCommand(CLI::App& app, int& exitCode) {
    auto args = std::make_shared<DiffArgs>();
    CLI::App* cmd = app.add_subcommand("diff", "Compare two images (any format OpenImageIO reads)");
    cmd->add_option("A", args->a, "first image")->required();
    cmd->add_option("B", args->b, "second image")->required();
    // NonNegativeNumber lets nan through (nan < 0 is false), and nan or inf makes every pair "equal".
    const CLI::Validator finiteNonNegative(
        [](std::string& text) {
            double v = 0;
            return CLI::detail::lexical_cast(text, v) && std::isfinite(v) && v >= 0 ? std::string()
                                                                                  : "expected a finite number >= 0, got " + text;
        },
        "FINITE>=0");
    cmd->add_option("--abs,--fail", args->abs, "per-channel fail threshold: a pixel fails when some |A - B| > T (default 0)")
        ->default_val(0.0)->check(finiteNonNegative);
    cmd->add_option("--failpercent", args->failPercent, "DIFFERENT only when more than P% of the pixels fail (default 0)")
        ->check(CLI::Range(0.0, 100.0));
    cmd->add_option("--warn", args->warn, "per-channel warning threshold: a pixel warns when some |A - B| > W")
        ->check(finiteNonNegative);
    cmd->add_option("--warnpercent", args->warnPercent, "WARNING only when more than P% of the pixels warn (default 0)")
        ->check(CLI::Range(0.0, 100.0));
    cmd->add_option("--heatmap", args->heatmapPath, "write the difference heat map (PNG or EXR); the scale is printed");
    cmd->add_option("--heatmap-scale", args->heatmapScale,
                    "the error E the heat map marks (at 60% of its scale): black <= E/1000, brightest >= 100 E "
                    "(default: --abs)")
        ->check(CLI::PositiveNumber);
    cmd->footer("Coordinates are GL window coordinates: x right, y up from the bottom row.\n"
                "Exit codes: 0 EQUAL or WARNING, 1 DIFFERENT, 2 usage or input error (unreadable image, size or "
                "channel mismatch, NaN or infinite values).");
    cmd->add_flag("--json", args->json, "print the statistics as JSON");
    cmd->callback([args, &exitCode] { exitCode = runDiff(*args); });
}

}  // namespace glint::cli
