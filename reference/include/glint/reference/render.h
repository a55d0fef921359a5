// The reference renderer: SceneDesc → image, no GL.
//
// Besides the colour, each pixel carries a coverage class and, where its centre lies within the
// vertex-snapping error of an edge, every value it may legally take (each nearby primitive's value
// or the background). The comparator (suite/compare.h) consumes these.
#pragma once

#include "glint/reference/geometry.h"
#include "glint/reference/policy.h"
#include "glint/reference/scene.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace glint {

enum class Coverage : std::uint8_t {
    background,  // no primitive may cover the centre
    interior,    // exactly one value is legal
    ambiguous,   // the centre is within the snapping error of an edge: see candidates
};

// RGBA float, rows bottom-up like GL's framebuffer (row 0 is window y = 0).
struct Image {
    int width = 0, height = 0;
    std::vector<glm::vec4> pixels;
    [[nodiscard]] glm::vec4& at(int x, int y) { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
    [[nodiscard]] const glm::vec4& at(int x, int y) const { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

struct RefImage {
    Image color;                          // the reference's own choice for every pixel
    std::vector<Coverage> coverage;       // width × height
    // For ambiguous pixel i: candidates[candidateBegin[i] .. candidateBegin[i+1]) (CSR layout);
    // the pixel's own colour is always among them.
    std::vector<std::uint32_t> candidateBegin;
    std::vector<glm::vec4> candidates;
};

struct RenderOptions {
    int threads = 0;  // 0: hardware concurrency. The result is identical for every count.
    // Run the general pipeline instead of the one specialized to the scene's effects (effects.h);
    // both give bit-identical images, this exists to show it and to time the difference.
    bool generalPipeline = false;
};

// Thread-safe: concurrent calls share nothing. Each calling thread keeps its working memory
// (primitives, edge table, band buffers: about 25 MB for a 512² frame of a 64×64-segment sphere)
// between calls, as a GL context keeps its own, and gives it back when the thread exits.
[[nodiscard]] RefImage render(const SceneDesc& scene, const Policy& policy, RenderOptions options = {});
// The same into `into`, reusing its storage: a caller rendering frame after frame (a benchmark)
// then allocates nothing per frame.
void render(const SceneDesc& scene, const Policy& policy, RenderOptions options, RefImage& into);
// The same from the scene already expanded (geometry.h: expandScene(scene)), as a GL backend
// receives it: tessellation is then not part of the call.
void render(const SceneDesc& scene, const ExpandedScene& expanded, const Policy& policy, RenderOptions options,
            RefImage& into);

}  // namespace glint
