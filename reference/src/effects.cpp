// deriveEffects(): which terms of the lighting equation can be non-zero in a scene.
#include "glint/reference/effects.h"

#include "glint/reference/geometry.h"

#include <algorithm>

namespace glint {
namespace {

constexpr std::array<std::string_view, kEffectCount> kNames = {
    "lighting",          "flat_shading",     "gouraud_shading", "phong_shading",   "ambient",
    "diffuse",           "specular",         "directional_light", "positional_light", "attenuation",
    "spot",              "multiple_lights",  "local_viewer",    "two_side",        "separate_specular",
    "color_material",    "normalize",        "rescale_normal",  "texture",
};

bool nonZeroRgb(const Color& c) { return c.r != 0.0 || c.g != 0.0 || c.b != 0.0; }

// u ⊙ v componentwise has a non-zero channel: the product a_cm·a_cl of the equation can be non-zero.
bool productNonZero(const Color& u, const Color& v) {
    return u.r * v.r != 0.0 || u.g * v.g != 0.0 || u.b * v.b != 0.0;
}

// The material properties a face may take once colour material has replaced the tracked ones by
// the current colour, which can be any colour: a tracked property counts as non-zero.
struct LitFace {
    Material m;
    bool emission = false, ambient = false, diffuse = false, specular = false;  // tracked
};

LitFace litFace(const Material& m, const ColorMaterial& cm, Face face) {
    LitFace f{m};
    if (!cm.enabled || !(cm.face == face || cm.face == Face::frontAndBack)) return f;
    switch (cm.mode) {
        case ColorMaterialMode::emission: f.emission = true; break;
        case ColorMaterialMode::ambient: f.ambient = true; break;
        case ColorMaterialMode::diffuse: f.diffuse = true; break;
        case ColorMaterialMode::specular: f.specular = true; break;
        case ColorMaterialMode::ambientAndDiffuse: f.ambient = f.diffuse = true; break;
    }
    return f;
}

bool term(bool tracked, const Color& materialColor, const Color& lightColor) {
    return tracked ? nonZeroRgb(lightColor) : productNonZero(materialColor, lightColor);
}

}  // namespace

std::string_view effectName(Effect e) { return kNames[static_cast<unsigned>(e)]; }

std::optional<Effect> effectFromName(std::string_view name) {
    const auto it = std::find(kNames.begin(), kNames.end(), name);
    if (it == kNames.end()) return std::nullopt;
    return static_cast<Effect>(it - kNames.begin());
}

std::span<const std::string_view> effectNames() { return kNames; }

std::vector<std::string> EffectSet::names() const {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < kEffectCount; ++i)
        if (flags[i]) out.emplace_back(kNames[i]);
    return out;
}

EffectSet deriveEffects(const SceneDesc& s) {
    EffectSet e;
    const bool lit = s.lighting;
    e.set(Effect::lighting, lit);
    e.set(Effect::flatShading, s.shadeModel == ShadeModel::flat);
    e.set(Effect::phongShading, s.shadeModel == ShadeModel::phong && lit);
    e.set(Effect::gouraudShading, s.shadeModel == ShadeModel::smooth || (s.shadeModel == ShadeModel::phong && !lit));
    e.set(Effect::texture, std::any_of(s.objects.begin(), s.objects.end(), [](const ObjectDesc& o) { return o.texture.has_value(); }));
    if (!lit) return e;

    // Every face material some vertex may be lit with: each object's (or the scene's) front, and
    // its back when two-sided lighting can select it.
    const bool twoSide = s.lightModel.twoSide;
    std::vector<LitFace> faces;
    auto addObject = [&](const ObjectDesc& o) {
        // With material changes between vertices, each state some vertex is lit with.
        for (const FaceMaterials& m : vertexMaterials(s, o)) {
            faces.push_back(litFace(m.front, s.colorMaterial, Face::front));
            if (twoSide) faces.push_back(litFace(m.back, s.colorMaterial, Face::back));
        }
    };
    for (const ObjectDesc& o : s.objects) addObject(o);
    if (s.objects.empty()) addObject(ObjectDesc{});

    bool ambient = false, diffuse = false, specular = false;
    for (const LitFace& f : faces)
        ambient = ambient || f.emission || nonZeroRgb(f.m.emission) || term(f.ambient, f.m.ambient, s.lightModel.ambient);
    for (std::size_t i = 0; i < s.lights.size(); ++i) {
        const Light& l = s.lights[i].light;
        bool a = false, d = false, sp = false;
        double shininess = 0;
        for (const LitFace& f : faces) {
            a = a || term(f.ambient, f.m.ambient, l.ambient);
            d = d || term(f.diffuse, f.m.diffuse, l.diffuse);
            if (term(f.specular, f.m.specular, l.specular)) {
                sp = true;
                shininess = std::max(shininess, f.m.shininess.value());
            }
        }
        if (!(a || d || sp)) continue;  // every term of this light is an exact zero
        e.activeLights.push_back(int(i));
        if (sp) {
            e.specularLights.push_back(int(i));
            e.shininess = std::max(e.shininess, shininess);
        }
        ambient = ambient || a;
        diffuse = diffuse || d;
        specular = specular || sp;
        if (s.lights[i].isPositional()) {
            e.set(Effect::positionalLight);
            if (!l.attenuation.isDefault()) e.set(Effect::attenuation);
        } else {
            e.set(Effect::directionalLight);
        }
        if (!l.spotCutoff.isOmni()) e.set(Effect::spot);
    }
    e.set(Effect::ambient, ambient);
    e.set(Effect::diffuse, diffuse);
    e.set(Effect::specular, specular);
    e.set(Effect::multipleLights, e.activeLights.size() > 1);
    e.set(Effect::localViewer, specular && s.lightModel.localViewer);
    e.set(Effect::separateSpecular, specular && s.lightModel.colorControl == ColorControl::separateSpecular);
    e.set(Effect::twoSide, twoSide);
    e.set(Effect::colorMaterial, s.colorMaterial.enabled);
    e.set(Effect::normalize, s.normalize);
    e.set(Effect::rescaleNormal, s.rescaleNormal);
    return e;
}

unsigned kernelMask(const EffectSet& e) {
    unsigned m = 0;
    if (e.has(Effect::specular)) m |= kernel::kSpecular;
    if (e.has(Effect::positionalLight)) m |= kernel::kPositional;
    if (e.has(Effect::attenuation)) m |= kernel::kAttenuation;
    if (e.has(Effect::spot)) m |= kernel::kSpot;
    if (e.has(Effect::localViewer)) m |= kernel::kLocalViewer;
    return m;
}

}  // namespace glint
