// The texture stage of a fragment: GL 2.1 §3.8.7 (the wrap modes GL_REPEAT and GL_CLAMP_TO_EDGE),
// §3.8.8 (GL_NEAREST: the texel at (floor(u), floor(v)), u = s·w_t, v = t·h_t), §3.8.13 (the
// texture environment of an RGBA texture, table 3.22: GL_MODULATE C = C_f·C_t, A = A_f·A_t;
// GL_REPLACE C = C_t, A = A_t), applied to the primary colour; the colour sum (§3.9) then adds the
// secondary colour after texturing (fragment.cpp).
//
// The texel GL selects depends on the floor of a coordinate GL computes in float: a pixel whose u
// (or v) lies within its error bound of a texel boundary may get either texel. selectTexels()
// returns the reference's own texel and every other texel within the bound; the fragment stage
// turns each into a candidate colour of the pixel (RefImage's ambiguity sets), exactly as a pixel
// near a triangle edge gets both sides' colours. TexcoordBound says what the bound holds.
//
// Not implemented: 1-D, 3-D and cube textures, mipmaps and every filter but GL_NEAREST, the wrap
// modes GL_CLAMP, GL_CLAMP_TO_BORDER and GL_MIRRORED_REPEAT, borders, texture formats other than
// RGBA8, the environments GL_DECAL, GL_BLEND, GL_ADD and GL_COMBINE, the texture matrix (always the
// identity), r and q coordinates (0 and 1), more than one texture unit, texturing of points and
// of flat-shaded primitives (expandScene refuses both).
#pragma once

#include "pipeline/pipeline.h"

#include "glint/reference/raster.h"
#include "glint/reference/scene.h"

#include <glm/glm.hpp>

#include <vector>

namespace glint::pipeline {

// The texel's value as GL holds it: each component k/255 (unorm8, §2.1.5 in reverse).
[[nodiscard]] glm::vec4 texelValue(const TextureDesc& texture, int i, int j);

// The texel index of integer part `cell` (floor(u)) along an axis of `size` texels: REPEAT keeps
// cell mod size (GL uses the fractional part of s), CLAMP_TO_EDGE clamps to [0, size − 1] (s is
// clamped to [1/2N, 1 − 1/2N]).
[[nodiscard]] int wrapTexel(TextureWrap wrap, double cell, int size);

struct TexelChoice {
    glm::vec4 own{0.0f};            // the texel at the reference's own (s, t)
    std::vector<glm::vec4> others;  // the other values GL may select, each ≠ own, each once
};

// The texels GL_NEAREST may select at (s, t) when GL's s and t are within errS and errT of them.
[[nodiscard]] TexelChoice selectTexels(const TextureDesc& texture, double s, double t, double errS, double errT);

// The rounding that softpipe's float setup of a plane's gradients (sp_setup.c) adds to a value
// interpolated through f at the primitive's vertices, in units of 2^-24 (the derivation is in
// fragment.cpp, above planeError), as the texture coordinates' bound takes it: the gradients'
// error times the distance from vmin, the largest over every vertex as vmin (the colour planes'
// softpipePlaneRounding takes only those that can be, and the error along the edges where that is
// smaller); 0 for a triangle of zero area, which has no plane.
[[nodiscard]] double softpipeGradientError(const RasterPrimitive& prim, const std::array<double, 3>& f);

// softpipe's whole rounding of the plane through f (setup, evaluation at the quad and the
// gradients' term; fragment.cpp, above planeError), in units of 2^-24, from the plane's own a0
// and products at each vertex that may be vmin, its rows running `rows` in a window of `height`
// (WindowRows::either: the larger of both ways); `premultiplied`: f holds the float products
// f_i·(1/w_i). −1 for a triangle of zero area.
[[nodiscard]] double softpipePlaneRounding(const RasterPrimitive& prim, const std::array<double, 3>& f, int height,
                                           int subpixelBits, bool premultiplied, WindowRows rows);

// The texture environment of an RGBA texture (table 3.22) on the fragment's primary colour.
[[nodiscard]] Vec4<float> textureEnvironment(TextureEnv env, const Vec4<float>& fragment, const glm::vec4& texel);

// A fragment's texture coordinate, interpolated as GL interpolates it (perspective-correct, eq.
// 3.6, unless Policy::texcoordInterpolation says otherwise), and the bound on how far GL's may be
// from it:
//   - rounding: GL evaluates the planes of s/w and 1/w in float and divides; each plane's error is
//     the colour model's interpolation term (fragment.cpp, planeError; Policy::planeArithmetic):
//     3·2^-24 times the magnitude of its terms on llvmpipe, so s is off by ≤ 3·2^-24·(mag(s/w) +
//     |s|·mag(1/w))·w; on softpipe 2^-24·((9·mag(s/w) + G(s/w)) + |s|·(8·mag(1/w) + G(1/w)))·w +
//     3·2^-24·|s|, G the gradients' term (softpipeGradientError);
//   - vertex positions: GL's window positions are within err_k of the reference's; moving vertex k
//     by d moves the value at the pixel as the plane at (pixel − μ_k·d), so s is off by
//     ≤ |∇s|·Σ_k |μ_k|·err_k, ∇s the window gradient of s at the fragment;
//   - the float product u = s·w_t and, for REPEAT with a non-power-of-two size, the fraction
//     taken before the product: 2·2^-24·(|s| + 1) in s.
struct TexcoordBound {
    double s = 0, t = 0;        // the reference's coordinate
    double errS = 0, errT = 0;  // GL's s and t lie within these of it
};
// `attrs`: the fragment's interpolated attributes (used for polygons drawn whole by the
// scanline-trapezoid method, whose coordinates come from there).
[[nodiscard]] TexcoordBound texcoordAt(const Pipeline& pipeline, const RasterPrimitive& prim,
                                       const raster::Fragment& f, const Attrs& attrs);

}  // namespace glint::pipeline
