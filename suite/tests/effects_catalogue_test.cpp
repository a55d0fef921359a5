// Every catalogue scene: the pipeline specialized to its effects renders the same bits as the
// general one, and the effects the scene's author lists are exactly the ones derived from it.
#include "glint/reference/effects.h"
#include "glint/reference/render.h"
#include "glint/suite/scene_loader.h"

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace glint;

namespace {

std::vector<fs::path> catalogue() {
    std::vector<fs::path> out;
    for (const auto& e : fs::recursive_directory_iterator(fs::path(GLINT_SOURCE_DIR) / "scenes"))
        if (e.is_regular_file() && e.path().extension() == ".toml") out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

// Bitwise, so that −0 against +0 and NaN against NaN are told apart exactly.
bool sameBits(const RefImage& a, const RefImage& b) {
    auto same = [](const auto& u, const auto& v) {
        return u.size() == v.size() && (u.empty() || std::memcmp(u.data(), v.data(), u.size() * sizeof(u[0])) == 0);
    };
    // The tolerance's inputs too: the per-pixel sensitivities, the unrounded values and ranges.
    return same(a.color.pixels, b.color.pixels) && same(a.coverage, b.coverage) &&
           same(a.candidateBegin, b.candidateBegin) && same(a.candidates, b.candidates) &&
           same(a.sensitivity, b.sensitivity) &&
           same(a.candidateSensitivity, b.candidateSensitivity) && same(a.unrounded, b.unrounded) &&
           same(a.unroundedCandidates, b.unroundedCandidates) && same(a.ranges, b.ranges);
}

}  // namespace

TEST_CASE("suite.effects.catalogue_is_not_empty", "[unit]") {
    CHECK(catalogue().size() >= 90);
}

TEST_CASE("suite.effects.specialized_pipeline_is_bit_identical_on_every_scene", "[unit]") {
    for (const fs::path& p : catalogue()) {
        const SceneDesc s = suite::loadScene(p.string());
        for (const std::string& profile : Policy::profileNames()) {
            const Policy policy = *Policy::profile(profile);
            RenderOptions general;
            general.threads = 1;
            general.generalPipeline = true;
            RenderOptions special = general;
            special.generalPipeline = false;
            INFO(p.string() << " under " << profile);
            CHECK(sameBits(render(s, policy, general), render(s, policy, special)));
        }
    }
}

TEST_CASE("suite.effects.authors_effects_match_the_derived_set", "[unit]") {
    for (const fs::path& p : catalogue()) {
        const SceneDesc s = suite::loadScene(p.string());
        for (const std::string& name : s.effects) {
            INFO(p.string() << ": effect \"" << name << "\" vocabulary: " << fmt::format("{}", effectNames()));
            CHECK(effectFromName(name).has_value());
        }
        std::vector<std::string> listed = s.effects;
        std::vector<std::string> derived = deriveEffects(s).names();
        auto order = [](const std::string& a, const std::string& b) { return *effectFromName(a) < *effectFromName(b); };
        if (std::all_of(listed.begin(), listed.end(), [](const std::string& n) { return effectFromName(n).has_value(); }))
            std::sort(listed.begin(), listed.end(), order);
        INFO(p.string() << ": derived effects = [" << fmt::format("\"{}\"", fmt::join(derived, "\", \"")) << "]");
        CHECK(listed == derived);
    }
}
