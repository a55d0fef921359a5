// The vertex stage (GL 2.1 §2.11 coordinate transformations, §2.11.3 normal transformation,
// §2.14 colours and colouring): each distinct vertex of a batch transformed to clip and window
// coordinates with a bound on GL's float error there, and lit per vertex (or its eye position and
// normal kept for Phong shading).
//
// Not implemented: vertex programs and shaders, texture coordinates and their generation, fog
// coordinates, user clip planes, colour index lighting, the current raster position (§2.13).
#pragma once

#include "pipeline/pipeline.h"
#include "runtime/probe_table.h"

#include "glint/reference/geometry.h"
#include "glint/reference/raster.h"

#include <glm/glm.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace glint::pipeline {

// The viewport transformation (§2.11.1) of a clip vertex, with glViewport(0, 0, W, H) and the
// default glDepthRange(0, 1).
struct Viewport {
    int width, height;
    [[nodiscard]] raster::WindowVertex window(const ClipVertex& v) const {
        return {(v.clip.x / v.clip.w + 1) * width / 2, (v.clip.y / v.clip.w + 1) * height / 2, v.err};
    }
    [[nodiscard]] double depth(const ClipVertex& v) const { return (v.clip.z / v.clip.w + 1) / 2; }
};

struct ShadedVertex {
    ClipVertex vertex;
    glm::vec4 flatFront{0.0f}, flatBack{0.0f};  // the colour sums a flat-shaded primitive takes
    // Its window position, depth and 1/w, for primitives that need no clipping (the clipper
    // computes these itself for the vertices it keeps).
    raster::WindowVertex window;
    double z = 0, invW = 0;
    // Some lighting decision of it can flip within GL's error (decisions.h): its colours may differ
    // between the decision frames. Everything else about it is the same in all three.
    bool flips = false;
};

// A batch's vertex list repeats each vertex of a mesh once per triangle that uses it (six times
// in a sphere): the vertex stage shades each distinct input once. Inputs count as the same only
// when bit for bit equal, so sharing a result changes nothing.
//
// Vertices with the same object position (−0 and +0 alike), whatever their normal or colour,
// share an id (ClipVertex::id): GL transforms equal positions by the batch's one modelview-
// projection to equal window positions, so the edges they span can be shared (shared_edges.h).
//
// The grouping runs on all threads: each thread groups a contiguous chunk of the inputs on its
// own, and then the chunks' first occurrences are numbered in chunk order, each value at the first
// of them, as one thread going through the inputs in order would number them (groupInOrder).
struct DistinctVertices {
    // Working space: one chunk's grouping.
    struct Chunk {
        runtime::ProbeTable<runtime::GroupSlot> table;
        std::vector<std::uint32_t> firsts;  // its items that are first of their value within it
        std::size_t begin = 0, end = 0;
    };
    std::vector<Chunk> chunks;
    // Working space: the chunks' firsts in chunk order (the candidates): where each chunk's begin,
    // and per candidate of a later chunk than the first, the earlier one it repeats and its number.
    std::vector<std::size_t> candidateBase, news;
    std::vector<std::uint32_t> origin, number;
    std::vector<std::uint64_t> hashes;              // working space: per input vertex, then per distinct one
    std::vector<std::uint32_t> positionRank;        // working space: per distinct vertex
    std::vector<std::uint32_t> positionFirsts;      // working space
    std::vector<std::uint32_t> distinctOf;          // per input vertex: its index in `distinct`
    std::vector<std::uint32_t> distinct;            // the first vertex of each distinct value, in order
    std::vector<std::uint32_t> positionId;          // per distinct vertex
    // Some shaded vertex lies outside the clip volume (shadeVertices', on its threads, for
    // assembleBatch: the quad split and whether the clipper runs).
    bool outside = false;
};

// Policy::backLightProducts = mesa22_3: per batch of pipeline.expanded, the back terms Mesa forms
// from the front (back_products.h), from one replay of the vbo state for the whole frame; empty
// where the policy, the lighting or the shading leaves no back term to form so.
[[nodiscard]] std::vector<std::array<bool, 3>> backFromFrontOfBatches(const Pipeline& pipeline);

// Shades the batch's distinct vertices into `out`, indexed as vertices.distinct (input vertex i
// is out[vertices.distinctOf[i]]). `backFromFront`: the batch's entry of backFromFrontOfBatches
// (all false where that is empty).
void shadeVertices(const Pipeline& pipeline, const DrawBatch& batch, const BatchMaterials& materials,
                   std::array<bool, 3> backFromFront, DistinctVertices& vertices, std::vector<ShadedVertex>& out);

// The decision frames' vertex stage (render.cpp): only the batch's input vertices `inputs`, into
// out[k] for inputs[k], each as shadeVertices shades it but for its id (left kCreated: the frame
// keeps the reference frame's shared edges). `out` is grown to inputs.size() where shorter, never
// shrunk: the reference frame's shadeVertices then finds it as long as it left it, instead of
// constructing its vertices again.
void shadeInputs(const Pipeline& pipeline, const DrawBatch& batch, const BatchMaterials& materials,
                 std::array<bool, 3> backFromFront, std::span<const std::uint32_t> inputs, std::vector<ShadedVertex>& out);

}  // namespace glint::pipeline
