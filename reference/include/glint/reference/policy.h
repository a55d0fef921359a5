// Everything the GL specification leaves open, or where an implementation deviates from it, as a
// named choice. Profiles bundle the choices of one implementation; see shared/GL-FACTS.md for the
// sources of each Mesa entry.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace glint {

// (n ⊙ ĥ)^s with s = 0 and n ⊙ ĥ = 0: the spec's pow leaves 0^0 open.
enum class ZeroPowZero {
    one,   // C pow and Mesa's shininess-0 fast path: specular = s_cm·s_cl wherever n·VP > 0
    zero,  // llvmpipe's exp2(log2(0)·0) when LIT is used with shininess 0 on one face only
};

// Whether a vertex exactly on the cone's boundary (−VP·ŝ = cos cutoff) is lit.
enum class SpotBoundary {
    inclusive,  // the spec: inside iff −VP ⊙ ŝ ≥ cos(cutoff)
    strict,     // Mesa's generated vertex program: inside iff cos(cutoff) < −VP ⊙ ŝ
};

// The specular direction term.
enum class SpecularModel {
    blinnHalfway,      // GL: (n ⊙ ĥ)^s, ĥ = normalize(VP + VPe)
    phongReflection,   // the classic Phong model: (r ⊙ VPe)^s, r = 2(n·VP)n − VP
};

// How a quad (v0 v1 v2 v3) becomes two triangles.
enum class QuadSplit {
    mesa,  // (v0,v1,v3), (v1,v2,v3) — gallium draw module, keeps the provoking vertex v3
    fan,   // (v0,v1,v2), (v0,v2,v3)
};

// How a GL_POLYGON with more than three vertices is shaded.
enum class PolygonMode {
    fanFromV0,          // Mesa: triangles (v0, vi, vi+1), barycentric per triangle
    scanlineTrapezoid,  // the lecture's Gouraud: edge interpolation, then span interpolation
};

enum class Interpolation {
    perspective,  // llvmpipe: colour interpolated perspective-correctly (divide by w)
    linear,       // softpipe: colour interpolated linearly in window space
};

enum class ProvokingVertex { last, first };

// How the implementation evaluates the lighting powers x^s (shininess and spot exponent). The
// reference always takes C pow; the tolerance model (suite/compare.cpp) budgets the difference.
enum class PowEvaluation {
    libm,      // C pow, within an ulp: covered by the lighting rounding term
    exp2Log2,  // exp2(s·log2 x) from polynomial approximations, as llvmpipe builds it (lp_bld_arit.c)
};

// How the implementation sets up and evaluates an attribute's plane a0 + x·∂a/∂x + y·∂a/∂y in
// float (the rounding bound of each is derived in reference/src/pipeline/fragment.cpp, planeError).
enum class PlaneArithmetic {
    fusedAtPixel,  // llvmpipe: a0 + x·dadx + y·dady as two fused multiply-adds at the pixel
                   // (lp_bld_interp.c), times 1/w; budgeted 3 roundings of the plane's magnitude
    softpipeQuad,  // softpipe: a0 at the window origin from the float setup (sp_setup.c), evaluated
                   // unfused at the quad's corner, + dadx, + dady to its pixels, ÷ the 1/w plane
                   // (tgsi_exec.c eval_linear_coef / eval_perspective_coef, sp_fs_exec.c)
};

// Which way the driver's own window rows run, where a rounding bound depends on it (softpipe's
// planes are anchored at the vertex lowest in its y: fragment.cpp, above planeError). Gallium
// drivers draw a window-system framebuffer (FlipY, Y_0_TOP) with the viewport's y negated, y' = H
// − y (Mesa 22.3.6 st_atom_viewport.c; main/framebuffer.c sets FlipY on every window-system
// framebuffer, OSMesa's included), and a framebuffer object as GL's y runs. Measured on the drivers
// (suite/tests/softpipe_rows_test.cpp): softpipe's float planes reproduced bit for bit that way up.
enum class WindowRows {
    either,     // not known: a bound takes both
    bottomUp,   // as GL's window y (a framebuffer object)
    topDown,    // y' = H − y (OSMesa's buffer)
};

// How the implementation computes a vertex's window position before snapping it to its subpixel
// grid. GL leaves that arithmetic open (float, within its precision); it decides the snap only of
// a vertex within a rounding of a tie (half a grid step), and there, under
// planesThroughSnappedVertices, the interpolated values of the triangles around the vertex.
enum class WindowArithmetic {
    exact,            // the reference's double evaluation (the tie goes by it)
    swiftshaderFloat, // float: P·MV multiplied in float (Mesa's MVP state), the vertex program's
                      // ((x·c0 + y·c1) + z·c2) + w·c3, then SwiftShader's X0xF + (x·(1/w))·WxF in
                      // 1/16 px with the half-pixel offset (src/Pipeline/VertexRoutine.cpp,
                      // src/Device/Renderer.cpp), rounded to nearest even
};

// How a back light product (a_cm·a_cl, d_cm·d_cl, s_cm·s_cl of the back material) is formed when
// the back material varies per vertex (colour material tracking the back face, or glMaterial in
// the vertex stream) under two-sided lighting.
enum class BackLightProducts {
    spec,       // GL 2.1 §2.14.1 with §2.14.3's back material: every channel the back's
    mesa22_3,   // Mesa 22.3's vertex program (src/mesa/main/ffvertex_prog.c, build_lighting): the
                // product is a MUL with writemask X (`emit_op2(p, OPCODE_MUL, tmp, 1, ...)`) into
                // the temporary the front face's per-vertex product of the same rank just
                // released, so red is the back's and green, blue and alpha are that front
                // product's. Modelled where that front product is of the same term (the light's
                // same colour times the front material's); see pipeline/back_products.h
};

// Which edges own the pixel centres that lie exactly on them, in window coordinates (y up).
enum class FillConvention {
    topLeft,     // D3D/most GL implementations in a y-down frame
    bottomLeft,  // the same rule seen in GL's y-up window frame (llvmpipe with a y-flipped FB)
    topRight,    // softpipe through OSMesa, as measured by suite/fill_convention.h (Mesa 22.3.6)
    bottomRight,
};

// How the implementation normalizes GL_NORMALIZE's normal and the direction VP to a positional
// light (owned by the deviations scenes, scenes/deviations/). The spec asks for the unit vector;
// a float evaluation of v/‖v‖ loses it where v·v leaves float's normal range.
enum class VectorNormalization {
    safe,            // the unit vector for every finite non-zero v (vecmath.h: safeNormalize)
    rsqFlushToZero,  // Mesa: v·rsq(v·v) in float (ffvertex_prog.c: emit_normalize_vec3, DP3 RSQ
                     // MUL) with denormals flushed to zero (gallium's draw module sets FTZ/DAZ):
                     // v·v below 2^-126 is 0 and rsq(0) = ∞ (v becomes ±∞, or NaN where a
                     // component is 0); v·v past FLT_MAX is ∞ and v becomes 0 (lighting.h)
};

struct Policy {
    std::string name = "spec";
    ZeroPowZero zeroPowZero = ZeroPowZero::one;
    SpotBoundary spotBoundary = SpotBoundary::inclusive;
    bool clampSpotCosToZero = false;  // Mesa: cos(cutoff) is clamped to ≥ 0 before the comparison
    bool spotOnDirectional = true;    // the spec (and Mesa) apply the spot factor to w = 0 lights
    SpecularModel specularModel = SpecularModel::blinnHalfway;
    QuadSplit quadSplit = QuadSplit::mesa;
    // The split of quads in a batch (one glBegin/glEnd) with some vertex outside the clip volume:
    // Mesa's draw module then runs its pipeline, whose decomposition differs from the fast path.
    QuadSplit quadSplitWhenClipping = QuadSplit::mesa;
    PolygonMode polygonMode = PolygonMode::fanFromV0;
    Interpolation colorInterpolation = Interpolation::perspective;
    // Texture coordinates: perspective-correct in every implementation measured (llvmpipe and
    // softpipe alike; softpipe interpolates only colours linearly); `linear` exists for the
    // negative control that shows a screen-linear coordinate fails the perspective scenes.
    Interpolation texcoordInterpolation = Interpolation::perspective;
    FillConvention fillConvention = FillConvention::topLeft;
    int subpixelBits = 8;
    // --- Attribute-plane arithmetic (issue #14; the tolerance model only) ---
    // How the implementation sets up and evaluates an attribute's plane in float, which decides
    // the rounding bound on an interpolated value (fragment.cpp: planeError; texture.cpp;
    // suite/compare.cpp).
    PlaneArithmetic planeArithmetic = PlaneArithmetic::fusedAtPixel;
    WindowRows windowRows = WindowRows::either;  // the tolerance model only, like planeArithmetic
    PowEvaluation powEvaluation = PowEvaluation::libm;  // the tolerance model only, like planeArithmetic
    // GL_QUADS_FOLLOW_PROVOKING_VERTEX_CONVENTION (ARB_provoking_vertex): false makes quads and
    // quad strips use their last vertex under both conventions (Mesa's gallium drivers report
    // false: "GL quads don't follow provoking vertex convention", draw/draw_pipe_vbuf.c).
    bool quadsFollowProvokingVertex = true;
    // Whether the attribute planes (the barycentrics a colour, normal or position is interpolated
    // with, GL 2.1 §3.5.1) pass through the vertices as snapped to the subpixel grid instead of
    // through their exact window positions. GL leaves it open, within its subpixel precision; with
    // few subpixel bits it moves an interpolated value by up to (gradient × half a grid step).
    // SwiftShader sets up its planes from the snapped fixed-point positions
    // (src/Pipeline/SetupRoutine.cpp: x0 = Float(X0) / subPixF).
    bool planesThroughSnappedVertices = false;
    WindowArithmetic windowArithmetic = WindowArithmetic::exact;

    // --- The back light products (issue #15) ---
    // A lighting answer the spec has (not an open choice): conformant() keeps `spec`.
    BackLightProducts backLightProducts = BackLightProducts::spec;
    // --- Mesa's float vector arithmetic (scenes/deviations/) ---
    // GL_NORMALIZE of the vertex normal under fixed-function lighting (not the Phong program's,
    // which normalizes in GLSL) and VP of a positional light.
    VectorNormalization normalization = VectorNormalization::safe;
    // 0^0 of the specular term, (n ⊙ ĥ)^0 at n ⊙ ĥ = 0 < n·VP, where Mesa's shininess-0 fast path
    // is off: ffvertex_prog.c (make_state_key) sets material_shininess_is_zero, and then gives
    // specular = s_cm·s_cl wherever n·VP > 0 without a pow, only when the front shininess is 0 and,
    // under two-sided lighting, the back's too (neither given per vertex). Otherwise every face
    // goes through LIT and the driver's pow: llvmpipe's exp2(0·log2 0) is 0, softpipe's powf 1.
    // Applied by forShininess(); `zeroPowZero` stays the answer of the fast path.
    ZeroPowZero zeroPowZeroUnderLit = ZeroPowZero::one;

    // Profiles: "spec", "mesa-llvmpipe", "mesa-softpipe", "mesa-softpipe-fbo", "zink-lavapipe",
    // "zink-swiftshader".
    [[nodiscard]] static std::optional<Policy> profile(std::string_view name);
    [[nodiscard]] static std::vector<std::string> profileNames();

    // The spec's answer wherever the spec has one (lighting: spot boundary and clamping, spot on
    // directional lights, 0^0, the specular model) combined with `implementation`'s choices where
    // the spec leaves them open (quad split, polygon decomposition, colour interpolation, provoking
    // vertex, fill convention, subpixel bits) and its arithmetic, which the tolerance budgets
    // (interpolation rounding, pow evaluation, window arithmetic). A conformance run compares against this; a
    // deviation from it is recorded as an expectation and checked under the full profile.
    [[nodiscard]] static Policy conformant(const Policy& implementation);

    // This policy for a frame whose materials have these shininesses: zeroPowZero replaced by
    // zeroPowZeroUnderLit unless Mesa's shininess-0 fast path applies (front 0 and, with
    // two-sided lighting, back 0; `perVertex`: some shininess given between vertices).
    [[nodiscard]] Policy forShininess(double front, double back, bool twoSide, bool perVertex) const;
};

}  // namespace glint
