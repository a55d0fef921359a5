// The vertex stage: GL 2.1 §2.11 (the modelview and projection transforms, the perspective
// division and the viewport, §2.11.1), §2.11.3 (the normal transform, rescale and normalize:
// normalEye, lighting.h), §2.14.1–2.14.3 (lighting with colour material, lighting.h / effects.h)
// and §2.14.6 (the clamp of the lit colours).
//
// GL computes all of it in float; the reference computes window positions in double and bounds
// how far GL's may lie from them (VertexErrorModel), and lights in float as GL does.
//
// Not implemented: see vertex_stage.h.
#include "pipeline/vertex_stage.h"

#include "pipeline/back_products.h"
#include "pipeline/decisions.h"
#include "pipeline/sensitivity.h"

#include "runtime/probe_table.h"
#include "runtime/team.h"

#include "glint/reference/lighting.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <new>
#include <span>
#include <type_traits>

namespace glint::pipeline {
namespace {

// GL's window position and depth of a vertex may differ from the double evaluation here by the
// float rounding of its transform. With P·MV and v rounded to float, each clip coordinate is a
// dot product of four terms after a matrix product of four-term dot products: its error is below
// γ·Σ_j |m_ij v_j| with γ = 16·ε (8ε covers both products, doubled for evaluation orders and for
// the float rounding of the inputs). Dividing by w adds |ndc|·γ·S_w/|w| and ε·|ndc|; the viewport
// adds ε·(|x_w| + W). Exactness (bound 0) is granted only when a float evaluation in both orders,
// P·(MV·v) and (P·MV)·v, reproduces the double result exactly and the result is on the grid.
struct VertexErrors {
    double position = 0, depth = 0;
    double clip = 0;  // γ·Σ_j |m_ij v_j|, the largest over the four clip coordinates
};

// A matrix's rows of |m_ij| as plain arrays, for the error bounds' sums of |m_ij v_j| (as
// |m_ij|·|v_j|, which rounds to the same value: rounding is symmetric in sign): glm's m[c][r] and
// v[c] are a switch on the index each, which -O2 kept inside those loops (a sixth of the vertex's
// own instructions). The sums add the same terms in the same order.
template <int C, int R> std::array<std::array<double, C>, R> absRowsOf(const glm::mat<C, R, double, glm::defaultp>& m) {
    std::array<std::array<double, C>, R> rows{};
    for (int r = 0; r < R; ++r)
        for (int c = 0; c < C; ++c) rows[std::size_t(r)][std::size_t(c)] = std::abs(m[c][r]);
    return rows;
}

// A matrix's columns as plain arrays, for transformed().
using Columns = std::array<std::array<double, 4>, 4>;
Columns columnsOf(const glm::dmat4& m) {
    Columns out{};
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) out[std::size_t(c)][std::size_t(r)] = m[c][r];
    return out;
}

// m·v with glm's roundings ((m0·v0 + m1·v1) + (m2·v2 + m3·v3) per component, as its operator*
// adds the columns' products), on plain arrays: through glm's vec4 temporaries the two transforms
// of a vertex took 20 instructions more.
glm::dvec4 transformed(const Columns& m, const glm::dvec4& v) {
    std::array<double, 4> out;
    for (std::size_t r = 0; r < 4; ++r) out[r] = (m[0][r] * v.x + m[1][r] * v.y) + (m[2][r] * v.z + m[3][r] * v.w);
    return {out[0], out[1], out[2], out[3]};
}

// The bound for every vertex of one batch: the matrices it needs are the batch's.
class VertexErrorModel {
public:
    VertexErrorModel(const glm::dmat4& projection, const glm::dmat4& modelview, int width, int height, int subpixelBits)
        : mvp_(projection * modelview), mvpRows_(absRowsOf(mvp_)), pf_(projection), mvf_(modelview), pmvf_(pf_ * mvf_), width_(width),
          height_(height), scale_(std::ldexp(1.0, subpixelBits)), snapError_(raster::snapError(subpixelBits)) {}

    [[nodiscard]] VertexErrors operator()(const glm::dvec3& p, const glm::dvec4& clip) const {
        const std::array<double, 4> v{std::abs(p.x), std::abs(p.y), std::abs(p.z), 1.0};
        std::array<double, 4> sum{};
        for (std::size_t r = 0; r < 4; ++r)
            for (std::size_t c = 0; c < 4; ++c) sum[r] += mvpRows_[r][c] * v[c];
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
        e.clip = gamma * std::max({sum[0], sum[1], sum[2], sum[3]});
        const double errX = axis(0, width_), errY = axis(1, height_);
        // Depth: the transform bound, float interpolation across the primitive (4ε) and a 24-bit
        // depth buffer's rounding (2^−25, doubled for a comparison between two rounded values).
        e.depth = axis(2, 1.0) + 4 * kFloatEps + 0x1p-24;

        // The exactness test. The float transforms only for a position that float holds and a
        // window position on the grid: a tessellated surface's vertices are neither, and the two
        // matrix products were a tenth of the vertex's own work.
        const glm::vec4 vf(glm::vec3(p), 1.0f);
        const glm::dvec2 winD((ndc.x + 1) * width_ / 2, (ndc.y + 1) * height_ / 2);
        auto winOf = [&](const glm::vec4& c) {
            return glm::dvec2((c.x / c.w + 1.0f) * float(width_) / 2.0f, (c.y / c.w + 1.0f) * float(height_) / 2.0f);
        };
        auto onGrid = [&] {
            return std::floor(winD.x * scale_) == winD.x * scale_ && std::floor(winD.y * scale_) == winD.y * scale_;
        };
        const bool exact =
            glm::dvec3(vf) == p && onGrid() && winOf(pf_ * (mvf_ * vf)) == winD && winOf(pmvf_ * vf) == winD;
        e.position = exact ? 0.0 : snapError_ + std::hypot(errX, errY);
        return e;
    }

private:
    glm::dmat4 mvp_;
    std::array<std::array<double, 4>, 4> mvpRows_;  // absRowsOf(mvp_)
    glm::mat4 pf_, mvf_, pmvf_;  // float P, MV and P·MV, as GL may compose them
    int width_, height_;
    double scale_, snapError_;
};

// What the vertex stage of one batch computes once.
struct BatchVertexSetup {
    Mat3<float> normalMatrix;
    float rescale;
    NormalOptions normals;
    bool clampSum;  // a fixed-point framebuffer clamps the colour sum
    Columns modelviewColumns, projectionColumns;  // of the vertex transforms (transformed())
    VertexErrorModel errors;
    // Gouraud lighting: the bounds of the lighting decisions (decisions.h) need the modelview and
    // the normal transform in double.
    bool decisions;
    glm::dmat4 modelview;
    Mat3<double> normalMatrixD;
    double rescaleD;
    std::array<std::array<double, 4>, 4> modelviewRows;  // absRowsOf(modelview)
    std::array<std::array<double, 3>, 3> normalRowsD;    // absRowsOf(normalMatrixD)
    // Policy::backLightProducts = mesa22_3: the back terms Mesa forms from the front (back_products.h).
    std::array<bool, 3> backFromFront{};
    std::vector<DecisionLight> decisionLights{};  // decisionLight() of each light, where `decisions`
};

// The inputs of the decision bounds at one vertex. The eye position's bound is the componentwise
// bound of a float matrix-vector product, γ·Σ_j |m_ij v_j| with γ = 16ε (as VertexErrorModel's).
// The normal's is not componentwise: n_eye = M⁻ᵀn needs a float inverse of the modelview, whose
// error is relative to the matrix, and GL_NORMALIZE's rsqrt is relative to ‖n‖: each component is
// taken to within 16ε·‖n_eye‖ plus the product's own γ·Σ_j |N_ij n_j|. A normal turned by 2^-24 rad
// is then within its bound, and a vertex whose n·VP is 0 exactly (hard/grazing_light_plane) may be
// lit or not.
// `eyeDivided`: the eye position divided by its w.
DecisionInputs decisionInputs(const BatchVertexSetup& setup, const Vertex& input, const glm::dvec4& eye,
                              const Vec3<double>& eyeDivided) {
    constexpr double gamma = 16 * kFloatEps;
    DecisionInputs in;
    in.eye = eyeDivided;
    const std::array<double, 4> v{std::abs(input.position.x), std::abs(input.position.y), std::abs(input.position.z), 1.0};
    std::array<double, 3> eyeError{};
    for (std::size_t r = 0; r < 3; ++r) {
        double sum = 0;
        for (std::size_t c = 0; c < 4; ++c) sum += setup.modelviewRows[r][c] * v[c];
        eyeError[r] = gamma * sum / std::abs(eye.w);
    }
    in.eyeError = Vec3<double>(eyeError[0], eyeError[1], eyeError[2]);
    Vec3<double> n = setup.normalMatrixD * Vec3<double>(input.normal);
    const std::array<double, 3> normal{std::abs(input.normal.x), std::abs(input.normal.y), std::abs(input.normal.z)};
    double product = 0;
    for (std::size_t r = 0; r < 3; ++r) {
        double sum = 0;
        for (std::size_t c = 0; c < 3; ++c) sum += setup.normalRowsD[r][c] * normal[c];
        product = std::max(product, gamma * sum);
    }
    double scale = 1;
    if (setup.normals.rescale) scale = setup.rescaleD;
    n *= scale;
    if (setup.normals.normalize) {
        const double len = glm::length(n);
        if (len > 0) {
            n /= len;
            scale /= len;
        }
    }
    in.normal = n;
    in.normalError = 16 * kFloatEps * glm::length(n) + product * scale;
    return in;
}

// Room for the Material colour material makes, left unconstructed where it makes none (two
// Materials default-initialized at every vertex cost as much as the copies they replaced).
union MaterialRoom {
    MaterialRoom() {}
    Material material;
};
static_assert(std::is_trivially_destructible_v<Material>);

// The face's material after colour material: `m` itself where colour material is off, else the
// result, made in `room`.
const Material& faceMaterial(const Material& m, const ColorMaterial& cm, Face face, const Color& color, MaterialRoom& room) {
    if (!cm.enabled) return m;
    return *::new (&room.material) Material(applyColorMaterial(m, cm, face, color));
}

// Into `out`, which it overwrites whole (in place: a ShadedVertex is over 200 bytes). `terms`: the
// front and back materials' sensitivityTerms() where colour material leaves them as they are, or
// null.
void shadeVertex(const Pipeline& pipeline, const BatchMaterials& materials, const BatchVertexSetup& setup,
                 const Vertex& input, const std::array<SensitivityTerms, 2>* terms, ShadedVertex& out) {
    const SceneDesc& s = pipeline.scene;
    ::new (&out) ShadedVertex{};  // in place: assigning a ShadedVertex{} built it aside and copied it
    const glm::dvec4 eye = transformed(setup.modelviewColumns, glm::dvec4(input.position, 1.0));
    out.vertex.clip = transformed(setup.projectionColumns, eye);
    const VertexErrors e = setup.errors(input.position, out.vertex.clip);
    out.vertex.err = e.position;
    out.vertex.zErr = e.depth;
    out.vertex.clipErr = e.clip;
    const Vec3<double> eyeDivided = Vec3<double>(eye) / eye.w;
    const Vec3<float> vEye(eyeDivided);
    const Vec3<float> n = normalEye<float>(setup.normalMatrix, setup.rescale, vec3Of<float>(input.normal), setup.normals);
    const Vec4<float> color = vec4Of<float>(input.color);
    Attrs& a = out.vertex.a;
    // The texture coordinate as GL stores it (float); zero for an untextured batch.
    a[texcoord::s] = float(input.texcoord.x);
    a[texcoord::t] = float(input.texcoord.y);
    if (pipeline.shading == Shading::phong) {
        for (int i = 0; i < 3; ++i) {
            a[phong::position + std::size_t(i)] = vEye[i];
            a[phong::normal + std::size_t(i)] = n[i];
        }
        store(a, phong::color, color);
        return;  // flat colours are unused under Phong shading
    }
    LitColor<float> front, back;
    // The faces' materials after colour material, where they are read (lighting on; the back
    // with two-sided lighting).
    MaterialRoom fmStorage, bmStorage;
    const Material& fm =
        s.lighting ? faceMaterial(materials.front, s.colorMaterial, Face::front, input.color, fmStorage) : materials.front;
    const Material& bm = s.lighting && s.lightModel.twoSide
                             ? faceMaterial(materials.back, s.colorMaterial, Face::back, input.color, bmStorage)
                             : materials.back;
    if (s.lighting) {
        front = pipeline.light(vEye, n, fm, materials.prepared ? &materials.preparedFront : nullptr);
        if (s.lightModel.twoSide) {
            const std::array<bool, 3>& fromFront = setup.backFromFront;
            if (fromFront[0] || fromFront[1] || fromFront[2]) back = lightBackMesa(pipeline, vEye, -n, bm, fm, fromFront);
            else back = pipeline.light(vEye, -n, bm, materials.prepared ? &materials.preparedBack : nullptr);
        } else {
            back = front;
        }
        // The lit colours' sensitivity for the per-pixel τ (sensitivity.h): the larger face's.
        const std::span<const Light> lights(pipeline.expanded.lightsEye);
        const Vec3<double> eyeD(vEye), nD(n);
        auto sense = [&](const Material& m, Face face, const Vec3<double>& normal) {
            const LightingSensitivity k =
                terms ? lightingSensitivity(lights, s.lightModel, pipeline.policy, (*terms)[face == Face::back], eyeD, normal)
                      : lightingSensitivity(lights, s.lightModel, pipeline.policy, m, eyeD, normal);
            out.vertex.sensitivity.rounding = std::max(out.vertex.sensitivity.rounding, float(k.rounding));
            out.vertex.sensitivity.pow = std::max(out.vertex.sensitivity.pow, float(k.pow));
        };
        sense(fm, Face::front, nD);
        if (s.lightModel.twoSide) sense(bm, Face::back, -nD);
    } else {
        front.primary = clampColor(color);
        back = front;
    }
    if (setup.decisions) {
        // A vertex whose decisions can flip: counted in the reference frame, lit with its
        // interval's end in the low and high frames (decisions.h).
        const DecisionInputs in = decisionInputs(setup, input, eye, eyeDivided);
        const std::span<const Light> lights(pipeline.expanded.lightsEye);
        DecisionInputs backIn;
        if (s.lightModel.twoSide) {
            backIn = in;
            backIn.normal = -in.normal;
        }
        const bool frontFlips = decisionsCanFlip(setup.decisionLights, fm, in);
        const bool backFlips = s.lightModel.twoSide && decisionsCanFlip(setup.decisionLights, bm, backIn);
        if (frontFlips || backFlips) {
            // A face whose decisions cannot flip keeps its own colour at both ends.
            auto intervalOf = [&](bool faceFlips, const Material& m, const DecisionInputs& at, const LitColor<float>& own) {
                LitInterval interval;
                if (faceFlips && decisionInterval(lights, s.lightModel, pipeline.policy, m, at, interval)) return interval;
                const LitColor<double> c{Vec4<double>(own.primary), Vec4<double>(own.secondary)};
                return LitInterval{c, c};
            };
            const LitInterval fi = intervalOf(frontFlips, fm, in, front);
            const LitInterval bi = s.lightModel.twoSide ? intervalOf(backFlips, bm, backIn, back) : fi;
            pipeline.flippableVertices.fetch_add(1, std::memory_order_relaxed);
            out.flips = true;
            // The interval's end, widened to hold the reference's own (float) colour.
            const bool low = pipeline.decisionFrame == DecisionFrame::low;
            auto end = [&](LitColor<float>& c, const LitInterval& i) {
                const LitColor<double>& bound = low ? i.low : i.high;
                const Vec4<float> p(bound.primary), q(bound.secondary);
                c.primary = low ? glm::min(c.primary, p) : glm::max(c.primary, p);
                c.secondary = low ? glm::min(c.secondary, q) : glm::max(c.secondary, q);
            };
            if (pipeline.decisionFrame != DecisionFrame::reference) {
                end(front, fi);
                end(back, bi);
            }
        }
    }
    store(a, gouraud::frontPrimary, front.primary);
    store(a, gouraud::frontSecondary, front.secondary);
    store(a, gouraud::backPrimary, back.primary);
    store(a, gouraud::backSecondary, back.secondary);
    out.flatFront = toVec4(colorSum(front, setup.clampSum));
    out.flatBack = toVec4(colorSum(back, setup.clampSum));
}

// A 128-bit product folded to 64 bits: vertexHash's and positionHash's step.
[[gnu::always_inline]] inline std::uint64_t foldProduct(std::uint64_t a, std::uint64_t b) {
    __extension__ using Wide = unsigned __int128;
    const Wide m = Wide(a) * Wide(b);
    return std::uint64_t(m) ^ std::uint64_t(m >> 64);
}

// The dedup's hash of a vertex's twelve words and its material state: the words in pairs, each
// pair's 128-bit product (after a xor with constants, so that no pair is zero) folded to 64 bits,
// and the pairs' folds xored. The six products do not wait on one another as a chain of twelve
// multiply steps did (a twentieth of the frame at 131 k triangles). A plain sum of word products
// would not do: a sign flip adds 2^63 whatever the constant, so a vertex mirrored in two words
// (x and n_x) would collide with its mirror. Which slots the vertices take changes nothing else
// (probe_table.h).
[[gnu::always_inline]] inline std::uint64_t vertexHash(const Vertex& v, std::uint32_t material) {
    static_assert(sizeof(Vertex) == 12 * sizeof(double), "Vertex is twelve doubles, no padding");
    static constexpr std::array<std::uint64_t, 12> kSalt = {
        0x9e3779b97f4a7c15u, 0xc2b2ae3d27d4eb4fu, 0x165667b19e3779f9u, 0xd6e8feb86659fd93u,
        0xff51afd7ed558ccdu, 0xc4ceb9fe1a85ec53u, 0x94d049bb133111ebu, 0xbf58476d1ce4e5b9u,
        0x2545f4914f6cdd1du, 0x9fb21c651e98df25u, 0xa0761d6478bd642fu, 0xe7037ed1a0b428dbu};
    const auto* bytes = reinterpret_cast<const unsigned char*>(&v);
    auto pair = [&](std::size_t k) {
        std::uint64_t a, b;
        std::memcpy(&a, bytes + 8 * k, 8);
        std::memcpy(&b, bytes + 8 * k + 8, 8);
        return foldProduct(a ^ kSalt[k], b ^ kSalt[k + 1]);
    };
    // Written out: -O2 keeps a loop over the pairs as a loop, at twice the instructions.
    const std::uint64_t h = pair(0) ^ pair(2) ^ pair(4) ^ pair(6) ^ pair(8) ^ pair(10) ^ material;
    return foldProduct(h ^ 0x8ebc6af09c88c6e3u, 0x589965cc75374cc3u);
}

// The position grouping's hash of a position's three words, as vertexHash's: a chain of multiply
// steps (the former hash), whose low bits pick the slot, mixed the words of a sphere's positions poorly (a third more slots shared
// a start than at random, and a lookup of an absent position probed half as long again).
[[gnu::always_inline]] inline std::uint64_t positionHash(const std::array<double, 3>& p) {
    const std::uint64_t x = std::bit_cast<std::uint64_t>(p[0]), y = std::bit_cast<std::uint64_t>(p[1]),
                        z = std::bit_cast<std::uint64_t>(p[2]);
    const std::uint64_t h = foldProduct(x ^ 0x9e3779b97f4a7c15u, y ^ 0xc2b2ae3d27d4eb4fu) ^
                            foldProduct(z ^ 0x165667b19e3779f9u, 0xd6e8feb86659fd93u);
    return foldProduct(h ^ 0x8ebc6af09c88c6e3u, 0x589965cc75374cc3u);
}

// Groups items [begin, end) by value into `table` (reset): rank[i] is the number of i's value
// among them, values numbered in the order of their first items, which `firsts` lists. `Keys`
// gives an item's hash (hash(i), written to hashes[i] where taken, for every first) and whether two
// are equal (equal(i, j)); with Keys::kRecent, also a word of the item (word(i)) by which the last
// item of each of 64 classes of words is kept, and an item equal to the last of its class takes
// its number without a hash or the table (Keys::kRecent says why that pays). `keys` is taken by
// value and the arrays as pointers, so that the loop keeps them in registers (through lambdas'
// captured references it reloaded them at every item: a tenth of the grouping).
template <class Keys>
void groupRange(runtime::ProbeTable<runtime::GroupSlot>& table, const Keys keys, std::size_t begin, std::size_t end,
                std::uint64_t* hashes, std::uint32_t* rank, std::vector<std::uint32_t>& firsts) {
    firsts.clear();
    table.reset(2 * (end - begin));
    std::array<std::size_t, 64> last;
    last.fill(end);  // none yet: not below the item
    for (std::size_t i = begin; i < end; ++i) {
        if constexpr (Keys::kRecent) {
            const std::uint64_t word = keys.word(i);
            std::size_t& lastOfClass = last[std::size_t((word * 0x9e3779b97f4a7c15u) >> 58)];
            const std::size_t j = lastOfClass;
            lastOfClass = i;
            if (j < i && keys.word(j) == word && keys.equal(i, j)) {
                rank[i] = rank[j];
                continue;
            }
        }
        const std::uint64_t hash = keys.hash(i);
        hashes[i] = hash;
        const std::uint16_t tag = std::uint16_t(hash >> 48);
        const auto found = table.find(
            hash, [&](const runtime::GroupSlot& slot) { return slot.tag == tag && keys.equal(i, std::size_t(slot.index)); });
        if (found.fresh) {
            found.slot->index = std::int32_t(i);
            found.slot->tag = tag;
            rank[i] = std::uint32_t(firsts.size());
            firsts.push_back(std::uint32_t(i));
        } else {
            rank[i] = rank[std::size_t(found.slot->index)];
        }
    }
}

// Groups items 0 … n − 1 by value (`keys`, as groupRange's), on up to `threads` threads
// (vertices.chunks, .hashes and the candidates' arrays are working space): rank[i] is the number
// of i's value, values numbered in the order of their first items, and firsts lists each value's
// first item in that order, as one thread going through the items in order would find them.
//
// Each chunk groups its own items. A value's first item overall is the first of its chunk, and
// the chunks and their firsts are in item order: the chunks' firsts in chunk order (the
// candidates) hold the values' first items in order, each after the candidates of the same value
// in earlier chunks. So a candidate is new (the first of its value) exactly when no earlier
// chunk's table holds its value, which the threads find out by reading those tables, each for a
// share of the candidates; the new ones are then numbered in candidate order (each share from
// where the new ones of the shares before it end), and the chunks renumber their items. Chunk 0's
// candidates are all new and keep their numbers, so that only the later chunks' items are
// renumbered.
template <class Keys>
void groupInOrder(runtime::Team& team, int threads, std::size_t n, DistinctVertices& work, const Keys& keys,
                  std::vector<std::uint32_t>& rank, std::vector<std::uint32_t>& firsts) {
    rank.resize(n);
    work.hashes.resize(n);
    constexpr std::size_t kMinChunk = 8192;
    const std::size_t chunks = std::clamp<std::size_t>(n / kMinChunk, 1, std::size_t(std::clamp(threads, 1, team.size())));
    if (work.chunks.size() < chunks) work.chunks.resize(chunks);
    team.run(n, int(chunks), kMinChunk, [&](std::size_t c, std::size_t begin, std::size_t end) {
        DistinctVertices::Chunk& chunk = work.chunks[c];
        chunk.begin = begin;
        chunk.end = end;
        groupRange(chunk.table, keys, begin, end, work.hashes.data(), rank.data(), chunk.firsts);
    });
    if (chunks == 1) {
        firsts.swap(work.chunks[0].firsts);
        return;
    }
    const std::vector<DistinctVertices::Chunk>& parts = work.chunks;
    // Chunk c's k-th first is candidate base[c] + k.
    std::vector<std::size_t>& base = work.candidateBase;
    base.assign(chunks + 1, 0);
    for (std::size_t c = 0; c < chunks; ++c) base[c + 1] = base[c] + parts[c].firsts.size();
    const std::size_t lead = base[1], later = base[chunks] - lead;
    // Calls f(c, k) for the later candidates [lead + from, lead + to), in order.
    auto eachLater = [&](std::size_t from, std::size_t to, auto&& f) {
        std::size_t c = 1;
        for (std::size_t x = lead + from; x < lead + to; ++x) {
            while (x >= base[c + 1]) ++c;
            f(c, x - base[c]);
        }
    };
    constexpr std::uint32_t kNew = ~std::uint32_t(0);
    constexpr std::size_t kMinShare = 4096, kAhead = 8;
    const std::vector<std::uint64_t>& hashes = work.hashes;
    // Per later candidate: kNew, or the earlier chunk's candidate of its value (a new one).
    work.origin.resize(later);
    work.news.assign(std::size_t(team.size()), 0);  // per share: its new candidates
    team.run(later, threads, kMinShare, [&](std::size_t share, std::size_t from, std::size_t to) {
        std::size_t news = 0;
        const runtime::ProbeTable<runtime::GroupSlot>& firstTable = parts[0].table;
        eachLater(from, to, [&](std::size_t c, std::size_t k) {
            // The first table's slot a few candidates on (most candidates end their probe there).
            if (k + kAhead < parts[c].firsts.size()) firstTable.prefetch(hashes[parts[c].firsts[k + kAhead]]);
            const std::size_t i = parts[c].firsts[k];
            const std::uint16_t tag = std::uint16_t(hashes[i] >> 48);
            std::uint32_t origin = kNew;
            for (std::size_t j = 0; j < c && origin == kNew; ++j) {
                const runtime::GroupSlot* slot = parts[j].table.lookup(hashes[i], [&](const runtime::GroupSlot& s) {
                    return s.tag == tag && keys.equal(i, std::size_t(s.index));
                });
                // rank[] of chunk j's items is still their number within chunk j.
                if (slot) origin = std::uint32_t(base[j] + rank[std::size_t(slot->index)]);
            }
            work.origin[base[c] + k - lead] = origin;
            news += origin == kNew;
        });
        work.news[share] = news;
    });
    std::size_t values = lead;
    for (std::size_t& news : work.news) values += std::exchange(news, values);  // now each share's first number
    // Per candidate of a later chunk: its value's number, once numbered (a new one's, or where it
    // repeats chunk 0's, that one's, which is its candidate index).
    work.number.resize(base[chunks]);
    firsts.resize(values);
    std::copy(parts[0].firsts.begin(), parts[0].firsts.end(), firsts.begin());
    team.run(later, threads, kMinShare, [&](std::size_t share, std::size_t from, std::size_t to) {
        std::uint32_t next = std::uint32_t(work.news[share]);
        eachLater(from, to, [&](std::size_t c, std::size_t k) {
            const std::size_t x = base[c] + k;
            if (work.origin[x - lead] != kNew) return;
            work.number[x] = next;
            firsts[next++] = parts[c].firsts[k];
        });
    });
    const std::size_t renumbered = n - parts[1].begin;
    team.run(renumbered, threads, kMinChunk, [&](std::size_t, std::size_t from, std::size_t to) {
        std::size_t c = 1;
        for (std::size_t i = parts[1].begin + from; i < parts[1].begin + to; ++i) {
            while (i >= parts[c].end) ++c;
            const std::size_t x = base[c] + rank[i];
            const std::uint32_t origin = work.origin[x - lead];
            rank[i] = origin == kNew ? work.number[x] : origin < lead ? origin : work.number[origin];
        }
    });
}

// The input vertices as groupRange's keys. Two are the same when their material states are
// (`materials`: each vertex's, DrawBatch::materialOf, or null for one material throughout) and
// their twelve words are, bit for bit.
struct VertexKeys {
    const Vertex* vertices;
    const std::uint32_t* materials;

    [[nodiscard]] std::uint64_t hash(std::size_t i) const { return vertexHash(vertices[i], materials ? materials[i] : 0); }
    [[nodiscard]] bool equal(std::size_t i, std::size_t j) const {
        if (materials && materials[i] != materials[j]) return false;
        __extension__ using Lanes = std::uint64_t __attribute__((vector_size(16)));
        const auto* x = reinterpret_cast<const unsigned char*>(&vertices[i]);
        const auto* y = reinterpret_cast<const unsigned char*>(&vertices[j]);
        Lanes differ{0, 0};
#pragma GCC unroll 6
        for (std::size_t k = 0; k < sizeof(Vertex); k += sizeof(Lanes)) {
            Lanes a, b;
            std::memcpy(&a, x + k, sizeof a);
            std::memcpy(&b, y + k, sizeof b);
            differ |= a ^ b;
        }
        return (differ[0] | differ[1]) == 0;
    }
    // A triangle list repeats a mesh's vertices close together: of a lat-long quad's six items
    // (a b c, a c d) the fourth and fifth repeat the first and third, and the next quad's first
    // and last its neighbour's second and third; so four in six are copies of the last vertex of
    // the same x, found without a hash or the table (hashing and probing every input vertex was
    // 8 % of the frame's instructions at 524 k triangles). A vertex of the same x and another
    // normal (a flat-shaded mesh) goes on to the table.
    static constexpr bool kRecent = true;
    [[nodiscard]] std::uint64_t word(std::size_t i) const {
        std::uint64_t x;
        std::memcpy(&x, &vertices[i].position.x, sizeof x);
        return x;
    }
};

// The distinct vertices' positions as groupRange's keys, with −0 as +0 (`distinct`: each one's
// input vertex).
struct PositionKeys {
    const Vertex* vertices;
    const std::uint32_t* distinct;

    [[nodiscard]] std::array<double, 3> position(std::size_t d) const {
        const glm::dvec3& p = vertices[distinct[d]].position;
        return {p.x + 0.0, p.y + 0.0, p.z + 0.0};  // + 0.0: −0 becomes +0
    }
    [[nodiscard]] std::uint64_t hash(std::size_t d) const { return positionHash(position(d)); }
    [[nodiscard]] bool equal(std::size_t d, std::size_t e) const { return position(d) == position(e); }
    static constexpr bool kRecent = false;
};

// `materialOf`: each vertex's material state (DrawBatch::materialOf), or empty: vertices lit with
// different materials are distinct even where their attributes agree.
void findDistinctVertices(const std::vector<Vertex>& vertices, const std::vector<std::uint32_t>& materialOf,
                          runtime::Team& team, int threads, DistinctVertices& found) {
    const std::uint32_t* const materials = materialOf.empty() ? nullptr : materialOf.data();
    groupInOrder(team, threads, vertices.size(), found, VertexKeys{vertices.data(), materials}, found.distinctOf,
                 found.distinct);
    // Position ids over the distinct vertices: the first distinct vertex of the same position.
    const std::size_t distinct = found.distinct.size();
    groupInOrder(team, threads, distinct, found, PositionKeys{vertices.data(), found.distinct.data()},
                 found.positionRank, found.positionFirsts);
    found.positionId.resize(distinct);
    team.run(distinct, threads, 8192, [&](std::size_t, std::size_t begin, std::size_t end) {
        for (std::size_t d = begin; d < end; ++d) found.positionId[d] = found.positionFirsts[found.positionRank[d]];
    });
}

// Policy::windowArithmetic = swiftshaderFloat: the window position SwiftShader snaps, from the
// float P·MV (Mesa's MVP state, multiplied in float), the vertex program's ((x·c0 + y·c1) + z·c2)
// + c3 and the vertex routine's X0xF + (x·(1/w))·WxF in 1/16 px, X0xF = 16·W/2 − 8 (the half-pixel
// offset): returned as 16·x = that + 8, exact in double, so that the raster's round-to-even snap of
// 16·x is SwiftShader's RoundInt. The error bound stays the double evaluation's.
raster::WindowVertex swiftshaderWindow(const glm::mat4& mvpf, const glm::dvec3& position, int width, int height,
                                       double err) {
    const glm::vec3 p(position);
    glm::vec4 c = p.x * mvpf[0];
    c = p.y * mvpf[1] + c;
    c = p.z * mvpf[2] + c;
    c = mvpf[3] + c;
    const float rhw = 1.0f / c.w;
    const float wxF = float(width) / 2 * 16, hyF = float(height) / 2 * 16;
    const float fx = (wxF - 8.0f) + c.x * rhw * wxF;
    const float fy = (hyF - 8.0f) + c.y * rhw * hyF;
    return {(double(fx) + 8) / 16, (double(fy) + 8) / 16, err};
}

// What every vertex of one batch is shaded with (shadeVertices, shadeInputs).
struct BatchShading {
    BatchVertexSetup setup;
    Viewport viewport;
    bool floatWindows;  // Policy::windowArithmetic = swiftshaderFloat
    glm::mat4 mvpf;     // its float P·MV
    // Gouraud lighting without colour material: the faces' sensitivityTerms(), of the batch's
    // materials and then of each of their states (BatchMaterials::states); empty otherwise.
    std::vector<std::array<SensitivityTerms, 2>> terms;

    BatchShading(const Pipeline& pipeline, const DrawBatch& batch, const BatchMaterials& materials,
                 std::array<bool, 3> backFromFront)
        : setup(setupOf(pipeline, batch, backFromFront)), viewport{pipeline.scene.width, pipeline.scene.height},
          floatWindows(pipeline.policy.windowArithmetic == WindowArithmetic::swiftshaderFloat),
          mvpf(glm::mat4(pipeline.expanded.projection) * glm::mat4(batch.modelview)) {
        const SceneDesc& s = pipeline.scene;
        if (!s.lighting || s.colorMaterial.enabled || pipeline.shading == Shading::phong) return;
        const std::span<const Light> lights(pipeline.expanded.lightsEye);
        auto add = [&](const BatchMaterials& m) {
            terms.push_back({sensitivityTerms(lights, s.lightModel, m.front), sensitivityTerms(lights, s.lightModel, m.back)});
        };
        add(materials);
        for (const BatchMaterials& state : materials.states) add(state);
    }

    static BatchVertexSetup setupOf(const Pipeline& pipeline, const DrawBatch& batch, std::array<bool, 3> backFromFront) {
        const SceneDesc& s = pipeline.scene;
        BatchVertexSetup setup{normalMatrix<float>(batch.modelview), rescaleFactor<float>(batch.modelview),
                // Policy::normalization is the fixed-function program's; the Phong program normalizes in GLSL.
                NormalOptions{s.rescaleNormal, s.normalize,
                              pipeline.shading == Shading::phong ? VectorNormalization::safe : pipeline.policy.normalization},
                s.framebuffer == FramebufferFormat::rgba8, columnsOf(batch.modelview), columnsOf(pipeline.expanded.projection),
                VertexErrorModel(pipeline.expanded.projection, batch.modelview, s.width, s.height, pipeline.policy.subpixelBits),
                s.lighting && pipeline.shading != Shading::phong, batch.modelview, normalMatrix<double>(batch.modelview),
                rescaleFactor<double>(batch.modelview), absRowsOf(batch.modelview), absRowsOf(normalMatrix<double>(batch.modelview)),
                backFromFront};
        if (setup.decisions)
            for (const Light& l : pipeline.expanded.lightsEye) setup.decisionLights.push_back(decisionLight(l, pipeline.policy));
        return setup;
    }

    // Input vertex i of the batch into `shaded`, with its window position, depth and 1/w (its id
    // left unset).
    void operator()(const Pipeline& pipeline, const DrawBatch& batch, const BatchMaterials& materials, std::size_t i,
                    ShadedVertex& shaded) const {
        const SceneDesc& s = pipeline.scene;
        // A material change between vertices: this vertex's state (materialOf).
        const BatchMaterials& m = batch.materialOf.empty() ? materials : materials.states[batch.materialOf[i]];
        const std::array<SensitivityTerms, 2>* t =
            terms.empty() ? nullptr : &terms[batch.materialOf.empty() ? 0 : 1 + std::size_t(batch.materialOf[i])];
        shadeVertex(pipeline, m, setup, batch.vertices[i], t, shaded);
        shaded.window = viewport.window(shaded.vertex);
        // Only a vertex GL has a finite window position for; the clipper takes the others.
        if (floatWindows && shaded.vertex.clip.w > 0)
            shaded.window = swiftshaderWindow(mvpf, batch.vertices[i].position, s.width, s.height, shaded.window.err);
        shaded.z = viewport.depth(shaded.vertex);
        shaded.invW = 1 / shaded.vertex.clip.w;
    }
};

}  // namespace

std::vector<std::array<bool, 3>> backFromFrontOfBatches(const Pipeline& pipeline) {
    const SceneDesc& s = pipeline.scene;
    std::vector<std::array<bool, 3>> out;
    if (pipeline.policy.backLightProducts != BackLightProducts::mesa22_3 || !s.lighting || !s.lightModel.twoSide ||
        pipeline.shading == Shading::phong)
        return out;
    // Mesa's vbo state depends on the batches before each one: one replay through all of them.
    for (const PerVertexProducts& products : mesaPerVertexProducts(s, pipeline.expanded))
        out.push_back(mesaBackFromFront(products));
    return out;
}

void shadeVertices(const Pipeline& pipeline, const DrawBatch& batch, const BatchMaterials& materials,
                   std::array<bool, 3> backFromFront, DistinctVertices& vertices, std::vector<ShadedVertex>& out) {
    const BatchShading shade(pipeline, batch, materials, backFromFront);
    findDistinctVertices(batch.vertices, batch.materialOf, *pipeline.team, pipeline.threads, vertices);
    out.resize(vertices.distinct.size());
    // Each vertex on its own: the result does not depend on how they are shared out.
    std::atomic<bool> outside{false};
    pipeline.team->run(vertices.distinct.size(), pipeline.threads, 1024, [&](std::size_t, std::size_t begin, std::size_t end) {
        bool chunkOutside = false;
        for (std::size_t k = begin; k < end; ++k) {
            shade(pipeline, batch, materials, vertices.distinct[k], out[k]);
            out[k].vertex.id = vertices.positionId[k];
            const glm::dvec4& c = out[k].vertex.clip;
            chunkOutside = chunkOutside || !(std::abs(c.x) <= c.w && std::abs(c.y) <= c.w && std::abs(c.z) <= c.w);
        }
        if (chunkOutside) outside.store(true, std::memory_order_relaxed);
    });
    vertices.outside = outside.load(std::memory_order_relaxed);
}

void shadeInputs(const Pipeline& pipeline, const DrawBatch& batch, const BatchMaterials& materials,
                 std::array<bool, 3> backFromFront, std::span<const std::uint32_t> inputs, std::vector<ShadedVertex>& out) {
    const BatchShading shade(pipeline, batch, materials, backFromFront);
    if (out.size() < inputs.size()) out.resize(inputs.size());
    pipeline.team->run(inputs.size(), pipeline.threads, 1024, [&](std::size_t, std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) shade(pipeline, batch, materials, inputs[k], out[k]);
    });
}

}  // namespace glint::pipeline
