// The reference pipeline's orchestration: one frame is the vertex stage, assembly and the shared
// edges per batch (in submission order), then rasterization and the fragments per band of rows.
// The stages live in pipeline/ (pipeline/pipeline.h lists them), the threads and tables they run
// on in runtime/.
//
// Not implemented: lines, texturing beyond pipeline/texture.h, fog, blending, alpha/stencil tests, user clip planes,
// glPolygonMode other than FILL, depth functions other than GL_LESS, multisampling.
#include "glint/reference/render.h"

#include "pipeline/assembly.h"
#include "pipeline/fragment.h"
#include "pipeline/pipeline.h"
#include "pipeline/shared_edges.h"
#include "pipeline/vertex_stage.h"
#include "pipeline/working_memory.h"
#include "runtime/team.h"

#include "glint/reference/effects.h"
#include "glint/reference/geometry.h"
#include "glint/reference/raster.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <memory>
#include <span>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

namespace glint {

using pipeline::Pipeline;
using pipeline::Shading;

namespace {

// Per band, the runs of columns [x0, x1] where a primitive that flips (RasterPrimitive::flips)
// may draw, sorted and disjoint (findFlipColumns). The decision frames draw and compare only
// these: every other pixel is reached by the reference frame's fragments alone, colours included.
// Band b's runs are runs[begin[b], begin[b + 1]).
struct FlipColumns {
    std::vector<std::uint32_t> begin;
    std::vector<std::array<int, 2>> runs;
    [[nodiscard]] std::span<const std::array<int, 2>> of(std::size_t band) const {
        return {runs.data() + begin[band], runs.data() + begin[band + 1]};
    }
};

}  // namespace

struct Renderer::State {
    pipeline::WorkingMemory memory;
    std::unique_ptr<runtime::Team> team;
    std::vector<std::uint32_t> binCursors;     // binPrimitives': per chunk of primitives and band
    std::vector<std::array<int, 2>> binBands;  // and per primitive its bands
    FlipColumns flipColumns;                // where the decision frames are drawn
    RefImage low, high;  // the decision frames (pipeline/decisions.h), drawn only when needed
};

namespace {

Shading shadingOf(const SceneDesc& scene) {
    if (scene.shadeModel == ShadeModel::flat) return Shading::flat;
    if (scene.shadeModel == ShadeModel::phong && scene.lighting) return Shading::phong;
    return Shading::smooth;
}

// The specialized pipeline (effects.h): the kernel for the scene's effects, the Phong fragment
// for them, and how many leading attributes they can make non-zero.
void specialize(Pipeline& p) {
    using namespace pipeline;
    p.specialized = true;
    p.effects = deriveEffects(p.scene);
    p.prepared = prepareLighting<float>(p.expanded.lightsEye, p.effects, p.scene.lightModel, p.policy);
    p.lightFn = specializedLightFn<float>(kernelMask(p.effects));
    if (p.shading == Shading::phong && !p.effects.has(Effect::colorMaterial))
        p.phongFn = specializedPhongFragment(kernelMask(p.effects));
    if (p.shading == Shading::phong) {
        // Position and normal; the current colour only feeds colour material.
        p.attrsUsed = p.effects.has(Effect::colorMaterial) ? phong::color + 4 : phong::color;
    } else if (!p.effects.has(Effect::twoSide)) {
        // Only the front colours can be selected; the secondary is zero without separate specular.
        p.attrsUsed = p.effects.has(Effect::separateSpecular) ? gouraud::backPrimary : gouraud::frontSecondary;
    }
}

pipeline::BatchMaterials materialsOf(const Pipeline& p, const Material& front, const Material& back) {
    pipeline::BatchMaterials m;
    m.front = front;
    m.back = back;
    if (p.specialized && !p.effects.has(Effect::colorMaterial)) {
        m.prepared = true;
        m.preparedFront = prepareMaterial(p.prepared, m.front);
        m.preparedBack = prepareMaterial(p.prepared, m.back);
    }
    return m;
}

pipeline::BatchMaterials materialsOf(const Pipeline& p, const DrawBatch& batch) {
    pipeline::BatchMaterials m = materialsOf(p, batch.front, batch.back);
    for (const FaceMaterials& state : batch.materials) m.states.push_back(materialsOf(p, state.front, state.back));
    return m;
}

// The image is worked in bands of rows. Each band lists the primitives that may touch it, in
// submission order, and is rasterized and resolved whole by one thread into a band-sized pixel
// state, so the result does not depend on which thread took it or how many there are.
constexpr int kBand = 16;

// Milliseconds on the steady clock since `from`, and `from` moved on to now.
double lapMs(std::chrono::steady_clock::time_point& from) {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - from).count();
    from = now;
    return ms;
}

// A frame's stage times (RenderOptions::stages, null: none taken), each stage a lap of one
// clock, so that they add up to the frame.
struct StageClock {
    StageTimes* times = nullptr;
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now(), at = start;
    void lap(double StageTimes::*stage) {
        if (times) times->*stage += lapMs(at);
    }
};

// The bands [b0, b1] a primitive is listed in: those of the rows it can draw in (empty: b1 < b0).
std::array<int, 2> bandsOf(const pipeline::RasterPrimitive& prim, int height) {
    if (prim.yMax < 0 || prim.yMin >= height) return {0, -1};
    return {std::max(0, prim.yMin) / kBand, std::min(height - 1, prim.yMax) / kBand};
}

// Each band's primitives, in submission order, on all threads: each chunk of the primitives
// counts what it adds to each band, and then writes its own from where the chunks before it end
// (`cursors`: per chunk and band). The counting pass keeps each primitive's bands (`bandsOfAll`),
// so that the writing pass reads 8 bytes a primitive, not a cache line of its 512.
void binPrimitives(const Pipeline& p, int bands, std::vector<std::vector<std::uint32_t>>& bins,
                   std::vector<std::uint32_t>& cursors, std::vector<std::array<int, 2>>& bandsOfAll) {
    const int H = p.scene.height;
    bins.resize(std::size_t(std::max(bands, 0)));
    if (bands <= 0) return;
    const std::size_t n = p.primitives.size(), nb = std::size_t(bands);
    constexpr std::size_t kMinChunk = 8192;
    const std::size_t chunks = std::clamp<std::size_t>(n / kMinChunk, 1, std::size_t(std::max(p.threads, 1)));
    cursors.assign(chunks * nb, 0);
    if (bandsOfAll.size() < n) bandsOfAll.resize(n);
    p.team->run(n, int(chunks), kMinChunk, [&](std::size_t c, std::size_t begin, std::size_t end) {
        std::uint32_t* const count = cursors.data() + c * nb;
        for (std::size_t i = begin; i < end; ++i) {
            const std::array<int, 2> range = bandsOf(p.primitives[i], H);
            bandsOfAll[i] = range;
            for (int b = range[0]; b <= range[1]; ++b) ++count[std::size_t(b)];
        }
    });
    for (std::size_t b = 0; b < nb; ++b) {
        std::uint32_t at = 0;
        for (std::size_t c = 0; c < chunks; ++c) at += std::exchange(cursors[c * nb + b], at);
        bins[b].resize(at);
    }
    p.team->run(n, int(chunks), kMinChunk, [&](std::size_t c, std::size_t begin, std::size_t end) {
        std::uint32_t* const cursor = cursors.data() + c * nb;
        for (std::size_t i = begin; i < end; ++i)
            for (int b = bandsOfAll[i][0]; b <= bandsOfAll[i][1]; ++b)
                bins[std::size_t(b)][cursor[std::size_t(b)]++] = std::uint32_t(i);
    });
}

int bandCount(const SceneDesc& scene) { return (scene.height + kBand - 1) / kBand; }

// The columns [x0, x1] a primitive may draw in, by the rasterizer's own bounds (empty: x1 < x0).
std::array<int, 2> primitiveColumns(const Pipeline& p, const pipeline::RasterPrimitive& prim) {
    const raster::PixelBox box = prim.point ? raster::pointPixels(prim.window[0], p.scene.width, p.scene.height)
                                            : raster::trianglePixels(prim.window, p.scene.width, p.scene.height);
    return {box.xMin, box.xMax};
}

// Runs closer than this many columns are drawn as one: each run scans its band's primitives, and
// a few pixels drawn twice over cost less than another scan.
constexpr int kRunGap = 16;

// FlipColumns of the frame's flipping primitives (`flipping`: assembly's list of their sources;
// a source's primitives follow its first), per band the columns of those binned in it, merged.
// From the list rather than the bins: a bin's primitives are scattered through the frame's list,
// and asking each whether it flips was a cache miss per binned primitive (7 ms of a 524 k-triangle
// frame, on one thread, for the 13 vertices that flip).
void findFlipColumns(const Pipeline& p, const std::vector<pipeline::FlippingBatch>& flipping, int bands,
                     FlipColumns& out) {
    const int H = p.scene.height;
    // (band, x0, x1) of each flipping primitive in each band it is binned in (binPrimitives' rows).
    std::vector<std::array<int, 3>> spans;
    for (const pipeline::FlippingBatch& batch : flipping)
        for (const std::size_t first : batch.firsts)
            for (std::size_t i = first; i < p.primitives.size() && p.primitives[i].batch == batch.batch &&
                                        p.primitives[i].source == p.primitives[first].source;
                 ++i) {
                const pipeline::RasterPrimitive& prim = p.primitives[i];
                if (!prim.flips) continue;
                const auto [b0, b1] = bandsOf(prim, H);
                const std::array<int, 2> c = primitiveColumns(p, prim);
                if (c[0] > c[1]) continue;
                for (int b = b0; b <= b1; ++b) spans.push_back({b, c[0], c[1]});
            }
    std::sort(spans.begin(), spans.end());
    out.begin.assign(1, 0);
    out.runs.clear();
    auto span = spans.begin();
    for (int b = 0; b < bands; ++b) {
        const std::size_t first = out.runs.size();
        for (; span != spans.end() && (*span)[0] == b; ++span) {
            const std::array<int, 2> c = {(*span)[1], (*span)[2]};
            if (out.runs.size() > first && c[0] <= out.runs.back()[1] + kRunGap)
                out.runs.back()[1] = std::max(out.runs.back()[1], c[1]);
            else
                out.runs.push_back(c);
        }
        out.begin.push_back(std::uint32_t(out.runs.size()));
    }
}

// Draws the bands of memory.bins (binPrimitives'). `flips` null: every band, every pixel; else
// only its runs of columns (the decision frames), every other pixel left as it was but for its
// candidates' offsets, which give it none.
// `clock`: where not null, its laps of the bands (with their raster and resolve thread time) and
// of the join.
void drawBands(const Pipeline& p, pipeline::WorkingMemory& memory, RefImage& out, const FlipColumns* flips = nullptr,
               StageClock* clock = nullptr) {
    StageTimes* const times = clock ? clock->times : nullptr;
    const SceneDesc& scene = p.scene;
    const int W = scene.width, H = scene.height;
    const raster::Grid grid{p.policy.subpixelBits, p.policy.fillConvention, p.policy.planesThroughSnappedVertices};
    const int bands = bandCount(scene);
    const std::vector<std::vector<std::uint32_t>>& bins = memory.bins;

    out.color.width = W;
    out.color.height = H;
    const std::size_t pixelCount = std::size_t(W) * std::size_t(H);
    out.color.pixels.resize(pixelCount);
    out.coverage.resize(pixelCount);
    out.sensitivity.resize(pixelCount);
    out.candidateBegin.resize(pixelCount + 1);
    out.candidates.clear();
    out.unroundedCandidates.clear();
    out.candidateSensitivity.clear();
    const bool fixedPoint = scene.framebuffer != FramebufferFormat::float32;
    out.unrounded.resize(fixedPoint ? pixelCount : 0);
    const glm::vec4 background = pipeline::quantize(glm::vec4(scene.background), scene.framebuffer);
    // Each band's candidates, with out.candidateBegin holding offsets within its band until the
    // bands are joined.
    std::vector<pipeline::BandCandidates>& bandCandidates = memory.bandCandidates;
    bandCandidates.resize(bins.size());
    for (pipeline::BandCandidates& c : bandCandidates) c.clear();

    const int workers = std::clamp(p.threads, 1, std::max(1, bands));
    memory.bandPixels.resize(std::size_t(workers));
    if (flips) {
        memory.binColumns.resize(std::size_t(workers));
        memory.runBins.resize(std::size_t(workers));
    }
    std::array<double, kMaxRenderThreads> rasterMs{}, resolveMs{};  // per worker, where timed
    p.team->forEachItem(std::size_t(std::max(bands, 0)), workers, [&](std::size_t worker, std::size_t band) {
        const int b = int(band);
        if (flips && flips->of(band).empty()) return;
        pipeline::BandPixels& pixels = memory.bandPixels[worker];
        const raster::Window window{W, H, b * kBand, std::min(H, (b + 1) * kBand)};
        pixels.reset(std::size_t(kBand) * std::size_t(W));
        const std::size_t first = std::size_t(b) * kBand * std::size_t(W);
        const std::size_t count = std::size_t(window.yEnd - window.yBegin) * std::size_t(W);
        pipeline::BandCandidates& candidates = bandCandidates[band];
        if (!flips) {
            if (!times) {
                pipeline::rasterizeBand(p, bins[band], grid, window, pixels);
                pipeline::resolveBand(p, pixels, first, 0, count, background, out, candidates);
            } else {
                auto at = std::chrono::steady_clock::now();
                pipeline::rasterizeBand(p, bins[band], grid, window, pixels);
                rasterMs[worker] += lapMs(at);
                pipeline::resolveBand(p, pixels, first, 0, count, background, out, candidates);
                resolveMs[worker] += lapMs(at);
            }
            pixels.markTaken();
            return;
        }
        // Each run drawn with the band's primitives that meet its columns (in submission order),
        // in a window narrowed to them: its pixels get every fragment the whole band gives them,
        // and no pixel outside the runs gets any.
        const std::span<const std::array<int, 2>> runs = flips->of(band);
        std::vector<std::array<int, 2>>& columns = memory.binColumns[worker];
        std::vector<std::uint32_t>& runBin = memory.runBins[worker];
        columns.clear();
        for (const std::uint32_t i : bins[band]) columns.push_back(primitiveColumns(p, p.primitives[i]));
        for (const std::array<int, 2>& run : runs) {
            runBin.clear();
            for (std::size_t k = 0; k < columns.size(); ++k)
                if (columns[k][0] <= run[1] && columns[k][1] >= run[0]) runBin.push_back(bins[band][k]);
            raster::Window narrow = window;
            narrow.xBegin = run[0];
            narrow.xEnd = run[1] + 1;
            pipeline::rasterizeBand(p, runBin, grid, narrow, pixels);
        }
        // Resolved row by row, run by run; a pixel between runs gets the offset where the next
        // resolved pixel's candidates begin, so that its own list is empty.
        std::size_t filled = 0;
        const auto fillTo = [&](std::size_t j) {
            std::fill(out.candidateBegin.begin() + std::ptrdiff_t(first + filled),
                      out.candidateBegin.begin() + std::ptrdiff_t(first + j), std::uint32_t(candidates.colors.size()));
        };
        for (std::size_t row = 0; row * std::size_t(W) < count; ++row)
            for (const std::array<int, 2>& run : runs) {
                const std::size_t begin = row * std::size_t(W) + std::size_t(run[0]);
                const std::size_t end = row * std::size_t(W) + std::size_t(run[1]) + 1;
                fillTo(begin);
                pipeline::resolveBand(p, pixels, first, begin, end, background, out, candidates);
                filled = end;
            }
        fillTo(count);
        pixels.markTaken();
    });

    if (times) {
        clock->lap(&StageTimes::bands);
        for (int w = 0; w < workers; ++w) {
            times->raster += rasterMs[std::size_t(w)];
            times->resolve += resolveMs[std::size_t(w)];
        }
    }
    // Join the bands' candidates into one CSR array.
    std::size_t base = 0;
    for (int b = 0; b < bands; ++b) {
        const std::size_t first = std::size_t(b) * kBand * std::size_t(W);
        const std::size_t last = std::min(pixelCount, first + std::size_t(kBand) * std::size_t(W));
        if (flips && flips->of(std::size_t(b)).empty()) {
            // Not drawn: no candidates, and offsets that end the band before it where its last
            // pixel's span is read.
            std::fill(out.candidateBegin.begin() + std::ptrdiff_t(first), out.candidateBegin.begin() + std::ptrdiff_t(last),
                      std::uint32_t(base));
            continue;
        }
        for (std::size_t i = first; i < last; ++i) out.candidateBegin[i] += std::uint32_t(base);
        const pipeline::BandCandidates& cands = bandCandidates[std::size_t(b)];
        out.candidates.insert(out.candidates.end(), cands.colors.begin(), cands.colors.end());
        out.unroundedCandidates.insert(out.unroundedCandidates.end(), cands.unrounded.begin(), cands.unrounded.end());
        out.candidateSensitivity.insert(out.candidateSensitivity.end(), cands.sensitivity.begin(),
                                        cands.sensitivity.end());
        base += cands.colors.size();
    }
    out.candidateBegin[pixelCount] = std::uint32_t(out.candidates.size());
    if (clock) clock->lap(&StageTimes::join);
}

// RefImage::ranges from the reference frame and the two decision frames, at the pixels of their
// runs of columns (`flips`): every other pixel is the same in all three. Their geometry is the
// same (only vertex colours differ), so a pixel's coverage and candidates correspond one to one
// unless a colour coincidence merged two candidates in one frame and not in another: then one
// range spans all of the pixel's values in the three frames.
void decisionRanges(const SceneDesc& scene, RefImage& out, const RefImage& low, const RefImage& high,
                    const FlipColumns& flips) {
    const bool fixedPoint = scene.framebuffer != FramebufferFormat::float32;
    auto own = [&](const RefImage& f, std::size_t i) { return fixedPoint ? f.unrounded[i] : f.color.pixels[i]; };
    auto candidates = [&](const RefImage& f, std::size_t i) {
        const std::vector<glm::vec4>& all = fixedPoint ? f.unroundedCandidates : f.candidates;
        return std::span<const glm::vec4>(all.data() + f.candidateBegin[i], f.candidateBegin[i + 1] - f.candidateBegin[i]);
    };
    const std::array<const RefImage*, 3> frames{&out, &low, &high};
    const auto compare = [&](std::size_t i) {
        const std::span<const glm::vec4> c0 = candidates(out, i), c1 = candidates(low, i), c2 = candidates(high, i);
        const bool sameOwn = own(out, i) == own(low, i) && own(out, i) == own(high, i);
        const bool sameCandidates = std::equal(c0.begin(), c0.end(), c1.begin(), c1.end()) &&
                                    std::equal(c0.begin(), c0.end(), c2.begin(), c2.end());
        if (sameOwn && sameCandidates) return;
        const std::uint32_t pixel = std::uint32_t(i);
        auto box = [&](auto&& valueOf) {
            CandidateRange r{pixel, valueOf(0), valueOf(0)};
            for (int f = 1; f < 3; ++f) {
                r.low = glm::min(r.low, valueOf(f));
                r.high = glm::max(r.high, valueOf(f));
            }
            out.ranges.push_back(r);
        };
        const bool corresponding = out.coverage[i] == low.coverage[i] && out.coverage[i] == high.coverage[i] &&
                                   c0.size() == c1.size() && c0.size() == c2.size();
        if (corresponding) {
            box([&](int f) { return own(*frames[std::size_t(f)], i); });
            for (std::size_t k = 0; k < c0.size(); ++k) box([&](int f) { return candidates(*frames[std::size_t(f)], i)[k]; });
            return;
        }
        CandidateRange r{pixel, own(out, i), own(out, i)};
        for (const RefImage* f : frames) {
            r.low = glm::min(r.low, own(*f, i));
            r.high = glm::max(r.high, own(*f, i));
            for (const glm::vec4& c : candidates(*f, i)) {
                r.low = glm::min(r.low, c);
                r.high = glm::max(r.high, c);
            }
        }
        out.ranges.push_back(r);
    };
    // In pixel order, as the ranges are listed.
    const std::size_t W = std::size_t(std::max(scene.width, 0));
    for (int b = 0; b < bandCount(scene); ++b)
        for (int y = b * kBand; y < std::min(scene.height, (b + 1) * kBand); ++y)
            for (const std::array<int, 2>& run : flips.of(std::size_t(b)))
                for (int x = run[0]; x <= run[1]; ++x) compare(std::size_t(y) * W + std::size_t(x));
}

}  // namespace

Renderer::Renderer() : state_(std::make_unique<State>()) {}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

void Renderer::releaseThreads() { state_->team.reset(); }

RefImage Renderer::render(const SceneDesc& scene, const Policy& policy, RenderOptions options) {
    RefImage out;
    render(scene, policy, options, out);
    return out;
}

void Renderer::render(const SceneDesc& scene, const Policy& policy, RenderOptions options, RefImage& into) {
    render(scene, expandScene(scene), policy, options, into);
}

void Renderer::render(const SceneDesc& scene, const ExpandedScene& expanded, const Policy& policy,
                      RenderOptions options, RefImage& out) {
    if (policy.subpixelBits < 1 || policy.subpixelBits > 16)
        throw std::invalid_argument("policy: subpixel bits must be in [1, 16]");
    pipeline::WorkingMemory& memory = state_->memory;
    StageClock clock{options.stages};
    if (clock.times) *clock.times = {};
    // Policy::zeroPowZeroUnderLit: whether the frame takes Mesa's shininess-0 fast path (of the
    // fixed-function program; the Phong program's pow is GLSL's).
    const auto perVertexShininess = [&] {
        for (const ObjectDesc& o : scene.objects)
            for (const MaterialChange& c : o.materialChanges)
                if (c.shininess) return true;
        return false;
    };
    const Policy lit = shadingOf(scene) == Shading::phong
                           ? policy
                           : policy.forShininess(scene.frontMaterial.shininess.value(), scene.backMaterial.shininess.value(),
                                                 scene.lightModel.twoSide, perVertexShininess());
    Pipeline p{.scene = scene, .policy = lit, .expanded = expanded, .primitives = memory.primitives};
    p.shading = shadingOf(scene);
    if (!options.generalPipeline && scene.lighting) specialize(p);
    p.threads = std::min(options.threads > 0 ? options.threads : int(std::max(1u, std::thread::hardware_concurrency())),
                         kMaxRenderThreads);
    if (!state_->team || state_->team->size() != p.threads) {
        state_->team.reset();
        state_->team = std::make_unique<runtime::Team>(p.threads);
    }
    runtime::Team& team = *state_->team;
    p.team = &team;
    // Policy::backLightProducts: one replay of Mesa's vbo state for all batches and frames.
    const std::vector<std::array<bool, 3>> backFromFront = pipeline::backFromFrontOfBatches(p);
    auto backFromFrontOf = [&](std::size_t batch) {
        return backFromFront.empty() ? std::array<bool, 3>{} : backFromFront[batch];
    };
    // The reference frame: the stages over every batch, then the bands.
    auto referenceFrame = [&] {
        p.decisionFrame = pipeline::DecisionFrame::reference;
        p.batches.clear();
        p.polygons.clear();
        p.nextEdgeId = 0;
        memory.flipping.clear();
        // The list keeps its length from the frame before, cut to this frame's at the end: what
        // assembly overwrites needs no construction (assembleBatch).
        std::size_t used = 0;
        for (std::size_t i = 0; i < expanded.batches.size(); ++i) {
            const DrawBatch& batch = expanded.batches[i];
            const pipeline::BatchMaterials& materials = p.batches.emplace_back(materialsOf(p, batch));
            const std::size_t firstPrimitive = used;
            clock.lap(&StageTimes::other);
            pipeline::shadeVertices(p, batch, materials, backFromFrontOf(i), memory.distinctVertices, memory.shaded);
            clock.lap(&StageTimes::vertex);
            used = pipeline::assembleBatch(p, batch, int(i), memory.shaded, memory.distinctVertices, used,
                                           memory.primitiveParts, memory.flipping);
            clock.lap(&StageTimes::assembly);
            p.nextEdgeId = pipeline::markInternalEdges(p.primitives, firstPrimitive, used, p.nextEdgeId, memory.edges,
                                                       team, p.threads);
            clock.lap(&StageTimes::sharedEdges);
        }
        memory.primitives.resize(used);
        binPrimitives(p, bandCount(scene), memory.bins, state_->binCursors, state_->binBands);
        clock.lap(&StageTimes::binning);
        drawBands(p, memory, out, nullptr, &clock);
    };
    // A decision frame: the reference frame's primitives, bins and shared edges, only the flipping
    // primitives' colours made again, from their vertices lit at `which` end (only colours differ
    // between the frames: ShadedVertex::flips); drawn in the bands that hold such a primitive.
    auto decisionFrame = [&](pipeline::DecisionFrame which, RefImage& into) {
        p.decisionFrame = which;
        for (const pipeline::FlippingBatch& flipping : memory.flipping) {
            const std::size_t i = std::size_t(flipping.batch);
            const DrawBatch& batch = expanded.batches[i];
            pipeline::shadeInputs(p, batch, p.batches[i], backFromFrontOf(i), flipping.inputs, memory.shaded);
            // The vertex stage's map from input vertex to shaded vertex serves for these alone.
            pipeline::recolorBatch(p, batch, flipping, memory.shaded, memory.distinctVertices.distinctOf);
        }
        drawBands(p, memory, into, &state_->flipColumns);
    };
    try {
        referenceFrame();
        out.ranges.clear();
        // Some vertex's lighting decision can flip within GL's error: the frames at both ends of
        // the vertices' intervals bound what GL may draw (pipeline/decisions.h).
        if (p.flippableVertices.load() > 0) {
            findFlipColumns(p, memory.flipping, bandCount(scene), state_->flipColumns);
            decisionFrame(pipeline::DecisionFrame::low, state_->low);
            decisionFrame(pipeline::DecisionFrame::high, state_->high);
            decisionRanges(scene, out, state_->low, state_->high, state_->flipColumns);
            clock.lap(&StageTimes::decisions);
        }
    } catch (...) {
        team.rest();
        throw;
    }
    team.rest();
    clock.lap(&StageTimes::other);
    if (clock.times) clock.times->total = std::chrono::duration<double, std::milli>(clock.at - clock.start).count();
}

// The calling thread's Renderer (a thread_local is not captured by the workers' lambdas: name it
// once), its threads joined after each frame as a one-shot call's.
namespace {
Renderer& threadRenderer() {
    thread_local Renderer renderer;
    return renderer;
}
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
            RefImage& into) {
    Renderer& renderer = threadRenderer();
    struct Release {
        Renderer& r;
        ~Release() { r.releaseThreads(); }
    } release{renderer};
    renderer.render(scene, expanded, policy, options, into);
}

}  // namespace glint
