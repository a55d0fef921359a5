// glint diff's idiff verdicts (--abs / --fail with --failpercent, --warn with --warnpercent, the
// exit codes, the heat map's printed scale, the coordinates of the worst pixel), and glint bench's progress.
#include "subprocess.h"

#include "glint/suite/image_io.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;

TEST_CASE("cli.diff.fail_and_warn_thresholds_and_percentages_decide_the_verdict", "[unit]") {
    const fs::path dir = fs::temp_directory_path() / ("glint-diff-verdicts-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    // 10 x 10 pixels (EXR, so the values are exact): 5 differ by 0.25 (5 %) and 10 more by 1/64
    // (15 % differ by more than 1/128).
    glint::Image a{10, 10, std::vector<glm::vec4>(100, glm::vec4(0.5f, 0.5f, 0.5f, 1.0f))}, b = a;
    for (int i = 0; i < 5; ++i) b.at(i, 9).g += 0.25f;  // the top row: y = 9 in GL window coordinates
    for (int i = 0; i < 10; ++i) b.at(i, 0).r += 1.0f / 64;
    const std::string pa = (dir / "a.exr").string(), pb = (dir / "b.exr").string();
    glint::suite::writeImage(a, pa);
    glint::suite::writeImage(b, pb);
    const auto diff = [&](std::vector<std::string> extra) {
        std::vector<std::string> args{"diff", pa, pb};
        args.insert(args.end(), extra.begin(), extra.end());
        return glint::test::runGlint(args);
    };

    const auto over = diff({"--abs", "0.125"});  // 5 % fail, none allowed
    CAPTURE(over.out, over.err);
    CHECK(over.exitCode == 1);
    CHECK_THAT(over.out, Catch::StartsWith("DIFFERENT: ") && Catch::Contains("5 of 100 pixels (5%) over 0.125 (allowed 0%)"));
    CHECK_THAT(over.out, Catch::Contains("worst pixel (0, 9) [GL window coordinates: x right, y up from the bottom row]"));

    const auto allowed = diff({"--fail", "0.125", "--failpercent", "5"});  // 5 % is not more than 5 %
    CAPTURE(allowed.out);
    CHECK(allowed.exitCode == 0);
    CHECK_THAT(allowed.out, Catch::StartsWith("EQUAL: "));
    const auto justOver = diff({"--fail", "0.125", "--failpercent", "4.9"});
    CHECK(justOver.exitCode == 1);

    const auto warning = diff({"--abs", "0.125", "--failpercent", "5", "--warn", "0.0078125"});
    CAPTURE(warning.out);
    CHECK(warning.exitCode == 0);
    CHECK_THAT(warning.out, Catch::StartsWith("WARNING: ") && Catch::Contains("warn: 15 pixels (15%) over 0.0078125 (allowed 0%)"));
    const auto warnAllowed = diff({"--abs", "0.125", "--failpercent", "5", "--warn", "0.0078125", "--warnpercent", "15"});
    CHECK_THAT(warnAllowed.out, Catch::StartsWith("EQUAL: "));

    const auto json = diff({"--abs", "0.125", "--warn", "0.0078125", "--json"});
    CAPTURE(json.out);
    CHECK_THAT(json.out, Catch::Contains("\"verdict\": \"DIFFERENT\"") && Catch::Contains("\"count_warn\": 15") &&
                             Catch::Contains("\"coordinates\": \"GL window coordinates"));

    const std::string heat = (dir / "heat.png").string();
    const auto scaled = diff({"--abs", "0.125", "--heatmap", heat, "--heatmap-scale", "0.01"});
    CAPTURE(scaled.out);
    CHECK_THAT(scaled.out, Catch::Contains("heat map " + heat + ": max-channel error, log scale, inferno (brighter is larger): "
                                           "black <= 1e-05, 0.01 at 60% of the scale, brightest >= 1"));
    CHECK(fs::exists(heat));

    const auto help = glint::test::runGlint({"diff", "--help"});
    CHECK_THAT(help.out, Catch::Contains("Exit codes: 0 EQUAL or WARNING, 1 DIFFERENT, 2 usage or input error"));
    fs::remove_all(dir);
}

// glint bench prints its table at the end, after minutes: stderr says which step it is on, one
// line per step when stderr is not a terminal (here, a file).
TEST_CASE("cli.bench.shows_its_progress_on_stderr", "[unit]") {
    const auto r = glint::test::runGlint({"bench", "--effects", "--scene", "lighting/diffuse", "--reps", "1", "--size", "16"});
    CAPTURE(r.exitCode, r.out, r.err);
    CHECK(r.exitCode == 0);
    CHECK(r.err == "glint bench: [1/2] lighting/diffuse.toml\nglint bench: [2/2] lighting/diffuse_directional.toml\n");
    CHECK_THAT(r.out, Catch::Contains("lighting/diffuse.toml") && Catch::Contains("lighting/diffuse_directional.toml"));
}
