#include "glint/suite/expectations.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace glint::suite;

namespace {
std::string writeTemp(const std::string& name, const std::string& text) {
    const fs::path dir = fs::temp_directory_path() / "glint-expectations-test";
    fs::create_directories(dir);
    const fs::path p = dir / name;
    std::ofstream(p) << text;
    return p.string();
}
}  // namespace

TEST_CASE("suite.expectations.entries_are_found_by_scene_path_suffix", "[unit]") {
    const std::string p = writeTemp("ok.toml", R"([[deviation]]
scene = "spot/cutoff_90.toml"
policy = "mesa-llvmpipe"
reason = "strict spot boundary"
source = "mesa: src/mesa/main/ffvertex_prog.c"
)");
    const Expectations e = loadExpectations(p);
    REQUIRE(e.deviations.size() == 1);
    CHECK(e.find("/abs/glint/scenes/spot/cutoff_90.toml") != nullptr);
    CHECK(e.find("spot/cutoff_90.toml") != nullptr);
    CHECK(e.find("/abs/glint/scenes/xspot/cutoff_90.toml") == nullptr);  // suffix must start a component
    CHECK(e.find("spot/cutoff_15.toml") == nullptr);
}

TEST_CASE("suite.expectations.malformed_entries_name_the_position_and_key", "[unit]") {
    const std::string unknownPolicy = writeTemp("bad1.toml", "[[deviation]]\nscene = \"a.toml\"\npolicy = \"mesa\"\nreason = \"r\"\nsource = \"s\"\n");
    CHECK_THROWS_WITH(loadExpectations(unknownPolicy), Catch::Contains(":3:") && Catch::Contains("deviation[0].policy"));
    const std::string missingReason = writeTemp("bad2.toml", "[[deviation]]\nscene = \"a.toml\"\npolicy = \"spec\"\nsource = \"s\"\n");
    CHECK_THROWS_WITH(loadExpectations(missingReason), Catch::Contains("deviation[0].reason"));
    const std::string unknownKey = writeTemp("bad3.toml", "[[deviation]]\nscene = \"a.toml\"\npolicy = \"spec\"\nreason = \"r\"\nsource = \"s\"\nwhy = 1\n");
    CHECK_THROWS_WITH(loadExpectations(unknownKey), Catch::Contains(":6:") && Catch::Contains("deviation[0].why"));
}

TEST_CASE("suite.expectations.absent_file_means_none", "[unit]") {
    CHECK(loadExpectations("/nonexistent/glint.toml").deviations.empty());
}
