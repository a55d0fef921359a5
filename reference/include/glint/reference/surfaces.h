// Built-in surfaces and their tessellation (declarations; see surfaces.cpp for what is not implemented).
#pragma once

#include "glint/reference/scene.h"

#include <glm/glm.hpp>

#include <vector>

namespace glint {

// A tessellated surface in object space: `primitive` is triangles, one normal per position,
// computed by the requested NormalSource.
struct Mesh {
    Primitive primitive = Primitive::triangles;
    std::vector<glm::dvec3> positions;
    std::vector<glm::dvec3> normals;
};

// Throws std::invalid_argument when the method does not exist for the surface (parametric
// normals of metaballs, which are implicit only).
[[nodiscard]] Mesh tessellate(const SurfaceDesc& surface, NormalSource normals);

}  // namespace glint
