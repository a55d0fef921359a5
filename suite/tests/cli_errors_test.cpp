// The CLI on bad input: every malformed scene, every unusable image. The contract (DESIGN.md):
// exit code 2, the reason on stderr, and nothing written — not the output, not a temporary, and
// an output that already exists is left as it was, byte for byte.
#include "subprocess.h"

#include "glint/suite/image_io.h"
#include "glint/suite/scene_loader.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using glint::test::runGlint;
using glint::test::slurp;

namespace {

const fs::path kSourceDir = GLINT_SOURCE_DIR;

// A fresh, empty directory per test case.
fs::path scratchDir(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("glint-cli-errors-" + std::to_string(getpid())) / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

std::vector<std::string> entries(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

std::string expectLine(const fs::path& scene) {
    std::ifstream in(scene);
    std::string first;
    std::getline(in, first);
    const std::string marker = "# expect: ";
    return first.rfind(marker, 0) == 0 ? first.substr(marker.size()) : "";
}

// `glint render SCENE -o OUT` must fail with exit 2 and `message` (the first of `lines` lines, one
// per error) on stderr, and write nothing into `dir`. With `existing`, OUT exists beforehand and
// must keep its bytes.
void requireRefusedWithoutWriting(const std::string& scene, const std::string& message, const fs::path& dir,
                                  bool existing = false, std::ptrdiff_t lines = 1) {
    const fs::path out = dir / "OUT.png";
    const std::string before = "not an image: an existing file the failed render must not touch\n";
    if (existing) std::ofstream(out, std::ios::binary) << before;
    const glint::test::ProcessResult r = runGlint({"render", scene, "-o", out.string()});
    CAPTURE(scene, existing, r.exitCode, r.out, r.err, message);
    CHECK(r.exitCode == 2);
    CHECK_THAT(r.err, Catch::StartsWith(message));
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == lines);  // the messages, nothing else
    CHECK(r.out.empty());
    if (existing) {
        CHECK(slurp(out) == before);
        CHECK(entries(dir) == std::vector<std::string>{"OUT.png"});  // and no temporary beside it
        fs::remove(out);
    } else {
        CHECK_FALSE(fs::exists(out));
        CHECK(entries(dir).empty());
    }
}

}  // namespace

TEST_CASE("cli.render.every_bad_scene_exits_2_and_writes_nothing", "[unit]") {
    std::vector<fs::path> scenes;
    for (const auto& e : fs::directory_iterator(kSourceDir / "suite" / "tests" / "bad_scenes"))
        if (e.path().extension() == ".toml") scenes.push_back(e.path());
    std::sort(scenes.begin(), scenes.end());
    REQUIRE(scenes.size() >= 30);
    const fs::path dir = scratchDir("bad_scenes");
    for (const fs::path& scene : scenes) {
        const std::string expected = expectLine(scene);
        REQUIRE_FALSE(expected.empty());
        // The loader's own message (scene_loader_test asserts the same prefix through the API).
        // Each glint process costs ~0.5 s of library loading here, so every scene runs once: even
        // ones into an empty directory, odd ones over an existing OUT.png (the loader refuses
        // before any output is opened, so both cases take the same path).
        const bool existing = (&scene - scenes.data()) % 2 == 1;
        // One line per error: the first expected line and each `# expect also: ` line.
        const std::string text = slurp(scene);
        std::ptrdiff_t lines = 1;
        for (std::size_t at = text.find("\n# expect also: "); at != std::string::npos; at = text.find("\n# expect also: ", at + 1))
            ++lines;
        requireRefusedWithoutWriting(scene.string(), scene.string() + expected, dir, existing, lines);
    }
}

TEST_CASE("cli.render.file_level_errors_exit_2_and_write_nothing", "[unit]") {
    const fs::path dir = scratchDir("file_level");
    const fs::path inputs = scratchDir("file_level_inputs");

    SECTION("a missing file") {
        const std::string missing = (inputs / "no_such_scene.toml").string();
        requireRefusedWithoutWriting(missing, missing + ": expected a scene file, got no such file\n", dir);
        requireRefusedWithoutWriting(missing, missing + ": expected a scene file, got no such file\n", dir, true);
    }
    SECTION("a directory given as a scene") {
        requireRefusedWithoutWriting(inputs.string(), inputs.string() + ": expected a scene file, got a directory\n", dir, true);
    }
    SECTION("a 50 MB file is refused by its size, before it is read") {
        // 50 × 2^20 bytes of valid TOML (comment lines): only the size can make it fail.
        const fs::path big = inputs / "fifty_megabytes.toml";
        {
            std::ofstream f(big, std::ios::binary);
            const std::string line = "# " + std::string(1021, 'x') + "\n";  // 1024 bytes
            for (int i = 0; i < 50 * 1024; ++i) f << line;
        }
        REQUIRE(fs::file_size(big) == 52'428'800u);
        requireRefusedWithoutWriting(
            big.string(),
            big.string() + ": expected a scene file of at most 1048576 bytes (1 MiB), got 52428800 bytes\n", dir);
    }
    SECTION("a valid scene with an output name that is neither .png nor .exr") {
        const fs::path out = dir / "OUT.jpg";
        const auto r = runGlint({"render", (kSourceDir / "scenes" / "lighting" / "diffuse.toml").string(), "-o", out.string()});
        CAPTURE(r.exitCode, r.err);
        CHECK(r.exitCode == 2);
        CHECK_THAT(r.err, Catch::Contains("expected an output name ending in .exr or .png"));
        CHECK(entries(dir).empty());
    }
}

namespace {

// A binary PNM (P6 RGB or P5 grey) of w × h, every sample `value`: 3 and 1 channels, which the
// suite's writer (always RGBA) cannot produce.
void writePnm(const fs::path& p, int channels, int w, int h, unsigned char value) {
    std::ofstream f(p, std::ios::binary);
    f << (channels == 3 ? "P6" : "P5") << "\n" << w << " " << h << "\n255\n";
    f << std::string(std::size_t(w * h * channels), char(value));
}

glint::Image flat(int w, int h, float v) {
    glint::Image img;
    img.width = w;
    img.height = h;
    img.pixels.assign(std::size_t(w * h), glm::vec4(v, v, v, 1));
    return img;
}

// `glint diff A B --heatmap H` must exit 2 with `message` on stderr and write no heat map.
std::string diffError(const fs::path& a, const fs::path& b, const std::string& message) {
    const fs::path heat = a.parent_path() / "heat.png";
    const auto r = runGlint({"diff", a.string(), b.string(), "--heatmap", heat.string()});
    CAPTURE(a.string(), b.string(), r.exitCode, r.out, r.err, message);
    CHECK(r.exitCode == 2);
    CHECK(r.err == "glint diff: " + message + "\n");
    CHECK(r.out.empty());
    CHECK_FALSE(fs::exists(heat));
    return r.err;
}

}  // namespace

TEST_CASE("cli.diff.bad_images_are_distinct_errors_with_exit_2", "[unit]") {
    const fs::path d = scratchDir("diff");
    const fs::path good = d / "good.png", good2 = d / "good2.png";
    glint::suite::writeImage(flat(8, 8, 0.5f), good.string());
    glint::suite::writeImage(flat(8, 8, 0.5f), good2.string());
    // The control: the same two files compare EQUAL, exit 0 — so a 2 below is the bad file's doing.
    const auto control = runGlint({"diff", good.string(), good2.string()});
    CAPTURE(control.err);
    REQUIRE(control.exitCode == 0);

    std::vector<std::string> messages;

    const fs::path missing = d / "missing.png";
    messages.push_back(diffError(missing, good, missing.string() + ": no such file"));

    const fs::path garbage = d / "garbage.png";
    std::ofstream(garbage, std::ios::binary) << "this is text, not a PNG\n";
    {
        const auto r = runGlint({"diff", good.string(), garbage.string()});
        CAPTURE(r.err);
        CHECK(r.exitCode == 2);
        CHECK_THAT(r.err, Catch::StartsWith("glint diff: " + garbage.string() + ": not a readable image"));
        messages.push_back(r.err);
    }

    // Truncated: the header (and so the size) is intact, the pixel data is cut off half-way.
    const fs::path truncated = d / "truncated.exr";
    glint::suite::writeImage(flat(64, 64, 0.25f), truncated.string());
    fs::resize_file(truncated, fs::file_size(truncated) / 2);
    {
        const auto r = runGlint({"diff", truncated.string(), truncated.string()});
        CAPTURE(r.err);
        CHECK(r.exitCode == 2);
        CHECK_THAT(r.err, Catch::StartsWith("glint diff: " + truncated.string() + ": truncated or corrupt"));
        messages.push_back(r.err);
    }

    const fs::path small = d / "small.png";
    glint::suite::writeImage(flat(4, 8, 0.5f), small.string());
    messages.push_back(diffError(good, small, "size mismatch: " + good.string() + " is 8x8, " + small.string() + " is 4x8"));

    const fs::path rgb = d / "rgb.ppm";
    writePnm(rgb, 3, 8, 8, 128);
    messages.push_back(diffError(good, rgb, "channel mismatch: " + good.string() + " has 4 channels, " + rgb.string() + " has 3"));

    const fs::path grey = d / "grey.pgm";
    writePnm(grey, 1, 8, 8, 128);
    messages.push_back(diffError(grey, good, grey.string() + ": expected 3 or 4 channels (RGB or RGBA), got 1"));

    // NaN pixels: two in one file (one pixel's r and another's a), so the count is checked too.
    glint::Image withNan = flat(8, 8, 0.5f);
    withNan.at(1, 2).r = std::numeric_limits<float>::quiet_NaN();
    withNan.at(5, 7).a = std::numeric_limits<float>::quiet_NaN();
    const fs::path nan = d / "nan.exr", ok = d / "ok.exr";
    glint::suite::writeImage(withNan, nan.string());
    glint::suite::writeImage(flat(8, 8, 0.5f), ok.string());
    messages.push_back(diffError(ok, nan, nan.string() + ": 2 channel values are NaN or infinite"));

    // Each cause reads differently.
    std::vector<std::string> sorted = messages;
    std::sort(sorted.begin(), sorted.end());
    CHECK(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end());
}

// --expectations FILE: a malformed file or an entry for a scene that does not exist stops the run
// before anything is checked (exit 2, file:line:col on stderr); a good one adds its entries to
// the backend's own, in any position on the command line.
TEST_CASE("cli.check.expectations_file_errors_exit_2_and_entries_apply", "[unit]") {
    const fs::path dir = scratchDir("expectations");
    const std::string scene = (kSourceDir / "scenes" / "lighting" / "diffuse.toml").string();
    const fs::path missingScene = dir / "missing_scene.toml";
    std::ofstream(missingScene) << "[[skip]]\nscene = \"lighting/difuse.toml\"\nreason = \"typo\"\n";
    glint::test::ProcessResult r = runGlint({"check", scene, "--expectations", missingScene.string()});
    CAPTURE(r.exitCode, r.out, r.err);
    CHECK(r.exitCode == 2);
    CHECK_THAT(r.err,
               Catch::StartsWith("glint check: " + missingScene.string() + ":2:") && Catch::Contains("skip[0].scene"));
    CHECK(r.out.empty());

    const fs::path unknownKey = dir / "unknown_key.toml";
    std::ofstream(unknownKey)
        << "[[fail]]\nscene = \"lighting/diffuse.toml\"\nreason = \"r\"\nframebufer = \"float\"\n";
    r = runGlint({"check", "--expectations", unknownKey.string(), scene});
    CAPTURE(r.exitCode, r.out, r.err);
    CHECK(r.exitCode == 2);
    CHECK_THAT(r.err,
               Catch::Contains(unknownKey.string() + ":4:") && Catch::Contains("fail[0].framebufer: unknown key"));

    r = runGlint({"check", scene, "--expectations", (dir / "absent.toml").string()});
    CHECK(r.exitCode == 2);
    CHECK_THAT(r.err, Catch::Contains("absent.toml: expected an expectations file, got no such file"));

    const fs::path skip = dir / "skip.toml";
    std::ofstream(skip) << "[[skip]]\nscene = \"lighting/diffuse.toml\"\nreason = \"not today\"\n";
    r = runGlint({"check", "--expectations", skip.string(), scene});
    CAPTURE(r.exitCode, r.out, r.err);
    CHECK(r.exitCode == 0);
    CHECK_THAT(r.out, Catch::StartsWith("SKIP") && Catch::Contains("not today [" + skip.string() + ":1]"));
    fs::remove_all(dir);
}
