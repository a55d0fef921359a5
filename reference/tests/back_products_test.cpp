// Policy::backLightProducts = mesa22_3 (lighting.h mesaBackLightProducts, pipeline/back_products.h):
// Mesa 22.3's back light products of a per-vertex back material, against values derived by hand
// from ffvertex_prog.c's `MUL tmp.x` and measured with a one-triangle OSMesa program on llvmpipe and
// softpipe (Mesa 22.3.6); and which products the vbo rules make per-vertex in a batch.
#include "pipeline/back_products.h"

#include "glint/reference/geometry.h"
#include "glint/reference/lighting.h"
#include "glint/reference/scene.h"
#include "lighting_test_support.h"

#include <catch2/catch.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <array>
#include <cmath>
#include <span>
#include <vector>

using namespace glint;
using namespace glint::test;

namespace {

constexpr std::array<bool, 3> kNone{false, false, false};
constexpr std::array<bool, 3> kAmbient{true, false, false};
constexpr std::array<bool, 3> kDiffuse{false, true, false};

// The back face lit with `fromFront` formed as Mesa forms it: one light, normal along it.
Vec4<float> backColor(const Material& back, const Material& front, const LightModel& lm, const Light& light,
                      std::array<bool, 3> fromFront) {
    const std::array<LightInputs<float>, 1> in{lightInputs<float>(light, lm)};
    const std::span<const LightInputs<float>> used(in);
    const MaterialInputs<float> m =
        mesaBackLightProducts(materialInputs(back, lm, used), materialInputs(front, lm, used), fromFront, 1);
    const Vec3<float> n(0, 0, 1), v(0, 0, 0);
    return clampColor(sumOverLights<float>(used, m, v, n, lm, Policy{}).primary);
}

// One light along the normal: n·VP = 1. d_cl = (0.5, 0.25, 0.125), a_cl = (0.3, 0.6, 0.9).
Light testLight() {
    Light l = directionalLight({0, 0, 1});
    l.diffuse = Color(0.5, 0.25, 0.125, 1);
    l.ambient = Color(0.3, 0.6, 0.9, 1);
    return l;
}

}  // namespace

TEST_CASE("reference.policy.back_light_products.diffuse_green_blue_from_the_front", "[unit]") {
    // Back d_cm = (0.6, 0.7, 0.8) per vertex, front d_cm = (0.2, 0.3, 0.1) per vertex (colour
    // material on the front diffuse), ambient products zero (a_cm = 0):
    //   spec:   d_cm·d_cl = (0.6·0.5, 0.7·0.25, 0.8·0.125) = (0.3, 0.175, 0.1)
    //   Mesa:   (0.6·0.5, 0.3·0.25, 0.1·0.125)             = (0.3, 0.075, 0.0125)
    // The OSMesa probe (glColorMaterial(GL_FRONT, GL_DIFFUSE), glMaterial(GL_BACK, GL_DIFFUSE)
    // between the vertices, a clockwise triangle) reads (0.300000, 0.075000, 0.012500) on both
    // llvmpipe and softpipe.
    constexpr glm::dvec4 kSpec(0.3, 0.175, 0.1, 1), kMesa(0.3, 0.075, 0.0125, 1);
    Material back = blackMaterial(), front = blackMaterial();
    back.diffuse = Color(0.6, 0.7, 0.8, 1);
    front.diffuse = Color(0.2, 0.3, 0.1, 1);
    const LightModel lm = darkModel();
    checkColor(backColor(back, front, lm, testLight(), kDiffuse), kMesa, relTol<float>());
    // Negative control: without the substitution the same inputs give the spec's value, which the
    // Mesa value misses by 0.1 in green.
    checkColor(backColor(back, front, lm, testLight(), kNone), kSpec, relTol<float>());
    CHECK(std::abs(double(backColor(back, front, lm, testLight(), kDiffuse).g) - kSpec.g) > 0.09);
}

TEST_CASE("reference.policy.back_light_products.ambient_product_only_not_the_scene_colour", "[unit]") {
    // Back a_cm = (0.2, 0.2, 0.3), front a_cm = (0.5, 0, 0), a_cs = 0.1, a_cl = (0.3, 0.6, 0.9), no
    // diffuse. The scene colour a_cm·a_cs = (0.02, 0.02, 0.03) is Mesa's full MAD of the back's
    // attributes; only the light product a_cm·a_cl takes the front's green and blue:
    //   spec: (0.02 + 0.06, 0.02 + 0.12, 0.03 + 0.27) = (0.08, 0.14, 0.30)
    //   Mesa: (0.02 + 0.06, 0.02 + 0.6·0, 0.03 + 0.9·0) = (0.08, 0.02, 0.03)
    // A model that replaced the back material itself would also move the scene colour:
    //   (0.05 + 0.06, 0, 0) = (0.11, 0, 0).
    constexpr glm::dvec4 kSpec(0.08, 0.14, 0.30, 1), kMesa(0.08, 0.02, 0.03, 1);
    Material back = blackMaterial(), front = blackMaterial();
    back.ambient = Color(0.2, 0.2, 0.3, 1);
    front.ambient = Color(0.5, 0, 0, 1);
    LightModel lm = darkModel();
    lm.ambient = Color(0.1, 0.1, 0.1, 1);
    Light l = testLight();
    l.diffuse = Color(0, 0, 0, 1);
    checkColor(backColor(back, front, lm, l, kAmbient), kMesa, relTol<float>());
    checkColor(backColor(back, front, lm, l, kNone), kSpec, relTol<float>());
}

TEST_CASE("reference.policy.back_light_products.ranks_pair_back_with_front_products", "[unit]") {
    using pipeline::mesaBackFromFront;
    using pipeline::PerVertexProducts;
    // The k-th per-vertex back product lands in the k-th per-vertex front product's temporary.
    // Same term at the same rank: modelled.
    CHECK(mesaBackFromFront(PerVertexProducts{{false, true, false}, {false, true, false}}) == kDiffuse);
    CHECK(mesaBackFromFront(PerVertexProducts{{true, true, true}, {true, true, true}}) ==
          std::array<bool, 3>{true, true, true});
    // Another term at that rank (front ambient, back diffuse: measured (0.3, 0.18, 0.09), the
    // front ambient product's green and blue): not a material substitution, not modelled.
    CHECK(mesaBackFromFront(PerVertexProducts{{true, false, false}, {false, true, false}}) == kNone);
    // No front product at that rank: a register nothing wrote (undefined), not modelled.
    CHECK(mesaBackFromFront(PerVertexProducts{{false, false, false}, {true, true, false}}) == kNone);
    // Front diffuse and specular, back all three: back ambient↔front diffuse, back diffuse↔front
    // specular, back specular↔nothing.
    CHECK(mesaBackFromFront(PerVertexProducts{{false, true, true}, {true, true, true}}) == kNone);
    // Constant back material: nothing to substitute.
    CHECK(mesaBackFromFront(PerVertexProducts{{true, true, true}, {false, false, false}}) == kNone);
}

namespace {

// Two quads, the second clockwise, colour material on the back, per-vertex colours: the shape of
// scenes/material/back_color_material_back.toml.
ExpandedScene twoQuads(std::size_t firstVertices = 4) {
    ExpandedScene e;
    DrawBatch b;
    b.primitive = Primitive::quads;
    b.perVertexColor = true;
    b.vertices.resize(4);
    e.batches.push_back(b);
    e.batches.push_back(b);
    e.batches[0].vertices.resize(firstVertices);
    return e;
}

SceneDesc colorMaterialOnBack(DrawPath path) {
    SceneDesc s;
    s.lighting = true;
    s.lightModel.twoSide = true;
    s.colorMaterial = ColorMaterial{true, Face::back, ColorMaterialMode::ambientAndDiffuse};
    s.drawPath = path;
    return s;
}

}  // namespace

TEST_CASE("reference.policy.back_light_products.vbo_keeps_materials_per_vertex_after_a_small_batch", "[unit]") {
    using pipeline::mesaPerVertexProducts;
    constexpr std::array<bool, 3> kAll{true, true, true}, kAmbientDiffuse{true, true, false};
    const SceneDesc immediate = colorMaterialOnBack(DrawPath::immediate);
    // The first batch: its glMaterial calls come before any vertex, and glBegin makes them current
    // values; only the colour-tracked back products are per vertex.
    {
        const auto p = mesaPerVertexProducts(immediate, twoQuads(), 0);
        CHECK(p.front == kNone);
        CHECK(p.back == kAmbientDiffuse);
    }
    // The second batch after 4 stored vertices: the glMaterial calls stay in the vertex format,
    // every product of both faces is per vertex (the back's ambient and diffuse through the colour).
    {
        const auto p = mesaPerVertexProducts(immediate, twoQuads(), 1);
        CHECK(p.front == kAll);
        CHECK(p.back == kAll);
    }
    // Negative controls: after 9 stored vertices the new attribute resets the format; a changed
    // modelview flushes it; glDrawArrays draws from the arrays alone.
    CHECK(mesaPerVertexProducts(immediate, twoQuads(9), 1).front == kNone);
    {
        ExpandedScene moved = twoQuads();
        moved.batches[1].modelview = glm::translate(glm::dmat4(1.0), glm::dvec3(0.001, 0, 0));
        CHECK(mesaPerVertexProducts(immediate, moved, 1).front == kNone);
    }
    {
        const auto p = mesaPerVertexProducts(colorMaterialOnBack(DrawPath::arrays), twoQuads(), 1);
        CHECK(p.front == kNone);
        CHECK(p.back == kAmbientDiffuse);
    }
    // A material change between vertices is glMaterial inside glBegin/glEnd on every path.
    {
        ExpandedScene changes = twoQuads();
        changes.batches[1].materialOf = {0, 0, 1, 1};
        CHECK(mesaPerVertexProducts(colorMaterialOnBack(DrawPath::vbo), changes, 1).front == kAll);
    }
}
