// Shared edges of a batch's triangles (GL 2.1 §3.5.1: watertight rasterization of triangles that
// share snapped vertices). Not implemented: see shared_edges.h.
#include "pipeline/shared_edges.h"

#include "runtime/team.h"

#include "glint/reference/render.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <utility>
#include <vector>

namespace glint::pipeline {

int markInternalEdges(std::vector<RasterPrimitive>& primitives, std::size_t first, std::size_t end, int nextId,
                      EdgeTable& edges, runtime::Team& team, int threads) {
    auto orientation = [](const RasterPrimitive& p) {
        const auto& w = p.window;
        const double a = (w[1].x - w[0].x) * (w[2].y - w[0].y) - (w[1].y - w[0].y) * (w[2].x - w[0].x);
        return a > 0 ? 1 : a < 0 ? -1 : 0;
    };
    const std::size_t triangles = end - first, count = 3 * triangles;
    // Where an edge's probe starts in `table`. A mesh numbers its vertices in the order it is
    // drawn, and its triangles are drawn in that order too: starting at 4·(smaller id) keeps the
    // slots a run of triangles touches together (a vertex is the smaller end of about three
    // edges), so that the table (64 bytes of it per triangle) is walked nearly in order instead
    // of taking a cache miss per edge. Ids beyond a quarter of the table (the clipper's, 16 apart)
    // take the spreading hash, since their local starts would pile up on a few slots. Which slot
    // an edge gets changes nothing else (probe_table.h).
    auto startOf = [](const runtime::ProbeTable<EdgeTable::Slot>& table, std::uint64_t key) {
        const std::uint64_t a = key >> 33, b = (key >> 1) & 0xffffffffu;  // the smaller id, the larger
        return b < table.capacity() / 4 ? 4 * a + (key & 3) : runtime::hashKey(key);
    };
    edges.slotOf.resize(count);
    edges.directionOf.resize(count);
    // Edge k runs from vertex k + 1 to vertex k + 2 (RasterPrimitive::internalEdge).
    static constexpr std::array<std::array<std::size_t, 2>, 3> kEnds = {{{1, 2}, {2, 0}, {0, 1}}};
    constexpr std::size_t kMinChunk = 4096;
    const std::size_t chunks = std::clamp<std::size_t>(triangles / kMinChunk, 1, std::size_t(std::max(threads, 1)));
    if (edges.tables.size() < chunks) edges.tables.resize(chunks);
    if (edges.fresh.size() < chunks) edges.fresh.resize(chunks);
    // The keys, then each chunk's insertions in order: a slot is fresh at its first edge, so each
    // chunk's `fresh` lists its slots in the order of their first edges.
    team.run(triangles, int(chunks), kMinChunk, [&](std::size_t c, std::size_t begin, std::size_t stop) {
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
        runtime::ProbeTable<EdgeTable::Slot>& table = edges.tables[c];
        std::vector<EdgeTable::Slot*>& fresh = edges.fresh[c];
        table.reset(3 * (stop - begin) + 1);
        fresh.clear();
        for (std::size_t e = 3 * begin; e < 3 * stop; ++e) {
            const std::uint8_t direction = edges.directionOf[e];
            if (direction == 0) continue;
            const std::uint64_t key = edges.slotOf[e].key;
            const auto found = table.find(startOf(table, key), [&](const EdgeTable::Slot& s) { return s.key == key; });
            EdgeTable::Slot& slot = *found.slot;
            if (found.fresh) {
                slot.key = key;
                fresh.push_back(&slot);
            }
            slot.directions |= direction;
            edges.slotOf[e].slot = &slot;
        }
    });
    // The chunks' fresh slots in chunk order (the candidates) hold each edge's first slot in the
    // order of their first edges, each after the slots of the same edge in earlier chunks: a
    // later chunk's slot whose edge an earlier chunk's table holds (a repeat) gives that one (the
    // earliest) its directions and takes its id once numbered; the others are numbered in order.
    std::array<std::size_t, kMaxRenderThreads + 1> base{};  // chunk c's k-th slot is candidate base[c] + k
    for (std::size_t c = 0; c < chunks; ++c) base[c + 1] = base[c] + edges.fresh[c].size();
    // Calls f(c, k) for the candidates [from, to), in order.
    auto each = [&](std::size_t from, std::size_t to, auto&& f) {
        std::size_t c = 0;
        for (std::size_t x = from; x < to; ++x) {
            while (x >= base[c + 1]) ++c;
            f(c, x - base[c]);
        }
    };
    constexpr int kRepeat = -2;  // Slot::id of a repeat until its edge is numbered
    constexpr std::size_t kMinShare = 8192;
    std::vector<std::array<EdgeTable::Slot*, 2>> repeats;  // each with its earliest slot
    if (chunks > 1) {
        std::array<std::vector<std::array<EdgeTable::Slot*, 2>>, kMaxRenderThreads> found;
        const std::size_t later = base[chunks] - base[1];
        team.run(later, threads, kMinShare, [&](std::size_t share, std::size_t from, std::size_t to) {
            found[share].clear();
            each(base[1] + from, base[1] + to, [&](std::size_t c, std::size_t k) {
                EdgeTable::Slot& slot = *edges.fresh[c][k];
                for (std::size_t j = 0; j < c; ++j) {
                    const runtime::ProbeTable<EdgeTable::Slot>& table = edges.tables[j];
                    const EdgeTable::Slot* earliest =
                        table.lookup(startOf(table, slot.key), [&](const EdgeTable::Slot& s) { return s.key == slot.key; });
                    if (!earliest) continue;
                    // Two shares may fold repeats into one slot; no other thread reads its directions.
                    std::atomic_ref<std::uint8_t>(const_cast<EdgeTable::Slot*>(earliest)->directions)
                        .fetch_or(slot.directions, std::memory_order_relaxed);
                    slot.id = kRepeat;
                    found[share].push_back({&slot, const_cast<EdgeTable::Slot*>(earliest)});
                    break;
                }
            });
        });
        for (const auto& f : found) repeats.insert(repeats.end(), f.begin(), f.end());
    }
    // An edge is internal when its slots were drawn both ways (its own way and the other): the
    // shared edges numbered in the order of their first edges, each share of the candidates
    // counting its own before it numbers them from where the shares before it end.
    // (One share, as on one thread, numbers them without counting.)
    edges.shares.assign(std::size_t(team.size()), 0);
    auto shared = [](const EdgeTable::Slot& s) { return s.id != kRepeat && s.directions == 3; };
    const bool oneShare = base[chunks] / kMinShare < 2 || std::min(threads, team.size()) < 2;
    if (!oneShare)
        team.run(base[chunks], threads, kMinShare, [&](std::size_t share, std::size_t from, std::size_t to) {
            std::size_t n = 0;
            each(from, to, [&](std::size_t c, std::size_t k) { n += shared(*edges.fresh[c][k]); });
            edges.shares[share] = n;
        });
    std::size_t numbered = std::size_t(nextId);
    for (std::size_t& n : edges.shares) numbered += std::exchange(n, numbered);  // now where each share's ids begin
    team.run(base[chunks], threads, kMinShare, [&](std::size_t share, std::size_t from, std::size_t to) {
        int id = int(edges.shares[share]);
        each(from, to, [&](std::size_t c, std::size_t k) {
            EdgeTable::Slot& s = *edges.fresh[c][k];
            if (s.id != kRepeat) s.id = s.directions == 3 ? id++ : -1;
        });
        edges.shares[share] = std::size_t(id);  // now where its ids end: the last share's, after them all
    });
    numbered = *std::max_element(edges.shares.begin(), edges.shares.end());
    for (const auto& [repeat, earliest] : repeats) repeat->id = earliest->id;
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
    return int(numbered);
}

}  // namespace glint::pipeline
