// Regression tests of issue 19's defects in the golden store, bless, image I/O, temporaries and
// the loader's scene-wide budget: each input here made the code before its fix crash, abort the
// run, overwrite a file it must not, allocate gigabytes or accept what it must refuse. Crafted
// files are in suite/tests/hardening/.
#include "glint/suite/golden.h"

#include "glint/suite/detail/temporary_file.h"
#include "glint/suite/format.h"
#include "glint/suite/image_io.h"
#include "glint/suite/scene_loader.h"
#include "glint/suite/staging.h"
#include "subprocess.h"

#include "../src/json.h"

#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <fstream>
#include <regex>
#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;
using glint::Image;
namespace gs = glint::suite;
using glint::test::runGlint;
using glint::test::slurp;

namespace {

// A directory of its own under the system temporary directory, removed when the test ends.
struct ScratchDir {
    fs::path path;
    explicit ScratchDir(const std::string& name)
        : path(fs::temp_directory_path() / fmt::format("glint-hardening-{}-{}", name, getpid())) {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~ScratchDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

void writeText(const fs::path& p, const std::string& text) {
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
}

Image flat(int w, int h, float v) { return Image{w, h, std::vector<glm::vec4>(std::size_t(w) * std::size_t(h), glm::vec4(v, v, v, 1))}; }

// The sidecar writeGolden writes for `key` with one field's JSON text replaced.
std::string sidecarWith(const std::string& key, const Image& image, const std::string& field, const std::string& json) {
    std::map<std::string, std::string> f{{"scene", "\"" + key + "\""},
                                         {"version", "\"test\""},
                                         {"policy", "\"" + gs::goldenPolicy().name + "\""},
                                         {"width", std::to_string(image.width)},
                                         {"height", std::to_string(image.height)},
                                         {"hash_algorithm", std::string("\"") + gs::kGoldenHashName + "\""},
                                         {"hash", "\"" + gs::hashHex(gs::goldenHash(image)) + "\""}};
    f[field] = json;
    std::string s = "{";
    for (const auto& [k, v] : f) s += (s.size() > 1 ? ", \"" : "\"") + k + "\": " + v;
    return s + "}\n";
}

const char* kSphereScene = R"(
size = [8, 8]
[[light]]
position = [0, 0, 1, 0]
[[object]]
surface = "sphere"
radius = 0.8
segments = [8, 4]
normal = "parametric"
)";

}  // namespace

TEST_CASE("suite.hardening.corrupt_sidecars_are_the_goldens_problem_not_an_exception", "[unit][golden]") {
    const ScratchDir dir("sidecar");
    const Image image = flat(4, 4, 0.5f);
    const std::string key = "x/a";
    gs::writeGolden(dir.path, key, image, gs::goldenPolicy().name);
    REQUIRE(gs::readGolden(dir.path, key).state == gs::GoldenState::present);
    const fs::path meta = gs::goldenMetaPath(dir.path, key);
    // Each made the code before the fix throw std::invalid_argument / out_of_range ("stoi",
    // "stoul") out of readGolden, or accept a damaged sidecar as present.
    const std::vector<std::pair<std::string, std::string>> bad{
        {"width", "true"},               // stoi("true")
        {"width", "99999999999999"},     // stoi out of range
        {"width", "4.9"},                // accepted as 4 before
        {"width", "4e0"},                // accepted as 4 before
        {"width", "-4"},
        {"hash", "\"\\u12g4\""},         // stoul on a bad \u escape
        {"hash", "\"\\u12\""},
        {"policy", "\"mesa-softpipe\""},  // a golden rendered under another policy
        {"scene", "\"x/b\""},             // another scene's sidecar
    };
    for (const auto& [field, json] : bad) {
        INFO(field << " = " << json);
        writeText(meta, sidecarWith(key, image, field, json));
        gs::GoldenLookup g;
        REQUIRE_NOTHROW(g = gs::readGolden(dir.path, key));
        CHECK(g.state == gs::GoldenState::inconsistent);
        CHECK_THAT(g.problem, Catch::StartsWith(meta.string() + ":"));
        CHECK(g.golden.has_value());  // the image itself was readable
    }
    // The negative control: the same writer with nothing replaced is present.
    writeText(meta, sidecarWith(key, image, "width", "4"));
    CHECK(gs::readGolden(dir.path, key).state == gs::GoldenState::present);
}

TEST_CASE("suite.hardening.a_temporary_with_a_huge_pid_is_stale_not_an_exception", "[unit][golden]") {
    const ScratchDir dir("hugepid");
    const fs::path huge = dir.path / ".a.tmp99999999999999999999999.exr";  // stol threw out_of_range
    const fs::path live = dir.path / fmt::format(".a.tmp{}-Ab12Cd.json", getpid());
    writeText(huge, "x");
    writeText(live, "x");
    std::vector<fs::path> stale;
    REQUIRE_NOTHROW(stale = gs::staleTemporaries(dir.path));
    CHECK(stale == std::vector<fs::path>{huge});
}

TEST_CASE("suite.hardening.temporaries_never_write_through_a_planted_link", "[unit][golden]") {
    const ScratchDir dir("symlink");
    const fs::path victim = dir.path / "victim.txt";
    writeText(victim, "precious");
    fs::create_directories(dir.path / "out");
    // Links at the names the code before the fix wrote its temporaries to (".<stem>.tmp<pid><ext>",
    // opened with fopen("wb") and by OpenImageIO): it wrote the victim.
    for (const char* name : {".image.tmp{}.exr", ".image.tmp{}.png", ".meta.tmp{}.json"})
        fs::create_symlink(victim, dir.path / "out" / fmt::format(fmt::runtime(name), getpid()));
    gs::writeImage(flat(2, 2, 0.25f), (dir.path / "out" / "image.exr").string());
    gs::writeImage(flat(2, 2, 0.25f), (dir.path / "out" / "image.png").string());
    gs::writeFileAtomically(dir.path / "out" / "meta.json", "{}\n");
    CHECK(slurp(victim) == "precious");
    CHECK(gs::readImage((dir.path / "out" / "image.exr").string()).pixels == flat(2, 2, 0.25f).pixels);
    CHECK(slurp(dir.path / "out" / "meta.json") == "{}\n");

    // The temporary itself: a new file (O_EXCL), never an existing name or link.
    const gs::detail::TemporaryFile t = gs::detail::createTemporaryBeside(dir.path / "out" / "z.json");
    struct stat st {};
    REQUIRE(lstat(t.path.c_str(), &st) == 0);
    CHECK(S_ISREG(st.st_mode));
    CHECK(std::regex_match(t.path.filename().string(), std::regex(fmt::format(R"(\.z\.tmp{}-[A-Za-z0-9]{{6}}\.json)", getpid()))));
    close(t.fd);
    fs::remove(t.path);
}

TEST_CASE("suite.hardening.a_failed_rename_says_why", "[unit]") {
    // The target is a non-empty directory: rename(2) fails with EISDIR / ENOTEMPTY. The code before
    // the fix printed "cannot rename into place: Success" (the cleanup's error code).
    const ScratchDir dir("rename");
    writeText(dir.path / "target.json" / "inside", "x");
    try {
        gs::writeFileAtomically(dir.path / "target.json", "{}");
        FAIL("no error");
    } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        INFO(what);
        CHECK(what.find("cannot rename into place") != std::string::npos);
        CHECK(what.find("Success") == std::string::npos);
    }
    // No temporary is left behind.
    int entries = 0;
    for (const auto& e : fs::directory_iterator(dir.path)) entries += e.path().filename() != "target.json";
    CHECK(entries == 0);
}

TEST_CASE("suite.hardening.an_image_header_over_the_pixel_limit_is_refused_before_allocating", "[unit]") {
    // 68 bytes claiming 20000 × 20000 RGBA: the code before the fix allocated 6.4 GB of floats and
    // spent half a minute before failing on the missing data.
    const fs::path png = fs::path(GLINT_SOURCE_DIR) / "suite/tests/hardening/header_20000x20000.png";
    REQUIRE(fs::file_size(png) == 68);
    try {
        (void)gs::readImage(png.string());
        FAIL("read");
    } catch (const gs::ImageError& e) {
        CHECK_THAT(std::string(e.what()), Catch::Contains("20000x20000") && Catch::Contains("16777216"));
    }
    const auto r = runGlint({"diff", png.string(), png.string()});
    CHECK(r.exitCode == 2);
    CHECK_THAT(r.err + r.out, Catch::Contains("glint's image limit"));
}

TEST_CASE("suite.hardening.bless_goes_on_past_a_corrupt_sidecar", "[unit][golden]") {
    const ScratchDir dir("bless-sidecar");
    const fs::path scenes = dir.path / "scenes", gold = dir.path / "golden";
    writeText(scenes / "t" / "a.toml", kSphereScene);
    writeText(scenes / "t" / "b.toml", kSphereScene);
    REQUIRE(runGlint({"bless", scenes.string(), "--golden-dir", gold.string(), "--threads", "1"}).exitCode == 0);
    const fs::path metaA = gold / "t" / "a.json";
    std::string text = slurp(metaA);
    text = std::regex_replace(text, std::regex(R"("width": 8)"), R"("width": true)");
    writeText(metaA, text);
    for (const char* command : {"golden", "bless"}) {
        const auto r = runGlint({command, scenes.string(), "--golden-dir", gold.string(), "--threads", "1"});
        INFO(command << "\n" << r.out << r.err);
        CHECK(r.err.find("stoi") == std::string::npos);
        CHECK_THAT(r.out, Catch::Contains(metaA.string()));
        CHECK_THAT(r.out, Catch::Contains("t/b"));  // the other scene was judged too
        if (std::string(command) == "golden") CHECK(r.exitCode == 1);
        else CHECK(r.exitCode == 0);  // the image is the render: only the sidecar is repaired
    }
    CHECK(gs::readGolden(gold, "t/a").state == gs::GoldenState::present);
}

TEST_CASE("suite.hardening.plain_bless_keeps_a_changed_golden_whose_sidecar_is_missing", "[unit][golden]") {
    const ScratchDir dir("bless-changed");
    const fs::path scenes = dir.path / "scenes", gold = dir.path / "golden";
    writeText(scenes / "t" / "a.toml", kSphereScene);
    // A golden image that is not the render, with no sidecar (or a damaged one).
    fs::create_directories(gold / "t");
    gs::writeImage(flat(8, 8, 0.75f), (gold / "t" / "a.exr").string());
    const std::string before = slurp(gold / "t" / "a.exr");
    for (const char* sidecar : {"", "{ not json"}) {
        if (*sidecar) writeText(gold / "t" / "a.json", sidecar);
        const auto r = runGlint({"bless", scenes.string(), "--golden-dir", gold.string(), "--threads", "1"});
        INFO(r.out << r.err);
        CHECK(r.exitCode == 1);  // the code before the fix: "repaired", exit 0, image replaced
        CHECK_THAT(r.out, Catch::Contains("changed") && Catch::Contains("kept"));
        CHECK(slurp(gold / "t" / "a.exr") == before);
    }
    // With --overwrite it is replaced: the negative control of the check above.
    const auto r = runGlint({"bless", scenes.string(), "--golden-dir", gold.string(), "--threads", "1", "--overwrite"});
    CHECK(r.exitCode == 0);
    CHECK(slurp(gold / "t" / "a.exr") != before);
    CHECK(gs::readGolden(gold, "t/a").state == gs::GoldenState::present);
}

TEST_CASE("suite.hardening.scene_keys_stay_below_the_golden_directory_and_are_unique", "[unit][golden]") {
    CHECK(gs::sceneKeyProblem("lighting/diffuse") == std::nullopt);
    CHECK(gs::sceneKeyProblem("../x").has_value());
    CHECK(gs::sceneKeyProblem("/etc/x").has_value());
    CHECK(gs::sceneKeyProblem("a/../../x").has_value());
    CHECK(gs::sceneKeyProblem("").has_value());
    CHECK_THROWS_AS(gs::writeGolden("unused", "../x", flat(1, 1, 0), "p"), gs::GoldenError);

    const ScratchDir dir("keys");
    writeText(dir.path / "x.toml", kSphereScene);
    fs::create_directories(dir.path / "work");
    // Run from dir/work: "../x.toml" has key "../x", which wrote dir/x.exr outside gold/ before.
    const fs::path cwd = fs::current_path();
    fs::current_path(dir.path / "work");
    const auto r = runGlint({"bless", "../x.toml", "--golden-dir", "gold", "--threads", "1"});
    fs::current_path(cwd);
    INFO(r.out << r.err);
    CHECK(r.exitCode == 2);
    CHECK_THAT(r.out, Catch::Contains("INPUT-ERROR") && Catch::Contains("\"../x\""));
    CHECK_FALSE(fs::exists(dir.path / "x.exr"));

    // Two files with one key (one/scenes/t/a.toml, two/scenes/t/a.toml): the second is an input
    // error, not a "changed" golden that overwrites the first's.
    writeText(dir.path / "one" / "scenes" / "t" / "a.toml", kSphereScene);
    writeText(dir.path / "two" / "scenes" / "t" / "a.toml", "background = [0, 0, 1, 1]\n" + std::string(kSphereScene));
    const fs::path gold = dir.path / "gold";
    const auto d = runGlint({"bless", (dir.path / "one" / "scenes").string(), (dir.path / "two" / "scenes").string(),
                             "--golden-dir", gold.string(), "--overwrite", "--threads", "1"});
    INFO(d.out << d.err);
    CHECK(d.exitCode == 2);
    CHECK_THAT(d.out, Catch::Contains("also from") && Catch::Contains("t/a"));
    CHECK_FALSE(std::regex_search(d.out, std::regex("(^|\n)changed")));
}

TEST_CASE("suite.hardening.the_scene_budget_names_the_object_that_crosses_it", "[unit]") {
    // Three spheres at the per-object maximum, each within its own limits: 6.3 million triangles.
    std::string text = "size = [8, 8]\n[[light]]\nposition = [0, 0, 1, 0]\n";
    for (int i = 0; i < 3; ++i)
        text += "\n[[object]]\nsurface = \"sphere\"\nsegments = [1024, 1024]\nnormal = \"parametric\"\n";
    try {
        (void)gs::parseScene(text, "big.toml");
        FAIL("accepted");
    } catch (const gs::SceneError& e) {
        INFO(e.what());
        CHECK(e.key() == "object[2]");  // 3 × 2 097 152 > 4 194 304: the third crosses it
        CHECK(e.line() == 15);          // its [[object]] line
        CHECK_THAT(e.message(), Catch::Contains("4194304") && Catch::Contains("--max-primitives"));
    }
    // Under a budget that admits them it loads; under a smaller one the first object is named.
    CHECK(gs::parseScene(text, "big.toml", gs::SceneBudget{3 * 2 * 1024 * 1024}).objects.size() == 3);
    CHECK_THROWS_WITH(gs::parseScene(text, "big.toml", gs::SceneBudget{1000}), Catch::Contains("object[0]"));
    // Explicit geometry is counted by its primitive's rule.
    glint::ObjectDesc strip;
    strip.primitive = glint::Primitive::triangleStrip;
    strip.vertices.resize(10);
    CHECK(gs::primitiveCount(strip) == 8);
    strip.primitive = glint::Primitive::quads;
    strip.vertices.resize(12);
    CHECK(gs::primitiveCount(strip) == 6);
}

TEST_CASE("suite.hardening.empty_and_comment_only_scenes_are_refused", "[unit]") {
    CHECK_THROWS_AS(gs::parseScene("", "empty.toml"), gs::SceneError);
    CHECK_THROWS_AS(gs::parseScene("# only a comment\n\n# and another\n", "comments.toml"), gs::SceneError);
}

TEST_CASE("suite.hardening.a_huge_unknown_key_is_cut_and_escaped", "[unit]") {
    // A 1 MB key with a terminal escape in it: printed in full, twice, escape included, before.
    try {
        (void)gs::parseScene("\"\\u001b[31m" + std::string(1'000'000, 'k') + "\" = 1\n", "k.toml");
        FAIL("accepted");
    } catch (const gs::SceneError& e) {
        const std::string what = e.what();
        CHECK(what.size() < 600);
        CHECK(what.find('\x1b') == std::string::npos);
        CHECK_THAT(what, Catch::Contains("\\x1b[31mkkk"));
    }
}

TEST_CASE("suite.hardening.a_degenerate_camera_blames_the_key_written", "[unit]") {
    // No `up`: the default (0, 1, 0) is parallel to center − eye. Blamed on `up` at [camera] before.
    const std::string text = "[camera]\neye = [0, 0, 0]\ncenter = [0, 5, 0]\n[[object]]\nvertices = [[0,0,0],[1,0,0],[0,1,0]]\nnormal = \"face\"\n";
    try {
        (void)gs::parseScene(text, "cam.toml");
        FAIL("accepted");
    } catch (const gs::SceneError& e) {
        CHECK(e.key() == "camera.center");
        CHECK(e.line() == 3);
    }
}

TEST_CASE("suite.hardening.diff_refuses_a_nan_or_infinite_threshold", "[unit]") {
    const ScratchDir dir("diff-abs");
    const std::string a = (dir.path / "a.exr").string();
    gs::writeImage(flat(2, 2, 0.5f), a);
    CHECK(runGlint({"diff", a, a, "--abs", "nan"}).exitCode == 2);
    CHECK(runGlint({"diff", a, a, "--abs", "inf"}).exitCode == 2);
    CHECK(runGlint({"diff", a, a, "--abs", "0.5"}).exitCode == 0);
}

TEST_CASE("suite.hardening.a_report_directory_is_replaced_whole_or_not_at_all", "[unit]") {
    const ScratchDir dir("staging");
    const fs::path report = dir.path / "report";
    writeText(report / "index.html", "old");
    writeText(report / "images" / "a.png", "old image");
    // A run that dies before committing (what a killed `check --report` is): the old report stays
    // whole, and the next run removes what the dead one staged.
    const fs::path staged = gs::makeStagingDirectory(report, {"index.html", "images"});
    writeText(staged / "index.html", "new, half");
    CHECK(slurp(report / "index.html") == "old");
    const fs::path dead = dir.path / ".report.tmp99999999999-AbCdEf";  // no such process
    fs::create_directories(dead);
    const fs::path next = gs::makeStagingDirectory(report, {"index.html", "images"});
    CHECK_FALSE(fs::exists(dead));
    CHECK(fs::exists(staged));  // ours: this process still runs
    writeText(next / "index.html", "new");
    gs::commitStagingDirectory(next, report);
    CHECK(slurp(report / "index.html") == "new");
    CHECK_FALSE(fs::exists(report / "images" / "a.png"));  // nothing of the old report is mixed in
    fs::remove_all(staged);
    // A directory with other files is never replaced: refused before anything is written.
    writeText(dir.path / "work" / "notes.txt", "mine");
    CHECK_THROWS_WITH(gs::makeStagingDirectory(dir.path / "work", {"index.html"}), Catch::Contains("notes.txt"));
    CHECK(slurp(dir.path / "work" / "notes.txt") == "mine");
    const auto r = runGlint({"check", (fs::path(GLINT_SOURCE_DIR) / "scenes/lighting/diffuse.toml").string(), "--report",
                             (dir.path / "work").string()});
    CHECK(r.exitCode == 2);
    CHECK(slurp(dir.path / "work" / "notes.txt") == "mine");
}
