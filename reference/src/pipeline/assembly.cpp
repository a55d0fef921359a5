// Primitive assembly, clipping, face determination and culling: GL 2.1 §2.6.1 (what glBegin's
// modes group), table 2.12 with ARB_provoking_vertex (the provoking vertex that flat shading
// takes its colour from), §2.12 (clipping, and the point's discard), §2.14.1 eq. 2.6 (the face a
// polygon shows, from its window-space area) and §3.5.1 (culling).
//
// Not implemented: see assembly.h.
#include "pipeline/assembly.h"

#include "pipeline/fragment.h"

#include "runtime/team.h"

#include "glint/reference/render.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <utility>

namespace glint::pipeline {

namespace {

// How many primitives n vertices drawn with `mode` make.
std::size_t primitiveCount(Primitive mode, std::size_t n, const Policy& policy) {
    switch (mode) {
        case Primitive::points: return n;
        case Primitive::triangles: return n / 3;
        case Primitive::triangleStrip:
        case Primitive::triangleFan: return n >= 3 ? n - 2 : 0;
        case Primitive::quads: return n / 4 * 2;
        case Primitive::quadStrip: return n >= 4 ? ((n - 4) / 2 + 1) * 2 : 0;
        case Primitive::polygon:
            if (n < 3) return 0;
            return policy.polygonMode == PolygonMode::scanlineTrapezoid ? 1 : n - 2;
    }
    return 0;
}

}  // namespace

PrimitiveList::PrimitiveList(Primitive mode, std::size_t n, const SceneDesc& scene, const Policy& policy, bool clipping)
    : mode_(mode), n_(n), size_(primitiveCount(mode, n, policy)), last_(scene.provokingVertex == ProvokingVertex::last),
      quadsLast_(last_ || !policy.quadsFollowProvokingVertex),
      mesaSplit_((clipping ? policy.quadSplitWhenClipping : policy.quadSplit) == QuadSplit::mesa),
      whole_(policy.polygonMode == PolygonMode::scanlineTrapezoid) {}

// GL 2.1 table 2.12 and ARB_provoking_vertex, vertices counted from 0.
AssembledPrimitive PrimitiveList::operator[](std::size_t k) const {
    // Half h of a quad q (two triangles per quad, in order).
    auto half = [&](std::array<std::size_t, 4> q, std::size_t h, std::size_t provoking) -> AssembledPrimitive {
        if (mesaSplit_) return h == 0 ? AssembledPrimitive{{q[0], q[1], q[3]}, provoking} : AssembledPrimitive{{q[1], q[2], q[3]}, provoking};
        return h == 0 ? AssembledPrimitive{{q[0], q[1], q[2]}, provoking} : AssembledPrimitive{{q[0], q[2], q[3]}, provoking};
    };
    switch (mode_) {
        case Primitive::points: return {{k}, k};
        case Primitive::triangles: {
            const std::size_t i = 3 * k;
            return {{i, i + 1, i + 2}, last_ ? i + 2 : i};
        }
        case Primitive::triangleStrip:
            // Odd triangles are wound (i+1, i, i+2) so that all faces of a strip agree.
            return {k % 2 == 0 ? std::array<std::size_t, 3>{k, k + 1, k + 2} : std::array<std::size_t, 3>{k + 1, k, k + 2},
                    last_ ? k + 2 : k};
        case Primitive::triangleFan: return {{0, k + 1, k + 2}, last_ ? k + 2 : k + 1};
        case Primitive::quads: {
            const std::size_t i = 4 * (k / 2);
            return half({i, i + 1, i + 2, i + 3}, k % 2, quadsLast_ ? i + 3 : i);
        }
        case Primitive::quadStrip: {
            // Quad k is (v2k, v2k+1, v2k+3, v2k+2). Under `last` it is split as the draw module
            // does after rotating it to end at its provoking vertex v2k+3 — the order geometry.cpp
            // uses when it expands a quad strip into quads.
            const std::size_t i = 2 * (k / 2);
            if (quadsLast_) return half({i + 2, i, i + 1, i + 3}, k % 2, i + 3);
            return half({i, i + 1, i + 3, i + 2}, k % 2, i);
        }
        case Primitive::polygon:
            // The polygon's provoking vertex is its first under both conventions.
            if (whole_) {
                AssembledPrimitive whole;
                whole.provoking = 0;
                whole.wholePolygon = true;
                whole.polygonSize = n_;
                return whole;
            }
            return {{0, k + 1, k + 2}, 0};
    }
    return {};
}

namespace {

// --- Clipping (§2.12) ----------------------------------------------------------------------------

ClipVertex lerp(const ClipVertex& a, const ClipVertex& b, double t) {
    ClipVertex r;
    r.clip = a.clip + t * (b.clip - a.clip);
    for (std::size_t i = 0; i < kAttrs; ++i) r.a[i] = float(double(a.a[i]) + t * (double(b.a[i]) - double(a.a[i])));
    // Its colours lie between its parents': so does their error.
    r.sensitivity = {std::max(a.sensitivity.rounding, b.sensitivity.rounding), std::max(a.sensitivity.pow, b.sensitivity.pow)};
    return r;
}

// Sutherland–Hodgman against the near and far planes (−w ≤ z ≤ w) and a guard band on x and y
// far outside the viewport (|x|, |y| ≤ g·w), which only keeps window coordinates small enough for
// int64 edge functions and changes no pixel. Attributes are interpolated linearly in clip space,
// which is exact for perspective-correct interpolation afterwards (§2.14.8).
//
// A vertex the clipper creates is never exact, and its error comes from clip space, not from its
// parents' window positions (a parent at w → 0 has a window error of order ε/w, which says nothing
// about a point on the near plane). GL computes, in float, d = plane ⊙ c for both parents,
// t = d_a/(d_a − d_b) and c = c_a + t·(c_b − c_a). With δ the parents' clip-coordinate bounds
// (ClipVertex::clipErr) and |p|₁ the plane's coefficient sum:
//   δd ≤ |p|₁·δ + 2ε·|p|₁·max|c|,  δt ≤ (|d_b|·δd_a + |d_a|·δd_b)/(d_a − d_b)² + 2ε·t,
//   δc ≤ δ_a + t·(δ_a + δ_b) + max|c_b − c_a|·δt + 3ε·(max|c_a| + t·max|c_b − c_a|),
// each doubled for GL's freedom in the evaluation order (and clipping against the planes in
// another order, which gives other intermediate vertices on the same polygon). The window error
// follows from δc as for an input vertex (vertex_stage.cpp): δ(x/w) ≤ (δc + |x/w|·δc)/w + ε|x/w|,
// times W/2, plus ε·(|x_w| + W) from the viewport and the snapping error.
// Clips `poly` in place (`scratch` is working space); an empty result: nothing is left.
void clipPolygon(std::vector<ClipVertex>& poly, std::vector<ClipVertex>& scratch, double guard, int width,
                 int height, int subpixelBits) {
    auto maxAbs = [](const glm::dvec4& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z), std::abs(v.w)}); };
    auto created = [&](const ClipVertex& a, const ClipVertex& b, const glm::dvec4& plane, double da, double db) {
        const double t = da / (da - db);
        ClipVertex r = lerp(a, b, t);
        const double p1 = std::abs(plane.x) + std::abs(plane.y) + std::abs(plane.z) + std::abs(plane.w);
        const double dErrA = p1 * a.clipErr + 2 * kFloatEps * p1 * maxAbs(a.clip);
        const double dErrB = p1 * b.clipErr + 2 * kFloatEps * p1 * maxAbs(b.clip);
        const double tErr = (std::abs(db) * dErrA + std::abs(da) * dErrB) / ((da - db) * (da - db)) + 2 * kFloatEps * t;
        const double span = maxAbs(b.clip - a.clip);
        r.clipErr = 2 * (a.clipErr + t * (a.clipErr + b.clipErr) + span * tErr +
                         3 * kFloatEps * (maxAbs(a.clip) + t * span));
        const double w = std::abs(r.clip.w);
        auto axis = [&](double c, double size) {
            const double ndc = c / r.clip.w;
            const double ndcErr = (r.clipErr + std::abs(ndc) * r.clipErr) / w + kFloatEps * std::abs(ndc);
            return size / 2 * ndcErr + kFloatEps * (std::abs((ndc + 1) * size / 2) + size);
        };
        r.err = raster::snapError(subpixelBits) + std::hypot(axis(r.clip.x, width), axis(r.clip.y, height));
        // Depth as vertex_stage.cpp bounds it: the transform, float interpolation across the
        // primitive and a 24-bit depth buffer's rounding.
        r.zErr = axis(r.clip.z, 1.0) + 4 * kFloatEps + 0x1p-24;
        if (!std::isfinite(r.err)) r.err = std::numeric_limits<double>::infinity();
        return r;
    };
    const std::array<glm::dvec4, 6> planes = {glm::dvec4(0, 0, 1, 1),     glm::dvec4(0, 0, -1, 1),
                                              glm::dvec4(1, 0, 0, guard), glm::dvec4(-1, 0, 0, guard),
                                              glm::dvec4(0, 1, 0, guard), glm::dvec4(0, -1, 0, guard)};
    for (const glm::dvec4& plane : planes) {
        bool allInside = true;
        for (const ClipVertex& v : poly) allInside = allInside && glm::dot(plane, v.clip) >= 0;
        if (allInside) continue;
        scratch.clear();
        for (std::size_t i = 0; i < poly.size(); ++i) {
            const ClipVertex& a = poly[i];
            const ClipVertex& b = poly[i + 1 == poly.size() ? 0 : i + 1];
            const double da = glm::dot(plane, a.clip), db = glm::dot(plane, b.clip);
            if (da >= 0) scratch.push_back(a);
            if ((da >= 0) != (db >= 0)) scratch.push_back(created(a, b, plane, da, db));
        }
        std::swap(poly, scratch);
        if (poly.size() < 3) {
            poly.clear();
            return;
        }
    }
}

// --- Face and culling (§2.14.1, §3.5.1) ------------------------------------------------------------

bool culled(bool front, CullFace cull) {
    switch (cull) {
        case CullFace::none: return false;
        case CullFace::front: return front;
        case CullFace::back: return !front;
        case CullFace::frontAndBack: return true;
    }
    return false;
}

// One vertex of a clipped polygon on its way to triangles: its clip vertex, window values and id.
struct ClippedVertex {
    const ClipVertex* vertex;
    raster::WindowVertex window;
    double z, invW;
    std::uint32_t id;
};

// Window coordinates stay within ±2^20 pixels: fixed point below 2^28, edge products below 2^59.
double guardBand(const SceneDesc& s) { return std::ldexp(1.0, 21) / std::max(s.width, s.height) - 1; }

// Inside the clip volume and the guard band, no plane clips anything: the vertices' own window
// values serve.
bool runsClipper(bool clipping, double guard) { return clipping || guard < 1; }

// What assembleBatch's primitives share.
struct BatchAssembly {
    Pipeline& pipeline;
    const DrawBatch& batch;
    int batchIndex;
    const std::vector<ShadedVertex>& shaded;
    std::span<const std::uint32_t> slotOf;  // per input vertex: its index in `shaded`
    // The primitives: `made`'s, or where that is null, `listed` (a decision frame's, recolorBatch).
    const PrimitiveList* made;
    std::span<const AssembledPrimitive> listed;
    double guard;     // the guard band, in units of w
    bool clipper;     // run the clipper (else no plane can clip anything)
    std::uint64_t createdBase;  // ids of clipper-made vertices start here
    std::vector<ScanlinePolygon>& polygons;  // where whole polygons go

    [[nodiscard]] AssembledPrimitive primitive(std::size_t index) const { return made ? (*made)[index] : listed[index]; }

    // Input vertex i, shaded.
    [[nodiscard]] const ShadedVertex& vertex(std::size_t i) const { return shaded[slotOf[i]]; }

    template <class Sink, class Flipped>
    void point(const AssembledPrimitive& p, std::size_t index, Sink&& next, Flipped&& flipped) const {
        const ShadedVertex& shadedVertex = vertex(p.vertices[0]);
        const ClipVertex& v = shadedVertex.vertex;
        // A point is discarded when its vertex is outside the clip volume (§2.12).
        if (!(v.clip.w > 0) || v.clip.z < -v.clip.w || v.clip.z > v.clip.w) return;
        RasterPrimitive& prim = *std::construct_at(&next());
        prim.point = true;
        prim.batch = batchIndex;
        prim.source = std::uint32_t(index);
        prim.window = {shadedVertex.window, shadedVertex.window, shadedVertex.window};
        prim.z = {shadedVertex.z, shadedVertex.z, shadedVertex.z};
        prim.invW = {shadedVertex.invW, shadedVertex.invW, shadedVertex.invW};
        prim.a = {v.a, v.a, v.a};
        prim.sensitivity = v.sensitivity;
        prim.zErr = v.zErr;
        prim.flatColor = shadedVertex.flatFront;  // points always take the front colour
        prim.flips = shadedVertex.flips;
        if (prim.flips) flipped(index);
        // Its rows: ⌊y⌋ ± 1, clamped before the int conversion (a point off-screen may lie 1e300
        // pixels away); one clamped to −2 or height + 1 touches no row.
        const int row = raster::floorBound(prim.window[0].y, -2, pipeline.scene.height + 1);
        prim.yMin = row - 1;
        prim.yMax = row + 1;
    }

    // A triangle no plane clips (nearly all): from the vertex stage's vertices straight into its
    // RasterPrimitive, each field written once. (Value-initializing the primitive, half a
    // kilobyte, and then copying each vertex in through a ClippedVertex were a fifth of
    // assembly's own instructions.) The face, culling and fields as run's general path makes them.
    template <class Sink, class Flipped>
    void unclipped(const AssembledPrimitive& p, std::size_t index, bool twoSide, bool anyFlips, Sink&& next,
                   Flipped&& flipped) const {
        const SceneDesc& s = pipeline.scene;
        const std::array<const ShadedVertex*, 3> v = {&vertex(p.vertices[0]), &vertex(p.vertices[1]),
                                                      &vertex(p.vertices[2])};
        if (!(v[0]->vertex.clip.w > 0 && v[1]->vertex.clip.w > 0 && v[2]->vertex.clip.w > 0)) return;
        double area = 0;
        for (std::size_t i = 0; i < 3; ++i) {
            const raster::WindowVertex& a = v[i]->window;
            const raster::WindowVertex& b = v[i == 2 ? 0 : i + 1]->window;
            area += a.x * b.y - b.x * a.y;
        }
        const bool front = s.frontFace == FrontFace::ccw ? area >= 0 : area <= 0;
        if (culled(front, s.cullFace)) return;
        const bool useBack = twoSide && !front;

        // Every field of the primitive, whatever next() left in it: a field added to
        // RasterPrimitive must be written here too (it moves `a`, its last, or grows it).
        static_assert(sizeof(RasterPrimitive) == 512 && offsetof(RasterPrimitive, a) == 280,
                      "RasterPrimitive changed: write its new field here");
        RasterPrimitive& prim = next();
        prim.window = {v[0]->window, v[1]->window, v[2]->window};
        prim.z = {v[0]->z, v[1]->z, v[2]->z};
        prim.invW = {v[0]->invW, v[1]->invW, v[2]->invW};
        prim.back = useBack;
        prim.flatColor = useBack ? vertex(p.provoking).flatBack : vertex(p.provoking).flatFront;
        prim.polygon = -1;
        prim.batch = batchIndex;
        prim.point = false;
        // The largest over the vertices, from 0 as the general path's.
        VertexSensitivity sensitivity{};
        double zErr = 0;
        for (std::size_t c = 0; c < 3; ++c) {
            const ClipVertex& cv = v[c]->vertex;
            prim.a[c] = cv.a;
            prim.vertexId[c] = cv.id;
            sensitivity.rounding = std::max(sensitivity.rounding, cv.sensitivity.rounding);
            sensitivity.pow = std::max(sensitivity.pow, cv.sensitivity.pow);
            zErr = std::max(zErr, cv.zErr);
        }
        prim.sensitivity = sensitivity;
        prim.zErr = zErr;
        prim.internalEdge = {};  // markInternalEdges' to set
        prim.edgeId = {-1, -1, -1};
        prim.flips = anyFlips && (v[0]->flips || v[1]->flips || v[2]->flips);
        if (prim.flips) flipped(index);
        prim.source = std::uint32_t(index);
        const raster::RowBounds rows = raster::triangleRows(prim.window, s.width, s.height);
        prim.yMin = rows.yMin;
        prim.yMax = rows.yMax;
        prim.planes = pipeline.shading != Shading::flat ? primitivePlaneMagnitudes(pipeline, prim) : PlaneMagnitudes{};
    }

    // Primitives [begin, end), in order, each into the RasterPrimitive that next() returns, which
    // may hold anything (a former frame's primitive): each is value-initialized first or has every
    // field written (unclipped). flipped(index) is called once its first RasterPrimitive is made,
    // where those flip (RasterPrimitive::flips), before the next one is asked for.
    template <class Sink, class Flipped> void run(std::size_t begin, std::size_t end, Sink&& next, Flipped&& flipped) const {
        const SceneDesc& s = pipeline.scene;
        const Viewport viewport{s.width, s.height};
        const bool twoSide = s.lighting && s.lightModel.twoSide;
        // Whether any vertex so far flips (the batch's are all shaded): only then is it asked per primitive.
        const bool anyFlips = pipeline.flippableVertices.load(std::memory_order_relaxed) > 0;
        std::vector<ClipVertex> poly, scratch;  // reused: one polygon at a time
        std::vector<ClippedVertex> kept;        // the clipper's, or a whole polygon's
        for (std::size_t index = begin; index < end; ++index) {
            const AssembledPrimitive p = primitive(index);
            if (batch.primitive == Primitive::points) {
                point(p, index, next, flipped);
                continue;
            }
            if (!clipper && !p.wholePolygon) {
                unclipped(p, index, twoSide, anyFlips, next, flipped);
                continue;
            }
            std::span<const ClippedVertex> clipped;
            auto each = [&](auto&& f) {
                if (p.wholePolygon) {
                    for (std::size_t i = 0; i < p.polygonSize; ++i) f(vertex(i));
                } else {
                    for (std::size_t i : p.vertices) f(vertex(i));
                }
            };
            if (!clipper) {
                kept.clear();
                each([&](const ShadedVertex& v) { kept.push_back({&v.vertex, v.window, v.z, v.invW, v.vertex.id}); });
                clipped = kept;
            } else {
                kept.clear();
                poly.clear();
                each([&](const ShadedVertex& v) { poly.push_back(v.vertex); });
                clipPolygon(poly, scratch, guard, s.width, s.height, pipeline.policy.subpixelBits);
                for (std::size_t j = 0; j < poly.size(); ++j) {
                    const ClipVertex& v = poly[j];
                    const std::uint32_t id = v.id != kCreated ? v.id : std::uint32_t(createdBase + 16 * index + j);
                    kept.push_back({&v, viewport.window(v), viewport.depth(v), 1 / v.clip.w, id});
                }
                clipped = kept;
            }
            if (clipped.empty()) continue;
            bool positiveW = true;
            for (const ClippedVertex& v : clipped) positiveW = positiveW && v.vertex->clip.w > 0;
            if (!positiveW) continue;

            // Face: the sign of the polygon's window-space area (§2.14.1, eq. 2.6), per glFrontFace.
            // (The next vertex without a modulo: an integer division per vertex, three per triangle.)
            double area = 0;
            for (std::size_t i = 0; i < clipped.size(); ++i) {
                const raster::WindowVertex& a = clipped[i].window;
                const raster::WindowVertex& b = clipped[i + 1 == clipped.size() ? 0 : i + 1].window;
                area += a.x * b.y - b.x * a.y;
            }
            const bool front = s.frontFace == FrontFace::ccw ? area >= 0 : area <= 0;
            if (culled(front, s.cullFace)) continue;
            const bool useBack = twoSide && !front;
            const glm::vec4 flat = useBack ? vertex(p.provoking).flatBack : vertex(p.provoking).flatFront;
            // Over the input vertices: the clipper's are made from them, and a whole polygon's
            // triangles interpolate all of its vertices (the provoking one is among them).
            bool flips = false;
            if (anyFlips) each([&](const ShadedVertex& v) { flips = flips || v.flips; });

            int polygonIndex = -1;
            if (p.wholePolygon) {
                ScanlinePolygon polygon;
                for (const ClippedVertex& v : clipped) {
                    polygon.window.emplace_back(v.window.x, v.window.y);
                    polygon.attrs.push_back(v.vertex->a);
                }
                polygonIndex = int(polygons.size());
                polygons.push_back(std::move(polygon));
            }
            // The clipped polygon is convex: a fan from its first vertex covers it exactly once.
            for (std::size_t k = 1; k + 1 < clipped.size(); ++k) {
                const std::array<std::size_t, 3> fan = {0, k, k + 1};
                RasterPrimitive& prim = *std::construct_at(&next());
                prim.batch = batchIndex;
                prim.source = std::uint32_t(index);
                prim.back = useBack;
                prim.flatColor = flat;
                prim.polygon = polygonIndex;
                prim.flips = flips;
                if (flips && k == 1) flipped(index);
                for (std::size_t c = 0; c < 3; ++c) {
                    const ClippedVertex& v = clipped[fan[c]];
                    prim.window[c] = v.window;
                    prim.z[c] = v.z;
                    prim.invW[c] = v.invW;
                    prim.a[c] = v.vertex->a;
                    prim.vertexId[c] = v.id;
                    prim.sensitivity.rounding = std::max(prim.sensitivity.rounding, v.vertex->sensitivity.rounding);
                    prim.sensitivity.pow = std::max(prim.sensitivity.pow, v.vertex->sensitivity.pow);
                    prim.zErr = std::max(prim.zErr, v.vertex->zErr);
                }
                // The rows the rasterizer itself bounds the triangle to (raster::triangleRows):
                // the bands it is listed in are exactly those it can draw in. (A margin of a row
                // each way, as before, listed a small triangle in a second band a third of the
                // time, where it was set up again to draw nothing.)
                const raster::RowBounds rows = raster::triangleRows(prim.window, s.width, s.height);
                prim.yMin = rows.yMin;
                prim.yMax = rows.yMax;
                // Here, once and on assembly's threads, not in every band the rasterizer draws it in.
                if (pipeline.shading != Shading::flat) prim.planes = primitivePlaneMagnitudes(pipeline, prim);
            }
        }
    }
};

// A FlippingBatch of the batch's primitives of the frame that some flipping vertex makes, if any:
// `made` lists, in order, each one's position in pipeline.primitives (that of its first
// RasterPrimitive) and its index in `primitives`.
void listFlipping(int batchIndex, bool clipping, const PrimitiveList& primitives,
                  std::span<const std::array<std::size_t, 2>> made, std::vector<FlippingBatch>& flipping) {
    if (made.empty()) return;
    FlippingBatch f;
    f.batch = batchIndex;
    f.clipping = clipping;
    for (const auto& [position, index] : made) {
        const AssembledPrimitive source = primitives[index];
        f.sources.push_back(source);
        f.firsts.push_back(position);
        if (source.wholePolygon) {
            for (std::size_t v = 0; v < source.polygonSize; ++v) f.inputs.push_back(std::uint32_t(v));
        } else {
            for (std::size_t v : source.vertices) f.inputs.push_back(std::uint32_t(v));
        }
    }
    std::sort(f.inputs.begin(), f.inputs.end());
    f.inputs.erase(std::unique(f.inputs.begin(), f.inputs.end()), f.inputs.end());
    flipping.push_back(std::move(f));
}

}  // namespace

std::size_t assembleBatch(Pipeline& pipeline, const DrawBatch& batch, int batchIndex,
                          const std::vector<ShadedVertex>& shaded, const DistinctVertices& vertices, std::size_t used,
                          std::vector<std::vector<RasterPrimitive>>& parts, std::vector<FlippingBatch>& flipping) {
    const SceneDesc& s = pipeline.scene;
    const double guard = guardBand(s);
    const bool clipping = vertices.outside;
    const PrimitiveList primitives(batch.primitive, batch.vertices.size(), s, pipeline.policy, clipping);
    // Ids of clipper-made vertices: primitive p's polygon vertex j gets createdBase + 16·p + j (a
    // clipped triangle has at most 9 vertices; a whole polygon is its batch's only primitive).
    const std::uint64_t createdBase = shaded.size();
    const std::uint64_t maxPolygon = primitives.size() == 1 ? primitives[0].polygonSize + 8 : 16;
    if (createdBase + 16 * std::uint64_t(primitives.size()) + maxPolygon > kMaxVertexId)
        throw std::length_error("render: a batch has too many vertices");
    const bool clipper = runsClipper(clipping, guard);
    const BatchAssembly assembly{pipeline, batch,   batchIndex,  shaded,           vertices.distinctOf, &primitives, {},
                                 guard,    clipper, createdBase, pipeline.polygons};

    // Primitives are independent but for whole polygons, which append to pipeline.polygons: those
    // batches, and small ones, are assembled by this thread alone; the others in contiguous
    // chunks, one per thread, in order.
    const bool wholePolygons = primitives.wholePolygon();
    std::vector<RasterPrimitive>& out = pipeline.primitives;
    const std::size_t chunks =
        wholePolygons ? 1 : std::clamp<std::size_t>(primitives.size() / 1024, 1, std::size_t(pipeline.threads));
    // Grows the list to hold `count` from `used` on. Only elements past its size are constructed
    // (the render keeps the list's length from frame to frame, render.cpp), and its capacity grows
    // geometrically: reserving exactly what each batch adds made a scene of many one-triangle
    // batches copy the whole list per batch (quadratic).
    auto room = [&](std::size_t count) {
        if (out.size() < used + count) out.resize(used + count);
    };
    // Per chunk, its flipping primitives as listFlipping takes them, but for their positions,
    // counted from the chunk's first RasterPrimitive (on the chunks' threads: a pass over the
    // frame's primitives for their flags afterwards was a serial tenth of assembly).
    std::array<std::vector<std::array<std::size_t, 2>>, kMaxRenderThreads> flipped;
    std::array<std::size_t, kMaxRenderThreads + 1> offsets{};  // where each chunk's primitives go, from `used`
    if (!clipper && !wholePolygons) {
        // At most one primitive each: every chunk writes its own in place, from its first
        // primitive's position on, and the chunks close up behind the first (which moves
        // nothing unless some were culled or discarded).
        room(primitives.size());
        std::array<std::size_t, kMaxRenderThreads> begins{}, counts{};
        pipeline.team->run(primitives.size(), int(chunks), 1024, [&](std::size_t c, std::size_t begin, std::size_t stop) {
            RasterPrimitive* const first = out.data() + used + begin;
            RasterPrimitive* at = first;
            flipped[c].clear();
            assembly.run(
                begin, stop, [&]() -> RasterPrimitive& { return *at++; },
                [&](std::size_t index) { flipped[c].push_back({std::size_t(at - first) - 1, index}); });
            begins[c] = begin;
            counts[c] = std::size_t(at - first);
        });
        for (std::size_t c = 0; c < chunks; ++c) {
            offsets[c + 1] = offsets[c] + counts[c];
            if (c == 0 || offsets[c] == begins[c]) continue;
            const auto from = out.begin() + std::ptrdiff_t(used + begins[c]);
            std::copy(from, from + std::ptrdiff_t(counts[c]), out.begin() + std::ptrdiff_t(used + offsets[c]));
        }
    } else {
        // Clipping can make several primitives of one: each chunk into its own list, then all of
        // them into place, each chunk's by its own thread.
        parts.resize(std::max(parts.size(), chunks));
        pipeline.team->run(primitives.size(), int(chunks), 1024, [&](std::size_t c, std::size_t begin, std::size_t stop) {
            std::vector<RasterPrimitive>& part = parts[c];
            part.clear();
            flipped[c].clear();
            assembly.run(
                begin, stop, [&]() -> RasterPrimitive& { return part.emplace_back(); },
                [&](std::size_t index) { flipped[c].push_back({part.size() - 1, index}); });
        });
        for (std::size_t c = 0; c < chunks; ++c) offsets[c + 1] = offsets[c] + parts[c].size();
        room(offsets[chunks]);
        pipeline.team->run(chunks, int(chunks), 1, [&](std::size_t, std::size_t begin, std::size_t stop) {
            for (std::size_t c = begin; c < stop; ++c)
                std::copy(parts[c].begin(), parts[c].end(), out.begin() + std::ptrdiff_t(used + offsets[c]));
        });
    }
    // Only a frame with flipping vertices so far has flipping primitives.
    if (pipeline.flippableVertices.load(std::memory_order_relaxed) > 0) {
        std::vector<std::array<std::size_t, 2>> made;
        for (std::size_t c = 0; c < chunks; ++c)
            for (const auto& [position, index] : flipped[c]) made.push_back({used + offsets[c] + position, index});
        listFlipping(batchIndex, clipping, primitives, made, flipping);
    }
    return used + offsets[chunks];
}

void recolorBatch(Pipeline& pipeline, const DrawBatch& batch, const FlippingBatch& flipping,
                  const std::vector<ShadedVertex>& shaded, std::vector<std::uint32_t>& slotOf) {
    slotOf.resize(batch.vertices.size());
    for (std::size_t k = 0; k < flipping.inputs.size(); ++k) slotOf[flipping.inputs[k]] = std::uint32_t(k);
    const double guard = guardBand(pipeline.scene);
    std::vector<ScanlinePolygon> polygons;
    // The clipper's own vertices' ids (createdBase) do not matter here: the frame keeps its shared edges.
    const BatchAssembly assembly{pipeline, batch, flipping.batch, shaded, slotOf, nullptr, flipping.sources, guard,
                                 runsClipper(flipping.clipping, guard), 0, polygons};
    std::vector<RasterPrimitive> made;
    for (std::size_t r = 0; r < flipping.sources.size(); ++r) {
        made.clear();
        polygons.clear();
        assembly.run(r, r + 1, [&]() -> RasterPrimitive& { return made.emplace_back(); }, [](std::size_t) {});
        // The same geometry makes the same primitives (culling, clipping, the fan), in the same
        // places: checked, as the frames' correspondence rests on it (decisionRanges).
        const std::vector<RasterPrimitive>& frame = pipeline.primitives;
        const std::size_t first = flipping.firsts[r], next = first + made.size();
        auto ofSource = [&](std::size_t i) {
            return i < frame.size() && frame[i].batch == flipping.batch && frame[i].source == frame[first].source;
        };
        auto same = [](const raster::WindowVertex& a, const raster::WindowVertex& b) { return a.x == b.x && a.y == b.y; };
        bool matches = !ofSource(next);
        for (std::size_t j = 0; j < made.size() && matches; ++j)
            matches = ofSource(first + j) && same(frame[first + j].window[0], made[j].window[0]) &&
                      same(frame[first + j].window[1], made[j].window[1]) && same(frame[first + j].window[2], made[j].window[2]);
        if (!matches) throw std::logic_error("render: a decision frame assembled other primitives than the reference frame");
        for (std::size_t j = 0; j < made.size(); ++j) {
            RasterPrimitive& prim = pipeline.primitives[first + j];
            prim.a = made[j].a;
            prim.flatColor = made[j].flatColor;
            prim.planes = made[j].planes;
        }
        if (!polygons.empty()) pipeline.polygons[std::size_t(pipeline.primitives[first].polygon)].attrs = polygons[0].attrs;
    }
}

}  // namespace glint::pipeline
