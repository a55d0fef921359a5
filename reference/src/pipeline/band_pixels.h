// The storage of one band of rows while its fragments arrive: per pixel the reference's own
// colour and depth and the candidates GL may leave there, each with its sensitivity (fragment.cpp
// decides what goes in). Laid out so that the common pixel, with one candidate, touches one cache
// line of state and one sensitivity.
#pragma once

#include "glint/reference/render.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace glint::pipeline {

// The sensitivity of two fragments' values at once: the larger of each part.
inline void mergeSensitivity(PixelSensitivity& into, const PixelSensitivity& s) {
    into.interpolation = std::max(into.interpolation, s.interpolation);
    into.pow = std::max(into.pow, s.pow);
    into.lighting = std::max(into.lighting, s.lighting);
}

struct Candidate {
    glm::vec4 color{0.0f};
    double zNear = 0;  // z − e, e rounded to float: the nearest its depth may be
};

// What a pixel rarely needs, kept beside its band's pixels: candidates beyond the first, with
// their sensitivities, and fragments uncertain at one shared edge waiting for the neighbour across
// it (once both have arrived the pair surely covers the pixel, no farther than the farther of the
// two).
struct PixelExtra {
    struct HalfPair {
        int edge = -1;
        double zFar = 0;
    };
    struct More {
        Candidate candidate;
        PixelSensitivity sensitivity;
    };
    std::array<HalfPair, 4> halves{};
    std::uint8_t halfCount = 0;
    std::vector<More> more;
};

// A fragment whose colour or sensitivity is made only once it is known to be wanted (fragment.cpp
// defers a Phong fragment's, most of its cost, and most such fragments are surely hidden by one
// drawn after them): its primitive and barycentrics, and what waits for it. `firstColor` and
// `firstSensitivity`: its pixel's first candidate's (meaningful only while the pixel has one);
// `refColor`: the pixel's own colour (PixelState::refColor). Whoever reads, merges, moves or
// overwrites one of them makes it first (settle), or drops it (a new first candidate or own colour).
struct DeferredFragment {
    std::uint32_t primitive = 0;
    bool firstColor = false, firstSensitivity = false, refColor = false;
    std::array<double, 3> lambda{};
    [[nodiscard]] bool pending() const { return firstColor || firstSensitivity || refColor; }
};

// Trivially copyable and one cache line, so that a band's pixels reset by assignment and each
// fragment touches one line.
struct alignas(64) PixelState {
    glm::vec4 refColor{0.0f};
    double refDepth = 1.0;
    double certainMin = std::numeric_limits<double>::infinity();  // min z + e over certain fragments
    Candidate first;          // the first candidate, when hasFirst
    std::int32_t extra = -1;  // index of its PixelExtra in the band, or −1
    bool hasFirst : 1 = false;
    bool refSet : 1 = false;
    bool backgroundPossible : 1 = true;
    bool watertightHit : 1 = false;  // some fragment is covered by it or its neighbour (Fragment::watertight)
    bool nearOpenEdge : 1 = false;   // some fragment is uncertain at an edge no neighbour shares
    [[nodiscard]] bool mayShowBackground() const { return backgroundPossible && (nearOpenEdge || !watertightHit); }
};
static_assert(sizeof(PixelState) == 64);

// The pixel state of one band of rows and its extras; candidates of a pixel are `first` followed
// by its extra's `more`, in the order they were pushed. Each candidate carries the sensitivity of
// the fragments that gave it (render.h: PixelSensitivity; the largest, where several gave one
// colour): the first's beside the pixel states, the others' in `more`. A candidate removed
// because a certain fragment hides it takes its sensitivity with it, so a pixel's tolerance is
// that of the fragments GL may still leave there, never of one surely drawn over.
class BandPixels {
public:
    // Every pixel back to its initial state. Lazily: resolveBand hands each pixel back cleared as
    // it reads it (take), which saves a pass over the band's 64 bytes a pixel; only a band not
    // resolved since (or of another size) is cleared here.
    void reset(std::size_t n) {
        if (!clean_ || pixels_.size() != n) {
            pixels_.resize(n);
            std::fill(pixels_.begin(), pixels_.end(), PixelState{});
            sensitivity_.assign(n, PixelSensitivity{});
            if (!deferred_.empty()) deferred_.assign(n, DeferredFragment{});
        }
        clean_ = false;
        deferring_ = false;
        extras_.clear();
    }
    // Pushes `c` as the first candidate of a pixel that has none and nothing deferred (settle()
    // first), its sensitivity deferred to d.
    void pushDeferred(PixelState& px, const Candidate& c, DeferredFragment d) {
        d.firstColor = d.refColor = false;
        d.firstSensitivity = true;
        defer(px, d);
        px.first = c;
        px.hasFirst = true;
    }
    // The fragment d becomes both the pixel's own colour (its caller sets refDepth and refSet) and
    // its first candidate, which it has none of, at depth zNear: its colour and sensitivity deferred.
    void pushDeferredOwn(PixelState& px, double zNear, DeferredFragment d) {
        d.firstColor = d.firstSensitivity = d.refColor = true;
        defer(px, d);
        px.first = {glm::vec4(0.0f), zNear};
        px.hasFirst = true;
    }
    // Since reset, something was deferred (settle() every pixel before it is read).
    [[nodiscard]] bool deferring() const { return deferring_; }
    // Pixel px's deferred parts, if any, made: make(d) gives {colour, sensitivity}, the latter only
    // where d.firstSensitivity. Call before anything reads, merges or moves its first candidate.
    template <class Make> void settle(PixelState& px, Make&& make) {
        if (!deferring_) return;
        DeferredFragment& d = deferred_[index(px)];
        if (!d.pending()) return;
        if (!px.hasFirst) d.firstColor = d.firstSensitivity = false;
        if (d.pending()) {
            const auto [color, sensitivity] = make(std::as_const(d));
            if (d.refColor) px.refColor = color;
            if (d.firstColor) px.first.color = color;
            if (d.firstSensitivity) sensitivity_[index(px)] = sensitivity;
        }
        d.firstColor = d.firstSensitivity = d.refColor = false;
    }
    // The pixel's own colour was just written: a deferred one is not it any more.
    void ownColorWritten(PixelState& px) {
        if (deferring_) deferred_[index(px)].refColor = false;
    }
    // Pixel i's state and its first candidate's sensitivity for the last time before the next
    // reset, leaving both in their initial state; its extra (candidate(), candidateCount(),
    // candidateSensitivity()) stays readable until then.
    [[nodiscard]] PixelState take(std::size_t i, PixelSensitivity& firstSensitivity) {
        const PixelState px = pixels_[i];
        pixels_[i] = PixelState{};
        firstSensitivity = sensitivity_[i];
        sensitivity_[i] = PixelSensitivity{};
        return px;
    }
    // take() for the pixels [begin, end), read in place: f(i, state, first candidate's sensitivity)
    // for each, which then go back to their initial state. The arrays are held by pointer, so that
    // what f stores (a byte may alias anything) does not make each pixel load them again.
    template <class F> void takeEach(std::size_t begin, std::size_t end, F&& f) {
        PixelState* const pixels = pixels_.data();
        PixelSensitivity* const sensitivity = sensitivity_.data();
        for (std::size_t i = begin; i < end; ++i) {
            f(i, std::as_const(pixels[i]), std::as_const(sensitivity[i]));
            pixels[i] = PixelState{};
            sensitivity[i] = PixelSensitivity{};
        }
    }
    // Every pixel that fragments can have reached since reset was taken: the band is clean.
    void markTaken() { clean_ = true; }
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
        return i == 0 ? px.first : extras_[std::size_t(px.extra)].more[i - 1].candidate;
    }
    // Candidate i > 0's sensitivity (the first's is take()'s).
    [[nodiscard]] const PixelSensitivity& moreSensitivity(const PixelState& px, std::size_t i) const {
        return extras_[std::size_t(px.extra)].more[i - 1].sensitivity;
    }
    // Candidates of one colour are one value: they merge into the first of them, at the nearest
    // depth any of them may have and the largest sensitivity, which eraseIf removes only when it
    // would have removed them all. A pixel's list is then as long as its distinct colours, not its
    // fragments (N coplanar copies of a triangle made it N long, each fragment scanning it:
    // quadratic). `px` is one of this band's pixels.
    void push(PixelState& px, const Candidate& c, const PixelSensitivity& s) {
        if (!px.hasFirst) {
            px.first = c;
            px.hasFirst = true;
            sensitivity_[index(px)] = s;
            // A deferred one left by an erased first candidate is not this one's.
            if (deferring_) deferred_[index(px)].firstColor = deferred_[index(px)].firstSensitivity = false;
            return;
        }
        pushAnother(px, c, s);
    }
    // The common pixel has at most its first candidate: decided here, inline.
    template <class Pred> void eraseIf(PixelState& px, Pred pred) {
        if (!px.hasFirst) return;  // no candidates, and an extra's `more` is then empty
        if (px.extra < 0) {
            if (pred(px.first)) px.hasFirst = false;
            return;
        }
        eraseIfExtra(px, pred);
    }

private:
    [[nodiscard]] std::size_t index(const PixelState& px) const { return std::size_t(&px - pixels_.data()); }
    template <class Pred> [[gnu::noinline]] void eraseIfExtra(PixelState& px, Pred pred) {
        const std::size_t total = candidateCount(px);
        std::vector<PixelExtra::More>* more = px.extra >= 0 ? &extras_[std::size_t(px.extra)].more : nullptr;
        PixelSensitivity& firstSensitivity = sensitivity_[index(px)];
        std::size_t w = 0;
        for (std::size_t r = 0; r < total; ++r) {
            const PixelExtra::More m =
                r == 0 ? PixelExtra::More{px.first, firstSensitivity} : (*more)[r - 1];
            if (pred(m.candidate)) continue;
            if (w == 0) {
                px.first = m.candidate;
                firstSensitivity = m.sensitivity;
            } else {
                (*more)[w - 1] = m;  // compaction only moves left: index w − 1 exists
            }
            ++w;
        }
        px.hasFirst = w > 0;
        if (more) more->resize(w > 0 ? w - 1 : 0);
    }

    std::vector<PixelSensitivity> sensitivity_;  // per pixel: its first candidate's
    // Out of line: most pixels get one candidate, and push() inlined whole made each fragment a call.
    [[gnu::noinline]] void pushAnother(PixelState& px, const Candidate& c, const PixelSensitivity& s) {
        if (px.first.color == c.color) {
            px.first.zNear = std::min(px.first.zNear, c.zNear);
            mergeSensitivity(sensitivity_[index(px)], s);
            return;
        }
        std::vector<PixelExtra::More>& more = extra(px).more;
        for (PixelExtra::More& m : more) {
            if (m.candidate.color != c.color) continue;
            m.candidate.zNear = std::min(m.candidate.zNear, c.zNear);
            mergeSensitivity(m.sensitivity, s);
            return;
        }
        more.push_back({c, s});
    }

    std::vector<PixelState> pixels_;
    std::vector<PixelExtra> extras_;
    // Pixel px's record, now d (deferred_ made at the first).
    DeferredFragment& defer(PixelState& px, const DeferredFragment& d) {
        if (deferred_.size() != pixels_.size()) deferred_.assign(pixels_.size(), DeferredFragment{});
        deferring_ = true;
        return deferred_[index(px)] = d;
    }
    std::vector<DeferredFragment> deferred_;  // per pixel, once a frame defers any
    bool clean_ = false;      // every pixel in its initial state (all taken since the last reset)
    bool deferring_ = false;  // something was deferred (defer()) since the last reset
};

// One band's ambiguous pixels' candidates as resolveBand leaves them, joined into RefImage's CSR
// arrays by the renderer: their values, the same before rounding (rgba8 only), and their
// sensitivities (RefImage::candidateSensitivity).
struct BandCandidates {
    std::vector<glm::vec4> colors, unrounded;
    std::vector<PixelSensitivity> sensitivity;
    void clear() {
        colors.clear();
        unrounded.clear();
        sensitivity.clear();
    }
};

}  // namespace glint::pipeline
