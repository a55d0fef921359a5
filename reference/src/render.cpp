// The reference pipeline: per-vertex (or per-pixel) lighting in float, clipping, primitive
// assembly, rasterization (raster.h) and the depth test, keeping for every pixel the set of
// values GL may legally produce there.
//
// Not implemented: lines, texturing, fog, blending, alpha/stencil tests, user clip planes,
// glPolygonMode other than FILL, depth functions other than GL_LESS, multisampling.
#include "glint/reference/render.h"

#include "glint/reference/effects.h"
#include "glint/reference/geometry.h"
#include "glint/reference/lighting.h"
#include "glint/reference/raster.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <span>
#include <stdexcept>
#include <thread>
#include <tuple>
#include <type_traits>
#include <vector>

namespace glint {
namespace {

// Float's unit roundoff: GL computes vertex transforms, lighting and interpolation in float.
constexpr double kFloatEps = 0x1p-24;

// Attributes carried per vertex and interpolated across a primitive. Gouraud: the front and back
// primary and secondary colours; Phong: eye position, eye normal and the current colour (for
// colour material).
constexpr std::size_t kAttrs = 16;
using Attrs = std::array<float, kAttrs>;
namespace gouraud { constexpr std::size_t frontPrimary = 0, frontSecondary = 4, backPrimary = 8, backSecondary = 12; }
namespace phong { constexpr std::size_t position = 0, normal = 3, color = 6; }

enum class Shading { flat, smooth, phong };

// A vertex's identity for shared edges (markInternalEdges): two vertices with the same id get the
// same window position from GL, bit for bit. kCreated: made by the clipper, not yet numbered.
constexpr std::uint32_t kCreated = 0xffffffffu;

struct ClipVertex {
    glm::dvec4 clip{0.0};
    Attrs a{};
    double err = 0;   // window position error bound (pixels); 0: exact
    double zErr = 0;  // window depth error bound
    std::uint32_t id = kCreated;
};

// What one batch needs at the pixel.
struct BatchContext {
    Material front, back;
    // The specialized pipeline without colour material: the materials' precomputed quantities.
    bool prepared = false;
    PreparedMaterial<float> preparedFront, preparedBack;
};

struct Polygon {  // a polygon kept whole for the scanline-trapezoid method
    std::vector<glm::dvec2> win;
    std::vector<Attrs> a;
};

struct Prim {
    std::array<raster::WindowVertex, 3> win{};
    std::array<double, 3> z{}, invW{};
    std::array<Attrs, 3> a{};
    double zErr = 0;
    bool back = false;   // the back face is showing and two-sided lighting is on: use back values
    glm::vec4 flatColor{0.0f};
    int polygon = -1;    // index into polygons: colours by the scanline-trapezoid method
    int batch = 0;
    bool point = false;
    std::array<std::uint32_t, 3> vertexId{};  // ClipVertex::id of each vertex
    std::array<bool, 3> internalEdge{};  // edge k (vertex k+1 → k+2) shared with a neighbour
    std::array<int, 3> edgeId{-1, -1, -1};  // the shared edge's id, the same in both triangles
    int yMin = 0, yMax = -1;  // rows it may touch
};

class Team;

struct Pipeline {
    const SceneDesc& scene;
    const Policy& policy;
    const ExpandedScene& ex;
    Shading shading = Shading::smooth;
    std::vector<BatchContext> batches;
    std::vector<Polygon> polygons;
    std::vector<Prim>& prims;  // Scratch::prims
    // The specialized pipeline (effects.h): the kernel for the scene's effects and the number of
    // leading attributes that can be non-zero. The general path keeps lightVertex() and kAttrs.
    bool specialized = false;
    EffectSet effects;
    PreparedLighting<float> prepared;
    SpecializedLightFn<float> lightFn = nullptr;
    std::size_t attrsUsed = kAttrs;
    int nextEdgeId = 0;  // shared-edge ids, unique across batches (markInternalEdges)
    int threads = 1;     // for the vertex stage, assembly and the bands
    Team* team = nullptr;  // their threads
    // The specialized Phong pixel (phongFragmentSpecialized), or null: phongFragment.
    glm::vec4 (*phongFn)(const Pipeline&, const Prim&, const Attrs&) = nullptr;

    // `pm`: m's precomputed quantities (BatchContext), or null.
    LitColor<float> light(const Vec3<float>& vEye, const Vec3<float>& n, const Material& m,
                          const PreparedMaterial<float>* pm = nullptr) const {
        if (specialized) return lightFn(prepared, vEye, n, m, pm);
        return lightVertex<float>(vEye, n, m, scene.lightModel, std::span<const Light>(ex.lightsEye), policy);
    }
};

glm::vec4 toVec4(const Vec4<float>& v) { return glm::vec4(v.x, v.y, v.z, v.w); }

void store(Attrs& a, std::size_t at, const Vec4<float>& v) {
    for (int i = 0; i < 4; ++i) a[at + std::size_t(i)] = v[i];
}
Vec4<float> load4(const Attrs& a, std::size_t at) { return {a[at], a[at + 1], a[at + 2], a[at + 3]}; }
Vec3<float> load3(const Attrs& a, std::size_t at) { return {a[at], a[at + 1], a[at + 2]}; }

using PhongFragmentFn = glm::vec4 (*)(const Pipeline&, const Prim&, const Attrs&);

// --- Vertex stage --------------------------------------------------------------------------------

// GL's window position and depth of a vertex may differ from the double evaluation here by the
// float rounding of its transform. With P·MV and v rounded to float, each clip coordinate is a
// dot product of four terms after a matrix product of four-term dot products: its error is below
// γ·Σ_j |m_ij v_j| with γ = 16·ε (8ε covers both products, doubled for evaluation orders and for
// the float rounding of the inputs). Dividing by w adds |ndc|·γ·S_w/|w| and ε·|ndc|; the viewport
// adds ε·(|x_w| + W). Exactness (bound 0) is granted only when a float evaluation in both orders,
// P·(MV·v) and (P·MV)·v, reproduces the double result exactly and the result is on the grid.
struct VertexErrors {
    double position = 0, depth = 0;
};

// The bound for every vertex of one batch: the matrices it needs are the batch's.
class VertexErrorModel {
public:
    VertexErrorModel(const glm::dmat4& projection, const glm::dmat4& modelview, int width, int height, int subpixelBits)
        : mvp_(projection * modelview), pf_(projection), mvf_(modelview), pmvf_(pf_ * mvf_), width_(width),
          height_(height), scale_(std::ldexp(1.0, subpixelBits)), snapError_(raster::snapError(subpixelBits)) {}

    [[nodiscard]] VertexErrors operator()(const glm::dvec3& p, const glm::dvec4& clip) const {
        const glm::dvec4 v(p, 1.0);
        std::array<double, 4> sum{};
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) sum[std::size_t(r)] += std::abs(mvp_[c][r] * v[c]);
        const double gamma = 16 * kFloatEps;
        const double w = std::abs(clip.w);
        const glm::dvec3 ndc = glm::dvec3(clip) / clip.w;
        auto axis = [&](int i, double size) {
            const double ndcErr = (gamma * sum[std::size_t(i)] + std::abs(ndc[i]) * gamma * sum[3]) / w +
                                  kFloatEps * std::abs(ndc[i]);
            const double win = (ndc[i] + 1) * size / 2;
            return size / 2 * ndcErr + kFloatEps * (std::abs(win) + size);
        };
        VertexErrors e;
        const double ex = axis(0, width_), ey = axis(1, height_);
        // Depth: the transform bound, float interpolation across the primitive (4ε) and a 24-bit
        // depth buffer's rounding (2^−25, doubled for a comparison between two rounded values).
        e.depth = axis(2, 1.0) + 4 * kFloatEps + 0x1p-24;

        // The exactness test.
        const glm::vec4 vf(glm::vec3(p), 1.0f);
        const glm::vec4 c1 = pf_ * (mvf_ * vf), c2 = pmvf_ * vf;
        const glm::dvec2 winD((ndc.x + 1) * width_ / 2, (ndc.y + 1) * height_ / 2);
        auto winOf = [&](const glm::vec4& c) {
            return glm::dvec2((c.x / c.w + 1.0f) * float(width_) / 2.0f, (c.y / c.w + 1.0f) * float(height_) / 2.0f);
        };
        const bool onGrid =
            std::floor(winD.x * scale_) == winD.x * scale_ && std::floor(winD.y * scale_) == winD.y * scale_;
        const bool exact = glm::dvec3(vf) == p && winOf(c1) == winD && winOf(c2) == winD && onGrid;
        e.position = exact ? 0.0 : snapError_ + std::hypot(ex, ey);
        return e;
    }

private:
    glm::dmat4 mvp_;
    glm::mat4 pf_, mvf_, pmvf_;  // float P, MV and P·MV, as GL may compose them
    int width_, height_;
    double scale_, snapError_;
};

struct WindowOf {
    int width, height;
    raster::WindowVertex xy(const ClipVertex& v) const {
        return {(v.clip.x / v.clip.w + 1) * width / 2, (v.clip.y / v.clip.w + 1) * height / 2, v.err};
    }
    double z(const ClipVertex& v) const { return (v.clip.z / v.clip.w + 1) / 2; }
};

struct LitVertex {
    ClipVertex cv;
    glm::vec4 flatFront{0.0f}, flatBack{0.0f};
    // Its window position, depth and 1/w, for primitives that need no clipping (the clipper
    // computes these itself for the vertices it keeps).
    raster::WindowVertex win;
    double z = 0, invW = 0;
};

// What the vertex stage of one batch computes once.
struct BatchVertexStage {
    Mat3<float> normalMatrix;
    float rescale;
    NormalOptions normals;
    bool clampSum;  // a fixed-point framebuffer clamps the colour sum
    VertexErrorModel errors;
};

LitVertex shadeVertex(const Pipeline& pl, const DrawBatch& batch, const BatchContext& bc, const BatchVertexStage& st,
                      const Vertex& vx) {
    const SceneDesc& s = pl.scene;
    LitVertex lv;
    const glm::dvec4 eye = batch.modelview * glm::dvec4(vx.position, 1.0);
    lv.cv.clip = pl.ex.projection * eye;
    const VertexErrors e = st.errors(vx.position, lv.cv.clip);
    lv.cv.err = e.position;
    lv.cv.zErr = e.depth;
    const Vec3<float> vEye(float(eye.x / eye.w), float(eye.y / eye.w), float(eye.z / eye.w));
    const Vec3<float> n = normalEye<float>(st.normalMatrix, st.rescale, vec3Of<float>(vx.normal), st.normals);
    const Vec4<float> color = vec4Of<float>(vx.color);
    if (pl.shading == Shading::phong) {
        for (int i = 0; i < 3; ++i) {
            lv.cv.a[phong::position + std::size_t(i)] = vEye[i];
            lv.cv.a[phong::normal + std::size_t(i)] = n[i];
        }
        store(lv.cv.a, phong::color, color);
        return lv;  // flat colours are unused under Phong shading
    }
    LitColor<float> front, back;
    if (s.lighting) {
        const Material fm = applyColorMaterial(batch.front, s.colorMaterial, Face::front, vx.color);
        front = pl.light(vEye, n, fm, bc.prepared ? &bc.preparedFront : nullptr);
        if (s.lightModel.twoSide) {
            const Material bm = applyColorMaterial(batch.back, s.colorMaterial, Face::back, vx.color);
            back = pl.light(vEye, -n, bm, bc.prepared ? &bc.preparedBack : nullptr);
        } else {
            back = front;
        }
    } else {
        front.primary = clampColor(color);
        back = front;
    }
    store(lv.cv.a, gouraud::frontPrimary, front.primary);
    store(lv.cv.a, gouraud::frontSecondary, front.secondary);
    store(lv.cv.a, gouraud::backPrimary, back.primary);
    store(lv.cv.a, gouraud::backSecondary, back.secondary);
    lv.flatFront = toVec4(colorSum(front, st.clampSum));
    lv.flatBack = toVec4(colorSum(back, st.clampSum));
    return lv;
}

// The calling thread and size() − 1 workers, for one render() call. Each parallel phase of the
// frame is handed out by bumping `phase_`; between phases the workers poll it, yielding the CPU
// at each look, for up to kSpin before they sleep on it, so that a phase following a short serial
// step starts at once. (Starting threads per phase cost more than the vertex stage itself on the
// 2-core build machine: a halted vCPU takes that long to wake. Polling without yielding was worse
// still whenever a worker shared a CPU with the caller: it held the CPU for whole time slices,
// and frames rendered between GL frames took twice as long.)
class Team {
public:
    explicit Team(int threads) : size_(std::max(threads, 1)) {
        for (int t = 1; t < size_; ++t) workers_.emplace_back([this, t] { serve(std::size_t(t)); });
    }
    Team(const Team&) = delete;
    Team& operator=(const Team&) = delete;
    [[nodiscard]] int size() const { return size_; }
    ~Team() {
        stop_.store(true, std::memory_order_relaxed);
        phase_.fetch_add(1, std::memory_order_release);
        phase_.notify_all();
        for (std::thread& w : workers_) w.join();
    }

    // Runs body(chunk, begin, end) over [0, n) split into contiguous chunks of at least minChunk,
    // at most maxChunks and size() of them, one thread each; chunk 0 runs on the calling thread.
    // The split depends only on n and the chunk count, never on timing.
    template <class Body> void run(std::size_t n, int maxChunks, std::size_t minChunk, Body&& body) {
        const std::size_t chunks = std::clamp<std::size_t>(n / std::max<std::size_t>(minChunk, 1), 1,
                                                           std::size_t(std::clamp(maxChunks, 1, size_)));
        if (chunks == 1) {
            body(std::size_t(0), std::size_t(0), n);
            return;
        }
        using B = std::remove_reference_t<Body>;
        job_ = {n, chunks, [](void* f, std::size_t c, std::size_t b, std::size_t e) { (*static_cast<B*>(f))(c, b, e); },
                static_cast<void*>(&body)};
        // Every worker acknowledges every phase, so that none still reads job_ when the next is set.
        pending_.store(size_ - 1, std::memory_order_relaxed);
        phase_.fetch_add(1, std::memory_order_release);
        phase_.notify_all();
        std::exception_ptr failure;
        try {
            body(std::size_t(0), std::size_t(0), n / chunks);
        } catch (...) {
            failure = std::current_exception();  // rethrown once the workers are done with `body`
        }
        awaitChange(pending_, [&] { return pending_.load(std::memory_order_acquire) == 0; });
        if (failure) std::rethrow_exception(failure);
    }

private:
    struct Job {
        std::size_t n = 0, chunks = 0;
        void (*call)(void*, std::size_t, std::size_t, std::size_t) = nullptr;
        void* body = nullptr;
    };
    static constexpr auto kSpin = std::chrono::milliseconds(2);

    // Polls done(), yielding in between, for up to kSpin, then sleeps on `a` between checks.
    template <class T, class Done> static void awaitChange(std::atomic<T>& a, Done done) {
        const auto start = std::chrono::steady_clock::now();
        for (unsigned spin = 0; !done(); ++spin) {
            std::this_thread::yield();
            if (spin % 16 == 15 && std::chrono::steady_clock::now() - start > kSpin) {
                const T seen = a.load(std::memory_order_acquire);
                if (!done()) a.wait(seen, std::memory_order_acquire);
            }
        }
    }

    void serve(std::size_t t) {
        std::uint64_t seen = 0;
        for (;;) {
            awaitChange(phase_, [&] { return phase_.load(std::memory_order_acquire) != seen; });
            seen = phase_.load(std::memory_order_acquire);
            if (stop_.load(std::memory_order_relaxed)) return;
            const Job job = job_;
            if (t < job.chunks) job.call(job.body, t, job.n * t / job.chunks, job.n * (t + 1) / job.chunks);
            if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) pending_.notify_one();
        }
    }

    int size_;
    std::vector<std::thread> workers_;
    Job job_;
    std::atomic<std::uint64_t> phase_{0};
    std::atomic<int> pending_{0};
    std::atomic<bool> stop_{false};
};

// A batch's vertex list repeats each vertex of a mesh once per triangle that uses it (six times
// in a sphere): the vertex stage shades each distinct input once. Inputs count as the same only
// when bit for bit equal, so sharing a result changes nothing.
//
// Vertices with the same object position (−0 and +0 alike), whatever their normal or colour,
// share an id (ClipVertex::id): GL transforms equal positions by the batch's one modelview-
// projection to equal window positions, so the edges they span can be shared (markInternalEdges).
struct VertexCache {
    struct Slot {
        std::int32_t index = -1;  // −1: empty
        std::uint32_t tag = 0;    // the high half of its key's hash, compared before the key
    };
    std::vector<Slot> slots;      // open addressing over vertex indices
    std::vector<std::uint64_t> hashes;  // per input vertex
    std::vector<std::uint32_t> distinctOf;  // per input vertex: its index in `distinct`
    std::vector<std::uint32_t> distinct;    // the first vertex of each distinct value, in order
    std::vector<std::uint32_t> positionId;  // per distinct vertex
};

// A hash of 64-bit words (or doubles, by their bits).
template <class Word, std::size_t N> std::uint64_t hashWords(const std::array<Word, N>& key) {
    std::uint64_t h = 0x9e3779b97f4a7c15u;
    for (const Word w : key) h = (h ^ std::bit_cast<std::uint64_t>(w)) * 0x100000001b3u + (h >> 29);
    return h ^ (h >> 32);
}

// Groups items 0 … n − 1 by key, given their keys' hashes: calls `first(i)` for the first item
// of each key and `same(i, j)` for a later item i equal to the earlier j, in order. `slots` is
// working space.
template <class Equal, class First, class Same>
void groupByKey(std::size_t n, const std::vector<std::uint64_t>& hashes, std::vector<VertexCache::Slot>& slots,
                Equal equal, First first, Same same) {
    std::size_t capacity = 16;
    while (capacity < 2 * n) capacity *= 2;
    slots.assign(capacity, VertexCache::Slot{});
    const std::size_t mask = capacity - 1;
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t tag = std::uint32_t(hashes[i] >> 32);
        for (std::size_t at = std::size_t(hashes[i]) & mask;; at = (at + 1) & mask) {
            VertexCache::Slot& slot = slots[at];
            if (slot.index < 0) {
                slot = {std::int32_t(i), tag};
                first(i);
                break;
            }
            if (slot.tag == tag && equal(i, std::size_t(slot.index))) {
                same(i, std::size_t(slot.index));
                break;
            }
        }
    }
}

void findDistinctVertices(const std::vector<Vertex>& vertices, Team& team, VertexCache& cache) {
    static_assert(sizeof(Vertex) == 10 * sizeof(double), "Vertex is ten doubles, no padding");
    const std::size_t n = vertices.size();
    cache.hashes.resize(n);
    // The hashes on all threads; the grouping, which depends on order, on this one.
    team.run(n, team.size(), 4096, [&](std::size_t, std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            std::array<std::uint64_t, 10> bits{};
            std::memcpy(bits.data(), &vertices[i], sizeof(Vertex));
            cache.hashes[i] = hashWords(bits);
        }
    });
    cache.distinctOf.resize(n);
    cache.distinct.clear();
    groupByKey(
        n, cache.hashes, cache.slots,
        [&](std::size_t i, std::size_t j) { return std::memcmp(&vertices[i], &vertices[j], sizeof(Vertex)) == 0; },
        [&](std::size_t i) {
            cache.distinctOf[i] = std::uint32_t(cache.distinct.size());
            cache.distinct.push_back(std::uint32_t(i));
        },
        [&](std::size_t i, std::size_t j) { cache.distinctOf[i] = cache.distinctOf[j]; });

    // Position ids over the distinct vertices.
    auto position = [&](std::size_t d) {
        const glm::dvec3& p = vertices[cache.distinct[d]].position;
        return std::array<double, 3>{p.x + 0.0, p.y + 0.0, p.z + 0.0};  // + 0.0: −0 becomes +0
    };
    const std::size_t distinct = cache.distinct.size();
    cache.hashes.resize(distinct);
    for (std::size_t d = 0; d < distinct; ++d) cache.hashes[d] = hashWords(position(d));
    cache.positionId.resize(distinct);
    groupByKey(
        distinct, cache.hashes, cache.slots, [&](std::size_t d, std::size_t e) { return position(d) == position(e); },
        [&](std::size_t d) { cache.positionId[d] = std::uint32_t(d); },
        [&](std::size_t d, std::size_t e) { cache.positionId[d] = cache.positionId[e]; });
}

// Shades the batch's distinct vertices into `out`, indexed as cache.distinct.
void shadeVertices(const Pipeline& pl, const DrawBatch& batch, const BatchContext& bc, VertexCache& cache,
                   std::vector<LitVertex>& out) {
    const SceneDesc& s = pl.scene;
    const BatchVertexStage stage{normalMatrix<float>(batch.modelview), rescaleFactor<float>(batch.modelview),
                                 NormalOptions{s.rescaleNormal, s.normalize}, s.framebuffer == FramebufferFormat::rgba8,
                                 VertexErrorModel(pl.ex.projection, batch.modelview, s.width, s.height, pl.policy.subpixelBits)};
    findDistinctVertices(batch.vertices, *pl.team, cache);
    out.resize(cache.distinct.size());
    const WindowOf wo{s.width, s.height};
    // Each vertex on its own: the result does not depend on how they are shared out.
    pl.team->run(cache.distinct.size(), pl.threads, 1024, [&](std::size_t, std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) {
            LitVertex& lv = out[k];
            lv = shadeVertex(pl, batch, bc, stage, batch.vertices[cache.distinct[k]]);
            lv.cv.id = cache.positionId[k];
            lv.win = wo.xy(lv.cv);
            lv.z = wo.z(lv.cv);
            lv.invW = 1 / lv.cv.clip.w;
        }
    });
}

// --- Primitive assembly --------------------------------------------------------------------------

struct Unit {
    std::array<std::size_t, 3> v{};  // a triangle in polygon order (the winding GL sees); a point: v[0]
    std::size_t provoking = 0;
    bool wholePolygon = false;   // the batch's vertices 0 … polygonSize − 1, rasterized whole by the
    std::size_t polygonSize = 0; // scanline-trapezoid method (v unused)
};

// GL 2.1 Table 2.12 and ARB_provoking_vertex, vertices counted from 0.
// `clipping`: some vertex of the batch lies outside the clip volume (Policy::quadSplitWhenClipping).
std::vector<Unit> assemble(Primitive p, std::size_t n, const SceneDesc& s, const Policy& policy, bool clipping) {
    std::vector<Unit> out;
    const bool last = s.provokingVertex == ProvokingVertex::last;
    const bool quadsLast = last || !policy.quadsFollowProvokingVertex;
    const QuadSplit split = clipping ? policy.quadSplitWhenClipping : policy.quadSplit;
    auto quad = [&](std::array<std::size_t, 4> q, std::size_t provoking) {
        if (split == QuadSplit::mesa) {
            out.push_back({{q[0], q[1], q[3]}, provoking, false});
            out.push_back({{q[1], q[2], q[3]}, provoking, false});
        } else {
            out.push_back({{q[0], q[1], q[2]}, provoking, false});
            out.push_back({{q[0], q[2], q[3]}, provoking, false});
        }
    };
    switch (p) {
        case Primitive::points:
            for (std::size_t i = 0; i < n; ++i) out.push_back({{i}, i, false});
            break;
        case Primitive::triangles:
            for (std::size_t i = 0; i + 2 < n; i += 3) out.push_back({{i, i + 1, i + 2}, last ? i + 2 : i, false});
            break;
        case Primitive::triangleStrip:
            for (std::size_t i = 0; i + 2 < n; ++i) {
                // Odd triangles are wound (i+1, i, i+2) so that all faces of a strip agree.
                const std::array<std::size_t, 3> t = i % 2 == 0 ? std::array<std::size_t, 3>{i, i + 1, i + 2}
                                                                : std::array<std::size_t, 3>{i + 1, i, i + 2};
                out.push_back({t, last ? i + 2 : i, false});
            }
            break;
        case Primitive::triangleFan:
            for (std::size_t i = 0; i + 2 < n; ++i) out.push_back({{0, i + 1, i + 2}, last ? i + 2 : i + 1, false});
            break;
        case Primitive::quads:
            for (std::size_t i = 0; i + 3 < n; i += 4) quad({i, i + 1, i + 2, i + 3}, quadsLast ? i + 3 : i);
            break;
        case Primitive::quadStrip:
            // Quad k is (v2k, v2k+1, v2k+3, v2k+2). Under `last` it is split as the draw module
            // does after rotating it to end at its provoking vertex v2k+3 — the order geometry.cpp
            // uses when it expands a quad strip into quads.
            for (std::size_t i = 0; i + 3 < n; i += 2) {
                if (quadsLast) quad({i + 2, i, i + 1, i + 3}, i + 3);
                else quad({i, i + 1, i + 3, i + 2}, i);
            }
            break;
        case Primitive::polygon:
            if (n < 3) break;
            // The polygon's provoking vertex is its first under both conventions.
            if (policy.polygonMode == PolygonMode::scanlineTrapezoid) {
                Unit u;
                u.provoking = 0;
                u.wholePolygon = true;
                u.polygonSize = n;
                out.push_back(u);
            } else {
                for (std::size_t i = 1; i + 1 < n; ++i) out.push_back({{0, i, i + 1}, 0, false});
            }
            break;
    }
    return out;
}

// --- Clipping ------------------------------------------------------------------------------------

ClipVertex lerp(const ClipVertex& a, const ClipVertex& b, double t) {
    ClipVertex r;
    r.clip = a.clip + t * (b.clip - a.clip);
    for (std::size_t i = 0; i < kAttrs; ++i) r.a[i] = float(double(a.a[i]) + t * (double(b.a[i]) - double(a.a[i])));
    return r;
}

// Sutherland–Hodgman against the near and far planes (−w ≤ z ≤ w) and a guard band on x and y
// far outside the viewport (|x|, |y| ≤ g·w), which only keeps window coordinates small enough for
// int64 edge functions and changes no pixel. Attributes are interpolated linearly in clip space,
// which is exact for perspective-correct interpolation afterwards. A vertex the clipper creates is
// never exact: to its parents' bound it adds the snapping error and GL's float rounding of t and of
// the interpolated clip coordinates, 32ε relative to the window coordinates' magnitude (with the
// viewport size, since x_w = (x/w + 1)·W/2 loses ε·W/2 near the centre).
// Clips `poly` in place (`scratch` is working space); an empty result: nothing is left.
void clipPolygon(std::vector<ClipVertex>& poly, std::vector<ClipVertex>& scratch, double guard, int width,
                 int height, int subpixelBits) {
    auto created = [&](const ClipVertex& a, const ClipVertex& b, double t) {
        ClipVertex r = lerp(a, b, t);
        const double xw = (r.clip.x / r.clip.w + 1) * width / 2, yw = (r.clip.y / r.clip.w + 1) * height / 2;
        r.err = std::max(a.err, b.err) + raster::snapError(subpixelBits) +
                32 * kFloatEps * (std::abs(xw) + std::abs(yw) + width + height);
        r.zErr = std::max(a.zErr, b.zErr) + 32 * kFloatEps;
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
            const ClipVertex& b = poly[(i + 1) % poly.size()];
            const double da = glm::dot(plane, a.clip), db = glm::dot(plane, b.clip);
            if (da >= 0) scratch.push_back(a);
            if ((da >= 0) != (db >= 0)) scratch.push_back(created(a, b, da / (da - db)));
        }
        std::swap(poly, scratch);
        if (poly.size() < 3) {
            poly.clear();
            return;
        }
    }
}

// --- Setup ---------------------------------------------------------------------------------------

bool culled(bool front, CullFace cull) {
    switch (cull) {
        case CullFace::none: return false;
        case CullFace::front: return front;
        case CullFace::back: return !front;
        case CullFace::frontAndBack: return true;
    }
    return false;
}

// The edges of a batch's triangles, in an open-addressing table kept between batches and frames
// (a batch has tens of thousands): keyed by the undirected edge (its two vertex ids, the smaller
// first) and the triangle's window-space orientation, with a bit for each direction it was drawn
// in. Across a fold (a silhouette, where a front- and a back-facing triangle meet) the neighbour
// lies on the same side of the edge, so the pair covers nothing beyond it: hence the orientation
// in the key. A slot is in use when its generation is the table's.
struct EdgeTable {
    struct Slot {
        std::uint64_t key = 0;  // smaller id · 2^33 + larger id · 2 + (orientation > 0)
        std::uint16_t generation = 0;
        std::uint8_t directions = 0;  // 1: drawn from the smaller id to the larger; 2: back
        int id = -1;
    };
    static_assert(sizeof(Slot) == 16);
    // A power of two above the batch's directed edges, so never full; a mesh draws each edge
    // twice, which keeps it about a third full (a soup of separate triangles fills it more).
    std::vector<Slot> slots;
    std::uint16_t generation = 0;
    std::vector<std::uint32_t> slotOf;      // per edge of each triangle: the k-th edge at 3·i + k
    std::vector<std::uint8_t> directionOf;  // 1 or 2 as Slot::directions; 0: the triangle has no edges
};

// Vertex ids stay below 2^31, so that an edge's key fits 64 bits (setupBatch checks).
constexpr std::uint32_t kMaxVertexId = 0x7fffffffu;

// An edge of a drawn triangle is internal when another drawn triangle of the same batch has the
// same two vertices in the opposite direction: GL computes a vertex once per glVertex, and equal
// object positions transform to equal window positions, so both triangles snap the edge's ends
// identically and their union has no crack along it, wherever the snapping puts them. Vertices
// are matched by id (ClipVertex::id): a vertex the clipper made is shared only by the triangles
// of the polygon it was made for.
//
// Returns the next unused edge id: ids are unique across the whole scene, so that a pixel never
// pairs fragments of two batches.
int markInternalEdges(std::vector<Prim>& prims, std::size_t first, int nextId, EdgeTable& t) {
    auto orientation = [](const Prim& p) {
        const auto& w = p.win;
        const double a = (w[1].x - w[0].x) * (w[2].y - w[0].y) - (w[1].y - w[0].y) * (w[2].x - w[0].x);
        return a > 0 ? 1 : a < 0 ? -1 : 0;
    };
    const std::size_t edges = 3 * (prims.size() - first);
    std::size_t capacity = 16;
    while (capacity <= edges) capacity *= 2;
    if (t.slots.size() < capacity || ++t.generation == 0) {
        t.slots.assign(std::max(capacity, t.slots.size()), EdgeTable::Slot{});
        t.generation = 1;
    }
    const std::size_t mask = std::bit_floor(t.slots.size()) - 1;
    auto find = [&](std::uint64_t key) {
        const std::uint64_t h = key * 0x9e3779b97f4a7c15u;
        for (std::size_t i = std::size_t(h ^ (h >> 29)) & mask;; i = (i + 1) & mask)
            if (t.slots[i].generation != t.generation || t.slots[i].key == key) return i;
    };
    t.slotOf.resize(edges);
    t.directionOf.assign(edges, 0);  // 0: no edge (a point, or a triangle without area)
    for (std::size_t i = first; i < prims.size(); ++i) {
        const int o = orientation(prims[i]);
        if (prims[i].point || o == 0) continue;
        for (std::size_t k = 0; k < 3; ++k) {
            const std::uint64_t a = prims[i].vertexId[(k + 1) % 3], b = prims[i].vertexId[(k + 2) % 3];
            const bool forward = a < b;
            const std::uint64_t key = (std::min(a, b) << 33) | (std::max(a, b) << 1) | (o > 0 ? 1u : 0u);
            const std::size_t at = find(key);
            EdgeTable::Slot& slot = t.slots[at];
            if (slot.generation != t.generation) slot = {key, t.generation, 0, -1};
            const std::uint8_t direction = forward ? 1 : 2;
            slot.directions |= direction;
            const std::size_t e = 3 * (i - first) + k;
            t.slotOf[e] = std::uint32_t(at);
            t.directionOf[e] = direction;
        }
    }
    for (std::size_t i = first; i < prims.size(); ++i) {
        Prim& pr = prims[i];
        if (t.directionOf[3 * (i - first)] == 0) continue;
        for (std::size_t k = 0; k < 3; ++k) {
            const std::size_t e = 3 * (i - first) + k;
            EdgeTable::Slot& slot = t.slots[t.slotOf[e]];
            pr.internalEdge[k] = (slot.directions & (3 - t.directionOf[e])) != 0;  // drawn the other way too
            if (!pr.internalEdge[k]) continue;
            if (slot.id < 0) slot.id = nextId++;
            pr.edgeId[k] = slot.id;
        }
    }
    return nextId;
}

// One vertex of a polygon on its way to triangles: its clip vertex, window values and id.
struct PolyVertex {
    const ClipVertex* cv;
    raster::WindowVertex win;
    double z, invW;
    std::uint32_t id;
};

void setupBatch(Pipeline& pl, const DrawBatch& batch, int batchIndex, std::vector<LitVertex>& lit, VertexCache& vertexCache,
                std::vector<std::vector<Prim>>& primParts, EdgeTable& edges) {
    const std::size_t firstPrim = pl.prims.size();
    const SceneDesc& s = pl.scene;
    shadeVertices(pl, batch, pl.batches[std::size_t(batchIndex)], vertexCache, lit);
    // Input vertex i, shaded.
    auto vertex = [&](std::size_t i) -> const LitVertex& { return lit[vertexCache.distinctOf[i]]; };
    const WindowOf wo{s.width, s.height};
    // Window coordinates stay within ±2^20 pixels: fixed point below 2^28, edge products below 2^59.
    const double guard = std::ldexp(1.0, 21) / std::max(s.width, s.height) - 1;
    const bool twoSide = s.lighting && s.lightModel.twoSide;

    const bool clipping = std::any_of(lit.begin(), lit.end(), [](const LitVertex& v) {
        const glm::dvec4& c = v.cv.clip;
        return !(std::abs(c.x) <= c.w && std::abs(c.y) <= c.w && std::abs(c.z) <= c.w);
    });
    // Inside the clip volume and the guard band, no plane clips anything: the vertices' own window
    // values serve.
    const bool clipper = clipping || guard < 1;
    const std::vector<Unit> units = assemble(batch.primitive, batch.vertices.size(), s, pl.policy, clipping);
    // Ids of clipper-made vertices: unit u's polygon vertex j gets createdBase + 16·u + j (a clipped
    // triangle has at most 9 vertices; a whole polygon is its batch's only unit).
    const std::uint64_t createdBase = lit.size();
    const std::uint64_t maxPolygon = units.size() == 1 ? units[0].polygonSize + 8 : 16;
    if (createdBase + 16 * std::uint64_t(units.size()) + maxPolygon > kMaxVertexId)
        throw std::length_error("render: a batch has too many vertices");
    // Units [begin, end) into `prims`, in order (a whole polygon also into pl.polygons).
    auto assembleUnits = [&](std::size_t begin, std::size_t end, std::vector<Prim>& prims) {
        std::vector<ClipVertex> poly, scratch;  // reused: one polygon at a time
        std::vector<PolyVertex> pv;
        for (std::size_t ui = begin; ui < end; ++ui) {
            const Unit& u = units[ui];
            if (batch.primitive == Primitive::points) {
                const LitVertex& lv = vertex(u.v[0]);
                const ClipVertex& v = lv.cv;
                // A point is discarded when its vertex is outside the clip volume (§2.12).
                if (!(v.clip.w > 0) || v.clip.z < -v.clip.w || v.clip.z > v.clip.w) continue;
                Prim pr;
                pr.point = true;
                pr.batch = batchIndex;
                pr.win = {lv.win, lv.win, lv.win};
                pr.z = {lv.z, lv.z, lv.z};
                pr.invW = {lv.invW, lv.invW, lv.invW};
                pr.a = {v.a, v.a, v.a};
                pr.zErr = v.zErr;
                pr.flatColor = lv.flatFront;  // points always take the front colour
                pr.yMin = int(std::floor(pr.win[0].y)) - 1;
                pr.yMax = int(std::floor(pr.win[0].y)) + 1;
                prims.push_back(pr);
                continue;
            }
            pv.clear();
            auto each = [&](auto&& f) {
                if (u.wholePolygon) {
                    for (std::size_t i = 0; i < u.polygonSize; ++i) f(vertex(i));
                } else {
                    for (std::size_t i : u.v) f(vertex(i));
                }
            };
            if (!clipper) {
                each([&](const LitVertex& lv) { pv.push_back({&lv.cv, lv.win, lv.z, lv.invW, lv.cv.id}); });
            } else {
                poly.clear();
                each([&](const LitVertex& lv) { poly.push_back(lv.cv); });
                clipPolygon(poly, scratch, guard, s.width, s.height, pl.policy.subpixelBits);
                for (std::size_t j = 0; j < poly.size(); ++j) {
                    const ClipVertex& v = poly[j];
                    const std::uint32_t id = v.id != kCreated ? v.id : std::uint32_t(createdBase + 16 * ui + j);
                    pv.push_back({&v, wo.xy(v), wo.z(v), 1 / v.clip.w, id});
                }
            }
            if (pv.empty()) continue;
            bool positiveW = true;
            for (const PolyVertex& v : pv) positiveW = positiveW && v.cv->clip.w > 0;
            if (!positiveW) continue;

            // Face: the sign of the polygon's window-space area (§2.14.1, eq. 2.6), per glFrontFace.
            double area = 0;
            for (std::size_t i = 0; i < pv.size(); ++i) {
                const raster::WindowVertex& a = pv[i].win;
                const raster::WindowVertex& b = pv[(i + 1) % pv.size()].win;
                area += a.x * b.y - b.x * a.y;
            }
            const bool front = s.frontFace == FrontFace::ccw ? area >= 0 : area <= 0;
            if (culled(front, s.cullFace)) continue;
            const bool useBack = twoSide && !front;
            const glm::vec4 flat = useBack ? vertex(u.provoking).flatBack : vertex(u.provoking).flatFront;

            int polygonIndex = -1;
            if (u.wholePolygon) {
                Polygon pg;
                for (const PolyVertex& v : pv) {
                    pg.win.emplace_back(v.win.x, v.win.y);
                    pg.a.push_back(v.cv->a);
                }
                polygonIndex = int(pl.polygons.size());
                pl.polygons.push_back(std::move(pg));
            }
            // The clipped polygon is convex: a fan from its first vertex covers it exactly once.
            for (std::size_t k = 1; k + 1 < pv.size(); ++k) {
                const std::array<std::size_t, 3> idx = {0, k, k + 1};
                Prim& pr = prims.emplace_back();
                pr.batch = batchIndex;
                pr.back = useBack;
                pr.flatColor = flat;
                pr.polygon = polygonIndex;
                double yMin = 1e300, yMax = -1e300;
                for (std::size_t c = 0; c < 3; ++c) {
                    const PolyVertex& v = pv[idx[c]];
                    pr.win[c] = v.win;
                    pr.z[c] = v.z;
                    pr.invW[c] = v.invW;
                    pr.a[c] = v.cv->a;
                    pr.vertexId[c] = v.id;
                    pr.zErr = std::max(pr.zErr, v.cv->zErr);
                    yMin = std::min(yMin, v.win.y - v.cv->err);
                    yMax = std::max(yMax, v.win.y + v.cv->err);
                }
                // Clamped before the conversion: yMin/yMax carry the vertices' error bounds, which
                // can exceed int's range (raster::pixelBound).
                pr.yMin = raster::pixelBound(std::floor(yMin - 0.5) - 1, -1, s.height);
                pr.yMax = raster::pixelBound(std::ceil(yMax - 0.5) + 1, -1, s.height);
            }
        }
    };
    // Units are independent but for whole polygons, which append to pl.polygons: those batches,
    // and small ones, are assembled by this thread alone; the others in contiguous chunks, one
    // per thread, concatenated in order.
    const bool wholePolygons = std::any_of(units.begin(), units.end(), [](const Unit& u) { return u.wholePolygon; });
    pl.prims.reserve(pl.prims.size() + units.size());  // one triangle each unless clipped
    const std::size_t chunks = wholePolygons ? 1 : std::clamp<std::size_t>(units.size() / 1024, 1, std::size_t(pl.threads));
    if (chunks == 1) {
        assembleUnits(0, units.size(), pl.prims);
    } else {
        std::vector<std::vector<Prim>>& parts = primParts;
        parts.resize(chunks - 1);
        for (std::vector<Prim>& part : parts) part.clear();
        pl.team->run(units.size(), int(chunks), 1, [&](std::size_t c, std::size_t begin, std::size_t end) {
            if (c == 0) assembleUnits(begin, end, pl.prims);
            else assembleUnits(begin, end, parts[c - 1]);
        });
        for (const std::vector<Prim>& part : parts) pl.prims.insert(pl.prims.end(), part.begin(), part.end());
    }
    pl.nextEdgeId = markInternalEdges(pl.prims, firstPrim, pl.nextEdgeId, edges);
}

// --- Fragment colour -----------------------------------------------------------------------------

// The lecture's Gouraud for an n-gon: the scanline through the centre meets the polygon's edges;
// attributes are interpolated along each edge in y, then along the span in x. Not invariant under
// rotation of the polygon (GL allows any convex combination for n > 3: §3.5.1). A centre above or
// below the polygon (a pixel GL may cover near a vertex) takes the nearest scanline inside.
Attrs scanlineAttrs(const Polygon& pg, double cx, double cy) {
    double yLo = 1e300, yHi = -1e300;
    for (const glm::dvec2& p : pg.win) {
        yLo = std::min(yLo, p.y);
        yHi = std::max(yHi, p.y);
    }
    const double y = std::clamp(cy, yLo, yHi);
    double xl = 1e300, xr = -1e300;
    Attrs al{}, ar{};
    const std::size_t n = pg.win.size();
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec2 &a = pg.win[i], &b = pg.win[(i + 1) % n];
        if (a.y == b.y) {
            if (a.y != y) continue;
            // A horizontal edge on the scanline: both endpoints are span ends.
            for (int end = 0; end < 2; ++end) {
                const glm::dvec2& p = end == 0 ? a : b;
                const Attrs& pa = end == 0 ? pg.a[i] : pg.a[(i + 1) % n];
                if (p.x < xl) { xl = p.x; al = pa; }
                if (p.x > xr) { xr = p.x; ar = pa; }
            }
            continue;
        }
        if (y < std::min(a.y, b.y) || y > std::max(a.y, b.y)) continue;
        const double t = (y - a.y) / (b.y - a.y);
        const double x = a.x + t * (b.x - a.x);
        Attrs e{};
        for (std::size_t k = 0; k < kAttrs; ++k)
            e[k] = float(pg.a[i][k] + t * (pg.a[(i + 1) % n][k] - pg.a[i][k]));
        if (x < xl) { xl = x; al = e; }
        if (x > xr) { xr = x; ar = e; }
    }
    if (!(xr > xl)) return al;
    const double t = (cx - xl) / (xr - xl);
    Attrs out{};
    for (std::size_t k = 0; k < kAttrs; ++k) out[k] = float(al[k] + t * (ar[k] - al[k]));
    return out;
}

// Phong: the equation per pixel at the interpolated position with the renormalized normal. Kept
// out of line, so that the flat and Gouraud paths of shadeFragment stay small enough to inline.
[[gnu::noinline]] glm::vec4 phongFragment(const Pipeline& pl, const Prim& pr, const Attrs& a) {
    const SceneDesc& s = pl.scene;
    const Vec3<float> pos = load3(a, phong::position);
    Vec3<float> n = safeNormalize(load3(a, phong::normal));
    const BatchContext& bc = pl.batches[std::size_t(pr.batch)];
    const Material& material = pr.back ? bc.back : bc.front;
    if (pr.back) n = -n;
    // Without colour material the batch's material is the one lit: the specialized pipeline
    // neither interpolates the current colour nor copies the material per pixel.
    if (bc.prepared) {
        const PreparedMaterial<float>& pm = pr.back ? bc.preparedBack : bc.preparedFront;
        return toVec4(colorSum(pl.light(pos, n, material, &pm), pl.scene.framebuffer == FramebufferFormat::rgba8));
    }
    const Vec4<float> color = load4(a, phong::color);
    const Color current(color.x, color.y, color.z, color.w);
    const Material m = applyColorMaterial(material, s.colorMaterial, pr.back ? Face::back : Face::front, current);
    const LitColor<float> c = pl.light(pos, n, m);
    return toVec4(colorSum(c, pl.scene.framebuffer == FramebufferFormat::rgba8));
}

// The specialized pipeline's Phong pixel without colour material: the kernel for Mask inlined
// into it, one instantiation per mask, chosen once per scene (Pipeline::phongFn).
template <unsigned Mask> glm::vec4 phongFragmentSpecialized(const Pipeline& pl, const Prim& pr, const Attrs& a) {
    const Vec3<float> pos = load3(a, phong::position);
    Vec3<float> n = safeNormalize(load3(a, phong::normal));
    const BatchContext& bc = pl.batches[std::size_t(pr.batch)];
    if (pr.back) n = -n;
    const PreparedMaterial<float>& pm = pr.back ? bc.preparedBack : bc.preparedFront;
    return toVec4(colorSum(lightVertexSpecialized<float, Mask>(pl.prepared, pos, n, pm),
                           pl.scene.framebuffer == FramebufferFormat::rgba8));
}

template <unsigned... M>
constexpr std::array<PhongFragmentFn, sizeof...(M)> phongFragmentTable(std::integer_sequence<unsigned, M...>) {
    return {&phongFragmentSpecialized<M>...};
}

[[gnu::always_inline]] inline glm::vec4 shadeFragment(const Pipeline& pl, const Prim& pr, const raster::Fragment& f) {
    if (pl.shading == Shading::flat || pr.point) {
        if (!(pr.point && pl.shading == Shading::phong)) return pr.flatColor;
    }
    Attrs a{};
    if (pr.polygon >= 0) {
        a = scanlineAttrs(pl.polygons[std::size_t(pr.polygon)], f.x + 0.5, f.y + 0.5);
    } else {
        std::array<double, 3> mu = f.lambda;
        const bool perspective = pl.shading == Shading::phong ||
                                 pl.policy.colorInterpolation == Interpolation::perspective;
        if (perspective) {
            // λ_i/w_i normalized: barycentrics in clip space (§3.5.1, eq. 3.6).
            double sum = 0;
            for (std::size_t i = 0; i < 3; ++i) sum += (mu[i] *= pr.invW[i]);
            for (double& m : mu) m /= sum;
        }
        // The specialized pipeline skips the attributes that are zero (or unused) everywhere.
        for (std::size_t k = 0; k < pl.attrsUsed; ++k)
            a[k] = float(mu[0] * pr.a[0][k] + mu[1] * pr.a[1][k] + mu[2] * pr.a[2][k]);
    }
    if (pl.shading != Shading::phong) {
        LitColor<float> c;
        // No clamp here: the vertex colours were clamped (CLAMP_VERTEX_COLOR), and a float
        // framebuffer keeps what the plane equations give, even a value extrapolated past 1 at a
        // pixel just outside the triangle (an ambiguous pixel's other candidate); colorSum clamps
        // for a fixed-point framebuffer.
        c.primary = load4(a, pr.back ? gouraud::backPrimary : gouraud::frontPrimary);
        c.secondary = load4(a, pr.back ? gouraud::backSecondary : gouraud::frontSecondary);
        return toVec4(colorSum(c, pl.scene.framebuffer == FramebufferFormat::rgba8));
    }
    return pl.phongFn ? pl.phongFn(pl, pr, a) : phongFragment(pl, pr, a);
}

// --- Pixels --------------------------------------------------------------------------------------

struct Candidate {
    glm::vec4 color{0.0f};
    double zNear = 0;  // z − e, e rounded to float: the nearest its depth may be
};

// What a pixel rarely needs, kept beside its band's pixels: candidates beyond the first, and
// fragments uncertain at one shared edge waiting for the neighbour across it (once both have
// arrived the pair surely covers the pixel, no farther than the farther of the two).
struct PixelExtra {
    struct HalfPair {
        int edge = -1;
        double zFar = 0;
    };
    std::array<HalfPair, 4> halves{};
    std::uint8_t halfCount = 0;
    std::vector<Candidate> more;
};

// Trivially copyable and one cache line, so that a band's pixels reset by assignment and each
// fragment touches one line.
struct alignas(64) PixelState {
    glm::vec4 refColor{0.0f};
    double refDepth = 1.0;
    double certainMin = std::numeric_limits<double>::infinity();  // min z + e over certain fragments
    Candidate first;              // the first candidate, when hasFirst
    std::int32_t extra = -1;      // index of its PixelExtra in the band, or −1
    bool hasFirst : 1 = false;
    bool refSet : 1 = false;
    bool backgroundPossible : 1 = true;
    bool watertightHit : 1 = false;  // some fragment is covered by it or its neighbour (Fragment::watertight)
    bool nearOpenEdge : 1 = false;   // some fragment is uncertain at an edge no neighbour shares
    [[nodiscard]] bool mayShowBackground() const { return backgroundPossible && (nearOpenEdge || !watertightHit); }
};
static_assert(sizeof(PixelState) == 64);

// The pixel state of one band of rows and its extras; candidates of a pixel are `first` followed
// by its extra's `more`, in the order they were pushed.
class BandPixels {
public:
    void reset(std::size_t n) {
        pixels_.resize(n);
        std::fill(pixels_.begin(), pixels_.end(), PixelState{});
        extras_.clear();
    }
    [[nodiscard]] PixelState& operator[](std::size_t i) { return pixels_[i]; }
    [[nodiscard]] const PixelState& operator[](std::size_t i) const { return pixels_[i]; }
    [[nodiscard]] PixelExtra& extra(PixelState& px) {
        if (px.extra < 0) {
            px.extra = std::int32_t(extras_.size());
            extras_.emplace_back();
        }
        return extras_[std::size_t(px.extra)];
    }
    [[nodiscard]] std::size_t candidateCount(const PixelState& px) const {
        if (!px.hasFirst) return 0;
        return 1 + (px.extra >= 0 ? extras_[std::size_t(px.extra)].more.size() : 0);
    }
    [[nodiscard]] const Candidate& candidate(const PixelState& px, std::size_t i) const {
        return i == 0 ? px.first : extras_[std::size_t(px.extra)].more[i - 1];
    }
    void push(PixelState& px, const Candidate& c) {
        if (!px.hasFirst) {
            px.first = c;
            px.hasFirst = true;
            return;
        }
        extra(px).more.push_back(c);
    }
    template <class Pred> void eraseIf(PixelState& px, Pred pred) {
        const std::size_t total = candidateCount(px);
        std::vector<Candidate>* more = px.extra >= 0 ? &extras_[std::size_t(px.extra)].more : nullptr;
        std::size_t w = 0;
        for (std::size_t r = 0; r < total; ++r) {
            const Candidate c = candidate(px, r);
            if (pred(c)) continue;
            if (w == 0) px.first = c;
            else (*more)[w - 1] = c;  // compaction only moves left: index w − 1 exists
            ++w;
        }
        px.hasFirst = w > 0;
        if (more) more->resize(w > 0 ? w - 1 : 0);
    }

private:
    std::vector<PixelState> pixels_;
    std::vector<PixelExtra> extras_;
};

// A fragment's possible fates under GL_LESS with depth values known to ±e: it cannot be the final
// colour when a certain fragment drawn before it is surely no farther (z_f − e_f ≥ z_g + e_g), or
// one drawn after it is surely nearer (z_g + e_g < z_f − e_f); everything else stays a candidate.
// The reference's own result is the exact depth test over the fragments it covers.
void processFragment(const Pipeline& pl, const Prim& pr, const raster::Fragment& f, BandPixels& band, PixelState& px) {
    // Relative to z_0, so that a constant depth interpolates exactly (coplanar ties stay ties).
    const double z = pr.z[0] + f.lambda[1] * (pr.z[1] - pr.z[0]) + f.lambda[2] * (pr.z[2] - pr.z[0]);
    const double e = pr.zErr;
    const bool depthTest = pl.scene.depthTest;
    if (depthTest) {
        const bool refPasses = f.covered && z < px.refDepth;
        const bool candidate = z - e < px.certainMin && z - e < 1.0;
        if (!f.certain) {
            if (!f.watertight) px.nearOpenEdge = true;
            else if (z + e < 1.0) px.watertightHit = true;
        }
        // A completed pair across a shared edge acts as one certain fragment at the farther depth.
        double pairBound = std::numeric_limits<double>::infinity();
        if (f.sharedEdge >= 0 && pr.edgeId[std::size_t(f.sharedEdge)] >= 0) {
            const int id = pr.edgeId[std::size_t(f.sharedEdge)];
            PixelExtra& x = band.extra(px);
            bool paired = false;
            for (std::size_t h = 0; h < x.halfCount; ++h) {
                if (x.halves[h].edge != id) continue;
                pairBound = std::max(x.halves[h].zFar, z + e);
                paired = true;
                break;
            }
            if (!paired && x.halfCount < x.halves.size()) x.halves[x.halfCount++] = {id, z + e};
        }
        if (pairBound < px.certainMin) {
            band.eraseIf(px, [&](const Candidate& c) { return c.zNear > pairBound; });
            px.certainMin = pairBound;
        }
        if (!refPasses && !candidate) return;
        const glm::vec4 color = shadeFragment(pl, pr, f);
        if (refPasses) {
            px.refDepth = z;
            px.refColor = color;
            px.refSet = true;
        }
        if (!candidate) return;
        if (f.certain) {
            band.eraseIf(px, [&](const Candidate& c) { return c.zNear > z + e; });
            px.certainMin = std::min(px.certainMin, z + e);
            if (z + e < 1.0) px.backgroundPossible = false;
        }
        band.push(px, {color, z - double(float(e))});
        return;
    }
    if (!f.certain) {
        if (f.watertight) px.watertightHit = true;
        else px.nearOpenEdge = true;
    }
    const glm::vec4 color = shadeFragment(pl, pr, f);
    if (f.covered) {
        px.refColor = color;
        px.refSet = true;
    }
    if (f.certain) {
        band.eraseIf(px, [](const Candidate&) { return true; });
        px.backgroundPossible = false;
    }
    band.push(px, {color, z - double(float(e))});
}

// Always inlined: a vec4 returned from a call comes back in two registers and is reassembled through
// memory, a store-forwarding stall per pixel (the same holds for colorSum and shadeFragment).
[[gnu::always_inline]] inline glm::vec4 quantize(glm::vec4 c, FramebufferFormat fb) {
    if (fb == FramebufferFormat::float32) return c;
    // Float → unorm8 rounds to nearest (§2.1.5).
    for (int i = 0; i < 4; ++i) c[i] = std::nearbyint(std::clamp(c[i], 0.0f, 1.0f) * 255.0f) / 255.0f;
    return c;
}

// Working memory kept between render() calls on one thread (render.h). A 512² frame of a
// 64×64-segment sphere needs about 25 MB of it; handing that back to the system after every
// frame made the next one fault it all in again (on the 2-core build machine: a sixth of the
// frame's time, and one frame in three several times slower).
struct Scratch {
    std::vector<Prim> prims;
    std::vector<LitVertex> lit;
    VertexCache vertexCache;
    std::vector<std::vector<Prim>> primParts;  // primitive assembly: the chunks after the first
    EdgeTable edges;
    std::vector<std::vector<std::uint32_t>> bins;              // per band: the primitives that may touch it
    std::vector<std::vector<glm::vec4>> bandCandidates;        // per band: its ambiguous pixels' candidates
    std::vector<BandPixels> bandPixels;                        // per worker
};

}  // namespace

RefImage render(const SceneDesc& scene, const Policy& policy, RenderOptions options) {
    RefImage out;
    render(scene, policy, options, out);
    return out;
}

void render(const SceneDesc& scene, const Policy& policy, RenderOptions options, RefImage& into) {
    render(scene, expandScene(scene), policy, options, into);
}

void render(const SceneDesc& scene, const ExpandedScene& expanded, const Policy& policy, RenderOptions options,
            RefImage& out) {
    if (policy.subpixelBits < 1 || policy.subpixelBits > 16)
        throw std::invalid_argument("policy: subpixel bits must be in [1, 16]");
    // The calling thread's (a thread_local is not captured by the workers' lambdas: name it once).
    thread_local Scratch callerScratch;
    Scratch& scratch = callerScratch;
    scratch.prims.clear();
    Pipeline pl{scene, policy, expanded, Shading::smooth, {}, {}, scratch.prims, false, {}, {}, nullptr, kAttrs};
    pl.shading = scene.shadeModel == ShadeModel::flat ? Shading::flat
                 : scene.shadeModel == ShadeModel::phong && scene.lighting ? Shading::phong
                                                                           : Shading::smooth;
    if (!options.generalPipeline && scene.lighting) {
        pl.specialized = true;
        pl.effects = deriveEffects(scene);
        pl.prepared = prepareLighting<float>(pl.ex.lightsEye, pl.effects, scene.lightModel, policy);
        pl.lightFn = specializedLightFn<float>(kernelMask(pl.effects));
        if (pl.shading == Shading::phong && !pl.effects.has(Effect::colorMaterial)) {
            static constexpr auto table = phongFragmentTable(std::make_integer_sequence<unsigned, kernel::kMaskCount>{});
            pl.phongFn = table[kernelMask(pl.effects)];
        }
        if (pl.shading == Shading::phong) {
            // Position and normal; the current colour only feeds colour material.
            pl.attrsUsed = pl.effects.has(Effect::colorMaterial) ? phong::color + 4 : phong::color;
        } else if (!pl.effects.has(Effect::twoSide)) {
            // Only the front colours can be selected; the secondary is zero without separate specular.
            pl.attrsUsed = pl.effects.has(Effect::separateSpecular) ? gouraud::backPrimary : gouraud::frontSecondary;
        }
    }
    pl.threads = options.threads > 0 ? options.threads : int(std::max(1u, std::thread::hardware_concurrency()));
    Team team(pl.threads);
    pl.team = &team;
    for (std::size_t i = 0; i < pl.ex.batches.size(); ++i) {
        BatchContext& bc = pl.batches.emplace_back();
        bc.front = pl.ex.batches[i].front;
        bc.back = pl.ex.batches[i].back;
        if (pl.specialized && !pl.effects.has(Effect::colorMaterial)) {
            bc.prepared = true;
            bc.preparedFront = prepareMaterial(pl.prepared, bc.front);
            bc.preparedBack = prepareMaterial(pl.prepared, bc.back);
        }
        setupBatch(pl, pl.ex.batches[i], int(i), scratch.lit, scratch.vertexCache, scratch.primParts, scratch.edges);
    }

    const int W = scene.width, H = scene.height;
    const raster::Grid grid{policy.subpixelBits, policy.fillConvention, policy.planesThroughSnappedVertices};

    // The image is worked in bands of rows. Each band lists the primitives that may touch it, in
    // submission order, and is rasterized and resolved whole by one thread into a band-sized
    // pixel state, so the result does not depend on which thread took it or how many there are.
    constexpr int kBand = 16;
    const int bands = (H + kBand - 1) / kBand;
    std::vector<std::vector<std::uint32_t>>& bins = scratch.bins;
    bins.resize(std::size_t(std::max(bands, 0)));
    for (std::vector<std::uint32_t>& bin : bins) bin.clear();
    for (std::size_t i = 0; i < pl.prims.size(); ++i) {
        const Prim& pr = pl.prims[i];
        if (pr.yMax < 0 || pr.yMin >= H) continue;
        const int b0 = std::max(0, pr.yMin) / kBand, b1 = std::min(H - 1, pr.yMax) / kBand;
        for (int b = b0; b <= b1; ++b) bins[std::size_t(b)].push_back(std::uint32_t(i));
    }

    out.color.width = W;
    out.color.height = H;
    const std::size_t pixelCount = std::size_t(W) * std::size_t(H);
    out.color.pixels.resize(pixelCount);
    out.coverage.resize(pixelCount);
    out.candidateBegin.resize(pixelCount + 1);
    out.candidates.clear();
    const glm::vec4 background = quantize(glm::vec4(scene.background), scene.framebuffer);
    // Each band's candidates, with out.candidateBegin holding offsets within its band until the
    // bands are joined.
    std::vector<std::vector<glm::vec4>>& bandCandidates = scratch.bandCandidates;
    bandCandidates.resize(bins.size());
    for (std::vector<glm::vec4>& c : bandCandidates) c.clear();

    auto resolveBand = [&](int b, const BandPixels& pixels) {
        std::vector<glm::vec4>& cands = bandCandidates[std::size_t(b)];
        std::vector<glm::vec4> distinct;
        const std::size_t first = std::size_t(b) * kBand * std::size_t(W);
        const std::size_t count = std::size_t(std::min(H, (b + 1) * kBand) - b * kBand) * std::size_t(W);
        for (std::size_t j = 0; j < count; ++j) {
            const PixelState& px = pixels[j];
            const std::size_t i = first + j;
            const glm::vec4 own = px.refSet ? quantize(px.refColor, scene.framebuffer) : background;
            out.color.pixels[i] = own;
            out.candidateBegin[i] = std::uint32_t(cands.size());
            // The common cases first: nothing may cover it, or exactly one fragment must.
            if (pixels.candidateCount(px) == 0 && !px.refSet) {
                out.coverage[i] = Coverage::background;
                continue;
            }
            if (pixels.candidateCount(px) == 1 && !px.mayShowBackground() && px.refSet &&
                quantize(px.first.color, scene.framebuffer) == own) {
                out.coverage[i] = Coverage::interior;
                continue;
            }
            distinct.assign(1, own);
            auto add = [&](const glm::vec4& c) {
                if (std::find(distinct.begin(), distinct.end(), c) == distinct.end()) distinct.push_back(c);
            };
            for (std::size_t k = 0; k < pixels.candidateCount(px); ++k) add(quantize(pixels.candidate(px, k).color, scene.framebuffer));
            if (px.mayShowBackground()) add(background);
            if (distinct.size() > 1) {
                out.coverage[i] = Coverage::ambiguous;
                cands.insert(cands.end(), distinct.begin(), distinct.end());
            } else {
                out.coverage[i] = px.refSet ? Coverage::interior : Coverage::background;
            }
        }
    };

    const int threads = std::clamp(pl.threads, 1, std::max(1, bands));
    scratch.bandPixels.resize(std::size_t(threads));
    std::atomic<int> nextBand{0};
    auto work = [&](int t) {
        BandPixels& pixels = scratch.bandPixels[std::size_t(t)];
        for (int b = nextBand++; b < bands; b = nextBand++) {
            const raster::Window window{W, H, b * kBand, std::min(H, (b + 1) * kBand)};
            pixels.reset(std::size_t(kBand) * std::size_t(W));
            for (const std::uint32_t i : bins[std::size_t(b)]) {
                const Prim& pr = pl.prims[i];
                auto emit = [&](const raster::Fragment& f) {
                    processFragment(pl, pr, f, pixels, pixels[std::size_t(f.y - window.yBegin) * std::size_t(W) + std::size_t(f.x)]);
                };
                if (pr.point) raster::point(pr.win[0], window, emit);
                else raster::triangle(pr.win, grid, window, pr.internalEdge, emit);
            }
            resolveBand(b, pixels);
        }
    };
    // One worker per thread (chunk c is worker c); the bands themselves are taken from nextBand.
    pl.team->run(std::size_t(threads), threads, 1, [&](std::size_t c, std::size_t, std::size_t) { work(int(c)); });

    // Join the bands' candidates into one CSR array.
    std::size_t base = 0;
    for (int b = 0; b < bands; ++b) {
        const std::size_t first = std::size_t(b) * kBand * std::size_t(W);
        const std::size_t last = std::min(pixelCount, first + std::size_t(kBand) * std::size_t(W));
        for (std::size_t i = first; i < last; ++i) out.candidateBegin[i] += std::uint32_t(base);
        const std::vector<glm::vec4>& cands = bandCandidates[std::size_t(b)];
        out.candidates.insert(out.candidates.end(), cands.begin(), cands.end());
        base += cands.size();
    }
    out.candidateBegin[pixelCount] = std::uint32_t(out.candidates.size());
}

}  // namespace glint
