// The suite's printed values: a colour reads back as the same floats, an argument quoted for the
// shell reads back as itself.
#include "glint/suite/format.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>

namespace gs = glint::suite;

namespace {

// The four channels of "(r, g, b, a)" parsed back with strtof.
glm::vec4 parseColor(const std::string& s) {
    glm::vec4 v(0.0f);
    const char* p = s.c_str();
    REQUIRE(*p == '(');
    ++p;
    for (int c = 0; c < 4; ++c) {
        char* end = nullptr;
        v[c] = std::strtof(p, &end);
        REQUIRE(end != p);
        p = end;
        if (c < 3) {
            REQUIRE(std::strncmp(p, ", ", 2) == 0);
            p += 2;
        }
    }
    REQUIRE(std::string(p) == ")");
    return v;
}

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

// 6 or 7 digits, which two of the old formatters printed, lose the last bits of these.
TEST_CASE("suite.format.color_round_trips_every_float", "[unit]") {
    const float third = 1.0f / 3.0f;
    const float nearOne = std::nextafter(1.0f, 0.0f);
    const float level = 200.0f / 255.0f;
    const float tiny = std::numeric_limits<float>::denorm_min();
    const float big = std::numeric_limits<float>::max();
    for (const glm::vec4& v : {glm::vec4(third, nearOne, level, 1.0f), glm::vec4(tiny, -0.0f, big, 0.1f),
                               glm::vec4(std::nextafter(level, 1.0f), 1e-7f, 123456.789f, -2.5f)}) {
        const std::string s = gs::formatColor(v);
        INFO(s);
        const glm::vec4 back = parseColor(s);
        for (int c = 0; c < 4; ++c) CHECK(sameBits(back[c], v[c]));
    }
    CHECK(gs::formatColor(glm::vec4(0.5f, 0.0f, 1.0f, 0.25f)) == "(0.5, 0, 1, 0.25)");
}

TEST_CASE("suite.format.shell_quote_reads_back_as_the_argument", "[unit]") {
    CHECK(gs::shellQuote("scenes/lighting/diffuse.toml") == "scenes/lighting/diffuse.toml");
    CHECK(gs::shellQuote("") == "''");
    for (const std::string arg : {"a b", "it's", "$HOME", "x;y", "'", "\"q\"", "a\\b"}) {
        const std::string quoted = gs::shellQuote(arg);
        INFO(quoted);
        CHECK(quoted != arg);
        // What /bin/sh makes of it is the argument itself.
        std::FILE* p = popen(("printf '%s' " + quoted).c_str(), "r");
        REQUIRE(p);
        std::string out;
        char buf[256];
        std::size_t n = 0;
        while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
        CHECK(pclose(p) == 0);
        CHECK(out == arg);
    }
}

TEST_CASE("suite.format.framebuffer_names_are_the_scene_formats", "[unit]") {
    CHECK(std::string(gs::framebufferName(glint::FramebufferFormat::float32)) == "float");
    CHECK(std::string(gs::framebufferName(glint::FramebufferFormat::rgba8)) == "rgba8");
}

TEST_CASE("suite.format.markup_escapes_entities_and_drops_what_xml_cannot_carry", "[unit]") {
    // Each character that could end an attribute, open a tag or start an entity is escaped once;
    // the text between them is kept byte for byte (UTF-8 included).
    CHECK(gs::escapeMarkup(R"(a"b'c<d>e&f)") == "a&quot;b&apos;c&lt;d&gt;e&amp;f");
    CHECK(gs::escapeMarkup("&amp;") == "&amp;amp;");
    CHECK(gs::escapeMarkup("τ ≤ 1e-5") == "τ ≤ 1e-5");
    // A terminal escape in a scene name must not reach the report; tab, LF and CR may.
    CHECK(gs::escapeMarkup("x\x1b[31my\x01z") == "x[31myz");
    CHECK(gs::escapeMarkup("a\tb\nc\rd") == "a\tb\nc\rd");
}
