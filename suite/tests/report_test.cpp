// Reports: the HTML and JSON writers on a hand-made entry ([unit]), and the whole path in a real
// browser ([report], hidden from the unit run; ctest label `report`): glint check --report on three
// scenes, one of them failing through --perturb-gl (a +2/255 red tint of its GL image), opened in
// headless Chromium, which must load every image and take a screenshot.
#include "glint/suite/report.h"

#include "glint/suite/image_diff.h"

#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
namespace gs = glint::suite;

namespace {

struct Run {
    int status = -1;
    std::string output;
};

Run run(const std::string& command) {
    Run r;
    std::FILE* p = popen((command + " 2>&1").c_str(), "r");
    REQUIRE(p);
    std::array<char, 4096> buf{};
    std::size_t n = 0;
    while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
    const int st = pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return r;
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::size_t count(const std::string& s, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t i = s.find(what); i != std::string::npos; i = s.find(what, i + 1)) ++n;
    return n;
}

gs::ReportEntry handMadeEntry() {
    gs::ReportEntry e;
    e.scenePath = "scenes/x/y.toml";
    e.sceneKey = "x/y";
    e.description = "a <script>x</script> & \"c\"";
    e.sceneText = "description = \"a <b>\"\n";
    e.backend = "osmesa";
    e.framebuffer = "float";
    e.outcome = gs::Outcome::fail;
    e.result.verdict = gs::Verdict::fail;
    e.result.maxError = 0.5f;
    e.result.tolerance = 1e-4f;
    e.result.pixels.ambiguous = 3;
    e.tolerance.abs = 1e-4f;
    e.tolerance.reason = "because\nof \"this\"";
    e.command = "glint check scenes/x/y.toml --backend osmesa --framebuffer float";
    e.golden.side = gs::MovedSide::gl;
    return e;
}

}  // namespace

TEST_CASE("suite.report.html_escapes_scene_text_and_links_each_scene", "[unit]") {
    gs::Report r;
    r.entries.push_back(handMadeEntry());
    const std::string h = gs::reportHtml(r);
    CHECK(h.find("<script>x") == std::string::npos);  // only ever as text
    CHECK(h.find("a &lt;script&gt;x&lt;/script&gt; &amp; &quot;c&quot;") != std::string::npos);
    CHECK(h.find("description = &quot;a &lt;b&gt;&quot;") != std::string::npos);
    CHECK(h.find("href=\"#x.y.osmesa.float\"") != std::string::npos);
    CHECK(h.find("id=\"x.y.osmesa.float\"") != std::string::npos);
    CHECK(h.find("GL moved") != std::string::npos);
    CHECK(h.find("http") == std::string::npos);  // nothing from the network
}

TEST_CASE("suite.report.json_escapes_and_carries_the_verdict", "[unit]") {
    gs::Report r;
    r.entries.push_back(handMadeEntry());
    const std::string j = gs::reportJson(r);
    CHECK(j.find("\"schema\": 1") != std::string::npos);
    CHECK(j.find("\"outcome\": \"FAIL\"") != std::string::npos);
    CHECK(j.find("\"success\": false") != std::string::npos);
    CHECK(j.find("\"reason\": \"because\\nof \\\"this\\\"\"") != std::string::npos);
    CHECK(j.find("\"side\": \"GL moved\"") != std::string::npos);
    CHECK(j.find("\"ambiguous\": 3") != std::string::npos);
}

// The entry carries the check's verdict and evidence, the scene's identity and text, and a command
// that reruns this one check as it ran (the framebuffer as checked, not as written).
TEST_CASE("suite.report.entry_is_built_from_the_check", "[unit]") {
    const fs::path dir = fs::temp_directory_path() / fmt::format("glint-report-entry-{}", getpid());
    fs::remove_all(dir);
    fs::create_directories(dir / "scenes" / "x");
    const fs::path file = dir / "scenes" / "x" / "y z.toml";
    const std::string text = "description = \"two words\"\n";
    std::ofstream(file, std::ios::binary) << text;

    glint::SceneDesc scene;
    scene.path = file.string();
    scene.description = "two words";
    scene.framebuffer = glint::FramebufferFormat::rgba8;
    gs::Expectation deviation;
    deviation.scene = "x/y z.toml";
    deviation.policy = "mesa-llvmpipe";
    deviation.reason = "a recorded reason";
    deviation.source = "mesa: a/b.c";
    deviation.where = "llvmpipe.toml:3";
    gs::SceneCheck c;
    c.outcome = gs::Outcome::xfailVerified;
    c.policy.name = "conformant-llvmpipe";
    c.tolerance.abs = 0.25f;
    c.tolerance.reason = "the reason";
    c.result.verdict = gs::Verdict::fail;
    c.result.maxError = 0.5f;
    c.deviationResult = gs::CompareResult{};
    c.expectation = &deviation;
    c.gl.renderer = "llvmpipe (LLVM 15.0.6, 256 bits)";
    c.gl.version = "2.1 Mesa";
    c.gl.subpixelBits = 8;
    c.referenceMs = 1.5;
    c.glMs = 2.5;

    const gs::ReportEntry e = gs::makeReportEntry(scene, "osmesa", c);
    CHECK(e.scenePath == file.string());
    CHECK(e.sceneKey == "x/y z");
    CHECK(e.description == "two words");
    CHECK(e.sceneText == text);
    CHECK(e.backend == "osmesa");
    CHECK(e.framebuffer == "rgba8");
    CHECK(e.outcome == gs::Outcome::xfailVerified);
    CHECK(e.result.maxError == 0.5f);
    CHECK(e.tolerance.reason == "the reason");
    CHECK(e.policy == "conformant-llvmpipe");
    CHECK(e.deviationResult.has_value());
    CHECK(e.deviationPolicy == "mesa-llvmpipe");
    CHECK(e.deviationReason == "a recorded reason");
    CHECK(e.deviationSource == "mesa: a/b.c");
    CHECK(e.expectationKind == "deviation");
    CHECK(e.expectationWhere == "llvmpipe.toml:3");
    CHECK(e.renderer == c.gl.renderer);
    CHECK(e.glVersion == "2.1 Mesa");
    CHECK(e.subpixelBits == 8);
    CHECK(e.referenceMs == 1.5);
    CHECK(e.glMs == 2.5);
    CHECK(e.command == "glint check '" + file.string() + "' --backend osmesa --framebuffer rgba8");
    CHECK(e.golden.side == gs::MovedSide::notJudged);
    CHECK(gs::reportAnchor(e) == "x.y z.osmesa.rgba8");
    fs::remove_all(dir);
}

// JUnit: each outcome as CI reads it, grouped by category, with the FAIL line as the message.
TEST_CASE("suite.report.junit_has_a_suite_per_category_and_an_element_per_outcome", "[unit]") {
    gs::Report r;
    gs::ReportEntry fail = handMadeEntry();  // x/y, FAIL, golden "GL moved"
    fail.result.worst = gs::WorstPixel{};
    fail.result.worst->x = 7;
    fail.result.worst->y = 9;
    gs::ReportEntry pass = handMadeEntry();
    pass.sceneKey = "x/z";
    pass.outcome = gs::Outcome::pass;
    gs::ReportEntry skip = handMadeEntry();
    skip.sceneKey = "spot/s";
    skip.outcome = gs::Outcome::skip;
    skip.expectationKind = "skip";
    skip.expectationWhere = "e.toml:4";
    skip.deviationReason = "too slow";
    gs::ReportEntry xfail = skip;
    xfail.sceneKey = "spot/k";
    xfail.outcome = gs::Outcome::xfail;
    xfail.expectationKind = "fail";
    xfail.deviationReason = "known <bug>";
    gs::ReportEntry error = handMadeEntry();
    error.sceneKey = "spot/e";
    error.outcome = gs::Outcome::backendError;
    error.error = "GL error GL_INVALID_ENUM";
    r.entries = {fail, pass, skip, xfail, error};
    const std::string j = gs::reportJunit(r);
    INFO(j);
    CHECK(
        j.rfind(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"glint check\" tests=\"5\" failures=\"1\" errors=\"1\" skipped=\"1\"",
            0) == 0);
    CHECK(j.find("<testsuite name=\"x\" tests=\"2\" failures=\"1\" errors=\"0\" skipped=\"0\"") != std::string::npos);
    CHECK(j.find("<testsuite name=\"spot\" tests=\"3\" failures=\"0\" errors=\"1\" skipped=\"1\"") !=
          std::string::npos);
    CHECK(j.find("<testcase classname=\"glint.osmesa.float.x\" name=\"y\" file=\"scenes/x/y.toml\"") !=
          std::string::npos);
    CHECK(
        j.find(
            "<failure type=\"FAIL\" message=\"FAIL: 0 interior (0 failing), 3 ambiguous (0 failing), 0 background (0 failing); worst pixel (7, 9)") !=
        std::string::npos);
    CHECK(j.find("τ = 0.0001: ; which side moved: GL moved") != std::string::npos);
    CHECK(j.find("name=\"z\" file=\"scenes/x/y.toml\" time=\"0.000\"/>") != std::string::npos);  // a pass is empty
    CHECK(j.find("<skipped message=\"expectation ([[skip]] at e.toml:4): too slow\"/>") != std::string::npos);
    CHECK(j.find("<system-out>XFAIL: expectation ([[fail]] at e.toml:4): known &lt;bug&gt;") != std::string::npos);
    CHECK(j.find("<error type=\"BACKEND-ERROR\" message=\"GL error GL_INVALID_ENUM\"/>") != std::string::npos);
    CHECK(j.find("<script>") == std::string::npos);
}

// The heat map reads the right way: brightness (Rec. 709 luma) rises with the error over the
// whole scale, and the far end (≥ 100 τ) is the brightest colour, not the darkest (turbo's
// dark red, which made a failure look like the least different area).
TEST_CASE("suite.report.heatmap_brightness_rises_with_the_error", "[unit]") {
    const double tau = 1e-3;
    constexpr int kSteps = 41;
    glint::Image a{kSteps, 1, std::vector<glm::vec4>(kSteps, glm::vec4(0.25f, 0.25f, 0.25f, 1.0f))}, b = a;
    for (int i = 0; i < kSteps; ++i)  // τ/1000 · 10^(5.5 i / 40): from below the scale to past its end
        b.at(i, 0).r += float(tau * 1e-3 * std::pow(10.0, 5.5 * i / (kSteps - 1)));
    const glint::Image h = gs::heatmap(a, b, tau);
    const auto luma = [](const glm::vec4& c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; };
    for (int i = 1; i < kSteps; ++i) {
        CAPTURE(i, luma(h.at(i - 1, 0)), luma(h.at(i, 0)));
        CHECK(luma(h.at(i, 0)) >= luma(h.at(i - 1, 0)) - 1e-6);
    }
    CHECK(luma(h.at(kSteps - 1, 0)) > 0.8);  // the worst is nearly white
    CHECK(luma(h.at(kSteps - 1, 0)) > luma(h.at(kSteps / 2, 0)) + 0.3);
}

// Failures first, whatever the run's order; each failure's images carry the worst-pixel marker at
// its pixel (the box's left and top in percent of a 4 x 2 image); a scene file name with a quote
// or an angle bracket stays inside its attribute.
TEST_CASE("suite.report.html_puts_failures_first_and_marks_the_worst_pixel", "[unit]") {
    gs::ReportEntry pass = handMadeEntry();
    pass.sceneKey = "a/\"q\"<b>";
    pass.outcome = gs::Outcome::pass;
    pass.result.verdict = gs::Verdict::pass;
    gs::ReportEntry fail = handMadeEntry();
    fail.sceneKey = "z/late";
    fail.result.refWidth = 4;
    fail.result.refHeight = 2;
    fail.result.worst = gs::WorstPixel{};
    fail.result.worst->x = 3;
    fail.result.worst->y = 1;  // the top row: PNG row 0
    fail.images.reference = "images/z.late.ref.png";
    fail.images.gl = "images/z.late.gl.png";
    gs::Report r;
    r.entries = {pass, fail};
    const std::string h = gs::reportHtml(r);
    INFO(h);
    const std::size_t failing = h.find("<section id=\"z.late.osmesa.float\" class=\"fail\"");
    const std::size_t passing = h.find("<section id=\"a.&quot;q&quot;&lt;b&gt;.osmesa.float\" class=\"pass ok\"");
    REQUIRE(failing != std::string::npos);
    REQUIRE(passing != std::string::npos);
    CHECK(failing < passing);
    CHECK(h.find("href=\"#a.&quot;q&quot;&lt;b&gt;.osmesa.float\"") != std::string::npos);
    CHECK(h.find("\"q\"") == std::string::npos);  // the raw name, nowhere
    CHECK(h.find("\"q\"<b>") == std::string::npos);
    // Table rows in the same order.
    CHECK(h.find("<a href=\"#z.late.osmesa.float\">") < h.find("<a href=\"#a.&quot;q"));
    const std::string mark = "<span class=worst data-x=3 data-y=1 title=\"worst pixel (3, 1)\" "
                             "style=\"left:75.0000%;top:0.0000%;width:25.0000%;height:50.0000%\"></span>";
    CHECK(count(h, mark) == 3);  // reference, GL, flicker (no difference image here)
    CHECK(h.find("<a href=\"#failures\">failures only</a> (1)") != std::string::npos);
    CHECK(h.find("<div id=failures>") != std::string::npos);
    // The summary by category: a row per category with its counts.
    CHECK(h.find("<tr><td>a</td><td class=n></td><td class=n>1</td></tr>") != std::string::npos);
    CHECK(h.find("<tr><td>z</td><td class=n>1</td><td class=n></td></tr>") != std::string::npos);
}

TEST_CASE("suite.report.coverage_mask_uses_three_colours", "[unit]") {
    glint::RefImage ref;
    ref.color = glint::Image{3, 1, std::vector<glm::vec4>(3, glm::vec4(0.5f))};
    ref.coverage = {glint::Coverage::background, glint::Coverage::interior, glint::Coverage::ambiguous};
    const glint::Image m = gs::coverageMask(ref);
    CHECK(m.at(0, 0) == gs::kMaskBackground);
    CHECK(m.at(1, 0) == gs::kMaskInterior);
    CHECK(m.at(2, 0) == gs::kMaskAmbiguous);
}

TEST_CASE("report.html.chromium_loads_every_image_of_a_failing_run", "[.][report]") {
    const char* cli = std::getenv("GLINT_CLI");
    REQUIRE(cli != nullptr);  // set by the ctest entry (golden/CMakeLists.txt)
    const std::string chromium = "/usr/bin/chromium";
    INFO("headless Chromium is required: apt-get install chromium (tools/run test installs it)");
    REQUIRE(fs::exists(chromium));

    const fs::path dir = fs::temp_directory_path() / "glint-report-test";
    fs::remove_all(dir);
    const std::string scenes = std::string(GLINT_SOURCE_DIR) + "/scenes";
    const Run check = run(fmt::format("{1} check {0}/lighting/diffuse.toml {0}/spot/cutoff_90.toml {0}/shading/flat_quads_last.toml "
                                      "--report {2} --json {2}/report.json --perturb-gl lighting/diffuse",
                                      scenes, cli, dir.string()));
    INFO(check.output);
    CHECK(check.status == 1);  // the perturbed scene fails the run
    // The failure line names the report page (with the scene's anchor) and the worst pixel.
    CHECK(std::regex_search(check.output, std::regex("FAIL .*lighting/diffuse\\.toml.*worst \\([0-9]+, [0-9]+\\)  report " +
                                                     (dir / "index.html").string() + "#lighting\\.diffuse\\.osmesa\\.float")));
    CHECK(check.output.find("which side moved: GL moved") != std::string::npos);
    CHECK(count(check.output, "PASS ") + count(check.output, "XFAIL-verified ") == 2);

    const std::string json = slurp(dir / "report.json");
    CHECK(count(json, "\"outcome\": \"FAIL\"") == 1);
    CHECK(json.find("\"side\": \"GL moved\"") != std::string::npos);

    const std::string index = slurp(dir / "index.html");
    const std::size_t images = count(index, "<img ");
    CHECK(images == 3 * 6);  // per scene: reference, GL, difference, legend, flicker, mask
    // The failure comes first although it is the run's first scene only by chance: the passing
    // scenes' sections follow it.
    const std::size_t failing = index.find("<section id=\"lighting.diffuse.osmesa.float\" class=\"fail\"");
    REQUIRE(failing != std::string::npos);
    CHECK(failing < index.find("<section id=\"spot.cutoff_90"));
    CHECK(failing < index.find("<section id=\"shading.flat_quads_last"));
    // The worst pixel as the JSON report has it.
    std::smatch worst;
    REQUIRE(std::regex_search(json, worst, std::regex("\"worst\": \\{\\s*\"x\": ([0-9]+),\\s*\"y\": ([0-9]+)")));
    const std::string worstXY = worst[1].str() + "," + worst[2].str();

    const std::string flags = fmt::format("--headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
                                          "--disable-background-networking --disable-component-update --disable-sync "
                                          "--virtual-time-budget=5000 --user-data-dir={}", (dir / "profile").string());
    const std::string url = "file://" + (dir / "index.html").string();
    const Run dom = run(fmt::format("timeout 120 {} {} --dump-dom {}", chromium, flags, url));
    const std::smatch m = [&] {
        std::smatch s;
        std::regex_search(dom.output, s, std::regex("<body[^>]*data-loaded=\"([^\"]*)\""));
        return s;
    }();
    INFO(dom.output.substr(0, 2000));
    REQUIRE(dom.status == 0);
    REQUIRE(m.size() == 2);
    CHECK(m[1].str() == std::to_string(images));  // every <img> decoded (naturalWidth > 0)
    // After layout, each marker sits on its pixel of its image (data-found, measured by the page
    // from the laid-out boxes, equals data-x, data-y). The first four are the FAIL's (reference,
    // GL, difference, flicker: failures come first) at the JSON's first "worst", the failing
    // scene's; the XFAIL-verified cutoff_90, which fails under the spec policy, has its own four.
    std::vector<std::string> found, marked;
    const std::regex markerRe("<span class=\"worst\"[^>]*data-x=\"([0-9]+)\" data-y=\"([0-9]+)\"[^>]*data-found=\"([-0-9]+,[-0-9]+)\"");
    for (auto it = std::sregex_iterator(dom.output.begin(), dom.output.end(), markerRe); it != std::sregex_iterator(); ++it) {
        marked.push_back((*it)[1].str() + "," + (*it)[2].str());
        found.push_back((*it)[3].str());
    }
    CHECK(found == marked);
    REQUIRE(marked.size() == 8);
    CHECK(std::vector<std::string>(marked.begin(), marked.begin() + 4) == std::vector<std::string>(4, worstXY));

    fs::remove_all(dir / "profile");
    const fs::path shot = dir / "screenshot.png";
    const Run ss = run(fmt::format("timeout 120 {} {} --window-size=1400,1800 --screenshot={} {}", chromium, flags, shot.string(), url));
    INFO(ss.output);
    REQUIRE(ss.status == 0);
    const std::string png = slurp(shot);
    REQUIRE(png.size() > 10000);
    CHECK(png.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
    // Kept for a person to look at; removed at the next run of this test.
    fs::remove_all(dir / "profile");
    UNSCOPED_INFO("screenshot: " << shot.string());
}

// glint check --junit on a real run: one failure (the +2/255 tint of --perturb-gl) and one pass;
// the run ends with the list of its failures.
TEST_CASE("cli.check.junit_file_carries_the_failure_line", "[unit]") {
    const char* cli = GLINT_CLI;
    const fs::path dir = fs::temp_directory_path() / fmt::format("glint-junit-test-{}", getpid());
    fs::remove_all(dir);
    const std::string scenes = std::string(GLINT_SOURCE_DIR) + "/scenes";
    const fs::path junit = dir / "junit.xml";
    const Run check =
        run(fmt::format("{1} check {0}/lighting/diffuse.toml {0}/lighting/emission.toml --junit {2} "
                        "--perturb-gl lighting/diffuse",
                        scenes, cli, junit.string()));
    INFO(check.output);
    CHECK(check.status == 1);
    // The failure's first line again, in the closing list, and the passing scene not in it.
    const std::size_t list = check.output.find("\nfailures:\n");
    REQUIRE(list != std::string::npos);
    CHECK(std::regex_search(check.output.substr(list),
                            std::regex("^\nfailures:\n  FAIL +\\S*lighting/diffuse\\.toml \\[osmesa float\\] max ")));
    CHECK(check.output.substr(list).find("emission") == std::string::npos);
    const std::string j = slurp(junit);
    INFO(j);
    CHECK(j.find("<testsuite name=\"lighting\" tests=\"2\" failures=\"1\" errors=\"0\" skipped=\"0\"") !=
          std::string::npos);
    CHECK(std::regex_search(
        j,
        std::regex(
            "<testcase classname=\"glint\\.osmesa\\.float\\.lighting\" name=\"diffuse\"[^>]*>"
            "<failure type=\"FAIL\" message=\"FAIL: [^\"]*worst pixel \\([0-9]+, [0-9]+\\) (interior|ambiguous|background): "
            "GL \\([^)]*\\) ref \\([^)]*\\) allowed \\[")));
    CHECK(std::regex_search(j, std::regex("name=\"emission\"[^>]*/>")));
    fs::remove_all(dir);
}
