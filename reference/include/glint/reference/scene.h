// SceneDesc: one scene as plain, validated values — GL state plus geometry, defaults applied.
//
// Both sides consume it: the reference renderer (render.h) and the GL backends (suite/). It is
// produced only by the scene loader (suite/scene_loader.h), which reports every bad key with its
// file position; nothing else parses scenes. Values are as the scene file gives them (lights in
// the space the scene names, transforms as a list of GL calls); expandScene() (geometry.h) turns
// them into eye-space lights and tessellated draw batches for both sides.
#pragma once

#include "glint/reference/policy.h"
#include "glint/reference/state.h"

#include <glm/glm.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace glint {

enum class FramebufferFormat { float32, rgba8 };
enum class ShadeModel { flat, smooth, phong };

// One fixed-function transform call, applied to the modelview in list order (post-multiplied,
// exactly as glTranslate/glRotate/glScale do).
struct TransformOp {
    enum class Kind { translate, rotate, scale };
    Kind kind = Kind::translate;
    glm::dvec3 v{0.0};   // translate/scale: the vector; rotate: the axis
    double angleDeg = 0;  // rotate only
};

struct Camera {
    enum class Projection { ortho, frustum, perspective };
    Projection projection = Projection::ortho;
    // ortho/frustum: l, r, b, t, n, f. perspective: fovy (degrees), n, f (aspect from the size).
    std::array<double, 6> params{-1, 1, -1, 1, -10, 10};
    bool lookAt = false;  // eye/center/up given: the view is gluLookAt(eye, center, up)
    glm::dvec3 eye{0, 0, 0}, center{0, 0, -1}, up{0, 1, 0};
};

enum class LightSpace {
    eye,     // glLightfv under the identity modelview
    world,   // glLightfv under the camera's view matrix
    object,  // glLightfv under view × the transform of the object LightDesc::object names
};

// A light as the scene writes it. `position` and `spotDirection` are in `space`, as glLightfv
// receives them; expandScene() transforms them into `light`'s eye-space positionEye and
// spotDirectionEye (lightToEye), which are left at their defaults here.
struct LightDesc {
    Light light;  // colours, attenuation and spot exponent and cutoff
    glm::dvec4 position{0.0, 0.0, 1.0, 0.0};
    glm::dvec3 spotDirection{0.0, 0.0, -1.0};
    LightSpace space = LightSpace::eye;
    std::size_t object = 0;  // space object: the index of the [[object]] the light is attached to
    // w ≠ 0 in any space: the modelview keeps w.
    [[nodiscard]] bool isPositional() const { return position.w != 0.0; }
};

enum class Primitive { points, triangles, triangleStrip, triangleFan, quads, quadStrip, polygon };

enum class NormalSource {
    given,              // `normals` array, issued with glNormal per vertex
    face,               // cross product of each primitive's first three vertices
    newell,             // Newell's area method over each primitive's vertices
    smooth,             // area-weighted average of the faces around each vertex
    smoothAngle,        // angle-weighted average
    parametric,         // ∂φ/∂u × ∂φ/∂v, analytic
    parametricNumeric,  // the same by central differences
    implicit,           // ∇f, analytic
    implicitNumeric,    // ∇f by central differences
};

enum class SurfaceKind { sphere, torus, ellipsoid, superquadric, metaballs };

struct Metaball {
    glm::dvec3 center{0.0};
    double radius = 0.5;  // field contribution r²/‖x − c‖² … see surfaces.h for the exact field
};

struct SurfaceDesc {
    SurfaceKind kind = SurfaceKind::sphere;
    double radius = 1.0;                    // sphere
    glm::dvec3 radii{1.0, 1.0, 1.0};        // ellipsoid and superquadric
    double majorRadius = 0.7;               // torus: R
    double minorRadius = 0.3;               // torus: r
    std::array<double, 2> exponents{1, 1};  // superquadric: ε1 (latitude), ε2 (longitude)
    std::array<int, 2> segments{32, 16};    // u (longitude), v (latitude) subdivisions
    std::vector<Metaball> balls;            // metaballs
    double threshold = 1.0;                 // metaballs: the iso-level
    int gridResolution = 32;                // metaballs: cells per axis of the marching grid
};

enum class DrawMode { triangles, points };

// glMaterial between two vertices of explicit geometry, inside glBegin … glEnd: from vertex
// `vertex` on (an index of the object's `vertices`), `face` takes the values given; the others
// keep theirs. Changes apply in list order.
struct MaterialChange {
    std::size_t vertex = 0;
    Face face = Face::frontAndBack;
    std::optional<Color> ambient, diffuse, specular, emission;
    std::optional<Exponent> shininess;
};

// One 2-D texture (GL 2.1 §3.8): an RGBA8 image, sampled GL_NEAREST, with its wrap modes and
// texture environment. Texel (i, j) is texels[j·width + i], row j = 0 at t = 0, the order
// glTexImage2D reads them in; its value in GL is each component k/255.
enum class TextureWrap { repeat, clampToEdge };
enum class TextureEnv { modulate, replace };  // GL_MODULATE, GL_REPLACE (§3.8.13, table 3.22)

struct TextureDesc {
    int width = 0, height = 0;
    std::vector<std::array<std::uint8_t, 4>> texels;
    TextureWrap wrapS = TextureWrap::repeat, wrapT = TextureWrap::repeat;
    TextureEnv env = TextureEnv::modulate;
};

struct ObjectDesc {
    Primitive primitive = Primitive::triangles;
    std::optional<SurfaceDesc> surface;  // present: a built-in surface, tessellated
    std::vector<glm::dvec3> vertices;    // explicit geometry, object space
    std::vector<glm::dvec3> normals;     // with NormalSource::given: one per vertex
    std::vector<Color> colors;           // empty, or one per vertex (glColor before each glVertex)
    std::optional<Color> color;          // one glColor for the whole object
    NormalSource normalSource = NormalSource::given;
    std::vector<TransformOp> transform;
    std::optional<Material> frontMaterial;  // per-object glMaterial; else the scene's
    std::optional<Material> backMaterial;
    std::vector<MaterialChange> materialChanges;  // explicit geometry only, sorted by vertex
    DrawMode draw = DrawMode::triangles;
    // A texture, bound and enabled (GL_TEXTURE_2D) for this object only. Its coordinates: explicit
    // geometry gives one (s, t) per vertex in `texcoords` (glTexCoord2d); a parametric surface
    // takes its own (u, v), scaled to [0, 1] (surfaces.h).
    std::optional<TextureDesc> texture;
    std::vector<glm::dvec2> texcoords;
};

struct Tolerance {
    double abs = 0;
    std::string reason;
};

// How a GL backend hands a batch's vertices to GL: a run option (glint check --draw), never a
// scene key. The reference draws the same vertices whatever the path, so it ignores it.
enum class DrawPath {
    immediate,  // glBegin, glColor/glNormal/glVertex per vertex, glEnd
    arrays,     // client vertex arrays, glDrawArrays
    elements,   // client vertex arrays over the batch's distinct vertices, glDrawElements
    vbo,        // the same in buffer objects, glDrawRangeElements from an element buffer
};

enum class FrontFace { ccw, cw };
enum class CullFace { none, front, back, frontAndBack };

struct SceneDesc {
    std::string path;         // the file it came from (for reports)
    std::string description;
    int width = 64, height = 64;
    FramebufferFormat framebuffer = FramebufferFormat::float32;
    DrawPath drawPath = DrawPath::immediate;  // set by the run, not the scene file
    Color background{0, 0, 0, 1};
    ShadeModel shadeModel = ShadeModel::smooth;
    bool lighting = true;     // GL_LIGHTING; off: the current colour passes through
    bool normalize = false;   // GL_NORMALIZE
    bool rescaleNormal = false;  // GL_RESCALE_NORMAL
    bool depthTest = true;    // GL_DEPTH_TEST with GL_LESS
    FrontFace frontFace = FrontFace::ccw;
    CullFace cullFace = CullFace::none;
    ProvokingVertex provokingVertex = ProvokingVertex::last;  // glProvokingVertex
    Camera camera;
    LightModel lightModel;
    std::vector<LightDesc> lights;  // GL_LIGHT0.. in order, at most 8
    Material frontMaterial;
    Material backMaterial;
    ColorMaterial colorMaterial;
    std::vector<ObjectDesc> objects;
    std::optional<Tolerance> tolerance;  // a scene's override, always with a reason
    std::vector<std::string> effects;    // what the author says the scene tests (checked)
};

}  // namespace glint
