// The accuracy study's plot (glint bench --plot): error against frame time, both on log axes, in
// panels side by side (the knobs in isolation, and the configurations end to end), one marker
// shape per knob family, each panel's Pareto front joined, every label placed where it overlaps
// no other label, marker or the legend (labels that fit nowhere are left out and counted in the
// returned svg's <desc>), and the legend inside the picture.
//
// The SVG is written for the structure test (suite/tests/accuracy_plot_test.cpp) as much as for a
// reader: labels are <text class="label">, markers <g class="marker" data-family data-panel
// data-name>, the legend <g class="legend"> with its <rect class="legend-box">, the fronts
// <polyline class="pareto">, and text boxes are estimated as kCharWidth per character of an
// 11 px font (DejaVu Sans' widest common glyphs, the digits, so that the estimate errs on the safe side).
#pragma once

#include <string>
#include <vector>

namespace glint::cli {

inline constexpr double kPlotFontSize = 11;
inline constexpr double kCharWidth = 7.0;  // px per character at kPlotFontSize: DejaVu Sans' digits, 0.64 em

struct PlotPoint {
    std::string name, family;
    double ms = 0, error = 0;  // error: mean LSBs
    bool pareto = false;
};

struct PlotPanel {
    std::string id, title, yTitle;
    std::vector<PlotPoint> points;
    bool front = true;  // join the points marked pareto as the panel's front
};

// `families`: in legend order; every point's family must be one of them.
[[nodiscard]] std::string accuracyPlotSvg(const std::vector<PlotPanel>& panels, const std::vector<std::string>& families,
                                          const std::string& title);

}  // namespace glint::cli
