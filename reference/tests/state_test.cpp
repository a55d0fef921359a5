// GL's defaults and ranges for the lighting state (GL 2.1 §2.14.2, tables 6.9–6.11).
#include "glint/reference/state.h"

#include <catch2/catch.hpp>

#include <limits>

using namespace glint;

TEST_CASE("reference.state.light0_differs_from_lights_1_to_7", "[unit]") {
    const Light l0 = Light::defaults(0);
    CHECK(l0.diffuse == Color(1, 1, 1, 1));
    CHECK(l0.specular == Color(1, 1, 1, 1));
    for (int i = 1; i < 8; ++i) {
        const Light li = Light::defaults(i);
        CHECK(li.diffuse == Color(0, 0, 0, 1));
        CHECK(li.specular == Color(0, 0, 0, 1));
        CHECK(li.ambient == Color(0, 0, 0, 1));
        CHECK(li.positionEye == glm::dvec4(0, 0, 1, 0));
        CHECK(li.spotDirectionEye == glm::dvec3(0, 0, -1));
        CHECK(li.spotCutoff.degrees() == 180.0);
        CHECK(li.attenuation.isDefault());
    }
}

TEST_CASE("reference.state.material_and_model_defaults", "[unit]") {
    const Material m;
    CHECK(m.ambient == Color(0.2, 0.2, 0.2, 1));
    CHECK(m.diffuse == Color(0.8, 0.8, 0.8, 1));
    CHECK(m.specular == Color(0, 0, 0, 1));
    CHECK(m.emission == Color(0, 0, 0, 1));
    CHECK(m.shininess.value() == 0.0);
    const LightModel lm;
    CHECK(lm.ambient == Color(0.2, 0.2, 0.2, 1));
    CHECK_FALSE(lm.localViewer);
    CHECK_FALSE(lm.twoSide);
    CHECK(lm.colorControl == ColorControl::single);
    const ColorMaterial cm;
    CHECK_FALSE(cm.enabled);
    CHECK(cm.face == Face::frontAndBack);
    CHECK(cm.mode == ColorMaterialMode::ambientAndDiffuse);
}

TEST_CASE("reference.state.out_of_range_values_cannot_be_constructed", "[unit]") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    CHECK_NOTHROW(Exponent(0.0));
    CHECK_NOTHROW(Exponent(128.0));
    CHECK_THROWS_AS(Exponent(128.0001), RangeError);
    CHECK_THROWS_AS(Exponent(-1e-9), RangeError);
    CHECK_THROWS_AS(Exponent(nan), RangeError);
    CHECK_NOTHROW(SpotCutoff(90.0));
    CHECK_NOTHROW(SpotCutoff(180.0));
    CHECK_THROWS_AS(SpotCutoff(91.0), RangeError);
    CHECK_THROWS_AS(SpotCutoff(179.9), RangeError);
    CHECK_THROWS_AS(SpotCutoff(-1.0), RangeError);
    CHECK_NOTHROW(Attenuation(0, 0, 0));
    CHECK_THROWS_AS(Attenuation(1, -0.5, 0), RangeError);
    CHECK_THROWS_AS(Attenuation(1, 0, std::numeric_limits<double>::infinity()), RangeError);
}

TEST_CASE("reference.state.color_material_replaces_only_the_tracked_property", "[unit]") {
    Material m;
    const Color c(0.1, 0.2, 0.3, 0.4);
    ColorMaterial cm{true, Face::front, ColorMaterialMode::specular};
    const Material front = applyColorMaterial(m, cm, Face::front, c);
    CHECK(front.specular == c);
    CHECK(front.diffuse == m.diffuse);
    const Material back = applyColorMaterial(m, cm, Face::back, c);
    CHECK(back.specular == m.specular);  // face = front leaves the back material alone
    cm.face = Face::frontAndBack;
    cm.mode = ColorMaterialMode::ambientAndDiffuse;
    const Material both = applyColorMaterial(m, cm, Face::back, c);
    CHECK(both.ambient == c);
    CHECK(both.diffuse == c);
    CHECK(both.emission == m.emission);
    cm.enabled = false;
    CHECK(applyColorMaterial(m, cm, Face::front, c).ambient == m.ambient);
}
