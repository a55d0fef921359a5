// The working memory a Renderer keeps from frame to frame (render.h). A 512² frame of a
// 64×64-segment sphere needs about 25 MB of it; handing that back to the system after every frame
// made the next one fault it all in again (on a 2-core machine: a sixth of the frame's time, and
// one frame in three several times slower).
#pragma once

#include "pipeline/assembly.h"
#include "pipeline/band_pixels.h"
#include "pipeline/pipeline.h"
#include "pipeline/shared_edges.h"
#include "pipeline/vertex_stage.h"

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace glint::pipeline {

struct WorkingMemory {
    std::vector<RasterPrimitive> primitives;
    std::vector<ShadedVertex> shaded;
    DistinctVertices distinctVertices;
    std::vector<std::vector<RasterPrimitive>> primitiveParts;  // assembly: the chunks after the first
    EdgeTable edges;
    std::vector<FlippingBatch> flipping;  // the reference frame's, for the decision frames
    std::vector<std::vector<std::uint32_t>> bins;        // per band: the primitives that may touch it
    std::vector<BandCandidates> bandCandidates;  // per band: its ambiguous pixels' candidates
    std::vector<BandPixels> bandPixels;                  // per worker
    // Per worker of a decision frame (render.cpp): a band's primitives' columns, and those that
    // meet one run of flipping columns.
    std::vector<std::vector<std::array<int, 2>>> binColumns;
    std::vector<std::vector<std::uint32_t>> runBins;
};

}  // namespace glint::pipeline
