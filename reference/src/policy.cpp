#include "glint/reference/policy.h"

namespace glint {

std::optional<Policy> Policy::profile(std::string_view name) {
    Policy p;
    if (name == "spec") return p;
    // Mesa's generated fixed-function vertex program (ffvertex_prog.c) and the gallium draw
    // module; see shared/GL-FACTS.md for each item's source.
    p.spotBoundary = SpotBoundary::strict;
    p.clampSpotCosToZero = true;
    // Measured on llvmpipe (scenes/shading/quads_smooth.toml, gouraud_perspective.toml): quads
    // split along v0–v2 (a fan) when the batch needs no clipping, and as the draw module's
    // pipeline decomposes them, (v0,v1,v3),(v1,v2,v3), when some vertex lies outside the clip
    // volume (draw_decompose_tmp.h, as GL-FACTS.md says).
    p.quadSplit = QuadSplit::fan;
    p.quadSplitWhenClipping = QuadSplit::mesa;
    p.polygonMode = PolygonMode::fanFromV0;
    p.subpixelBits = 8;
    p.quadsFollowProvokingVertex = false;
    // llvmpipe's pow; softpipe is budgeted the same (GL-FACTS.md measured llvmpipe's error).
    p.powEvaluation = PowEvaluation::exp2Log2;
    // Every profile here runs Mesa 22.3's fixed-function vertex program (zink too): its back light
    // products of a per-vertex back material are red-only (ffvertex_prog.c, build_lighting).
    p.backLightProducts = BackLightProducts::mesa22_3;
    // GL_NORMALIZE and VP as v·rsq(v·v) in float, denormals flushed (measured on llvmpipe and
    // softpipe alike, and on zink over lavapipe and SwiftShader, which run the same program:
    // scenes/deviations/normalize_tiny_huge, light_1e-30_from_vertex).
    p.normalization = VectorNormalization::rsqFlushToZero;
    // Fill conventions and subpixel bits as measured by detectFillConvention() and
    // GL_SUBPIXEL_BITS on Mesa 22.3.6 (suite/tests/osmesa_backend_test.cpp asserts them).
    if (name == "mesa-llvmpipe") {
        p.name = "mesa-llvmpipe";
        p.colorInterpolation = Interpolation::perspective;
        p.fillConvention = FillConvention::bottomLeft;  // top-left in llvmpipe's y-down raster
        p.subpixelBits = 8;                             // FIXED_ORDER 8 (lp_rast.h)
        // LIT's pow(0, 0) off the shininess-0 fast path (scenes/deviations/shininess_0_front_only).
        p.zeroPowZeroUnderLit = ZeroPowZero::zero;
        return p;
    }
    // mesa-softpipe-fbo: softpipe drawing into a framebuffer object (the EGL backend), where its
    // rows are not flipped as OSMesa's are: measured bottomRight (suite/tests/egl_backend_test.cpp).
    if (name == "mesa-softpipe" || name == "mesa-softpipe-fbo") {
        p.name = std::string(name);
        // Measured: softpipe on Mesa 22.3.6 interpolates colours perspective-correctly too
        // (scenes/shading/gouraud_perspective.toml fails by 0.44 under `linear`), although
        // GL-FACTS.md reads sp_state_derived.c as linear.
        p.colorInterpolation = Interpolation::perspective;
        p.fillConvention = name == "mesa-softpipe" ? FillConvention::topRight : FillConvention::bottomRight;
        p.subpixelBits = 4;
        // softpipe draws every quad through the draw module's pipeline (measured).
        p.quadSplit = QuadSplit::mesa;
        // Its planes' float setup and unfused per-quad evaluation (fragment.cpp: planeError),
        // anchored at the vertex lowest in its own rows: OSMesa's window-system buffer runs
        // top-down, a framebuffer object bottom-up (policy.h: WindowRows).
        p.planeArithmetic = PlaneArithmetic::softpipeQuad;
        p.windowRows = name == "mesa-softpipe" ? WindowRows::topDown : WindowRows::bottomUp;
        return p;
    }
    // zink: Mesa's GL on Vulkan. Vulkan has no quads; zink's are split (v0,v1,v3),(v1,v2,v3) and
    // follow the provoking-vertex convention (measured on lavapipe and on SwiftShader alike:
    // scenes/shading/quads_smooth.toml, flat_quads_first.toml, flat_quad_strip_first.toml).
    if (name == "zink-lavapipe" || name == "zink-swiftshader") {
        p.name = std::string(name);
        p.colorInterpolation = Interpolation::perspective;
        p.fillConvention = FillConvention::bottomLeft;
        p.quadSplit = QuadSplit::mesa;
        p.quadsFollowProvokingVertex = true;
        p.subpixelBits = 8;  // lavapipe rasterizes as llvmpipe does
        // lavapipe's pow is llvmpipe's: 0^0 = 0 off the shininess-0 fast path (measured; SwiftShader's is 1).
        if (name == "zink-lavapipe") p.zeroPowZeroUnderLit = ZeroPowZero::zero;
        if (name == "zink-swiftshader") {
            // Google's SwiftShader as Chromium builds it (SWIFTSHADER_LEGACY_PRECISION): vertices
            // snapped to 4 subpixel bits (src/Vulkan/VkConfig.hpp: SUBPIXEL_PRECISION_BITS), and
            // the attribute planes set up from the snapped positions (src/Pipeline/SetupRoutine.cpp).
            p.subpixelBits = 4;
            p.planesThroughSnappedVertices = true;
            // Window positions in float as Mesa's vertex program and SwiftShader's vertex routine
            // compute them: it decides the snap of a vertex near a tie (material/shininess_0_5 and
            // _10_5: four vertices of the rotated sphere at 16·y = 668.5 + 1e-7; surfaces/metaballs).
            p.windowArithmetic = WindowArithmetic::swiftshaderFloat;
        }
        return p;
    }
    return std::nullopt;
}

Policy Policy::conformant(const Policy& implementation) {
    Policy p;  // the spec's lighting answers
    p.name = implementation.name + "+spec-lighting";
    p.quadSplit = implementation.quadSplit;
    p.quadSplitWhenClipping = implementation.quadSplitWhenClipping;
    p.polygonMode = implementation.polygonMode;
    p.colorInterpolation = implementation.colorInterpolation;
    p.quadsFollowProvokingVertex = implementation.quadsFollowProvokingVertex;
    p.planesThroughSnappedVertices = implementation.planesThroughSnappedVertices;
    p.windowArithmetic = implementation.windowArithmetic;
    p.fillConvention = implementation.fillConvention;
    p.subpixelBits = implementation.subpixelBits;
    p.planeArithmetic = implementation.planeArithmetic;
    p.windowRows = implementation.windowRows;
    p.powEvaluation = implementation.powEvaluation;
    return p;
}

Policy Policy::forShininess(double front, double back, bool twoSide, bool perVertex) const {
    Policy p = *this;
    const bool fastPath = !perVertex && front == 0 && (!twoSide || back == 0);
    if (!fastPath) p.zeroPowZero = zeroPowZeroUnderLit;
    return p;
}

std::vector<std::string> Policy::profileNames() { return {"spec", "mesa-llvmpipe", "mesa-softpipe", "mesa-softpipe-fbo", "zink-lavapipe", "zink-swiftshader"}; }

}  // namespace glint
