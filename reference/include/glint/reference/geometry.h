// From SceneDesc to what both renderers draw: matrices, eye-space lights, and draw batches.
//
// This is the one place where a scene's geometry is made concrete (surfaces tessellated, normals
// computed by the method the scene names, colours assigned), so the reference and the GL backends
// draw exactly the same vertices. The GL backend issues each batch with glBegin(primitive),
// glColor/glNormal/glVertex per vertex, under `modelview`; lights with glLightfv under the
// modelview the scene names, which lightsEye already reflects.
#pragma once

#include "glint/reference/scene.h"

#include <glm/glm.hpp>

#include <vector>

namespace glint {

struct Vertex {
    glm::dvec3 position{0.0};  // object space
    glm::dvec3 normal{0.0, 0.0, 1.0};
    Color color{1.0, 1.0, 1.0, 1.0};
};

struct DrawBatch {
    Primitive primitive = Primitive::triangles;  // as GL is told; may differ from the object's
                                                 // (face normals on a strip become triangles)
    std::vector<Vertex> vertices;
    glm::dmat4 modelview{1.0};                   // view × object transforms
    Material front, back;
    bool perVertexColor = false;  // issue glColor before each vertex (else `vertices[0].color` once)
    DrawMode draw = DrawMode::triangles;
};

struct ExpandedScene {
    glm::dmat4 projection{1.0};
    glm::dmat4 view{1.0};
    std::vector<Light> lightsEye;  // GL_LIGHT0.. as stored by glLightfv (eye coordinates)
    std::vector<DrawBatch> batches;
};

// glOrtho / glFrustum / gluPerspective (aspect = width/height) as GL composes them.
[[nodiscard]] glm::dmat4 projectionMatrix(const Camera& camera, int width, int height);
// gluLookAt(eye, center, up), or the identity when the camera has no look-at.
[[nodiscard]] glm::dmat4 viewMatrix(const Camera& camera);
// The transform list applied to the identity, each op post-multiplied like its GL call.
[[nodiscard]] glm::dmat4 transformMatrix(const std::vector<TransformOp>& ops);
// What glLightfv stores: position and spot direction transformed by the modelview in force.
[[nodiscard]] Light lightToEye(const LightDesc& desc, const glm::dmat4& view);

// The materials an object's faces are lit with, before colour material: an object's [material]
// sets both faces, like glMaterial(GL_FRONT_AND_BACK), and its [material.back] then overrides
// the back; an object with neither has the scene's [material] and [material.back]. The one
// resolution: expansion, the effect set (effects.h) and the tolerance all take it from here.
struct FaceMaterials {
    Material front, back;
};
[[nodiscard]] FaceMaterials faceMaterials(const SceneDesc& scene, const ObjectDesc& object);

// Throws std::invalid_argument for a combination the scene loader should have rejected.
[[nodiscard]] ExpandedScene expandScene(const SceneDesc& scene);

}  // namespace glint
