// Policy::backLightProducts = mesa22_3: which of a batch's back light products Mesa 22.3 forms
// wrongly, and the back face's lighting with them.
//
// Mesa's generated vertex program (src/mesa/main/ffvertex_prog.c, build_lighting) takes a light
// product a_cm·a_cl, d_cm·d_cl or s_cm·s_cl from its precomputed STATE_LIGHTPROD constant when the
// material is constant, and computes it per vertex when the material is a vertex attribute: the
// colour (colour material, VERT_ATTRIB_COLOR0 varying) or a glMaterial value in the vertex stream
// (VERT_ATTRIB_MAT). Per light, the front face's per-vertex products are MULs into fresh
// temporaries (get_temp: the lowest free), released after the front sum; the back face's are
// `MUL tmp.x` (writemask 1) into temporaries taken the same way, so the k-th per-vertex back
// product lands in the register of the k-th per-vertex front product: red is the back's, green,
// blue and alpha that front product's (when it is of the same term: the front material's channels
// times the same light colour), or, with fewer per-vertex front products than back ones, a register
// nothing wrote (NIR `undefined`: llvmpipe and softpipe give different values, and llvmpipe another
// one when unrelated state changes the code around it). Only the first case is modelled; the
// others keep the spec's value, and a scene that shows them is a known failure.
//
// Whether Mesa sees a material as per-vertex is decided by vbo's immediate-mode buffer from the
// harness's call sequence (suite/src/gl_scene.cpp: both faces' five glMaterial calls before each
// batch, outside glBegin/glEnd; colour per vertex or once before glBegin; glMaterial between
// vertices for material changes): see mesaPerVertexProducts().
//
// Not modelled: a k-th back product whose k-th front product is of another term (e.g. colour
// material on the front ambient, a per-vertex back diffuse: the back diffuse reads
// (d_cm.r·d_cl.r, a_cm.g·a_cl.g, a_cm.b·a_cl.b) of the front, measured), which is not a material
// substitution; the decision intervals (decisions.h) of a flippable back-facing vertex, which keep
// the spec's back material.
#pragma once

#include "pipeline/pipeline.h"

#include "glint/reference/lighting.h"

#include <array>
#include <cstddef>
#include <vector>

namespace glint::pipeline {

// Which light products (ambient, diffuse, specular) each face computes per vertex in a batch.
struct PerVertexProducts {
    std::array<bool, 3> front{}, back{};
};

// Mesa 22.3 with the harness's calls: the batch's per-vertex products. A product is per vertex
// when colour material tracks it and COLOR0 is a vertex attribute (per-vertex colours; or the
// one colour before glBegin still in vbo's vertex format), or when glMaterial sets it (not
// tracked) and the MAT attributes are in the vertex format: the batch changes materials between
// vertices (glMaterial inside glBegin/glEnd: on every draw path, which then draws with
// glArrayElement), or, drawn in immediate mode, it is not the first batch and vbo kept the
// previous batch's vertex format (carriedVertexFormat()).
[[nodiscard]] PerVertexProducts mesaPerVertexProducts(const SceneDesc& scene, const ExpandedScene& expanded,
                                                      std::size_t batch);
// The same for every batch, in order, from one replay (the vertex stage's, once per frame: a replay
// per batch would be quadratic in the batches).
[[nodiscard]] std::vector<PerVertexProducts> mesaPerVertexProducts(const SceneDesc& scene, const ExpandedScene& expanded);

// The back terms whose product Mesa takes green, blue and alpha of from the front product of the
// same term: the k-th per-vertex back term where the k-th per-vertex front term is the same term.
[[nodiscard]] std::array<bool, 3> mesaBackFromFront(const PerVertexProducts& products);

// The back face's lit colour at a vertex with the terms of `fromFront` formed as Mesa forms them
// (mesaBackLightProducts, lighting.h): `back` and `front` are the faces' materials after colour
// material, `nBack` the back normal (−n).
[[nodiscard]] LitColor<float> lightBackMesa(const Pipeline& pipeline, const Vec3<float>& vEye,
                                            const Vec3<float>& nBack, const Material& back, const Material& front,
                                            std::array<bool, 3> fromFront);

}  // namespace glint::pipeline
