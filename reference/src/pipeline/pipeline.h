// What the stages of one frame share: the frame's state (Pipeline) and the forms a primitive takes
// on its way from the vertex stage to the pixels.
//
// The stages, in order (each file opens with the GL 2.1 sections it implements):
//   vertex_stage   transform, window-position error bounds, lighting per vertex, vertex dedup
//   assembly       primitive assembly and the provoking vertex, clipping, face and culling
//   shared_edges   which triangle edges a neighbour of the same batch shares
//   fragment       colour per fragment, the depth test and the candidate sets of each pixel
// render.cpp runs them over the batches and the bands of rows.
//
// A primitive is, in turn: an AssembledPrimitive (vertex indices and the provoking vertex, from
// assembly), a polygon of ClippedVertex (after clipping) and one or more RasterPrimitive (the
// points and triangles the rasterizer draws); a polygon rasterized whole by the scanline-trapezoid
// method also keeps its ScanlinePolygon.
#pragma once

#include "pipeline/attributes.h"

#include "glint/reference/effects.h"
#include "glint/reference/geometry.h"
#include "glint/reference/lighting.h"
#include "glint/reference/policy.h"
#include "glint/reference/raster.h"
#include "glint/reference/scene.h"

#include <glm/glm.hpp>

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace glint::runtime {
class Team;
}

namespace glint::pipeline {

// Float's unit roundoff: GL computes vertex transforms, lighting and interpolation in float.
constexpr double kFloatEps = 0x1p-24;

enum class Shading { flat, smooth, phong };

// Which end of its interval a vertex whose lighting decision can flip is lit with (decisions.h):
// the reference frame lights it as the reference does; the low and high frames, drawn only when
// some vertex can flip, bound what GL may draw around it (RefImage::ranges).
enum class DecisionFrame { reference, low, high };

// A vertex's identity for shared edges (shared_edges.h): two vertices with the same id get the
// same window position from GL, bit for bit. kCreated: made by the clipper, not yet numbered.
constexpr std::uint32_t kCreated = 0xffffffffu;
// Vertex ids stay below 2^31, so that an edge's key fits 64 bits (assembleBatch checks).
constexpr std::uint32_t kMaxVertexId = 0x7fffffffu;

// How much GL's rounding can move a vertex's lit colour (sensitivity.h), carried to the pixels of
// its primitives for the per-pixel τ of Gouraud shading; zero where the vertex is not lit.
struct VertexSensitivity {
    float rounding = 0;  // Σ of the lighting equation's terms' magnitudes (per unit relative rounding)
    float pow = 0;       // Σ s_cm·s_cl·att·spot·max(s, 1)·x^s (per unit error in exp2's exponent)
};

struct ClipVertex {
    glm::dvec4 clip{0.0};
    Attrs a{};
    double err = 0;      // window position error bound (pixels); 0: exact
    double zErr = 0;     // window depth error bound
    double clipErr = 0;  // bound on each clip coordinate's error (what the clipper propagates)
    std::uint32_t id = kCreated;
    VertexSensitivity sensitivity{};
};

// A batch's materials as the fragments need them.
struct BatchMaterials {
    Material front, back;
    // The specialized pipeline without colour material: the materials' precomputed quantities.
    bool prepared = false;
    PreparedMaterial<float> preparedFront, preparedBack;
    // A batch with material changes between vertices (DrawBatch::materials): each state's
    // materials, prepared alike; empty for a batch with one material.
    std::vector<BatchMaterials> states;
};

// A polygon kept whole for the scanline-trapezoid method (Policy::polygonMode).
struct ScanlinePolygon {
    std::vector<glm::dvec2> window;
    std::vector<Attrs> attrs;
};

// The plane rounding bounds of a primitive's interpolated attributes (fragment.cpp,
// planeMagnitudes), in units of the comparator's interpolation term: the largest over its colours;
// per component for Phong's normal and position, a box for each (where the components' planes
// differ, as across a sphere's silhouette slivers, where the normal's component across the sliver
// changes fastest, the lighting's slopes weigh each by its own bound: sensitivity.h).
struct PlaneMagnitudes {
    double color = 0;
    // Under perspective-correct interpolation the colour's bound at a pixel whose w is w:
    // colorPerW·w + colorFixed (`color` is that at the primitive's largest w); 0 and 0 otherwise.
    double colorPerW = 0, colorFixed = 0;
    glm::dvec3 normal{0.0}, position{0.0};
};

// A point or triangle as the rasterizer draws it. In the order a band reads it: what every
// fragment of a flat-shaded triangle reads comes first, within kFlatPrimitiveBytes (three cache
// lines of its eight, which the rasterizer prefetches alone under flat shading), then the colour
// planes' bounds and the attributes, which the other shadings read too. Aligned to its eight
// cache lines, so that it spans no ninth; `a` stays last (assembly's direct fill checks it).
struct alignas(64) RasterPrimitive {
    std::array<raster::WindowVertex, 3> window{};
    std::array<double, 3> z{}, invW{};
    double zErr = 0;
    glm::vec4 flatColor{0.0f};
    int polygon = -1;  // index into Pipeline::polygons: colours by the scanline-trapezoid method
    int batch = 0;
    bool point = false;
    bool back = false;  // the back face is showing and two-sided lighting is on: use back values
    // Some vertex it is made from flips (ShadedVertex::flips): it may draw other colours in the
    // decision frames. Only counted while the frame has such vertices.
    bool flips = false;
    std::array<bool, 3> internalEdge{};     // edge k (vertex k+1 → k+2) shared with a neighbour
    std::array<int, 3> edgeId{-1, -1, -1};  // the shared edge's id, the same in both triangles
    int yMin = 0, yMax = -1;                // rows it may touch
    // The largest over its vertices: a Gouraud colour is a convex combination of theirs, so its
    // error is at most the largest of theirs.
    VertexSensitivity sensitivity{};
    std::array<std::uint32_t, 3> vertexId{};  // ClipVertex::id of each vertex
    std::uint32_t source = 0;  // the AssembledPrimitive of its batch it was made from (assembly.h)
    PlaneMagnitudes planes{};  // set by assembly (primitivePlaneMagnitudes)
    std::array<Attrs, 3> a{};
};
// The leading bytes of a RasterPrimitive that a flat-shaded triangle's fragments read.
inline constexpr std::size_t kFlatPrimitiveBytes = offsetof(RasterPrimitive, sensitivity);

struct Pipeline;
// The lit colours of a Phong fragment from its interpolated attributes (before texturing and the
// colour sum).
using PhongFragmentFn = LitColor<float> (*)(const Pipeline&, const RasterPrimitive&, const Attrs&);

// The state of one frame, read by every stage.
struct Pipeline {
    const SceneDesc& scene;
    const Policy& policy;
    const ExpandedScene& expanded;
    std::vector<RasterPrimitive>& primitives;  // the frame's, in submission order
    Shading shading = Shading::smooth;
    std::vector<BatchMaterials> batches{};
    std::vector<ScanlinePolygon> polygons{};
    // The specialized pipeline (effects.h): the kernel for the scene's effects and the number of
    // leading attributes that can be non-zero. The general path keeps lightVertex() and kAttrs.
    bool specialized = false;
    EffectSet effects{};
    PreparedLighting<float> prepared{};
    SpecializedLightFn<float> lightFn = nullptr;
    std::size_t attrsUsed = kAttrs;
    PhongFragmentFn phongFn = nullptr;  // the specialized Phong fragment, or null: phongFragment
    int nextEdgeId = 0;                 // shared-edge ids, unique across batches
    int threads = 1;                    // for the vertex stage, assembly and the bands
    runtime::Team* team = nullptr;      // their threads
    DecisionFrame decisionFrame = DecisionFrame::reference;
    // Vertices of the frame whose lighting decisions can flip within GL's error (decisions.h),
    // counted by the vertex stage's threads.
    mutable std::atomic<std::size_t> flippableVertices{0};

    // The lighting equation (§2.14.1) at one vertex or fragment. `pm`: m's precomputed
    // quantities (BatchMaterials), or null.
    [[nodiscard]] LitColor<float> light(const Vec3<float>& vEye, const Vec3<float>& n, const Material& m,
                                        const PreparedMaterial<float>* pm = nullptr) const {
        if (specialized) return lightFn(prepared, vEye, n, m, pm);
        return lightVertex<float>(vEye, n, m, scene.lightModel, std::span<const Light>(expanded.lightsEye), policy);
    }
    [[nodiscard]] bool fixedPointFramebuffer() const { return scene.framebuffer == FramebufferFormat::rgba8; }
};

}  // namespace glint::pipeline
