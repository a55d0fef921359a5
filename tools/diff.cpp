// glint diff A B: any two images OpenImageIO reads, compared channel by channel.
#include "commands.h"

#include "glint/suite/image_diff.h"
#include "glint/suite/image_io.h"

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <utility>

namespace glint::cli {
namespace {

struct DiffArgs {
    std::string a, b, heatmapPath;
    double abs = 0.0;
    bool json = false;
};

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
    if (!args.heatmapPath.empty()) suite::writeImage(suite::heatmap(a, b, args.abs), args.heatmapPath);
    const bool equal = s.maxError <= args.abs;
    if (args.json) {
        fmt::print("{{\"equal\": {}, \"threshold\": {}, \"max\": {}, \"mean\": {}, \"rms\": {}, "
                   "\"psnr\": {}, \"count_over\": {}, \"pixels\": {}, \"worst\": {{\"x\": {}, \"y\": {}, "
                   "\"a\": [{}, {}, {}, {}], \"b\": [{}, {}, {}, {}]}}}}\n",
                   equal, args.abs, s.maxError, s.meanError, s.rmsError,
                   std::isfinite(s.psnr) ? fmt::format("{:.3f}", s.psnr) : "null", s.countOver,
                   s.pixels, s.worstX, s.worstY, s.worstA.r, s.worstA.g, s.worstA.b, s.worstA.a,
                   s.worstB.r, s.worstB.g, s.worstB.b, s.worstB.a);
    } else {
        fmt::print("{}: max {:.3g}, mean {:.3g}, RMS {:.3g}, PSNR {} dB, {} of {} pixels over {:g}\n",
                   equal ? "EQUAL" : "DIFFERENT", s.maxError, s.meanError, s.rmsError,
                   std::isfinite(s.psnr) ? fmt::format("{:.2f}", s.psnr) : "inf", s.countOver,
                   s.pixels, args.abs);
        if (s.maxError > 0)
            fmt::print("worst pixel ({}, {}) [y up]: A ({:.6g}, {:.6g}, {:.6g}, {:.6g})  B ({:.6g}, {:.6g}, {:.6g}, {:.6g})\n",
                       s.worstX, s.worstY, s.worstA.r, s.worstA.g, s.worstA.b, s.worstA.a,
                       s.worstB.r, s.worstB.g, s.worstB.b, s.worstB.a);
    }
    return equal ? kPass : kFail;
}

}  // namespace

void addDiffCommand(CLI::App& app, int& exitCode) {
    auto args = std::make_shared<DiffArgs>();
    CLI::App* cmd = app.add_subcommand("diff", "Compare two images (any format OpenImageIO reads)");
    cmd->add_option("A", args->a, "first image")->required();
    cmd->add_option("B", args->b, "second image")->required();
    cmd->add_option("--abs", args->abs, "per-channel threshold; equal when max |A - B| <= T")
        ->default_val(0.0)
        ->check(CLI::Validator(
            [](std::string& text) {
                // NonNegativeNumber lets nan through (nan < 0 is false), and nan or inf makes every pair "equal".
                double v = 0;
                return CLI::detail::lexical_cast(text, v) && std::isfinite(v) && v >= 0
                           ? std::string()
                           : "expected a finite number >= 0, got " + text;
            },
            "FINITE>=0"));
    cmd->add_option("--heatmap", args->heatmapPath, "write the difference heat map (PNG or EXR), scaled to --abs");
    cmd->add_flag("--json", args->json, "print the statistics as JSON");
    cmd->callback([args, &exitCode] { exitCode = runDiff(*args); });
}

}  // namespace glint::cli
