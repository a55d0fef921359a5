// Primitive assembly (GL 2.1 §2.6.1, table 2.12 and ARB_provoking_vertex for the provoking
// vertex, Policy for the quad split), clipping (§2.12) and the face and culling of a polygon
// (§2.14.1 eq. 2.6, §3.5.1): a batch's shaded vertices become the points and triangles the
// rasterizer draws.
//
// Not implemented: lines and line loops, edge flags, user clip planes, glPolygonMode other than
// FILL, polygon offset and stipple, the raster position's clipping.
#pragma once

#include "pipeline/pipeline.h"
#include "pipeline/vertex_stage.h"

#include "glint/reference/geometry.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace glint::pipeline {

// One primitive as glBegin's mode groups the vertices: a triangle in polygon order (the winding
// GL sees) or a point (vertices[0]), with its provoking vertex, or a whole polygon.
struct AssembledPrimitive {
    std::array<std::size_t, 3> vertices{};
    std::size_t provoking = 0;
    bool wholePolygon = false;    // the batch's vertices 0 … polygonSize − 1, rasterized whole by the
    std::size_t polygonSize = 0;  // scanline-trapezoid method (`vertices` unused)
};

// The primitives of n vertices drawn with `mode`, each made when asked for (a batch has up to a
// million: listing them, 48 bytes each, held the other threads up for 3 % of a frame at 524 k
// triangles, and for ten times that in the first frames, which faulted the list's pages in).
// `clipping`: some vertex of the batch lies outside the clip volume (Policy::quadSplitWhenClipping).
class PrimitiveList {
public:
    PrimitiveList(Primitive mode, std::size_t n, const SceneDesc& scene, const Policy& policy, bool clipping);
    [[nodiscard]] std::size_t size() const { return size_; }
    // The k-th primitive (k < size()).
    [[nodiscard]] AssembledPrimitive operator[](std::size_t k) const;
    // Its primitive is one whole polygon (Policy::polygonMode = scanlineTrapezoid).
    [[nodiscard]] bool wholePolygon() const { return mode_ == Primitive::polygon && whole_ && size_ == 1; }

private:
    Primitive mode_;
    std::size_t n_, size_;
    bool last_;       // the provoking vertex is the last (ProvokingVertex::last)
    bool quadsLast_;  // so is a quad's (or Policy::quadsFollowProvokingVertex is off)
    bool mesaSplit_;  // QuadSplit::mesa
    bool whole_;      // PolygonMode::scanlineTrapezoid
};

// The primitives of one batch that some flipping vertex makes (RasterPrimitive::flips), with what
// their assembly needs to make them again in the decision frames (recolorBatch).
struct FlippingBatch {
    int batch = 0;
    bool clipping = false;                    // assembleBatch's: the quad split, and whether the clipper runs
    std::vector<AssembledPrimitive> sources;  // the assembled primitives, in order
    std::vector<std::size_t> firsts;          // each one's first RasterPrimitive in pipeline.primitives
    std::vector<std::uint32_t> inputs;        // the input vertices they use, ascending, each once
};

// The batch's primitives, clipped, face-determined and culled, written in submission order to
// pipeline.primitives from `used` on (a whole polygon also to pipeline.polygons); returns the end
// of what it wrote. The list is grown as needed but never shrunk: what lies past its `used` (a
// former frame's primitives, kept so that they need not be constructed again) is overwritten, and
// the caller cuts the list to its used length once the frame's batches are done. `shaded` and
// `vertices` are the vertex stage's (shadeVertices); `parts` is working space. Those of its
// primitives that flip are appended to `flipping` as one FlippingBatch, if there are any.
[[nodiscard]] std::size_t assembleBatch(Pipeline& pipeline, const DrawBatch& batch, int batchIndex,
                                        const std::vector<ShadedVertex>& shaded, const DistinctVertices& vertices,
                                        std::size_t used, std::vector<std::vector<RasterPrimitive>>& parts,
                                        std::vector<FlippingBatch>& flipping);

// A decision frame's primitives (render.cpp), from the reference frame's: the batch's flipping
// ones made again from `shaded`, the vertex stage's of flipping.inputs (shadeInputs), and what of
// them depends on the vertices' colours written over the frame's: their attributes, flat colour
// and plane magnitudes, and a whole polygon's attributes. Nothing else differs between the frames
// (ShadedVertex::flips). `slotOf` is working space: input vertex i is shaded[slotOf[i]].
void recolorBatch(Pipeline& pipeline, const DrawBatch& batch, const FlippingBatch& flipping,
                  const std::vector<ShadedVertex>& shaded, std::vector<std::uint32_t>& slotOf);

}  // namespace glint::pipeline
