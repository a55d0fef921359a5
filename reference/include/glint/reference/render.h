// The reference renderer: SceneDesc → image, no GL.
//
// Besides the colour, each pixel carries a coverage class and, where its centre lies within the
// vertex-snapping error of an edge, every value it may legally take (each nearby primitive's value
// or the background). The comparator (suite/compare.h) consumes these.
#pragma once

#include "glint/reference/geometry.h"
#include "glint/reference/image.h"
#include "glint/reference/policy.h"
#include "glint/reference/scene.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <memory>
#include <vector>

namespace glint {

enum class Coverage : std::uint8_t {
    background,  // no primitive may cover the centre
    interior,    // exactly one value is legal
    ambiguous,   // the centre is within the snapping error of an edge: see candidates
};

// How sensitive a pixel's colour is to the two errors GL's arithmetic makes that vary from pixel
// to pixel, for the comparator's τ (suite/compare.cpp), at the pixel's own values; the maximum
// over every fragment drawn at the pixel.
struct PixelSensitivity {
    // Attribute interpolation: a bound on the colour's error per unit of 3u (u = 2^-24) of the
    // attribute planes' rounding (reference/src/pipeline/fragment.cpp, planeError: the plane's
    // magnitude where the driver evaluates it fused at the pixel, softpipe's derived setup and quad
    // evaluation otherwise): Gouraud's colours directly; Phong's normal and position errors carried
    // through the lighting equation by sensitivity.h's phongSensitivity, a bound on the whole change
    // for errors inside each component's own box (exact to first order: the lights' and terms'
    // slopes summed per channel, then Σ e_i·|G_i|; the second-order rest, the powers' curvature,
    // spot, attenuation and gate over their exact ranges), not a first-order slope.
    float interpolation = 0;
    // Σ over lights of (specular colour) · att · spot · max(s, 1) · x^s, what an error ε in the
    // exponent of exp2(s·log2 x) moves the colour by, per unit of ε: Phong at the fragment's own
    // x, Gouraud the largest over its primitive's vertices (each at its own x).
    float pow = 0;
    // Lit fragments (Phong, and Gouraud from its vertices as `pow`): the sum of the lighting
    // equation's terms' magnitudes, each bounded by its own coefficients, attenuation and spot
    // factor (reference/src/pipeline/sensitivity.h), per unit of relative rounding per term.
    float lighting = 0;
};

// The comparator's τ per unit of PixelSensitivity::interpolation (suite/compare.cpp,
// deriveTolerance; reference/src/pipeline/sensitivity.h): 3u, u = 2^-24, the unit the reference
// counts each plane's rounding bound in, for every implementation.
inline constexpr double kInterpolationRoundingPerUnit = 3 * 0x1p-24;

// Where a vertex's lighting decision (spot cone, specular gate, a vertex on a positional light) can
// flip within GL's error, the colours its primitives give a pixel run between two frames, one
// with every such vertex at the low end of its lit interval and one at the high end
// (reference/src/pipeline/decisions.h): GL may leave any value in [low, high], per channel,
// besides what the pixel's coverage allows. Like a candidate, `low` and `high` are unrounded in a
// fixed-point frame (clamped to [0, 1]).
struct CandidateRange {
    std::uint32_t pixel = 0;
    glm::vec4 low{0.0f}, high{0.0f};
};

struct RefImage {
    Image color;                          // the reference's own choice for every pixel
    std::vector<Coverage> coverage;       // width × height
    // For ambiguous pixel i: candidates[candidateBegin[i] .. candidateBegin[i+1]) (CSR layout);
    // the pixel's own colour is always among them.
    std::vector<std::uint32_t> candidateBegin;
    std::vector<glm::vec4> candidates;
    // A fixed-point (rgba8) frame only: the same values before the conversion to fixed point
    // (clamped to [0, 1], not rounded), `unrounded` per pixel and `unroundedCandidates` parallel to
    // `candidates`. The comparator judges GL's level against these, so that the reference's own
    // rounding forgives nothing (suite/compare.cpp). Empty for a float frame, whose `color` and
    // `candidates` are unrounded. An rgba8 pixel whose fragments round to one level but differ
    // before rounding is ambiguous.
    std::vector<glm::vec4> unrounded;
    std::vector<glm::vec4> unroundedCandidates;
    // Per pixel (width × height), the largest of the fragments GL may leave there; empty from a
    // RefImage made by hand: then τ is global.
    std::vector<PixelSensitivity> sensitivity;
    // Parallel to `candidates` where `sensitivity` is set: each candidate's own, that of the
    // fragments that give its value (the background's is zero), so that GL's value is judged by
    // the tolerance of the fragment it may be, not by the largest of a pixel's (a silhouette's
    // sliver beside the triangle that surely covers the pixel). Empty: each candidate takes its
    // pixel's.
    std::vector<PixelSensitivity> candidateSensitivity;
    // Sorted by pixel, several per pixel where it has several candidates; empty where no vertex's
    // decision can flip (the common case).
    std::vector<CandidateRange> ranges;
};

inline constexpr int kMaxRenderThreads = 64;

// Where one frame's wall-clock time went, stage by stage, in ms (RenderOptions::stages). Each
// stage runs from when the calling thread starts it until its last thread is done, so the stages
// and `other` (what lies between them: the frame's setup, the batches' materials) add up to
// `total`. The bands rasterize and resolve band by band on all threads at once: `raster` (the
// triangle setup and the fragments) and `resolve` are those parts' thread time summed over the
// threads, within `bands`' wall time.
struct StageTimes {
    double vertex = 0;       // the vertex stage: the dedup, lighting and its bounds, window positions
    double assembly = 0;     // assembly, clipping, culling, plane magnitudes
    double sharedEdges = 0;  // the shared-edge table
    double binning = 0;      // the primitives listed per band
    double bands = 0;        // rasterization, fragments and resolve, on all threads
    double join = 0;         // the bands' candidates joined into the image's
    double decisions = 0;    // the decision frames and their ranges (0 where no lighting decision can flip)
    double other = 0;
    double total = 0;
    double raster = 0, resolve = 0;  // thread time within `bands`
};

struct RenderOptions {
    // 0: hardware concurrency. The result is identical for every count. At most kMaxRenderThreads
    // (64) are used: a 1024-row frame has 64 bands of 16 rows, one thread each, and thousands of
    // threads would only run into the system's thread limit.
    int threads = 0;
    // Run the general pipeline instead of the one specialized to the scene's effects (effects.h);
    // both give bit-identical images, this exists to show it and to time the difference.
    bool generalPipeline = false;
    // Where not null, the frame's stage times are written there (a few clock reads a band).
    StageTimes* stages = nullptr;
};

// The reference renderer as an object that keeps its worker threads and its working memory
// (primitives, edge table, band buffers: about 25 MB for a 512² frame of a 64×64-segment sphere)
// from frame to frame, as a GL context keeps its own: a caller rendering frame after frame into
// the same RefImage then allocates nothing and starts no thread per frame. Between frames the
// workers sleep. One thread at a time may use a Renderer; two Renderers share nothing.
class Renderer {
public:
    Renderer();
    ~Renderer();
    Renderer(Renderer&&) noexcept;
    Renderer& operator=(Renderer&&) noexcept;

    // The scene already expanded (geometry.h: expandScene(scene)), as a GL backend receives it
    // (tessellation is then not part of the call), into `into`, reusing its storage.
    void render(const SceneDesc& scene, const ExpandedScene& expanded, const Policy& policy, RenderOptions options,
                RefImage& into);
    void render(const SceneDesc& scene, const Policy& policy, RenderOptions options, RefImage& into);
    [[nodiscard]] RefImage render(const SceneDesc& scene, const Policy& policy, RenderOptions options = {});

    // Joins the worker threads now (the next frame starts them again); the memory is kept.
    void releaseThreads();

private:
    struct State;
    std::unique_ptr<State> state_;
};

// One frame each, for callers that do not keep a Renderer. Thread-safe: concurrent calls share
// nothing. Each calling thread keeps its working memory between calls (a Renderer of its own,
// given back when the thread exits), but not its worker threads, which each call starts and joins.
[[nodiscard]] RefImage render(const SceneDesc& scene, const Policy& policy, RenderOptions options = {});
void render(const SceneDesc& scene, const Policy& policy, RenderOptions options, RefImage& into);
void render(const SceneDesc& scene, const ExpandedScene& expanded, const Policy& policy, RenderOptions options,
            RefImage& into);

}  // namespace glint
