// Shared edges of a batch's triangles (GL 2.1 §3.5.1: watertight rasterization of triangles that
// share snapped vertices). Not implemented: see shared_edges.h.
#include "pipeline/shared_edges.h"

#include "runtime/team.h"

#include <algorithm>
#include <array>

namespace glint::pipeline {

int markInternalEdges(std::vector<RasterPrimitive>& primitives, std::size_t first, std::size_t end, int nextId,
                      EdgeTable& edges, runtime::Team& team, int threads) {
    auto orientation = [](const RasterPrimitive& p) {
        const auto& w = p.window;
        const double a = (w[1].x - w[0].x) * (w[2].y - w[0].y) - (w[1].y - w[0].y) * (w[2].x - w[0].x);
        return a > 0 ? 1 : a < 0 ? -1 : 0;
    };
    const std::size_t triangles = end - first, count = 3 * triangles;
    edges.table.reset(count + 1);
    // Where an edge's probe starts. A mesh numbers its vertices in the order it is drawn, and its
    // triangles are drawn in that order too: starting at 4·(smaller id) keeps the slots a run of
    // triangles touches together (a vertex is the smaller end of about three edges), so that the
    // table (64 bytes of it per triangle) is walked nearly in order instead of taking a cache miss
    // per edge. Ids beyond a quarter of the table (the clipper's, 16 apart) take the spreading
    // hash, since their local starts would pile up on a few slots. Which slot an edge gets
    // changes nothing else (probe_table.h).
    const std::uint64_t localIds = edges.table.capacity() / 4;
    auto startOf = [&](std::uint64_t key) {
        const std::uint64_t a = key >> 33, b = (key >> 1) & 0xffffffffu;  // the smaller id, the larger
        return b < localIds ? 4 * a + (key & 3) : runtime::hashKey(key);
    };
    edges.slotOf.resize(count);
    edges.directionOf.resize(count);
    // Edge k runs from vertex k + 1 to vertex k + 2 (RasterPrimitive::internalEdge).
    static constexpr std::array<std::array<std::size_t, 2>, 3> kEnds = {{{1, 2}, {2, 0}, {0, 1}}};
    constexpr std::size_t kMinChunk = 4096;
    const std::size_t chunks = std::clamp<std::size_t>(triangles / kMinChunk, 1, std::size_t(std::max(threads, 1)));
    // The keys, on all threads.
    team.run(triangles, int(chunks), kMinChunk, [&](std::size_t, std::size_t begin, std::size_t stop) {
        for (std::size_t t = begin; t < stop; ++t) {
            const RasterPrimitive& prim = primitives[first + t];
            const int o = prim.point ? 0 : orientation(prim);
            for (std::size_t k = 0; k < 3; ++k) {
                const std::size_t e = 3 * t + k;
                const std::uint64_t a = prim.vertexId[kEnds[k][0]], b = prim.vertexId[kEnds[k][1]];
                // 0: no edge (a point, or a triangle without area)
                edges.directionOf[e] = o == 0 ? 0 : a < b ? 1 : 2;
                edges.slotOf[e].key = (std::min(a, b) << 33) | (std::max(a, b) << 1) | (o > 0 ? 1u : 0u);
            }
        }
    });
    // The insertions, in order: a slot is fresh at its first edge, so `fresh` lists the slots in
    // the order of their first edges.
    edges.fresh.resize(count);
    std::size_t slots = 0;
    for (std::size_t e = 0; e < count; ++e) {
        const std::uint8_t direction = edges.directionOf[e];
        if (direction == 0) continue;
        const std::uint64_t key = edges.slotOf[e].key;
        const auto found = edges.table.find(startOf(key), [&](const EdgeTable::Slot& s) { return s.key == key; });
        EdgeTable::Slot& slot = *found.slot;
        if (found.fresh) {
            slot.key = key;
            edges.fresh[slots++] = &slot;
        }
        slot.directions |= direction;
        edges.slotOf[e].slot = &slot;
    }
    // An edge is internal when its slot was drawn both ways (its own way and the other): the
    // shared edges numbered in the order of their first edges, each edge's id then its slot's.
    int id = nextId;
    for (std::size_t i = 0; i < slots; ++i) edges.fresh[i]->id = edges.fresh[i]->directions == 3 ? id++ : -1;
    team.run(triangles, int(chunks), kMinChunk, [&](std::size_t, std::size_t begin, std::size_t stop) {
        for (std::size_t t = begin; t < stop; ++t) {
            if (edges.directionOf[3 * t] == 0) continue;
            RasterPrimitive& prim = primitives[first + t];
            for (std::size_t k = 0; k < 3; ++k) {
                const int edgeId = edges.slotOf[3 * t + k].slot->id;
                prim.internalEdge[k] = edgeId >= 0;
                prim.edgeId[k] = edgeId;
            }
        }
    });
    return id;
}

}  // namespace glint::pipeline
