// The accuracy study's plot (tools/accuracy_plot.h): its structure, not its pixels. No two labels'
// boxes overlap, none covers a marker or the legend, the legend lies inside the picture, every
// knob family has its own marker in the legend and every point its family's marker, both log axes
// are titled and ticked, a Pareto front is drawn. Checked on a plot the built `glint bench`
// writes now (one scene, 24×24) and on docs/accuracy.svg as committed, with negative controls:
// the checker finds a label moved onto another, a legend moved out, a family without its marker.
#include "subprocess.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// As tools/accuracy_plot.h estimates an 11 px label: 7 px per character, 9 above the baseline,
// 3 below.
constexpr double kCharWidth = 7.0;

struct Box {
    double x0, y0, x1, y1;
    bool overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
    bool inside(const Box& o) const { return x0 >= o.x0 && y0 >= o.y0 && x1 <= o.x1 && y1 <= o.y1; }
};

std::string unescape(std::string s) {
    for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{{"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&amp;", "&"}}) {
        for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
    }
    return s;
}

std::size_t codePoints(const std::string& s) {
    return std::size_t(std::count_if(s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

std::size_t countMatches(const std::string& s, const std::string& pattern) {
    const std::regex re(pattern);
    return std::size_t(std::distance(std::sregex_iterator(s.begin(), s.end(), re), std::sregex_iterator()));
}

std::string attr(const std::string& element, const std::string& name) {
    std::smatch m;
    if (std::regex_search(element, m, std::regex("\\b" + name + "=\"([^\"]*)\""))) return m[1];
    return "";
}

// A marker's shape as drawn: its element, how many numbers it has, and its colour.
std::string signature(const std::string& markup) {
    std::smatch m;
    if (!std::regex_search(markup, m, std::regex("<(circle|polygon|rect|path)[^>]*>"))) return "none";
    const std::string shape = m[0];
    const std::string numbers = std::regex_replace(shape, std::regex("#[0-9a-f]+|[^0-9.\\-]+"), " ");
    const std::size_t count = countMatches(numbers, "[0-9.\\-]+");
    const std::string colour = attr(shape, "fill").empty() || attr(shape, "fill") == "none" ? attr(shape, "stroke") : attr(shape, "fill");
    return std::string(m[1]) + "/" + std::to_string(count) + "/" + colour;
}

struct PlotCheck {
    std::vector<std::string> problems;
    std::map<std::string, std::size_t> labels, markers;  // per panel
};

PlotCheck checkPlot(const std::string& svg) {
    PlotCheck r;
    auto problem = [&](std::string p) { r.problems.push_back(std::move(p)); };
    std::smatch m;
    if (!std::regex_search(svg, m, std::regex("viewBox=\"0 0 ([0-9.]+) ([0-9.]+)\""))) {
        problem("no viewBox");
        return r;
    }
    const Box picture{0, 0, std::stod(m[1]), std::stod(m[2])};
    if (!std::regex_search(svg, m, std::regex("<rect class=\"legend-box\"[^>]*>"))) {
        problem("no legend box");
        return r;
    }
    const std::string lr = m[0];
    const Box legend{std::stod(attr(lr, "x")), std::stod(attr(lr, "y")), std::stod(attr(lr, "x")) + std::stod(attr(lr, "width")),
                     std::stod(attr(lr, "y")) + std::stod(attr(lr, "height"))};
    if (!legend.inside(picture)) problem("the legend box is outside the picture");
    // The plot areas, in panel order.
    std::map<std::string, Box> areas;
    const std::regex panelRe("<g class=\"panel\" data-panel=\"([^\"]*)\">\\s*<rect class=\"plot-area\"[^>]*>");
    for (std::sregex_iterator it(svg.begin(), svg.end(), panelRe), end; it != end; ++it) {
        const std::string e = (*it)[0];
        const std::string rect = e.substr(e.find("<rect"));
        areas[(*it)[1]] = {std::stod(attr(rect, "x")), std::stod(attr(rect, "y")), std::stod(attr(rect, "x")) + std::stod(attr(rect, "width")),
                           std::stod(attr(rect, "y")) + std::stod(attr(rect, "height"))};
    }
    if (areas.empty()) problem("no panel");
    // Legend entries: one per family, each with a marker of its own shape.
    std::map<std::string, std::string> legendShape;
    const std::regex entryRe("<g class=\"legend-entry\" data-family=\"([^\"]*)\">(.*?)</g>");
    for (std::sregex_iterator it(svg.begin(), svg.end(), entryRe), end; it != end; ++it)
        if ((*it)[1] != "pareto") legendShape[unescape((*it)[1])] = signature((*it)[2]);
    if (legendShape.empty()) problem("no legend entries");
    std::set<std::string> shapes;
    for (const auto& [family, shape] : legendShape)
        if (!shapes.insert(shape).second) problem("family " + family + " shares its marker " + shape);
    if (svg.find("data-family=\"pareto\"") == std::string::npos) problem("the legend does not show the Pareto front");
    // Markers.
    std::map<std::string, std::vector<Box>> markerBoxes;
    std::set<std::string> familiesDrawn;
    const std::regex markerRe("<g class=\"marker\"([^>]*)>(.*?)</g>");
    for (std::sregex_iterator it(svg.begin(), svg.end(), markerRe), end; it != end; ++it) {
        const std::string head = (*it)[1], body = (*it)[2];
        const std::string family = unescape(attr(head, "data-family")), panel = attr(head, "data-panel");
        const double x = std::stod(attr(head, "data-x")), y = std::stod(attr(head, "data-y"));
        familiesDrawn.insert(family);
        ++r.markers[panel];
        markerBoxes[panel].push_back({x - 5, y - 5, x + 5, y + 5});
        if (!legendShape.count(family)) problem("family " + family + " has no legend entry");
        else if (signature(body) != legendShape[family]) problem("a marker of " + family + " is not its legend's shape");
        if (!areas.count(panel) || !Box{x, y, x, y}.inside(areas[panel])) problem("a marker lies outside its plot area");
    }
    for (const auto& [family, shape] : legendShape)
        if (!familiesDrawn.count(family)) problem("legend family " + family + " has no marker in the plot");
    // Labels.
    std::vector<std::pair<std::string, Box>> boxes;
    const std::regex labelRe("<text class=\"label\"([^>]*)>([^<]*)</text>");
    for (std::sregex_iterator it(svg.begin(), svg.end(), labelRe), end; it != end; ++it) {
        const std::string head = (*it)[1], text = unescape((*it)[2]), panel = attr(head, "data-panel");
        const double x = std::stod(attr(head, "x")), y = std::stod(attr(head, "y"));
        if (!attr(head, "text-anchor").empty()) problem("a label with an anchor the check does not model");
        const Box b{x, y - 9, x + kCharWidth * double(codePoints(text)), y + 3};
        ++r.labels[panel];
        if (!b.inside(picture)) problem("label " + text + " is outside the picture");
        if (!areas.count(panel) || !b.inside(areas[panel])) problem("label " + text + " is outside its plot area");
        if (b.overlaps(legend)) problem("label " + text + " overlaps the legend");
        for (const Box& mb : markerBoxes[panel])
            if (b.overlaps(mb)) problem("label " + text + " covers a marker");
        for (const auto& [other, ob] : boxes)
            if (b.overlaps(ob)) problem("labels " + other + " and " + text + " overlap");
        boxes.emplace_back(text, b);
    }
    // Axes: per panel, both titled as log scales, and ticked.
    const std::size_t logTitles = countMatches(svg, "class=\"axis-title\"[^>]*>[^<]*\\(log scale\\)<");
    if (logTitles != 2 * areas.size()) problem("axis titles saying (log scale): " + std::to_string(logTitles));
    const std::size_t ticks = countMatches(svg, "class=\"tick\"");
    if (ticks < 4 * areas.size()) problem("too few tick labels: " + std::to_string(ticks));
    const std::size_t fronts = countMatches(svg, "<polyline class=\"pareto\" points=\"[0-9]");
    if (fronts < 1) problem("no Pareto front drawn");
    return r;
}

std::string docsPlot() { return glint::test::slurp(fs::path(GLINT_SOURCE_DIR) / "docs" / "accuracy.svg"); }

}  // namespace

TEST_CASE("cli.bench.accuracy_plot_structure_of_a_fresh_plot", "[unit]") {
    const fs::path svg = fs::temp_directory_path() / ("glint-accuracy-plot-" + std::to_string(getpid()) + ".svg");
    const auto r = glint::test::runGlint({"bench", "--size", "24", "--reps", "1", "--scene", "sphere/1 light/s=128", "--plot", svg.string()});
    REQUIRE(r.exitCode == 0);
    // Both tables are printed, the isolated one first.
    const std::size_t isolated = r.out.find("1. Each knob alone"), endToEnd = r.out.find("2. End to end");
    CHECK(isolated != std::string::npos);
    CHECK(endToEnd != std::string::npos);
    CHECK(isolated < endToEnd);
    const PlotCheck c = checkPlot(glint::test::slurp(svg));
    fs::remove(svg);
    CAPTURE(c.problems);
    CHECK(c.problems.empty());
    CHECK(c.markers.at("isolated") > 10);
    CHECK(c.markers.at("end-to-end") > 10);
}

TEST_CASE("cli.bench.accuracy_plot_structure_of_docs_accuracy_svg", "[unit]") {
    const std::string svg = docsPlot();
    REQUIRE_FALSE(svg.empty());
    const PlotCheck c = checkPlot(svg);
    CAPTURE(c.problems);
    CHECK(c.problems.empty());
    // Every knob alone is labelled (the end-to-end panel labels what fits, its front first).
    CHECK(c.labels.at("isolated") == c.markers.at("isolated"));
    CHECK(svg.find("<desc class=\"unplaced\" data-panel=\"isolated\">0</desc>") != std::string::npos);
}

TEST_CASE("cli.bench.accuracy_plot_check_finds_overlaps_a_legend_outside_and_a_missing_marker", "[unit]") {
    const std::string svg = docsPlot();
    REQUIRE(checkPlot(svg).problems.empty());
    // One label moved onto the first one.
    {
        std::smatch first;
        REQUIRE(std::regex_search(svg, first, std::regex("<text class=\"label\"[^>]*>")));
        const std::string x = attr(first[0], "x"), y = attr(first[0], "y");
        const std::size_t second = svg.find("<text class=\"label\"", std::size_t(first.position(0)) + 1);
        REQUIRE(second != std::string::npos);
        const std::size_t close = svg.find('>', second);
        const std::string head = svg.substr(second, close - second);
        const std::string moved = std::regex_replace(std::regex_replace(head, std::regex(" x=\"[^\"]*\""), " x=\"" + x + "\""),
                                                     std::regex(" y=\"[^\"]*\""), " y=\"" + y + "\"");
        const std::string bad = svg.substr(0, second) + moved + svg.substr(close);
        const auto problems = checkPlot(bad).problems;
        CAPTURE(problems);
        CHECK(std::any_of(problems.begin(), problems.end(), [](const std::string& p) { return p.find("overlap") != std::string::npos; }));
    }
    // The legend moved past the right edge.
    {
        const std::string bad = std::regex_replace(svg, std::regex("(<rect class=\"legend-box\" x=\")[0-9.]+"), "$012000");
        const auto problems = checkPlot(bad).problems;
        CAPTURE(problems);
        CHECK(std::find(problems.begin(), problems.end(), "the legend box is outside the picture") != problems.end());
    }
    // A family's legend marker drawn as another's.
    {
        const std::string bad = std::regex_replace(svg, std::regex("(<g class=\"legend-entry\" data-family=\"pow\">)<polygon"),
                                                   "$1<circle r=\"5\" fill=\"#1f77b4\"/><polygon");
        const auto problems = checkPlot(bad).problems;
        CAPTURE(problems);
        CHECK_FALSE(problems.empty());
    }
}
