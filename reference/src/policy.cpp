#include "glint/reference/policy.h"

namespace glint {

std::optional<Policy> Policy::profile(std::string_view name) {
    Policy p;
    if (name == "spec") return p;
    // Mesa's generated fixed-function vertex program (ffvertex_prog.c) and the gallium draw
    // module; see shared/GL-FACTS.md for each item's source.
    p.spotBoundary = SpotBoundary::strict;
    p.clampSpotCosToZero = true;
    p.quadSplit = QuadSplit::mesa;
    p.polygonMode = PolygonMode::fanFromV0;
    p.subpixelBits = 8;
    p.quadsFollowProvokingVertex = false;
    if (name == "mesa-llvmpipe") {
        p.name = "mesa-llvmpipe";
        p.colorInterpolation = Interpolation::perspective;
        return p;
    }
    if (name == "mesa-softpipe") {
        p.name = "mesa-softpipe";
        p.colorInterpolation = Interpolation::linear;
        return p;
    }
    return std::nullopt;
}

std::vector<std::string> Policy::profileNames() { return {"spec", "mesa-llvmpipe", "mesa-softpipe"}; }

}  // namespace glint
