// From SceneDesc to what both renderers draw: matrices, eye-space lights, and draw batches.
//
// This is the one place where a scene's geometry is made concrete (surfaces tessellated, normals
// computed by the method the scene names, colours assigned), so the reference and the GL backends
// draw exactly the same vertices. The GL backend issues each batch with glBegin(primitive),
// glColor/glNormal/glVertex per vertex, under `modelview`; lights with glLightfv under the
// modelview the scene names (lightModelviews), which lightsEye reflects.
#pragma once

#include "glint/reference/scene.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace glint {

struct Vertex {
    glm::dvec3 position{0.0};  // object space
    glm::dvec3 normal{0.0, 0.0, 1.0};
    Color color{1.0, 1.0, 1.0, 1.0};
    glm::dvec2 texcoord{0.0};  // (s, t); GL's current texture coordinate starts at (0, 0, 0, 1)
};

// The materials an object's faces are lit with, before colour material: an object's [material]
// sets both faces, like glMaterial(GL_FRONT_AND_BACK), and its [material.back] then overrides
// the back; an object with neither has the scene's [material] and [material.back]. The one
// resolution: expansion, the effect set (effects.h) and the tolerance all take it from here.
struct FaceMaterials {
    Material front, back;
};
[[nodiscard]] FaceMaterials faceMaterials(const SceneDesc& scene, const ObjectDesc& object);
// Every pair of materials the object's vertices are lit with: faceMaterials first, then the state
// after each of its material changes, in order.
[[nodiscard]] std::vector<FaceMaterials> vertexMaterials(const SceneDesc& scene, const ObjectDesc& object);

struct DrawBatch {
    Primitive primitive = Primitive::triangles;  // as GL is told; may differ from the object's
                                                 // (face normals on a strip become triangles)
    std::vector<Vertex> vertices;
    glm::dmat4 modelview{1.0};                   // view × object transforms
    Material front, back;
    // Material changes between vertices (MaterialChange): vertex i is lit with
    // materials[materialOf[i]], and materials[0] is {front, back}. Both empty when the batch has
    // one material throughout.
    std::vector<FaceMaterials> materials;
    std::vector<std::uint32_t> materialOf;
    bool perVertexColor = false;  // issue glColor before each vertex (else `vertices[0].color` once)
    DrawMode draw = DrawMode::triangles;
    // The object's texture: bound and GL_TEXTURE_2D enabled for this batch only, with each
    // vertex's texcoord issued (glTexCoord2d or a texture-coordinate array). None: disabled.
    std::optional<TextureDesc> texture;
};

struct ExpandedScene {
    glm::dmat4 projection{1.0};
    glm::dmat4 view{1.0};
    std::vector<Light> lightsEye;  // GL_LIGHT0.. as stored by glLightfv (eye coordinates)
    // The modelview each light is specified under (lightModelview): the GL backend loads it and
    // issues the scene's own position and spot direction, so that GL does the transform.
    std::vector<glm::dmat4> lightModelviews;
    std::vector<DrawBatch> batches;
};

// glOrtho / glFrustum / gluPerspective (aspect = width/height) as GL composes them.
[[nodiscard]] glm::dmat4 projectionMatrix(const Camera& camera, int width, int height);
// gluLookAt(eye, center, up), or the identity when the camera has no look-at.
[[nodiscard]] glm::dmat4 viewMatrix(const Camera& camera);
// The transform list applied to the identity, each op post-multiplied like its GL call.
[[nodiscard]] glm::dmat4 transformMatrix(const std::vector<TransformOp>& ops);
// The modelview in force when the light is specified: the identity (space eye), the view (world),
// or view × the transform of the object it is attached to (object; std::invalid_argument when
// `objects` has no such object).
[[nodiscard]] glm::dmat4 lightModelview(const LightDesc& desc, const glm::dmat4& view,
                                        const std::vector<ObjectDesc>& objects);
// What glLightfv stores under `modelview` (GL 2.1 §2.14.2): the position transformed by it, the
// spot direction by its upper left 3×3.
[[nodiscard]] Light lightUnder(const LightDesc& desc, const glm::dmat4& modelview);
// lightUnder(desc, lightModelview(desc, view, objects)).
[[nodiscard]] Light lightToEye(const LightDesc& desc, const glm::dmat4& view,
                               const std::vector<ObjectDesc>& objects = {});


// Throws std::invalid_argument for a combination the scene loader should have rejected.
[[nodiscard]] ExpandedScene expandScene(const SceneDesc& scene);

}  // namespace glint
