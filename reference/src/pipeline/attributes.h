// The attributes a vertex carries to the fragments of its primitives, interpolated by the
// clipper (GL 2.1 §2.14.8) and across the primitive (§3.5.1, eq. 3.6), in one fixed layout of
// 18 floats: 16 of colours (Gouraud) or lighting inputs (Phong), then the texture coordinate.
//
// Not carried: r and q of the texture coordinate (always 0 and 1), fog coordinates, point sizes;
// colour index mode.
#pragma once

#include "glint/reference/lighting.h"

#include <glm/glm.hpp>

#include <array>
#include <cstddef>

namespace glint::pipeline {

constexpr std::size_t kAttrs = 18;
using Attrs = std::array<float, kAttrs>;

// Gouraud shading: the front and back primary and secondary colours (§2.14.1), so that the face
// a primitive shows can pick its pair after assembly (§2.14.1, two-sided lighting).
namespace gouraud {
constexpr std::size_t frontPrimary = 0, frontSecondary = 4, backPrimary = 8, backSecondary = 12;
}
// Phong shading: eye position, eye normal and the current colour (for colour material, §2.14.3).
namespace phong {
constexpr std::size_t position = 0, normal = 3, color = 6;
}

// Texture unit 0's (s, t), for both shadings (texture.h). Always interpolated perspective-correctly.
namespace texcoord {
constexpr std::size_t s = 16, t = 17;
}

inline glm::vec4 toVec4(const Vec4<float>& v) { return glm::vec4(v.x, v.y, v.z, v.w); }

inline void store(Attrs& a, std::size_t at, const Vec4<float>& v) {
    for (int i = 0; i < 4; ++i) a[at + std::size_t(i)] = v[i];
}
inline Vec4<float> load4(const Attrs& a, std::size_t at) { return {a[at], a[at + 1], a[at + 2], a[at + 3]}; }
inline Vec3<float> load3(const Attrs& a, std::size_t at) { return {a[at], a[at + 1], a[at + 2]}; }

}  // namespace glint::pipeline
