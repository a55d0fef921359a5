// Rasterization of one band of rows and what happens at each fragment: GL 2.1 §3.3 (points of
// size 1) and §3.5 (polygons: raster.h decides coverage), §3.5.1 (attribute interpolation,
// eq. 3.6; the scanline-trapezoid method for n > 3), §2.14.7 (flat shading), Phong shading per
// fragment, texturing (texture.h), §3.9 (the colour sum), §4.1.6 (the depth test, GL_LESS only) and §2.1.5 (the
// conversion to a fixed-point framebuffer). Beside the reference's own result each pixel keeps
// every value GL may leave there (the candidate sets, RefImage).
//
// Not implemented: lines, wide and antialiased points, texturing beyond texture.h's, fog, the alpha, stencil and
// scissor tests, blending, dithering, logic ops, depth functions other than GL_LESS, masks,
// multisampling, polygon stipple and offset.
#pragma once

#include "pipeline/band_pixels.h"
#include "pipeline/pipeline.h"

#include "glint/reference/raster.h"
#include "glint/reference/render.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace glint::pipeline {

// The specialized Phong fragment for kernel mask `mask` (effects.h), for scenes without colour
// material.
[[nodiscard]] PhongFragmentFn specializedPhongFragment(unsigned mask);

// The magnitudes of a primitive's attribute planes (RasterPrimitive::planes), which bound their
// interpolation's rounding at its fragments; zero for a point, and for flat shading (nothing is
// interpolated).
[[nodiscard]] PlaneMagnitudes primitivePlaneMagnitudes(const Pipeline& pipeline, const RasterPrimitive& prim);

// Draws the primitives `bin` (indices into pipeline.primitives, in submission order) into the
// band `window`, whose pixels start out in `pixels` reset.
void rasterizeBand(const Pipeline& pipeline, const std::vector<std::uint32_t>& bin, const raster::Grid& grid,
                   const raster::Window& window, BandPixels& pixels);

// The band's pixels [begin, end) (indices within the band, whose first pixel is `first` of the
// image) into out.color, out.coverage and out.sensitivity (the largest of its candidates'), with
// the candidates of its ambiguous pixels and their sensitivities appended to `band` and their
// offsets in it in out.candidateBegin; for a fixed-point frame also the unrounded values
// (out.unrounded, and band.unrounded). They are left reset (BandPixels::take): once every pixel
// rasterizeBand's windows reached is resolved, the band is ready for the next (markTaken).
void resolveBand(const Pipeline& pipeline, BandPixels& pixels, std::size_t first, std::size_t begin, std::size_t end,
                 glm::vec4 background, RefImage& out, BandCandidates& band);

// Float → unorm8 rounds to nearest (§2.1.5). Always inlined: a vec4 returned from a call comes back
// in two registers and is reassembled through memory, a store-forwarding stall per pixel.
[[gnu::always_inline]] inline glm::vec4 quantize(glm::vec4 c, FramebufferFormat fb) {
    if (fb == FramebufferFormat::float32) return c;
    for (int i = 0; i < 4; ++i) c[i] = std::nearbyint(std::clamp(c[i], 0.0f, 1.0f) * 255.0f) / 255.0f;
    return c;
}

}  // namespace glint::pipeline
