#include "glint/suite/report.h"

#include "glint/suite/format.h"
#include "glint/suite/image_diff.h"
#include "glint/suite/image_io.h"
#include "json.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace glint::suite {
namespace fs = std::filesystem;

namespace {

std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

void jsonVec(JsonWriter& w, const glm::vec4& v) {
    w.beginArray();
    for (int c = 0; c < 4; ++c) w.value(double(v[c]));
    w.endArray();
}

void jsonCounts(JsonWriter& w, const CoverageCounts& c) {
    w.beginObject();
    w.key("interior").value(c.interior);
    w.key("ambiguous").value(c.ambiguous);
    w.key("background").value(c.background);
    w.endObject();
}

void jsonResult(JsonWriter& w, const CompareResult& r) {
    w.beginObject();
    w.key("verdict").value(toString(r.verdict));
    w.key("ref_size").beginArray().value(r.refWidth).value(r.refHeight).endArray();
    w.key("gl_size").beginArray().value(r.glWidth).value(r.glHeight).endArray();
    w.key("max_error").value(double(r.maxError));
    w.key("tolerance").value(double(r.tolerance));
    w.key("pixels");
    jsonCounts(w, r.pixels);
    w.key("failing");
    jsonCounts(w, r.failing);
    w.key("worst");
    if (r.worst) {
        const WorstPixel& p = *r.worst;
        w.beginObject();
        w.key("x").value(p.x);
        w.key("y").value(p.y);
        w.key("coverage").value(toString(p.coverage));
        w.key("ref");
        jsonVec(w, p.ref);
        w.key("gl");
        jsonVec(w, p.gl);
        w.key("allowed_low");
        jsonVec(w, p.allowedLow);
        w.key("allowed_high");
        jsonVec(w, p.allowedHigh);
        w.key("candidates").beginArray();
        for (const glm::vec4& c : p.candidates) jsonVec(w, c);
        w.endArray();
        w.key("error").value(double(p.error));
        w.key("excess").value(double(p.excess));
        w.endObject();
    } else {
        w.null();
    }
    w.endObject();
}

// The heat map's colour scale as a 256 × 1 strip: error 10^(−3 + 5·x/255) τ at column x, through
// heatmap() itself so the legend cannot drift from the images.
Image legendStrip() {
    constexpr int kWidth = 256;
    Image zero{kWidth, 1, std::vector<glm::vec4>(kWidth, glm::vec4(0, 0, 0, 1))}, ramp = zero;
    const double span = kHeatmapDecadesBelow + kHeatmapDecadesAbove;
    for (int x = 0; x < kWidth; ++x)
        ramp.at(x, 0).r = float(std::pow(10.0, -kHeatmapDecadesBelow + span * double(x) / double(kWidth - 1)));
    return heatmap(zero, ramp, 1.0);
}

std::string swatch(const glm::vec4& c) {
    return fmt::format("<span class=sw style=\"background:rgb({},{},{})\"></span>", int(std::lround(255 * c.r)),
                       int(std::lround(255 * c.g)), int(std::lround(255 * c.b)));
}

std::string verdictClass(Outcome o) {
    switch (o) {
        case Outcome::pass: return "pass";
        case Outcome::xfailVerified: return "xfail";
        case Outcome::xpass: return "xpass";
        case Outcome::backendError: return "error";
        case Outcome::xfail: return "xfail";
        case Outcome::flake: return "flake";
        case Outcome::skip: return "skip";
        case Outcome::crash: return "crash";
        case Outcome::timeout: return "timeout";
        case Outcome::fail: break;
    }
    return "fail";
}

constexpr const char* kStyle = R"(
body{font:14px/1.4 system-ui,sans-serif;margin:1.5em;color:#222;background:#fafafa}
table{border-collapse:collapse}td,th{padding:2px 8px;border-bottom:1px solid #ddd;text-align:left}
td.n{text-align:right;font-variant-numeric:tabular-nums}
.v{font-weight:bold}.pass .v,.v.pass{color:#1a7f37}.fail .v,.v.fail{color:#c62828}
.xfail .v,.v.xfail,.flake .v,.v.flake{color:#8a6d00}.skip .v,.v.skip{color:#777}.xpass .v,.v.xpass{color:#b35c00}.error .v,.v.error,.crash .v,.v.crash,.timeout .v,.v.timeout{color:#6a1b9a}
section{background:#fff;border:1px solid #ddd;border-radius:6px;padding:0.8em 1em;margin:1em 0}
section.fail{border-color:#c62828}
p.partial{background:#fff3cd;border:1px solid #b35c00;padding:0.5em 1em;font-weight:bold}
figure{display:inline-block;margin:0 12px 6px 0;vertical-align:top}
figcaption{font-size:12px;color:#555}
img.px{width:256px;image-rendering:pixelated;image-rendering:crisp-edges;border:1px solid #ccc;background:#888}
img.legend{width:256px;height:12px;image-rendering:pixelated;display:block}
.scale{width:256px;position:relative;height:1.2em;font-size:11px;color:#555}
.scale span{position:absolute;transform:translateX(-50%)}
.sw{display:inline-block;width:0.9em;height:0.9em;border:1px solid #999;vertical-align:middle;margin:0 3px}
pre{background:#f3f3f3;padding:0.6em;overflow:auto;max-height:24em}
.mark{position:relative;display:inline-block;line-height:0}
.worst{position:absolute;box-sizing:border-box;outline:2px solid #ff00ff;outline-offset:1px;pointer-events:none}
.worst::after{content:'';position:absolute;left:50%;top:50%;width:18px;height:18px;margin:-9px 0 0 -9px;border:2px solid #ff00ff;border-radius:50%;box-shadow:0 0 0 1px #fff}
#failures:target .ok{display:none}
table.cat td.n{min-width:2.5em}
code{background:#f3f3f3;padding:1px 4px}
)";

// The filter, the flicker view and the load check (data-loaded: how many images decoded, or
// "missing:N" when some did not), which the report test reads back through --dump-dom.
constexpr const char* kScript = R"(
function applyFilter(){var v=document.getElementById('filter').value;
 document.querySelectorAll('[data-verdict]').forEach(function(e){
  e.style.display=(v==='all'||e.dataset.verdict===v)?'':'none';});}
document.getElementById('filter').addEventListener('change',applyFilter);
setInterval(function(){if(!document.getElementById('flicker').checked)return;
 document.querySelectorAll('img.flick').forEach(function(i){
  var gl=i.dataset.showing!=='gl';i.dataset.showing=gl?'gl':'ref';
  i.src=gl?i.dataset.gl:i.dataset.ref;
  i.closest('figure').querySelector('figcaption').textContent=gl?'flicker: GL':'flicker: reference';});},600);
function zoom(){var z=+document.getElementById('zoom').value;
 document.querySelectorAll('img.px').forEach(function(i){i.style.width=z?(i.naturalWidth*z)+'px':'';});}
document.getElementById('zoom').addEventListener('change',zoom);
function exposure(){var ev=+document.getElementById('exposure').value;
 document.getElementById('ev').textContent=(ev>0?'+':'')+ev;
 document.querySelectorAll('img.exposable').forEach(function(i){i.style.filter=ev?'brightness('+Math.pow(2,ev)+')':'';});}
document.getElementById('exposure').addEventListener('input',exposure);
// Where each worst-pixel marker lands on its image, in the image's pixels (window coordinates,
// y up), after layout: data-found, which the report test compares with the marker's data-x/y.
function locate(){document.querySelectorAll('.worst').forEach(function(m){
 var i=m.parentNode.querySelector('img'),r=i.getBoundingClientRect(),b=m.getBoundingClientRect();
 if(!r.width||!i.naturalWidth)return;
 var col=Math.floor((b.left+b.width/2-r.left)/r.width*i.naturalWidth),row=Math.floor((b.top+b.height/2-r.top)/r.height*i.naturalHeight);
 m.dataset.found=col+','+(i.naturalHeight-1-row);});}
window.addEventListener('load',locate);
window.addEventListener('load',function(){var imgs=document.images,bad=0;
 for(var k=0;k<imgs.length;++k)if(!(imgs[k].complete&&imgs[k].naturalWidth>0))++bad;
 document.body.setAttribute('data-loaded',bad?('missing:'+bad):String(imgs.length));});
)";

// The worst pixel's marker over an image of the entry: a box the size of one of its pixels (in
// percent, so it follows the zoom) with a ring around it. PNG rows run top-down, y runs up.
std::string marker(const ReportEntry& e) {
    const CompareResult& r = e.result;
    if (r.verdict != Verdict::fail || !r.worst || r.refWidth <= 0 || r.refHeight <= 0) return "";
    const double w = 100.0 / r.refWidth, h = 100.0 / r.refHeight;
    return fmt::format("<span class=worst data-x={} data-y={} title=\"worst pixel ({}, {})\" "
                       "style=\"left:{:.4f}%;top:{:.4f}%;width:{:.4f}%;height:{:.4f}%\"></span>",
                       r.worst->x, r.worst->y, r.worst->x, r.worst->y, w * r.worst->x, h * (r.refHeight - 1 - r.worst->y), w, h);
}

// `mark`: marker() or empty; `extra`: more classes of the image.
std::string figure(const std::string& src, const std::string& caption, const std::string& mark = "",
                   const std::string& extra = "") {
    return fmt::format("<figure><span class=mark><img class=\"px{}\" src=\"{}\" alt=\"{}\">{}</span><figcaption>{}</figcaption></figure>",
                       extra.empty() ? "" : " " + extra, escapeMarkup(src), escapeMarkup(caption), mark, escapeMarkup(caption));
}

std::string section(const ReportEntry& e) {
    const CompareResult& r = e.result;
    std::string s = fmt::format(
        "<section id=\"{}\" class=\"{}{}\" data-verdict={}>\n<h2>{} <small>[{} {}]</small> <span class=\"v\">{}</span></h2>\n",
        escapeMarkup(reportAnchor(e)), verdictClass(e.outcome), isSuccess(e.outcome) ? " ok" : "", verdictClass(e.outcome),
        escapeMarkup(e.sceneKey), escapeMarkup(e.backend), escapeMarkup(e.framebuffer), toString(e.outcome));
    if (!e.description.empty()) s += fmt::format("<p>{}</p>\n", escapeMarkup(e.description));
    if (e.outcome == Outcome::skip) {
        s += "<p>not run: skipped by its expectation</p>\n";
    } else if (!e.error.empty()) {
        const bool lost = e.outcome == Outcome::crash || e.outcome == Outcome::timeout;
        s += fmt::format("<p>{}: <code>{}</code></p>\n", lost ? "worker process lost" : "backend error", escapeMarkup(e.error));
    } else {
        s += fmt::format("<p>max error {:.4g} (τ {:.4g}); pixels: interior {}, ambiguous {}, background {}; failing: interior {}, ambiguous {}, background {}</p>\n",
                         r.maxError, r.tolerance, r.pixels.interior, r.pixels.ambiguous, r.pixels.background,
                         r.failing.interior, r.failing.ambiguous, r.failing.background);
        if (r.verdict == Verdict::sizeMismatch)
            s += fmt::format("<p>size mismatch: reference {}×{}, GL {}×{}</p>\n", r.refWidth, r.refHeight, r.glWidth, r.glHeight);
        if (r.worst)
            s += fmt::format(
                "<p>{} pixel ({}, {}) [window coordinates, y up], {}: ref {} gl {} allowed [{} .. {}]</p>\n",
                r.verdict == Verdict::fail ? "worst" : "largest error at", r.worst->x, r.worst->y,
                toString(r.worst->coverage), formatColor(r.worst->ref), formatColor(r.worst->gl),
                formatColor(r.worst->allowedLow), formatColor(r.worst->allowedHigh));
    }
    if (e.golden.side != MovedSide::notJudged)
        s += fmt::format("<p><b>which side moved:</b> {} — {}</p>\n", toString(e.golden.side), escapeMarkup(e.golden.detail));
    if (!e.deviationPolicy.empty())
        s += fmt::format("<p>expectation (policy {}): {} [{}]</p>\n", escapeMarkup(e.deviationPolicy), escapeMarkup(e.deviationReason), escapeMarkup(e.deviationSource));
    else if (!e.expectationKind.empty())
        s += fmt::format("<p>expectation ([[{}]] at {}): {}</p>\n", escapeMarkup(e.expectationKind), escapeMarkup(e.expectationWhere),
                         escapeMarkup(e.deviationReason));
    s += "<div>";
    const ReportImages& im = e.images;
    const std::string mark = marker(e);
    // Exposure applies to the colour images of float framebuffers (their PNGs' 8-bit values).
    const std::string exposable = e.framebuffer == "float" ? "exposable" : "";
    if (!im.reference.empty()) s += figure(im.reference, "reference", mark, exposable);
    if (!im.gl.empty()) s += figure(im.gl, "GL", mark, exposable);
    if (!im.difference.empty()) {
        s += fmt::format("<figure><span class=mark><img class=px src=\"{}\" alt=\"difference\">{}</span><img class=legend src=\"legend.png\" alt=\"heat map scale\">"
                         "<div class=scale><span style=\"left:0%\">τ/1000</span><span style=\"left:{:.0f}%\">τ = {:.3g}</span><span style=\"left:100%\">100τ</span></div>"
                         "<figcaption>|GL − reference|, max over channels, log scale: brighter is further out</figcaption></figure>",
                         escapeMarkup(im.difference), mark, 100 * kHeatmapToleranceMark, r.tolerance);
    }
    if (!im.reference.empty() && !im.gl.empty())
        s += fmt::format("<figure><span class=mark><img class=\"px flick{2}\" src=\"{0}\" data-ref=\"{0}\" data-gl=\"{1}\" alt=\"flicker\">{3}</span><figcaption>flicker: reference</figcaption></figure>",
                         escapeMarkup(im.reference), escapeMarkup(im.gl), exposable.empty() ? "" : " " + exposable, mark);
    if (!im.mask.empty())
        s += fmt::format("<figure><img class=px src=\"{}\" alt=\"coverage\"><figcaption>coverage: {}background {}interior {}ambiguous</figcaption></figure>",
                         escapeMarkup(im.mask), swatch(kMaskBackground), swatch(kMaskInterior), swatch(kMaskAmbiguous));
    s += "</div>\n";
    s += fmt::format("<p>tolerance: τ = {:.4g} ({} framebuffer): {}</p>\n", e.tolerance.abs, escapeMarkup(e.framebuffer), escapeMarkup(e.tolerance.reason));
    s += fmt::format("<p>reference policy: <code>{}</code>; GL_RENDERER <code>{}</code>, GL_VERSION <code>{}</code>, GL_SUBPIXEL_BITS {}; reference {:.1f} ms, GL {:.1f} ms</p>\n",
                     escapeMarkup(e.policy), escapeMarkup(e.renderer), escapeMarkup(e.glVersion), e.subpixelBits, e.referenceMs, e.glMs);
    s += fmt::format("<p>reproduce: <code>{}</code></p>\n", escapeMarkup(e.command));
    s += fmt::format("<details><summary>{}</summary><pre>{}</pre></details>\n</section>\n", escapeMarkup(e.scenePath), escapeMarkup(e.sceneText));
    return s;
}

}  // namespace

std::string reportAnchor(const ReportEntry& e) {
    std::string a = e.sceneKey + "." + e.backend + "." + e.framebuffer;
    std::replace(a.begin(), a.end(), '/', '.');
    return a;
}

ReportEntry makeReportEntry(const SceneDesc& scene, const std::string& backend, const SceneCheck& c) {
    ReportEntry e;
    e.scenePath = scene.path;
    e.sceneKey = sceneKey(scene.path);
    e.description = scene.description;
    e.sceneText = readText(scene.path);
    e.backend = backend;
    e.framebuffer = framebufferName(scene.framebuffer);
    e.outcome = c.outcome;
    e.result = c.result;
    e.tolerance = c.tolerance;
    e.policy = c.policy.name;
    e.deviationResult = c.deviationResult;
    if (c.expectation) {
        e.expectationKind = toString(c.expectation->kind);
        e.expectationWhere = c.expectation->where;
        e.deviationPolicy = c.expectation->policy;
        e.deviationReason = c.expectation->reason;
        e.deviationSource = c.expectation->source;
    }
    e.error = c.error;
    e.renderer = c.gl.renderer;
    e.glVersion = c.gl.version;
    e.subpixelBits = c.gl.subpixelBits;
    e.referenceMs = c.referenceMs;
    e.glMs = c.glMs;
    e.command =
        fmt::format("glint check {} --backend {} --framebuffer {}", shellQuote(scene.path), backend, e.framebuffer);
    return e;
}

Image coverageMask(const RefImage& ref) {
    Image m{ref.color.width, ref.color.height, std::vector<glm::vec4>(ref.color.pixels.size(), kMaskBackground)};
    for (std::size_t i = 0; i < m.pixels.size() && i < ref.coverage.size(); ++i) {
        if (ref.coverage[i] == Coverage::interior) m.pixels[i] = kMaskInterior;
        if (ref.coverage[i] == Coverage::ambiguous) m.pixels[i] = kMaskAmbiguous;
    }
    return m;
}

void writeReportImages(const fs::path& dir, const SceneCheck& check, ReportEntry& entry) {
    if (check.outcome == Outcome::skip || !check.error.empty()) return;  // nothing rendered on both sides
    const fs::path images = dir / "images";
    fs::create_directories(images);
    std::string stem = reportAnchor(entry);
    const auto write = [&](const Image& img, const std::string& suffix) {
        const std::string name = "images/" + stem + suffix;
        writeImage(img, (dir / name).string());
        return name;
    };
    entry.images.reference = write(check.reference.color, ".ref.png");
    entry.images.gl = write(check.gl.color, ".gl.png");
    entry.images.mask = write(coverageMask(check.reference), ".mask.png");
    if (check.reference.color.width == check.gl.color.width && check.reference.color.height == check.gl.color.height)
        entry.images.difference = write(heatmap(check.reference.color, check.gl.color, check.tolerance.abs), ".diff.png");
}

std::string reportJson(const Report& report) {
    JsonWriter w;
    w.beginObject();
    w.key("schema").value(kReportSchemaVersion);
    w.key("glint_version").value(report.glintVersion);
    w.key("gl_stack").value(report.glStack);
    w.key("invocation").value(report.invocation);
    w.key("started").value(report.started);
    w.key("total_ms").value(report.totalMs);
    std::map<std::string, int> counts;
    for (const ReportEntry& e : report.entries) ++counts[toString(e.outcome)];
    w.key("counts").beginObject();
    for (const auto& [k, n] : counts) w.key(k).value(n);
    w.endObject();
    w.key("scenes").beginArray();
    for (const ReportEntry& e : report.entries) {
        w.beginObject();
        w.key("scene").value(e.sceneKey);
        w.key("path").value(e.scenePath);
        w.key("description").value(e.description);
        w.key("backend").value(e.backend);
        w.key("framebuffer").value(e.framebuffer);
        w.key("outcome").value(toString(e.outcome));
        w.key("success").value(isSuccess(e.outcome));
        w.key("policy").value(e.policy);
        w.key("tolerance").beginObject();
        w.key("abs").value(double(e.tolerance.abs));
        w.key("reason").value(e.tolerance.reason);
        w.endObject();
        w.key("result");
        if (e.outcome == Outcome::skip || !e.error.empty()) w.null();
        else jsonResult(w, e.result);
        w.key("deviation");
        if (e.expectationKind.empty()) {
            w.null();
        } else {
            w.beginObject();
            w.key("kind").value(e.expectationKind);
            w.key("where").value(e.expectationWhere);
            w.key("policy").value(e.deviationPolicy);
            w.key("reason").value(e.deviationReason);
            w.key("source").value(e.deviationSource);
            w.key("result");
            if (e.deviationResult) jsonResult(w, *e.deviationResult);
            else w.null();
            w.endObject();
        }
        w.key("error").value(e.error);
        w.key("gl").beginObject();
        w.key("renderer").value(e.renderer);
        w.key("version").value(e.glVersion);
        w.key("subpixel_bits").value(e.subpixelBits);
        w.endObject();
        w.key("reference_ms").value(e.referenceMs);
        w.key("gl_ms").value(e.glMs);
        w.key("command").value(e.command);
        w.key("golden").beginObject();
        w.key("side").value(toString(e.golden.side));
        w.key("detail").value(e.golden.detail);
        if (e.golden.side == MovedSide::reference || e.golden.side == MovedSide::gl) {
            w.key("max_error").value(e.golden.diff.maxError);
            w.key("max_ulps").value(static_cast<long long>(e.golden.diff.maxUlps));
        }
        w.endObject();
        w.key("images").beginObject();
        w.key("reference").value(e.images.reference);
        w.key("gl").value(e.images.gl);
        w.key("difference").value(e.images.difference);
        w.key("mask").value(e.images.mask);
        w.endObject();
        w.key("scene_text").value(e.sceneText);
        w.endObject();
    }
    w.endArray();
    w.endObject();
    return w.str() + "\n";
}

std::string reportHtml(const Report& report) {
    constexpr std::array kVerdicts{"fail", "crash", "timeout", "error", "xpass", "flake", "xfail", "skip", "pass"};
    // Failures first, then the rest, each in the run's order.
    std::vector<const ReportEntry*> ordered;
    for (const bool failures : {true, false})
        for (const ReportEntry& e : report.entries)
            if (isSuccess(e.outcome) != failures) ordered.push_back(&e);
    std::map<std::string, int> counts;
    std::map<std::string, std::map<std::string, int>> byCategory;  // category → verdict class → count
    for (const ReportEntry& e : report.entries) {
        ++counts[verdictClass(e.outcome)];
        ++byCategory[e.sceneKey.substr(0, e.sceneKey.find('/'))][verdictClass(e.outcome)];
    }
    std::string s = fmt::format("<!DOCTYPE html>\n<html lang=en><head><meta charset=utf-8><title>glint check{}</title>\n<style>",
                                report.partial ? " (partial)" : "");
    s += kStyle;
    s += fmt::format("</style></head>\n<body data-loaded=pending{}>\n<h1>glint check{}</h1>\n",
                     report.partial ? " data-partial" : "", report.partial ? " (partial)" : "");
    if (report.partial)
        s += fmt::format("<p class=partial id=partial>Partial report: {} of {} checks done. The run had not finished when "
                         "this page was written: it is still going, or it was stopped. A finished run replaces the "
                         "report directory with its complete report.</p>\n",
                         report.checksDone, report.checksPlanned);
    s += fmt::format("<p>glint {} · {} · {} · {} scenes in {:.1f} s</p>\n<p><code>{}</code></p>\n", escapeMarkup(report.glintVersion),
                     escapeMarkup(report.glStack), escapeMarkup(report.started), report.entries.size(), report.totalMs / 1000.0,
                     escapeMarkup(report.invocation));
    s += "<p>";
    for (const char* v : kVerdicts)
        if (counts.count(v)) s += fmt::format("<span class=\"v {}\">{} {}</span> &nbsp; ", v, counts[v], v);
    s += "</p>\n";
    // The summary by category: a column per verdict the run has.
    s += "<table class=cat><thead><tr><th>category</th>";
    for (const char* v : kVerdicts)
        if (counts.count(v)) s += fmt::format("<th class=\"v {0}\">{0}</th>", v);
    s += "</tr></thead><tbody>\n";
    for (const auto& [category, n] : byCategory) {
        s += fmt::format("<tr><td>{}</td>", escapeMarkup(category));
        for (const char* v : kVerdicts)
            if (counts.count(v)) s += n.count(v) ? fmt::format("<td class=n>{}</td>", n.at(v)) : std::string("<td class=n></td>");
        s += "</tr>\n";
    }
    s += "</tbody></table>\n";
    s += fmt::format("<p>show: <a href=\"#failures\">failures only</a> ({}) · <a href=\"#\">all</a> &nbsp; "
                     "<label>verdict <select id=filter><option value=all>all</option>",
                     std::count_if(report.entries.begin(), report.entries.end(), [](const ReportEntry& e) { return !isSuccess(e.outcome); }));
    for (const char* v : kVerdicts) s += fmt::format("<option value={0}>{0}</option>", v);
    s += "</select></label> &nbsp; <label><input type=checkbox id=flicker checked> flicker reference/GL</label>"
         " &nbsp; <label>zoom <select id=zoom><option value=0>fit</option><option value=1>×1</option>"
         "<option value=4>×4</option><option value=8>×8</option></select></label>"
         " &nbsp; <label>exposure of float images <input type=range id=exposure min=-4 max=8 step=0.5 value=0>"
         " <output id=ev>0</output> stops</label></p>\n";
    s += "<div id=failures>\n";
    s += "<table><thead><tr><th>scene</th><th>backend</th><th>framebuffer</th><th>verdict</th><th>max error</th><th>τ</th>"
         "<th>ambiguous</th><th>ref ms</th><th>GL ms</th><th>golden</th></tr></thead><tbody>\n";
    for (const ReportEntry* e : ordered) {
        s += fmt::format(
            "<tr class=\"{0}{12}\" data-verdict={0}><td><a href=\"#{1}\">{2}</a></td><td>{3}</td><td>{4}</td><td class=v>{5}</td>"
            "<td class=n>{6:.3g}</td><td class=n>{7:.3g}</td><td class=n>{8}</td><td class=n>{9:.1f}</td><td class=n>{10:.1f}</td><td>{11}</td></tr>\n",
            verdictClass(e->outcome), escapeMarkup(reportAnchor(*e)), escapeMarkup(e->sceneKey), escapeMarkup(e->backend),
            escapeMarkup(e->framebuffer), toString(e->outcome), e->result.maxError, e->tolerance.abs, e->result.pixels.ambiguous,
            e->referenceMs, e->glMs, e->golden.side == MovedSide::notJudged ? "" : toString(e->golden.side),
            isSuccess(e->outcome) ? " ok" : "");
    }
    s += "</tbody></table>\n";
    for (const ReportEntry* e : ordered) s += section(*e);
    s += "</div>\n<script>";
    s += kScript;
    s += "</script>\n</body></html>\n";
    return s;
}

void writeHtmlReport(const fs::path& dir, const Report& report) {
    fs::create_directories(dir);
    // Once per report directory: the page is rewritten after each scene, the legend never changes.
    if (std::error_code ec; !fs::exists(dir / "legend.png", ec)) writeImage(legendStrip(), (dir / "legend.png").string());
    writeFileAtomically(dir / "index.html", reportHtml(report));
}

void writeJsonReport(const fs::path& file, const Report& report) {
    if (file.has_parent_path()) fs::create_directories(file.parent_path());
    writeFileAtomically(file, reportJson(report));
}

}  // namespace glint::suite
