// Which lighting effects a scene actually uses, and the lighting kernel specialized to them.
//
// deriveEffects() reads a SceneDesc and names every effect that can change a pixel: a light
// whose colours are all zero, a specular term whose s_cm·s_cl is zero for every light, a local
// viewer without any specular term, are *not* used. The renderer (render.cpp) then runs
// lightVertexSpecialized<T, Mask>, instantiated for the mask of the kernel effects, through a
// table filled once per scene: a disabled effect is not branched over per vertex, it is absent.
//
// The specialized kernel gives results bit-identical to lightVertex() (lighting.h): it performs
// the same floating-point operations in the same order on every term it keeps, and the terms it
// drops are those whose value is exactly zero or one for every input: a zero colour product
// contributes +0, a directional light's attenuation is 1, an omni light's spot factor is 1, a
// positional light with k = (1, 0, 0) has 1/(1 + 0·d + 0·d²) = 1. Quantities constant over the
// scene (a directional light's VP, its half vector under the infinite viewer, light colours in T,
// and without colour material the material's colours and products: PreparedMaterial) are
// computed once with the very expressions lighting.h uses per vertex.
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
};
inline constexpr std::size_t kEffectCount = 18;

[[nodiscard]] std::string_view effectName(Effect e);
[[nodiscard]] std::optional<Effect> effectFromName(std::string_view name);
[[nodiscard]] std::span<const std::string_view> effectNames();  // the whole vocabulary

struct EffectSet {
    std::array<bool, kEffectCount> flags{};
    // Lights (indices into SceneDesc::lights) that can contribute: some colour is non-zero.
    std::vector<int> activeLights;

    [[nodiscard]] bool has(Effect e) const { return flags[static_cast<unsigned>(e)]; }
    void set(Effect e, bool on = true) { flags[static_cast<unsigned>(e)] = on; }
    [[nodiscard]] std::vector<std::string> names() const;  // in vocabulary order
    bool operator==(const EffectSet&) const = default;
};

[[nodiscard]] EffectSet deriveEffects(const SceneDesc& scene);

// --- The specialized kernel ------------------------------------------------------------------

// The effects that change the lighting kernel's code; the others (two-side, separate specular,
// colour material, normalize, shading) change which data the pipeline carries.
namespace kernel {
inline constexpr unsigned kSpecular = 1u << 0;
inline constexpr unsigned kPositional = 1u << 1;
inline constexpr unsigned kAttenuation = 1u << 2;
inline constexpr unsigned kSpot = 1u << 3;
inline constexpr unsigned kLocalViewer = 1u << 4;
inline constexpr unsigned kMaskCount = 1u << 5;
}  // namespace kernel

[[nodiscard]] unsigned kernelMask(const EffectSet& effects);

// One contributing light with its scene-constant quantities precomputed.
template <class T> struct PreparedLight {
    const Light* light = nullptr;
    Vec3<T> ambient{T(0)}, diffuse{T(0)}, specular{T(0)};
    Vec3<T> vpDirectional{T(0)};  // vpUnit() of a w = 0 light
    Vec3<T> halfInfinite{T(0)};   // halfVector(vpDirectional, (0,0,1))
};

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
    for (int i : effects.activeLights) {
        const Light& l = lightsEye[std::size_t(i)];
        PreparedLight<T> p;
        p.light = &l;
        p.ambient = vec3Of<T>(glm::dvec3(l.ambient));
        p.diffuse = vec3Of<T>(glm::dvec3(l.diffuse));
        p.specular = vec3Of<T>(glm::dvec3(l.specular));
        if (!l.isPositional()) {
            p.vpDirectional = vpUnit(l, Vec3<T>(T(0)));
            p.halfInfinite = halfVector(p.vpDirectional, Vec3<T>(T(0), T(0), T(1)));
        }
        out.lights.push_back(p);
    }
    return out;
}

// A material's scene-constant quantities, for a face whose material colour material does not
// change: the very expressions lightVertexSpecialized() would evaluate per call, so that using
// them changes no bit. `ambient[i]` is a_cm·a_cl of PreparedLighting::lights[i]. A fixed array,
// not a vector: with colour material the kernel prepares one per vertex or pixel.
template <class T> struct PreparedMaterial {
    Vec3<T> acm{T(0)}, dcm{T(0)}, scm{T(0)};
    Vec3<T> base{T(0)};  // e_cm + a_cm·a_cs
    T shininess = T(0), alpha = T(0);
    std::array<Vec3<T>, kMaxLights> ambient{};
};

template <class T>
[[nodiscard]] PreparedMaterial<T> prepareMaterial(const PreparedLighting<T>& pre, const Material& material) {
    PreparedMaterial<T> m;
    m.acm = vec3Of<T>(glm::dvec3(material.ambient));
    m.dcm = vec3Of<T>(glm::dvec3(material.diffuse));
    m.scm = vec3Of<T>(glm::dvec3(material.specular));
    m.base = vec3Of<T>(glm::dvec3(material.emission)) + m.acm * vec3Of<T>(glm::dvec3(pre.model->ambient));
    m.shininess = T(material.shininess.value());
    m.alpha = T(material.diffuse.a);
    if (pre.lights.size() > m.ambient.size()) throw std::invalid_argument("prepareMaterial: more than 8 lights");
    for (std::size_t i = 0; i < pre.lights.size(); ++i) m.ambient[i] = m.acm * pre.lights[i].ambient;
    return m;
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

// Always inlined into its callers (the table's entry points below and the specialized Phong
// pixel), which is the point of instantiating it per mask.
template <class T, unsigned Mask>
[[nodiscard, gnu::always_inline]] inline LitColor<T> lightVertexSpecialized(const PreparedLighting<T>& pre,
                                                                          const Vec3<T>& vertexEye, const Vec3<T>& n,
                                                                          const PreparedMaterial<T>& m) {
    constexpr bool specularOn = (Mask & kernel::kSpecular) != 0;
    constexpr bool positionalOn = (Mask & kernel::kPositional) != 0;
    constexpr bool attenuationOn = (Mask & kernel::kAttenuation) != 0;
    constexpr bool spotOn = (Mask & kernel::kSpot) != 0;
    constexpr bool localViewerOn = (Mask & kernel::kLocalViewer) != 0;
    const Policy& policy = *pre.policy;
    const LightModel& model = *pre.model;
    const Vec3<T>& dcm = m.dcm;
    Vec3<T> sum = m.base;
    Vec3<T> specularSum(T(0));
    [[maybe_unused]] Vec3<T> vpe(T(0), T(0), T(1));
    if constexpr (specularOn && localViewerOn) vpe = vpEye(vertexEye, true);
    for (std::size_t i = 0; i < pre.lights.size(); ++i) {
        const PreparedLight<T>& pl = pre.lights[i];
        const Light& light = *pl.light;
        const bool positional = positionalOn && light.isPositional();
        const Vec3<T> vp = positional ? vpUnit(light, vertexEye) : pl.vpDirectional;
        // Without attenuation and spot, att·spot = 1·1: `scale` is exactly 1 and multiplying by it
        // is the identity, so both the product and the `scale == 0` test drop out.
        [[maybe_unused]] T scale = T(1);
        if constexpr (attenuationOn || spotOn) {
            const T att = attenuationOn && positional ? attenuation(light, vertexEye) : T(1);
            const T sf = spotOn ? spotFactor(light, vp, policy) : T(1);
            scale = att * sf;
            if (scale == T(0)) continue;
        }
        const Vec3<T>& ambient = m.ambient[i];
        const Vec3<T> diffuse = diffuseTerm(n, vp) * dcm * pl.diffuse;
        if constexpr (attenuationOn || spotOn) sum += scale * (ambient + diffuse);
        else sum += ambient + diffuse;
        if constexpr (specularOn) {
            T spec = T(0);
            if (glm::dot(n, vp) > T(0)) {
                T base;
                if (policy.specularModel == SpecularModel::blinnHalfway) {
                    const Vec3<T> h = (localViewerOn || positional) ? halfVector(vp, vpe) : pl.halfInfinite;
                    base = clampedDot(n, h);
                } else {
                    base = clampedDot(reflectionVector(n, vp), vpe);
                }
                spec = lightingPow(base, m.shininess, policy);
            }
            const Vec3<T> specular = spec * m.scm * pl.specular;
            if constexpr (attenuationOn || spotOn) specularSum += scale * specular;
            else specularSum += specular;
        }
    }
    const LitColor<T> out = litColor(sum, specularSum, m.alpha, model.colorControl);
    // Without specular the secondary colour is +0 in every channel, which clamping keeps.
    if constexpr (!specularOn) return {clampColor(out.primary), out.secondary};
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
