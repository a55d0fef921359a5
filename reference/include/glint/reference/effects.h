// Which lighting effects a scene actually uses, and the lighting kernel specialized to them.
//
// deriveEffects() reads a SceneDesc and names every effect that can change a pixel: a light
// whose colours are all zero, a specular term whose s_cm·s_cl is zero for every light, a local
// viewer without any specular term, are *not* used. The renderer (render.cpp) then runs
// lightVertexSpecialized<T, Mask>, instantiated for the mask of the kernel effects, through a
// table filled once per scene: a disabled effect is not branched over per vertex, it is absent.
//
// The specialized kernel is lighting.h's sumOverLights() itself, instantiated with the bits of
// the kernel effects the scene does not use cleared, so it gives results bit-identical to
// lightVertex(): the terms it keeps are the same operations in the same order, and the terms it
// drops are those whose value is exactly zero or one for every input: a zero colour product
// contributes +0, a directional light's attenuation is 1, an omni light's spot factor is 1, a
// positional light with k = (1, 0, 0) has 1/(1 + 0·d + 0·d²) = 1. Quantities constant over the
// scene (LightInputs and, without colour material, MaterialInputs) are computed once per scene
// instead of once per call, by the same functions.
// The one input where the two differ is outside every scene the loader accepts: a non-unit normal
// so long that (n ⊙ ĥ)^s overflows to ∞ while s_cm·s_cl = 0 (the general path then gives ∞·0 = NaN,
// the specialized one 0).
//
// render.cpp also instantiates its Phong pixel per mask, with this kernel inlined, and carries
// only the attributes the effects can make non-zero. Not specialized: geometry, clipping,
// rasterization and the depth test, which no effect changes.
#pragma once

#include "glint/reference/lighting.h"
#include "glint/reference/scene.h"

#include <array>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace glint {

// The vocabulary of `effects = [...]` in scene files, one name per flag, in this order.
enum class Effect : unsigned {
    lighting,           // GL_LIGHTING on
    flatShading,        // shade_model = "flat"
    gouraudShading,     // shade_model = "smooth" (or "phong" with lighting off: nothing to light per pixel)
    phongShading,       // shade_model = "phong" with lighting on
    ambient,            // some a_cm·a_cs or a_cm·a_cl (or the emission e_cm) can be non-zero
    diffuse,            // d_cm·d_cl ≠ 0 for some light
    specular,           // s_cm·s_cl ≠ 0 for some light (with colour material on specular: s_cl ≠ 0)
    directionalLight,   // some contributing light has w = 0
    positionalLight,    // some contributing light has w ≠ 0: VP and the distance per vertex
    attenuation,        // some contributing positional light has k ≠ (1, 0, 0)
    spot,               // some contributing light has a cutoff ≠ 180
    multipleLights,     // more than one light contributes
    localViewer,        // local_viewer with a specular term (without one it changes nothing)
    twoSide,            // two_side with lighting on
    separateSpecular,   // separate_specular with a specular term
    colorMaterial,      // GL_COLOR_MATERIAL with lighting on
    normalize,          // GL_NORMALIZE with lighting on
    rescaleNormal,      // GL_RESCALE_NORMAL with lighting on
    texture,            // some object has a 2-D texture (GL_TEXTURE_2D on for it), lit or not
};
inline constexpr std::size_t kEffectCount = 19;

[[nodiscard]] std::string_view effectName(Effect e);
[[nodiscard]] std::optional<Effect> effectFromName(std::string_view name);
[[nodiscard]] std::span<const std::string_view> effectNames();  // the whole vocabulary

struct EffectSet {
    std::array<bool, kEffectCount> flags{};
    // Lights (indices into SceneDesc::lights) that can contribute: some colour is non-zero.
    std::vector<int> activeLights;
    // The active lights whose specular term can be non-zero on some face, and the largest
    // shininess of a face it can be non-zero on (0 without specular).
    std::vector<int> specularLights;
    double shininess = 0;

    [[nodiscard]] bool has(Effect e) const { return flags[static_cast<unsigned>(e)]; }
    void set(Effect e, bool on = true) { flags[static_cast<unsigned>(e)] = on; }
    [[nodiscard]] std::vector<std::string> names() const;  // in vocabulary order
    bool operator==(const EffectSet&) const = default;
};

[[nodiscard]] EffectSet deriveEffects(const SceneDesc& scene);

// --- The specialized kernel ------------------------------------------------------------------

// The bits of lighting.h's kernel:: mask that `effects` needs: specular, positional light,
// attenuation, spot and local viewer change the kernel's code; the other effects (two-side,
// separate specular, colour material, normalize, shading) change which data the pipeline carries.
[[nodiscard]] unsigned kernelMask(const EffectSet& effects);

// The contributing lights with their scene-constant quantities (lighting.h's LightInputs).
template <class T> using PreparedLight = LightInputs<T>;

template <class T> struct PreparedLighting {
    std::vector<PreparedLight<T>> lights;
    const LightModel* model = nullptr;
    const Policy* policy = nullptr;
};

template <class T>
[[nodiscard]] PreparedLighting<T> prepareLighting(std::span<const Light> lightsEye, const EffectSet& effects,
                                                  const LightModel& model, const Policy& policy) {
    PreparedLighting<T> out;
    out.model = &model;
    out.policy = &policy;
    for (int i : effects.activeLights) out.lights.push_back(lightInputs<T>(lightsEye[std::size_t(i)], model));
    return out;
}

// A material's scene-constant quantities, for a face whose material colour material does not
// change; `ambient[i]` pairs it with PreparedLighting::lights[i].
template <class T> using PreparedMaterial = MaterialInputs<T>;

template <class T>
[[nodiscard]] PreparedMaterial<T> prepareMaterial(const PreparedLighting<T>& pre, const Material& material) {
    return materialInputs<T>(material, *pre.model, pre.lights);
}

// lightVertex() (lighting.h) with the terms of the effects outside Mask left out. `prepared`:
// the material's precomputed quantities, or null to compute them from `material`.
template <class T, unsigned Mask>
[[nodiscard]] LitColor<T> lightVertexSpecialized(const PreparedLighting<T>& pre, const Vec3<T>& vertexEye,
                                                 const Vec3<T>& n, const Material& material,
                                                 const PreparedMaterial<T>* prepared) {
    if (prepared) return lightVertexSpecialized<T, Mask>(pre, vertexEye, n, *prepared);
    return lightVertexSpecialized<T, Mask>(pre, vertexEye, n, prepareMaterial(pre, material));
}

// The one loop, sumOverLights(), instantiated for Mask and clamped as lightVertex() clamps.
// Always inlined into its callers (the table's entry points below and the specialized Phong
// pixel), which is the point of instantiating it per mask.
template <class T, unsigned Mask>
[[nodiscard, gnu::always_inline]] inline LitColor<T> lightVertexSpecialized(const PreparedLighting<T>& pre,
                                                                          const Vec3<T>& vertexEye, const Vec3<T>& n,
                                                                          const PreparedMaterial<T>& m) {
    const LitColor<T> out = sumOverLights<T, Mask>(pre.lights, m, vertexEye, n, *pre.model, *pre.policy);
    // Without specular the secondary colour is +0 in every channel, which clamping keeps.
    if constexpr ((Mask & kernel::kSpecular) == 0) return {clampColor(out.primary), out.secondary};
    else return {clampColor(out.primary), clampColor(out.secondary)};
}

template <class T>
using SpecializedLightFn = LitColor<T> (*)(const PreparedLighting<T>&, const Vec3<T>&, const Vec3<T>&,
                                           const Material&, const PreparedMaterial<T>*);

namespace detail {
template <class T, unsigned... M>
constexpr std::array<SpecializedLightFn<T>, sizeof...(M)> lightTable(std::integer_sequence<unsigned, M...>) {
    return {&lightVertexSpecialized<T, M>...};
}
}  // namespace detail

// The kernel for `mask`, from a table of every instantiation (chosen once per scene).
template <class T> [[nodiscard]] SpecializedLightFn<T> specializedLightFn(unsigned mask) {
    static constexpr auto table = detail::lightTable<T>(std::make_integer_sequence<unsigned, kernel::kMaskCount>{});
    return table[mask];
}

}  // namespace glint
