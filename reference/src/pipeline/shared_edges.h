// Which edges of a batch's triangles another triangle of the batch shares: GL's rasterization is
// watertight along them (GL 2.1 §3.5.1, the point-sampling rule applied to both triangles with
// the very same snapped vertices), so a pixel near one is covered by one of the two triangles
// for certain, wherever snapping puts the edge (raster::Fragment::watertight).
//
// Not implemented: sharing across batches (GL may transform a position differently under another
// modelview), or with vertices the clipper made for another polygon.
#pragma once

#include "pipeline/pipeline.h"
#include "runtime/probe_table.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace glint::runtime {
class Team;
}

namespace glint::pipeline {

// The edges of a batch's triangles, kept between batches and frames (a batch has tens of
// thousands): keyed by the undirected edge (its two vertex ids, the smaller first) and the
// triangle's window-space orientation, with a bit for each direction it was drawn in. Across a
// fold (a silhouette, where a front- and a back-facing triangle meet) the neighbour lies on the
// same side of the edge, so the pair covers nothing beyond it: hence the orientation in the key.
struct EdgeTable {
    struct Slot {
        std::uint64_t key = 0;  // smaller id · 2^33 + larger id · 2 + (orientation > 0)
        int id = -1;            // once numbered: the shared edge's id, or −1 where it is drawn one way only
        std::uint8_t directions = 0;  // 1: drawn from the smaller id to the larger; 2: back
        std::uint16_t generation = 0;
    };
    static_assert(sizeof(Slot) == 16);
    // Larger than the batch's directed edges, so never full; a mesh draws each edge twice, which
    // keeps it about a third full (a soup of separate triangles fills it more).
    runtime::ProbeTable<Slot> table;
    // Per edge of each triangle, the k-th edge at 3·i + k: its key, then its slot.
    union KeyOrSlot {
        std::uint64_t key;
        Slot* slot;
    };
    std::vector<KeyOrSlot> slotOf;
    std::vector<std::uint8_t> directionOf;  // 1 or 2 as Slot::directions; 0: the triangle has no edges
    std::vector<Slot*> fresh;               // the slots in use, in the order of their first edges (3·i + k)
};

// Marks the internal edges (RasterPrimitive::internalEdge, edgeId) of primitives[first, end), one
// batch's. An edge is internal when another drawn triangle of the same batch has the same two
// vertices in the opposite direction: GL computes a vertex once per glVertex, and equal object
// positions transform to equal window positions, so both triangles snap the edge's ends
// identically and their union has no crack along it. Vertices are matched by id
// (ClipVertex::id): a vertex the clipper made is shared only by the triangles of its polygon.
//
// Returns the next unused edge id: ids are unique across the whole scene, so that a pixel never
// pairs fragments of two batches. Shared edges are numbered in the order of their first edge
// (3·i + k). Only the table's insertions and the numbering of its slots run on this thread; the
// keys before them and the marks after them run on up to `threads` of `team`, with the same
// result for any count.
[[nodiscard]] int markInternalEdges(std::vector<RasterPrimitive>& primitives, std::size_t first, std::size_t end,
                                    int nextId, EdgeTable& edges, runtime::Team& team, int threads);

}  // namespace glint::pipeline
