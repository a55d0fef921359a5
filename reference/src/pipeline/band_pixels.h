// The storage of one band of rows while its fragments arrive: per pixel the reference's own
// colour and depth and the candidates GL may leave there (fragment.cpp decides what goes in).
// Laid out so that the common pixel, with one candidate, touches one cache line.
#pragma once

#include "glint/reference/render.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace glint::pipeline {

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
// by its extra's `more`, in the order they were pushed.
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
        }
        clean_ = false;
        extras_.clear();
    }
    // Pixel i's state and sensitivity for the last time before the next reset, leaving both in
    // their initial state; its extra (candidate(), candidateCount()) stays readable until then.
    [[nodiscard]] PixelState take(std::size_t i, PixelSensitivity& sensitivity) {
        const PixelState px = pixels_[i];
        pixels_[i] = PixelState{};
        sensitivity = sensitivity_[i];
        sensitivity_[i] = PixelSensitivity{};
        return px;
    }
    // Every pixel that fragments can have reached since reset was taken: the band is clean.
    void markTaken() { clean_ = true; }
    // The largest sensitivity of the fragments drawn at pixel i (render.h: PixelSensitivity).
    void addSensitivity(std::size_t i, const PixelSensitivity& s) {
        PixelSensitivity& t = sensitivity_[i];
        t.interpolation = std::max(t.interpolation, s.interpolation);
        t.pow = std::max(t.pow, s.pow);
        t.lighting = std::max(t.lighting, s.lighting);
    }
    [[nodiscard]] const PixelSensitivity& sensitivity(std::size_t i) const { return sensitivity_[i]; }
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
    // Candidates of one colour are one value: they merge into the first of them, at the nearest
    // depth any of them may have, which eraseIf removes only when it would have removed them all.
    // A pixel's list is then as long as its distinct colours, not its fragments (N coplanar copies
    // of a triangle made it N long, each fragment scanning it: quadratic).
    void push(PixelState& px, const Candidate& c) {
        if (!px.hasFirst) {
            px.first = c;
            px.hasFirst = true;
            return;
        }
        pushAnother(px, c);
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
    template <class Pred> [[gnu::noinline]] void eraseIfExtra(PixelState& px, Pred pred) {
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

    std::vector<PixelSensitivity> sensitivity_;
    // Out of line: most pixels get one candidate, and push() inlined whole made each fragment a call.
    [[gnu::noinline]] void pushAnother(PixelState& px, const Candidate& c) {
        if (px.first.color == c.color) {
            px.first.zNear = std::min(px.first.zNear, c.zNear);
            return;
        }
        std::vector<Candidate>& more = extra(px).more;
        for (Candidate& m : more) {
            if (m.color != c.color) continue;
            m.zNear = std::min(m.zNear, c.zNear);
            return;
        }
        more.push_back(c);
    }

    std::vector<PixelState> pixels_;
    std::vector<PixelExtra> extras_;
    bool clean_ = false;  // every pixel in its initial state (all taken since the last reset)
};

}  // namespace glint::pipeline
