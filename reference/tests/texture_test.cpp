// The texture stage's pieces (src/pipeline/texture.h) against hand-derived values: the wrap of a
// texel index (GL 2.1 §3.8.7), GL_NEAREST's floor and the candidate texels within a coordinate's
// bound (§3.8.8), the two environments (§3.8.13, table 3.22).
#include "pipeline/texture.h"

#include <catch2/catch.hpp>

using namespace glint;
using namespace glint::pipeline;

namespace {

// 4 × 1 texels of distinct values: k = 0, 85, 170, 255 in red, so texel i reads i/3.
TextureDesc ramp(TextureWrap wrap) {
    TextureDesc t;
    t.width = 4;
    t.height = 1;
    for (const int r : {0, 85, 170, 255}) t.texels.push_back({std::uint8_t(r), 0, 0, 255});
    t.wrapS = t.wrapT = wrap;
    return t;
}

}  // namespace

TEST_CASE("reference.texture.repeat_takes_the_index_mod_the_size_and_clamp_the_edge", "[unit]") {
    CHECK(wrapTexel(TextureWrap::repeat, -1, 8) == 7);
    CHECK(wrapTexel(TextureWrap::repeat, 8, 8) == 0);
    CHECK(wrapTexel(TextureWrap::repeat, 19, 8) == 3);
    CHECK(wrapTexel(TextureWrap::clampToEdge, -3, 8) == 0);
    CHECK(wrapTexel(TextureWrap::clampToEdge, 9, 8) == 7);
    CHECK(wrapTexel(TextureWrap::clampToEdge, 5, 8) == 5);
}

TEST_CASE("reference.texture.texels_are_k_over_255", "[unit]") {
    const TextureDesc t = ramp(TextureWrap::repeat);
    CHECK(texelValue(t, 1, 0).r == 85.0f / 255.0f);
    CHECK(texelValue(t, 3, 0).a == 1.0f);
}

TEST_CASE("reference.texture.nearest_is_the_floor_and_only_a_boundary_is_ambiguous", "[unit]") {
    const TextureDesc t = ramp(TextureWrap::repeat);
    // s = 0.6: u = 2.4, texel 2, 0.4 texel from any boundary: one texel.
    const TexelChoice inside = selectTexels(t, 0.6, 0.5, 1e-6, 1e-6);
    CHECK(inside.own == texelValue(t, 2, 0));
    CHECK(inside.others.empty());
    // s = 0.5: u = 2 exactly, floor 2; within 1e-6 of the boundary, texel 1 too.
    const TexelChoice edge = selectTexels(t, 0.5, 0.5, 1e-6, 1e-6);
    CHECK(edge.own == texelValue(t, 2, 0));
    REQUIRE(edge.others.size() == 1);
    CHECK(edge.others[0] == texelValue(t, 1, 0));
    // s = 1.0 under repeat: u = 4, texel 0, and texel 3 across the boundary; under clamp both
    // sides are texel 3, so nothing is ambiguous.
    const TexelChoice wrapped = selectTexels(t, 1.0, 0.5, 1e-6, 1e-6);
    CHECK(wrapped.own == texelValue(t, 0, 0));
    REQUIRE(wrapped.others.size() == 1);
    CHECK(wrapped.others[0] == texelValue(t, 3, 0));
    const TextureDesc c = ramp(TextureWrap::clampToEdge);
    const TexelChoice clamped = selectTexels(c, 1.0, 0.5, 1e-6, 1e-6);
    CHECK(clamped.own == texelValue(c, 3, 0));
    CHECK(clamped.others.empty());
    // A bound wider than the texture: every other texel, each once.
    CHECK(selectTexels(t, 0.5, 0.5, 10.0, 0.0).others.size() == 3);
}

TEST_CASE("reference.texture.modulate_multiplies_and_replace_takes_the_texel", "[unit]") {
    const Vec4<float> fragment(0.5f, 1.0f, 0.25f, 0.5f);
    const glm::vec4 texel(0.5f, 0.25f, 1.0f, 0.5f);
    CHECK(textureEnvironment(TextureEnv::modulate, fragment, texel) == Vec4<float>(0.25f, 0.25f, 0.25f, 0.25f));
    CHECK(textureEnvironment(TextureEnv::replace, fragment, texel) == Vec4<float>(0.5f, 0.25f, 1.0f, 0.5f));
}
