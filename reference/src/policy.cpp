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
    // Fill conventions and subpixel bits as measured by detectFillConvention() and
    // GL_SUBPIXEL_BITS on Mesa 22.3.6 (suite/tests/osmesa_backend_test.cpp asserts them).
    if (name == "mesa-llvmpipe") {
        p.name = "mesa-llvmpipe";
        p.colorInterpolation = Interpolation::perspective;
        p.fillConvention = FillConvention::bottomLeft;  // top-left in llvmpipe's y-down raster
        p.subpixelBits = 8;                             // FIXED_ORDER 8 (lp_rast.h)
        return p;
    }
    if (name == "mesa-softpipe") {
        p.name = "mesa-softpipe";
        p.colorInterpolation = Interpolation::linear;
        p.fillConvention = FillConvention::topRight;
        p.subpixelBits = 4;
        return p;
    }
    return std::nullopt;
}

Policy Policy::conformant(const Policy& implementation) {
    Policy p;  // the spec's lighting answers
    p.name = implementation.name + "+spec-lighting";
    p.quadSplit = implementation.quadSplit;
    p.polygonMode = implementation.polygonMode;
    p.colorInterpolation = implementation.colorInterpolation;
    p.provokingVertex = implementation.provokingVertex;
    p.quadsFollowProvokingVertex = implementation.quadsFollowProvokingVertex;
    p.fillConvention = implementation.fillConvention;
    p.subpixelBits = implementation.subpixelBits;
    return p;
}

std::vector<std::string> Policy::profileNames() { return {"spec", "mesa-llvmpipe", "mesa-softpipe"}; }

}  // namespace glint
