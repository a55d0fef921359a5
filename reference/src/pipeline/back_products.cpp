// See back_products.h. The vbo rules are Mesa 22.3's src/mesa/vbo/vbo_exec_api.c:
// - glMaterial and glColor outside glBegin/glEnd are vertex attributes too (_mesa_Materialfv,
//   ATTR_UNION_BASE): each adds its attribute to the immediate-mode vertex format; glMaterial skips
//   the properties colour material tracks.
// - An attribute new to the format (vbo_exec_wrap_upgrade_vertex) first draws the stored vertices;
//   received outside glBegin/glEnd while more than 8 are stored, it also resets the format to the
//   current values ("attempt to isolate attributes received outside begin/end").
// - glBegin with a format that holds no position (only attributes set outside glBegin/glEnd)
//   makes them current values (_mesa_Begin's heuristic flush).
// - Any FLUSH_VERTICES while vertices are stored (after glEnd) draws them and resets the format:
//   the harness's glLoadMatrixd when the matrix changes (load_matrix compares it first), its
//   texture calls, and glDraw* (FLUSH_FOR_DRAW) of the array paths.
#include "pipeline/back_products.h"

#include "glint/reference/effects.h"

#include <glm/glm.hpp>

#include <span>
#include <vector>

namespace glint::pipeline {
namespace {

constexpr std::size_t kAmbient = 0, kDiffuse = 1, kSpecular = 2;

// The light-product terms colour material replaces on `face`.
std::array<bool, 3> trackedTerms(const ColorMaterial& cm, Face face) {
    std::array<bool, 3> t{};
    if (!cm.enabled || (cm.face != Face::frontAndBack && cm.face != face)) return t;
    switch (cm.mode) {
        case ColorMaterialMode::ambient: t[kAmbient] = true; break;
        case ColorMaterialMode::diffuse: t[kDiffuse] = true; break;
        case ColorMaterialMode::specular: t[kSpecular] = true; break;
        case ColorMaterialMode::ambientAndDiffuse: t[kAmbient] = t[kDiffuse] = true; break;
        case ColorMaterialMode::emission: break;  // the scene colour, not a light product
    }
    return t;
}

// vbo_exec_wrap_upgrade_vertex: more stored vertices than this and a new attribute outside
// glBegin/glEnd resets the format.
constexpr std::size_t kUpgradeResetAbove = 8;

// What vbo's immediate-mode vertex format holds (attributes that are per-vertex in the next draw).
struct VertexFormat {
    bool position = false;  // with the normal: a batch has been issued into it
    bool color = false;
    bool material = false;  // the glMaterial attributes (every untracked property of both faces)
};

struct Varying {
    bool color = false, material = false;
};

// The vbo state through the batches, as the harness's calls drive it: what is per-vertex in each
// batch's draw, for batches 0 … min(last, count − 1) (one replay for all of them).
std::vector<Varying> varyingInputs(const SceneDesc& scene, const ExpandedScene& expanded, std::size_t last) {
    std::vector<Varying> out;
    VertexFormat f;
    std::size_t stored = 0;   // vertices in vbo's buffer (vert_count)
    bool unflushed = false;   // FLUSH_STORED_VERTICES pending: a glEnd since the last flush
    glm::mat4 loaded(1.0f);   // setState ends with glLoadIdentity
    bool textured = false;
    const auto flush = [&] {
        if (!unflushed) return;
        f = {};
        stored = 0;
        unflushed = false;
    };
    const auto addOutsideBeginEnd = [&](bool& attribute) {
        if (attribute) return;
        if (stored > kUpgradeResetAbove && (f.position || f.color || f.material)) f = {};
        stored = 0;  // the upgrade drew them
        attribute = true;
    };
    for (std::size_t j = 0; j <= last && j < expanded.batches.size(); ++j) {
        const DrawBatch& b = expanded.batches[j];
        const bool arrayElements = !b.materialOf.empty();  // glBegin + glArrayElement off immediate
        const bool glBeginEnd = scene.drawPath == DrawPath::immediate || arrayElements;
        addOutsideBeginEnd(f.material);  // setMaterial(GL_FRONT), setMaterial(GL_BACK)
        if (glm::mat4(b.modelview) != loaded) flush();
        loaded = glm::mat4(b.modelview);
        if (b.texture || textured) flush();
        textured = b.texture.has_value();
        if (!b.perVertexColor) addOutsideBeginEnd(f.color);  // glColor4d before the batch
        if (!glBeginEnd) {
            // glDraw*: FLUSH_FOR_DRAW, then the arrays (colour only when per-vertex).
            flush();
            out.push_back({b.perVertexColor, false});
            continue;
        }
        if (!f.position) f = {};  // _mesa_Begin: attributes from outside glBegin/glEnd only
        f.color = f.color || b.perVertexColor;
        f.material = f.material || arrayElements;
        out.push_back({f.color, f.material});
        f.position = true;
        stored += b.vertices.size();
        unflushed = true;
    }
    return out;
}

PerVertexProducts productsOf(const SceneDesc& scene, const Varying& v) {
    PerVertexProducts p;
    const std::array<bool, 3> front = trackedTerms(scene.colorMaterial, Face::front);
    const std::array<bool, 3> back = trackedTerms(scene.colorMaterial, Face::back);
    for (std::size_t t = 0; t < 3; ++t) {
        p.front[t] = front[t] ? v.color : v.material;
        p.back[t] = back[t] ? v.color : v.material;
    }
    return p;
}

}  // namespace

PerVertexProducts mesaPerVertexProducts(const SceneDesc& scene, const ExpandedScene& expanded, std::size_t batch) {
    const std::vector<Varying> v = varyingInputs(scene, expanded, batch);
    // A batch past the last: the last batch's state, as the replay through all of them left it.
    return productsOf(scene, v.empty() ? Varying{} : v.back());
}

std::vector<PerVertexProducts> mesaPerVertexProducts(const SceneDesc& scene, const ExpandedScene& expanded) {
    std::vector<PerVertexProducts> out;
    for (const Varying& v : varyingInputs(scene, expanded, expanded.batches.size())) out.push_back(productsOf(scene, v));
    return out;
}

std::array<bool, 3> mesaBackFromFront(const PerVertexProducts& products) {
    std::array<std::size_t, 3> frontTerms{};
    std::size_t fronts = 0;
    for (std::size_t t = 0; t < 3; ++t)
        if (products.front[t]) frontTerms[fronts++] = t;
    std::array<bool, 3> out{};
    std::size_t rank = 0;
    for (std::size_t t = 0; t < 3; ++t) {
        if (!products.back[t]) continue;
        out[t] = rank < fronts && frontTerms[rank] == t;
        ++rank;
    }
    return out;
}

LitColor<float> lightBackMesa(const Pipeline& pipeline, const Vec3<float>& vEye, const Vec3<float>& nBack,
                              const Material& back, const Material& front, std::array<bool, 3> fromFront) {
    const LightModel& model = pipeline.scene.lightModel;
    if (pipeline.specialized) {
        const PreparedMaterial<float> m = mesaBackLightProducts(prepareMaterial(pipeline.prepared, back),
                                                                prepareMaterial(pipeline.prepared, front), fromFront,
                                                                pipeline.prepared.lights.size());
        return pipeline.lightFn(pipeline.prepared, vEye, nBack, back, &m);
    }
    // lightVertex()'s steps with the back inputs replaced.
    const std::span<const Light> lights(pipeline.expanded.lightsEye);
    std::array<LightInputs<float>, kMaxLights> inputs;
    for (std::size_t i = 0; i < lights.size(); ++i) inputs[i] = lightInputs<float>(lights[i], model);
    const std::span<const LightInputs<float>> used(inputs.data(), lights.size());
    const MaterialInputs<float> m = mesaBackLightProducts(materialInputs(back, model, used),
                                                          materialInputs(front, model, used), fromFront, used.size());
    const LitColor<float> c = sumOverLights<float>(used, m, vEye, nBack, model, pipeline.policy);
    return {clampColor(c.primary), clampColor(c.secondary)};
}

}  // namespace glint::pipeline
