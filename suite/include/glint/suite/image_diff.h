// Statistics and heat maps of the difference of two images, through OpenImageIO's ImageBufAlgo.
// This is the plain image-against-image comparison of `glint diff`; the conformance comparator,
// which knows coverage classes and candidates, is compare.h.
#pragma once

#include "glint/reference/image.h"

#include <string>

namespace glint::suite {

struct DiffStats {
    double maxError = 0;   // largest |a − b| over all channels and pixels
    double meanError = 0;  // mean over all channels and pixels
    double rmsError = 0;
    double psnr = 0;       // dB, for a peak of 1; +inf for identical images
    long long countOver = 0;  // pixels with some channel |a − b| > threshold
    int worstX = 0, worstY = 0;  // window coordinates (y up) of the largest error
    glm::vec4 worstA{0}, worstB{0};
    long long pixels = 0;
};

// Both images must have the same size (checked by the caller: a size mismatch is its own error).
[[nodiscard]] DiffStats diffImages(const Image& a, const Image& b, double threshold);

// Number of NaN or infinite channel values.
[[nodiscard]] long long nonFiniteCount(const Image& image);

// Per-pixel max-channel error mapped through inferno (perceptually ordered, its brightness rising
// with the error: the worst pixels are the brightest) on a log scale relative to
// `tolerance`: errors of τ/1000 and below are black, τ sits at the legend's mark (0.6 of the
// scale), 100·τ and above are the map's last colour. So "just within" and "far out" differ.
[[nodiscard]] Image heatmap(const Image& a, const Image& b, double tolerance);
// Where τ lies on the heat map's 0..1 scale, and the decades the scale spans (for legends).
inline constexpr double kHeatmapToleranceMark = 0.6;
inline constexpr double kHeatmapDecadesBelow = 3.0;
inline constexpr double kHeatmapDecadesAbove = 2.0;

}  // namespace glint::suite
