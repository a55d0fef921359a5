// Shared edges of a batch's triangles (GL 2.1 §3.5.1: watertight rasterization of triangles that
// share snapped vertices). Not implemented: see shared_edges.h.
#include "pipeline/shared_edges.h"

#include <algorithm>
#include <array>

namespace glint::pipeline {

int markInternalEdges(std::vector<RasterPrimitive>& primitives, std::size_t first, int nextId, EdgeTable& edges) {
    auto orientation = [](const RasterPrimitive& p) {
        const auto& w = p.window;
        const double a = (w[1].x - w[0].x) * (w[2].y - w[0].y) - (w[1].y - w[0].y) * (w[2].x - w[0].x);
        return a > 0 ? 1 : a < 0 ? -1 : 0;
    };
    const std::size_t count = 3 * (primitives.size() - first);
    edges.table.reset(count + 1);
    // Where an edge's probe starts. A mesh numbers its vertices in the order it is drawn, and its
    // triangles are drawn in that order too: starting at 4·(smaller id) keeps the slots a run of
    // triangles touches together (a vertex is the smaller end of about three edges), so that the
    // table (64 bytes of it per triangle) is walked nearly in order instead of taking a cache miss
    // per edge. Ids beyond a quarter of the table (the clipper's, 16 apart) take the spreading
    // hash, since their local starts would pile up on a few slots. Which slot an edge gets
    // changes nothing else (probe_table.h).
    const std::uint64_t localIds = edges.table.capacity() / 4;
    auto startOf = [&](std::uint64_t a, std::uint64_t b, std::uint64_t key) {
        return std::max(a, b) < localIds ? 4 * std::min(a, b) + (key & 3) : runtime::hashKey(key);
    };
    edges.slotOf.resize(count);
    edges.directionOf.assign(count, 0);  // 0: no edge (a point, or a triangle without area)
    // Edge k runs from vertex k + 1 to vertex k + 2 (RasterPrimitive::internalEdge).
    static constexpr std::array<std::array<std::size_t, 2>, 3> kEnds = {{{1, 2}, {2, 0}, {0, 1}}};
    for (std::size_t i = first; i < primitives.size(); ++i) {
        const int o = orientation(primitives[i]);
        if (primitives[i].point || o == 0) continue;
        const std::array<std::uint32_t, 3>& ids = primitives[i].vertexId;
        for (std::size_t k = 0; k < 3; ++k) {
            const std::uint64_t a = ids[kEnds[k][0]], b = ids[kEnds[k][1]];
            const std::uint64_t key = (std::min(a, b) << 33) | (std::max(a, b) << 1) | (o > 0 ? 1u : 0u);
            EdgeTable::Slot& slot =
                *edges.table.find(startOf(a, b, key), [&](const EdgeTable::Slot& s) { return s.key == key; }).slot;
            slot.key = key;
            const std::uint8_t direction = a < b ? 1 : 2;
            slot.directions |= direction;
            const std::size_t e = 3 * (i - first) + k;
            edges.slotOf[e] = &slot;
            edges.directionOf[e] = direction;
        }
    }
    for (std::size_t i = first; i < primitives.size(); ++i) {
        RasterPrimitive& prim = primitives[i];
        if (edges.directionOf[3 * (i - first)] == 0) continue;
        for (std::size_t k = 0; k < 3; ++k) {
            const std::size_t e = 3 * (i - first) + k;
            EdgeTable::Slot& slot = *edges.slotOf[e];
            prim.internalEdge[k] = (slot.directions & (3 - edges.directionOf[e])) != 0;  // drawn the other way too
            if (!prim.internalEdge[k]) continue;
            if (slot.id < 0) slot.id = nextId++;
            prim.edgeId[k] = slot.id;
        }
    }
    return nextId;
}

}  // namespace glint::pipeline
