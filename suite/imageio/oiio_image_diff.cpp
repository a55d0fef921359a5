#include "glint/suite/image_diff.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace glint::suite::oiio {
namespace {

// A read-only ImageBuf view of an Image (no copy). OIIO's rows run top-down; ours bottom-up, which
// does not matter for statistics, only for the coordinates it reports (converted below).
OIIO::ImageBuf view(const Image& image) {
    OIIO::ImageSpec spec(image.width, image.height, 4, OIIO::TypeDesc::FLOAT);
    return OIIO::ImageBuf(spec, const_cast<glm::vec4*>(image.pixels.data()));
}

}  // namespace

DiffStats diffImages(const Image& a, const Image& b, double threshold) {
    DiffStats s;
    s.pixels = static_cast<long long>(a.width) * a.height;
    const OIIO::ImageBuf A = view(a), B = view(b);
    const auto r = OIIO::ImageBufAlgo::compare(A, B, float(threshold), float(threshold));
    s.maxError = r.maxerror;
    s.meanError = r.meanerror;
    s.rmsError = r.rms_error;
    s.psnr = r.rms_error == 0.0 ? std::numeric_limits<double>::infinity() : r.PSNR;
    s.countOver = static_cast<long long>(r.nfail);
    s.worstX = r.maxx;
    s.worstY = r.maxy;
    if (a.width > 0 && a.height > 0) {
        s.worstA = a.at(s.worstX, s.worstY);
        s.worstB = b.at(s.worstX, s.worstY);
    }
    return s;
}

Image heatmap(const Image& a, const Image& b, double tolerance) {
    // err/τ on a log scale: 10^-3 → 0, 1 → 0.6, 10^2 → 1.
    const double span = kHeatmapDecadesBelow + kHeatmapDecadesAbove;
    Image scalar{a.width, a.height, std::vector<glm::vec4>(a.pixels.size())};
    for (std::size_t i = 0; i < a.pixels.size(); ++i) {
        const glm::vec4 d = glm::abs(a.pixels[i] - b.pixels[i]);
        const double err = std::max({d.r, d.g, d.b, d.a});
        double t = 0.0;
        if (err > 0.0 && tolerance > 0.0)
            t = std::clamp((std::log10(err / tolerance) + kHeatmapDecadesBelow) / span, 0.0, 1.0);
        else if (err > 0.0)
            t = 1.0;
        scalar.pixels[i] = glm::vec4(float(t), 0.0f, 0.0f, 1.0f);
    }
    OIIO::ImageBuf mapped = OIIO::ImageBufAlgo::color_map(view(scalar), 0, "inferno");
    Image out{a.width, a.height, std::vector<glm::vec4>(a.pixels.size())};
    for (std::size_t i = 0; i < scalar.pixels.size(); ++i) {
        if (scalar.pixels[i].r == 0.0f) {
            out.pixels[i] = glm::vec4(0, 0, 0, 1);  // below τ/1000 (or equal): black
            continue;
        }
        float rgb[3];
        const int x = int(i % std::size_t(a.width)), y = int(i / std::size_t(a.width));
        mapped.getpixel(x, y, rgb, 3);
        out.pixels[i] = glm::vec4(rgb[0], rgb[1], rgb[2], 1.0f);
    }
    return out;
}

}  // namespace glint::suite::oiio
