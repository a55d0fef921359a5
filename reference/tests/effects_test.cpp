// deriveEffects(): each flag from the state that turns it on, and only from that; the
// specialized kernel against lightVertex() on hand-built scenes.
#include "glint/reference/effects.h"
#include "glint/reference/render.h"

#include <catch2/catch.hpp>

#include <cstring>
#include <string>
#include <vector>

using namespace glint;

namespace {

// A lit sphere with one directional light: diffuse only (zero ambient and specular everywhere).
SceneDesc diffuseOnly() {
    SceneDesc s;
    s.width = s.height = 32;
    s.lightModel.ambient = Color(0, 0, 0, 1);
    s.frontMaterial.ambient = Color(0, 0, 0, 1);
    s.backMaterial.ambient = Color(0, 0, 0, 1);
    LightDesc l;
    l.light = Light::defaults(0);
    l.light.specular = Color(0, 0, 0, 1);
    l.position = {1, 1, 1, 0};
    s.lights.push_back(l);
    ObjectDesc o;
    SurfaceDesc surf;
    surf.radius = 0.8;
    surf.segments = {12, 6};
    o.surface = surf;
    o.normalSource = NormalSource::parametric;
    s.objects.push_back(o);
    return s;
}

std::vector<std::string> names(const SceneDesc& s) { return deriveEffects(s).names(); }
using Names = std::vector<std::string>;

}  // namespace

TEST_CASE("reference.effects.vocabulary_round_trips", "[unit]") {
    REQUIRE(effectNames().size() == kEffectCount);
    for (std::size_t i = 0; i < kEffectCount; ++i) {
        const Effect e = static_cast<Effect>(i);
        CAPTURE(i, effectName(e));
        CHECK(effectFromName(effectName(e)) == e);
    }
    CHECK_FALSE(effectFromName("phong").has_value());
}

TEST_CASE("reference.effects.diffuse_only_scene", "[unit]") {
    CHECK(names(diffuseOnly()) == Names{"lighting", "gouraud_shading", "diffuse", "directional_light"});
}

TEST_CASE("reference.effects.each_flag_from_its_state", "[unit]") {
    SceneDesc s = diffuseOnly();
    SECTION("lighting off leaves only the shading mode") {
        s.lighting = false;
        s.shadeModel = ShadeModel::phong;  // no lighting: nothing to evaluate per pixel
        CHECK(names(s) == Names{"gouraud_shading"});
    }
    SECTION("specular needs both s_cm and s_cl non-zero in the same channel") {
        s.frontMaterial.specular = Color(1, 0, 0, 1);
        s.lights[0].light.specular = Color(0, 1, 0, 1);  // (1,0,0)·(0,1,0) = 0
        CHECK_FALSE(deriveEffects(s).has(Effect::specular));
        s.lights[0].light.specular = Color(0.5, 0, 0, 1);
        CHECK(deriveEffects(s).has(Effect::specular));
    }
    SECTION("colour material on specular makes s_cm the vertex colour") {
        s.colorMaterial.enabled = true;
        s.colorMaterial.mode = ColorMaterialMode::specular;
        CHECK_FALSE(deriveEffects(s).has(Effect::specular));  // s_cl is still zero
        s.lights[0].light.specular = Color(1, 1, 1, 1);
        CHECK(deriveEffects(s).has(Effect::specular));
        CHECK(deriveEffects(s).has(Effect::colorMaterial));
    }
    SECTION("local viewer and separate specular only count with a specular term") {
        s.lightModel.localViewer = true;
        s.lightModel.colorControl = ColorControl::separateSpecular;
        CHECK_FALSE(deriveEffects(s).has(Effect::localViewer));
        CHECK_FALSE(deriveEffects(s).has(Effect::separateSpecular));
        s.frontMaterial.specular = Color(1, 1, 1, 1);
        s.lights[0].light.specular = Color(1, 1, 1, 1);
        CHECK(deriveEffects(s).has(Effect::localViewer));
        CHECK(deriveEffects(s).has(Effect::separateSpecular));
    }
    SECTION("attenuation only on a positional light") {
        s.lights[0].light.attenuation = Attenuation(1, 0.5, 0);
        CHECK_FALSE(deriveEffects(s).has(Effect::attenuation));  // w = 0: att = 1
        s.lights[0].position.w = 1;
        CHECK(deriveEffects(s).has(Effect::attenuation));
        CHECK(deriveEffects(s).has(Effect::positionalLight));
        CHECK_FALSE(deriveEffects(s).has(Effect::directionalLight));
    }
    SECTION("a spot is a cutoff other than 180") {
        s.lights[0].light.spotCutoff = SpotCutoff(30);
        CHECK(deriveEffects(s).has(Effect::spot));
    }
    SECTION("a light whose every product is zero does not count") {
        LightDesc dark;
        dark.light = Light::defaults(1);  // black diffuse and specular, black ambient
        s.lights.push_back(dark);
        const EffectSet e = deriveEffects(s);
        CHECK(e.activeLights == std::vector<int>{0});
        CHECK_FALSE(e.has(Effect::multipleLights));
        s.lights[1].light.diffuse = Color(0.2, 0.2, 0.2, 1);
        CHECK(deriveEffects(s).has(Effect::multipleLights));
    }
    SECTION("specular lights and the largest shininess a specular term is raised to") {
        constexpr double kLit = 20, kUnlit = 90;  // an object without specular colour has kUnlit
        s.lights[0].light.specular = Color(1, 1, 1, 1);
        s.frontMaterial.specular = Color(0.5, 0.5, 0.5, 1);
        s.frontMaterial.shininess = Exponent(kLit);
        LightDesc diffuseLight;
        diffuseLight.light = Light::defaults(1);
        diffuseLight.light.diffuse = Color(0.3, 0.3, 0.3, 1);
        s.lights.push_back(diffuseLight);  // specular (0, 0, 0): contributes, but no highlight
        ObjectDesc dull = s.objects[0];
        dull.frontMaterial = Material{};
        dull.frontMaterial->shininess = Exponent(kUnlit);
        s.objects.push_back(dull);
        const EffectSet e = deriveEffects(s);
        CHECK(e.activeLights == std::vector<int>{0, 1});
        CHECK(e.specularLights == std::vector<int>{0});
        CHECK(e.shininess == kLit);
        s.frontMaterial.specular = Color(0, 0, 0, 1);
        CHECK(deriveEffects(s).specularLights.empty());
        CHECK(deriveEffects(s).shininess == 0);
    }
    SECTION("the back material counts only with two-sided lighting") {
        s.backMaterial.emission = Color(0.5, 0, 0, 1);
        CHECK_FALSE(deriveEffects(s).has(Effect::ambient));
        s.lightModel.twoSide = true;
        CHECK(deriveEffects(s).has(Effect::ambient));
        CHECK(deriveEffects(s).has(Effect::twoSide));
    }
    SECTION("normalize, rescale and shading modes") {
        s.normalize = true;
        s.rescaleNormal = true;
        s.shadeModel = ShadeModel::flat;
        CHECK(names(s) == Names{"lighting", "flat_shading", "diffuse", "directional_light", "normalize", "rescale_normal"});
    }
}

// The specialized kernel is lightVertex() with the zero terms removed: same bits for every mask
// the state can produce, over a spread of vertices and normals (including unnormalized ones).
TEST_CASE("reference.effects.specialized_kernel_matches_light_vertex_bitwise", "[unit]") {
    SceneDesc s = diffuseOnly();
    s.frontMaterial.specular = Color(0.6, 0.5, 0.4, 1);
    s.frontMaterial.shininess = Exponent(20);
    s.lights[0].light.specular = Color(1, 1, 1, 1);
    LightDesc p;
    p.light = Light::defaults(1);
    p.light.diffuse = Color(0.3, 0.4, 0.5, 1);
    p.light.specular = Color(0.2, 0.2, 0.2, 1);
    p.position = {-1, 0.5, 2, 1};
    s.lights.push_back(p);
    for (unsigned variant = 0; variant < 16; ++variant) {
        s.lightModel.localViewer = (variant & 1) != 0;
        s.lights[1].light.attenuation = (variant & 2) ? Attenuation(0.5, 0.3, 0.1) : Attenuation();
        s.lights[1].light.spotCutoff = (variant & 4) ? SpotCutoff(40) : SpotCutoff(180);
        s.lights[1].spotDirection = {0.5, -0.25, -1};
        s.lightModel.colorControl = (variant & 8) ? ColorControl::separateSpecular : ColorControl::single;
        const EffectSet e = deriveEffects(s);
        const std::vector<Light> lights = {s.lights[0].light, s.lights[1].light};
        const Policy policy;
        const PreparedLighting<float> pre = prepareLighting<float>(lights, e, s.lightModel, policy);
        const auto fn = specializedLightFn<float>(kernelMask(e));
        const PreparedMaterial<float> material = prepareMaterial(pre, s.frontMaterial);
        for (int i = 0; i < 200; ++i) {
            const float a = 0.37f * float(i), b = 0.11f * float(i);
            const Vec3<float> v(std::sin(a) * 0.8f, std::cos(b) * 0.6f, -0.5f + 0.3f * std::sin(a + b));
            const Vec3<float> n = Vec3<float>(std::cos(a), std::sin(b), 0.5f + std::cos(a - b)) * (0.5f + 0.01f * float(i));
            const LitColor<float> g = lightVertex<float>(v, n, s.frontMaterial, s.lightModel, lights, policy);
            const LitColor<float> k = fn(pre, v, n, s.frontMaterial, nullptr);
            const LitColor<float> kp = fn(pre, v, n, s.frontMaterial, &material);  // the precomputed material
            CAPTURE(variant, i, kernelMask(e), g.primary.x, k.primary.x, g.secondary.x, k.secondary.x);
            CHECK(std::memcmp(&g, &k, sizeof g) == 0);
            CHECK(std::memcmp(&g, &kp, sizeof g) == 0);
        }
    }
}

// Flat, Gouraud and two-sided Phong through the whole renderer: the images agree bit for bit.
TEST_CASE("reference.effects.render_paths_agree_bitwise", "[unit]") {
    SceneDesc s = diffuseOnly();
    for (ShadeModel m : {ShadeModel::flat, ShadeModel::smooth, ShadeModel::phong}) {
        s.shadeModel = m;
        s.lightModel.twoSide = m == ShadeModel::phong;
        RenderOptions g{1, true}, k{1, false};
        const RefImage a = render(s, Policy{}, g), b = render(s, Policy{}, k);
        CAPTURE(int(m));
        REQUIRE(a.color.pixels.size() == b.color.pixels.size());
        CHECK(std::memcmp(a.color.pixels.data(), b.color.pixels.data(), a.color.pixels.size() * sizeof(glm::vec4)) == 0);
        CHECK(a.coverage == b.coverage);
    }
}
