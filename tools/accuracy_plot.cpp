// The accuracy study's plot (accuracy_plot.h).
#include "accuracy_plot.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace glint::cli {
namespace {

std::string escapeXml(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c == '&') o += "&amp;";
        else if (c == '<') o += "&lt;";
        else if (c == '>') o += "&gt;";
        else if (c == '"') o += "&quot;";
        else o += c;
    }
    return o;
}

std::size_t codePoints(const std::string& s) {
    return std::size_t(std::count_if(s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

struct Box {
    double x0, y0, x1, y1;
    [[nodiscard]] bool overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
    [[nodiscard]] bool inside(const Box& o) const { return x0 >= o.x0 && y0 >= o.y0 && x1 <= o.x1 && y1 <= o.y1; }
};

// A label's box from its text's left end and baseline (the same estimate the structure test uses).
Box textBox(double x, double baseline, const std::string& text) {
    return {x, baseline - 9, x + kCharWidth * double(codePoints(text)), baseline + 3};
}

constexpr std::array<const char*, 8> kColors = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#555555"};

// One shape per family, in legend order: circle, triangle up, square, diamond, triangle down, plus,
// cross, hexagon.
std::string markerShape(std::size_t family, double x, double y) {
    const std::string c = kColors[family % kColors.size()];
    const double r = 5;
    switch (family % 8) {
        case 0: return fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{}\" fill=\"{}\"/>", x, y, r, c);
        case 1: return fmt::format("<polygon points=\"{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}\" fill=\"{}\"/>", x, y - r - 1,
                                   x - r - 0.5, y + r - 1, x + r + 0.5, y + r - 1, c);
        case 2: return fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{}\" height=\"{}\" fill=\"{}\"/>", x - r + 0.5,
                                   y - r + 0.5, 2 * r - 1, 2 * r - 1, c);
        case 3: return fmt::format("<polygon points=\"{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}\" fill=\"{}\"/>", x,
                                   y - r - 1, x + r, y, x, y + r + 1, x - r, y, c);
        case 4: return fmt::format("<polygon points=\"{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}\" fill=\"{}\"/>", x, y + r + 1,
                                   x - r - 0.5, y - r + 1, x + r + 0.5, y - r + 1, c);
        case 5: return fmt::format("<path d=\"M{:.1f},{:.1f}h{}M{:.1f},{:.1f}v{}\" stroke=\"{}\" stroke-width=\"2.5\"/>", x - r,
                                   y, 2 * r, x, y - r, 2 * r, c);
        case 6: return fmt::format("<path d=\"M{:.1f},{:.1f}l{},{}M{:.1f},{:.1f}l{},{}\" stroke=\"{}\" stroke-width=\"2.5\"/>",
                                   x - r + 1, y - r + 1, 2 * r - 2, 2 * r - 2, x - r + 1, y + r - 1, 2 * r - 2, -(2 * r - 2), c);
        default: {
            std::string pts;
            for (int k = 0; k < 6; ++k) {
                const double a = 3.14159265358979 / 3 * k;
                pts += fmt::format("{:.1f},{:.1f} ", x + r * std::cos(a), y + r * std::sin(a));
            }
            return fmt::format("<polygon points=\"{}\" fill=\"{}\"/>", pts, c);
        }
    }
}

std::string decadeLabel(int k) {
    if (k >= -2 && k <= 3) return fmt::format("{:g}", std::pow(10.0, k));
    return fmt::format("1e{}", k);
}

struct Axis {
    double lo, hi;  // log10 of the range
    double p0, p1;  // pixels
    [[nodiscard]] double at(double v) const { return p0 + (std::log10(v) - lo) / (hi - lo) * (p1 - p0); }
};

}  // namespace

std::string accuracyPlotSvg(const std::vector<PlotPanel>& panels, const std::vector<std::string>& families,
                            const std::string& title) {
    const double W = 1400, H = 800, plotW = 520, plotH = 640, top = 70, left0 = 85, gap = 95;
    const double legendX = left0 + 2 * plotW + gap + 40, legendW = W - legendX - 12;
    const Box picture{0, 0, W, H};
    auto familyIndex = [&](const std::string& f) {
        const auto it = std::find(families.begin(), families.end(), f);
        if (it == families.end()) throw std::invalid_argument("accuracyPlotSvg: unknown family " + f);
        return std::size_t(it - families.begin());
    };

    std::string s = fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
        "font-family=\"DejaVu Sans, sans-serif\" font-size=\"{2}\">\n"
        "<rect width=\"{0}\" height=\"{1}\" fill=\"white\"/>\n"
        "<text class=\"title\" x=\"{3}\" y=\"26\" font-size=\"15\">{4}</text>\n",
        W, H, kPlotFontSize, left0, escapeXml(title));

    // The legend first: the labels avoid its box.
    std::vector<std::size_t> used;
    for (const PlotPanel& p : panels)
        for (const PlotPoint& pt : p.points) used.push_back(familyIndex(pt.family));
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    const double legendY = top, rowH = 18;
    const double legendH = 28 + rowH * double(used.size() + 4);
    const Box legend{legendX, legendY, legendX + legendW, legendY + legendH};
    s += fmt::format("<g class=\"legend\">\n<rect class=\"legend-box\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"white\" stroke=\"#999\"/>\n",
                     legend.x0, legend.y0, legendW, legendH);
    s += fmt::format("<text x=\"{}\" y=\"{}\" font-weight=\"bold\">knob family</text>\n", legendX + 10, legendY + 18);
    for (std::size_t k = 0; k < used.size(); ++k) {
        const double y = legendY + 36 + rowH * double(k);
        s += fmt::format("<g class=\"legend-entry\" data-family=\"{}\">{}<text x=\"{}\" y=\"{}\">{}</text></g>\n",
                         escapeXml(families[used[k]]), markerShape(used[k], legendX + 18, y - 4), legendX + 32, y,
                         escapeXml(families[used[k]]));
    }
    {
        const double y = legendY + 36 + rowH * double(used.size());
        s += fmt::format("<g class=\"legend-entry\" data-family=\"pareto\"><line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#333\" "
                         "stroke-width=\"1.5\" stroke-dasharray=\"5,3\"/><text x=\"{}\" y=\"{}\">Pareto front</text></g>\n",
                         legendX + 8, y - 4, legendX + 28, y - 4, legendX + 32, y);
        s += fmt::format("<text x=\"{}\" y=\"{}\" fill=\"#a00000\">red label: on the</text>\n", legendX + 10, y + rowH);
        s += fmt::format("<text x=\"{}\" y=\"{}\" fill=\"#a00000\">front (in panel 1:</text>\n", legendX + 10, y + 2 * rowH - 4);
        s += fmt::format("<text x=\"{}\" y=\"{}\" fill=\"#a00000\">best of its family)</text>\n", legendX + 10, y + 3 * rowH - 8);
    }
    s += "</g>\n";

    for (std::size_t pi = 0; pi < panels.size(); ++pi) {
        const PlotPanel& panel = panels[pi];
        const double x0 = left0 + double(pi) * (plotW + gap), x1 = x0 + plotW, y0 = top, y1 = top + plotH;
        const Box area{x0, y0, x1, y1};
        double tMin = 1e300, tMax = 0, eMin = 1e300, eMax = 0;
        for (const PlotPoint& p : panel.points) {
            tMin = std::min(tMin, p.ms);
            tMax = std::max(tMax, p.ms);
            if (p.error > 0) eMin = std::min(eMin, p.error), eMax = std::max(eMax, p.error);
        }
        if (panel.points.empty() || !(tMax > 0)) continue;
        if (eMax == 0) eMin = eMax = 1;
        // A margin of a tenth of a decade (time) and half a decade (error) keeps markers off the frame.
        const Axis ax{std::log10(tMin) - 0.1, std::log10(tMax) + 0.1, x0, x1};
        const Axis ay{std::floor(std::log10(eMin) - 0.5), std::ceil(std::log10(eMax) + 0.5), y1, y0};
        const double floorError = std::pow(10.0, ay.lo);
        auto yOf = [&](double e) { return ay.at(std::max(e, floorError)); };
        s += fmt::format("<g class=\"panel\" data-panel=\"{}\">\n", escapeXml(panel.id));
        s += fmt::format("<rect class=\"plot-area\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#999\"/>\n", x0,
                         y0, plotW, plotH);
        s += fmt::format("<text class=\"panel-title\" x=\"{}\" y=\"{}\" font-size=\"13\" font-weight=\"bold\">{}</text>\n", x0, y0 - 12,
                         escapeXml(panel.title));
        // Error decades: every one gridded, at most 8 labelled.
        const int d0 = int(ay.lo), d1 = int(ay.hi), step = std::max(1, (d1 - d0 + 7) / 8);
        for (int d = d0; d <= d1; ++d) {
            const double y = ay.at(std::pow(10.0, d));
            s += fmt::format("<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"#e4e4e4\"/>\n", x0, y, x1, y);
            if ((d - d0) % step == 0)
                s += fmt::format("<text class=\"tick\" x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>\n", x0 - 6, y + 4, decadeLabel(d));
        }
        // Time: 1, 2, 5 per decade.
        for (int d = int(std::floor(ax.lo)); d <= int(std::ceil(ax.hi)); ++d) {
            for (double m : {1.0, 2.0, 5.0}) {
                const double v = m * std::pow(10.0, d);
                if (std::log10(v) < ax.lo || std::log10(v) > ax.hi) continue;
                const double x = ax.at(v);
                s += fmt::format("<line x1=\"{:.1f}\" y1=\"{}\" x2=\"{:.1f}\" y2=\"{}\" stroke=\"#e4e4e4\"/>\n", x, y0, x, y1);
                s += fmt::format("<text class=\"tick\" x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{:g}</text>\n", x, y1 + 16, v);
            }
        }
        s += fmt::format("<text class=\"axis-title\" x=\"{}\" y=\"{}\" text-anchor=\"middle\">frame time, ms (log scale)</text>\n",
                         (x0 + x1) / 2, y1 + 36);
        s += fmt::format("<text class=\"axis-title\" transform=\"translate({},{}) rotate(-90)\" text-anchor=\"middle\">{}</text>\n",
                         x0 - 58, (y0 + y1) / 2, escapeXml(panel.yTitle));

        // The front, then the markers, then the labels.
        std::vector<const PlotPoint*> front;
        for (const PlotPoint& p : panel.points)
            if (p.pareto) front.push_back(&p);
        std::sort(front.begin(), front.end(), [](auto a, auto b) { return a->ms < b->ms; });
        std::string pts;
        for (const PlotPoint* p : front) pts += fmt::format("{:.1f},{:.1f} ", ax.at(p->ms), yOf(p->error));
        if (panel.front) s += fmt::format("<polyline class=\"pareto\" points=\"{}\" fill=\"none\" stroke=\"#333\" stroke-width=\"1.5\" stroke-dasharray=\"5,3\"/>\n", pts);
        std::vector<Box> obstacles{legend};
        for (const PlotPoint& p : panel.points) {
            const double x = ax.at(p.ms), y = yOf(p.error);
            obstacles.push_back({x - 6, y - 6, x + 6, y + 6});
            s += fmt::format("<g class=\"marker\" data-family=\"{}\" data-panel=\"{}\" data-name=\"{}\" data-x=\"{:.1f}\" data-y=\"{:.1f}\">{}</g>\n",
                             escapeXml(p.family), escapeXml(panel.id), escapeXml(p.name), x, y, markerShape(familyIndex(p.family), x, y));
        }
        // Greedy placement, the front's labels first: the nearest of 8 directions at growing
        // distances whose box stays in the plot area clear of every marker, label and the legend;
        // a leader line joins a label set off from its marker.
        std::vector<const PlotPoint*> order;
        for (const PlotPoint& p : panel.points) order.push_back(&p);
        std::stable_sort(order.begin(), order.end(), [](auto a, auto b) { return a->pareto && !b->pareto; });
        int unplaced = 0;
        for (const PlotPoint* p : order) {
            const double x = ax.at(p->ms), y = yOf(p->error);
            const double w = kCharWidth * double(codePoints(p->name)), h = 12;
            bool placed = false;
            for (double d : {8.0, 14.0, 22.0, 32.0, 44.0, 58.0, 76.0, 100.0, 130.0}) {
                const std::array<std::array<double, 2>, 8> corners = {{{x + d, y - h / 2},          // right
                                                                       {x - d - w, y - h / 2},      // left
                                                                       {x - w / 2, y - d - h},      // above
                                                                       {x - w / 2, y + d},          // below
                                                                       {x + d * 0.7, y - d * 0.7 - h},  // above right
                                                                       {x - d * 0.7 - w, y - d * 0.7 - h},
                                                                       {x + d * 0.7, y + d * 0.7},
                                                                       {x - d * 0.7 - w, y + d * 0.7}}};
                for (const auto& c : corners) {
                    const double tx = c[0], baseline = c[1] + 9;
                    const Box b = textBox(tx, baseline, p->name);
                    if (!b.inside(area) || std::any_of(obstacles.begin(), obstacles.end(), [&](const Box& o) { return b.overlaps(o); }))
                        continue;
                    if (d > 8) {
                        const double lx = std::clamp(x, b.x0, b.x1), ly = std::clamp(y, b.y0, b.y1);
                        s += fmt::format("<line class=\"leader\" x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#aaa\"/>\n", x,
                                         y, lx, ly);
                    }
                    s += fmt::format("<text class=\"label\" data-panel=\"{}\" x=\"{:.1f}\" y=\"{:.1f}\"{}>{}</text>\n", escapeXml(panel.id), tx,
                                     baseline, p->pareto ? " fill=\"#a00000\"" : "", escapeXml(p->name));
                    obstacles.push_back(b);
                    placed = true;
                    break;
                }
                if (placed) break;
            }
            if (!placed) ++unplaced;
        }
        s += fmt::format("<desc class=\"unplaced\" data-panel=\"{}\">{}</desc>\n</g>\n", escapeXml(panel.id), unplaced);
    }
    (void)picture;
    s += "</svg>\n";
    return s;
}

}  // namespace glint::cli
