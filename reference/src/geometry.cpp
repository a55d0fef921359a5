// Matrices as the GL calls build them, lights as glLightfv stores them, and draw batches.
//
// Not implemented here: normals of built-in surfaces (surfaces.cpp's tessellate() computes them by
// the parametric/implicit methods); parametric or implicit normals of explicit geometry, which
// have no surface to differentiate (std::invalid_argument).
#include "glint/reference/geometry.h"

#include "glint/reference/lighting.h"
#include "glint/reference/normals.h"
#include "glint/reference/surfaces.h"

#include <cmath>
#include <map>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>

namespace glint {
namespace {

// A matrix written row by row, the way the GL spec prints it; glm stores columns.
glm::dmat4 rows(const std::array<double, 16>& r) {
    glm::dmat4 m(0.0);
    for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 4; ++col) m[col][row] = r[std::size_t(row * 4 + col)];
    return m;
}

// GL 2.1 §2.11.2, glOrtho.
glm::dmat4 ortho(double l, double r, double b, double t, double n, double f) {
    return rows({2 / (r - l), 0, 0, -(r + l) / (r - l),  //
                 0, 2 / (t - b), 0, -(t + b) / (t - b),  //
                 0, 0, -2 / (f - n), -(f + n) / (f - n), //
                 0, 0, 0, 1});
}

// GL 2.1 §2.11.2, glFrustum.
glm::dmat4 frustum(double l, double r, double b, double t, double n, double f) {
    return rows({2 * n / (r - l), 0, (r + l) / (r - l), 0,  //
                 0, 2 * n / (t - b), (t + b) / (t - b), 0,  //
                 0, 0, -(f + n) / (f - n), -2 * f * n / (f - n), //
                 0, 0, -1, 0});
}

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

// GL 2.1 §2.11.2, glRotate: R = u·uᵀ + cos θ (I − u·uᵀ) + sin θ S, u the normalized axis.
glm::dmat4 rotation(double angleDeg, glm::dvec3 axis) {
    const double len = glm::length(axis);
    if (!(len > 0)) throw std::invalid_argument("rotate: the axis is the zero vector");
    const glm::dvec3 u = axis / len;
    const double c = std::cos(radians(angleDeg)), s = std::sin(radians(angleDeg));
    const double x = u.x, y = u.y, z = u.z;
    return rows({x * x * (1 - c) + c, x * y * (1 - c) - z * s, x * z * (1 - c) + y * s, 0,
                 y * x * (1 - c) + z * s, y * y * (1 - c) + c, y * z * (1 - c) - x * s, 0,
                 x * z * (1 - c) - y * s, y * z * (1 - c) + x * s, z * z * (1 - c) + c, 0,
                 0, 0, 0, 1});
}

// --- Primitive decomposition shared by the normal methods ---------------------------------------

// The independent pieces of a primitive as vertex-index lists, in the vertex order GL's draw
// module hands them on (mesa: src/gallium/auxiliary/draw/draw_decompose_tmp.h), chosen so that the
// piece drawn as GL_TRIANGLES / GL_QUADS has the same provoking vertex as in the original strip
// or fan under `pv` (ARB_provoking_vertex's table) and the same winding.
std::vector<std::vector<std::size_t>> pieces(Primitive p, std::size_t n, ProvokingVertex pv) {
    std::vector<std::vector<std::size_t>> out;
    const bool last = pv == ProvokingVertex::last;
    switch (p) {
        case Primitive::points:
            for (std::size_t i = 0; i < n; ++i) out.push_back({i});
            break;
        case Primitive::triangles:
            for (std::size_t i = 0; i + 2 < n; i += 3) out.push_back({i, i + 1, i + 2});
            break;
        case Primitive::triangleStrip:
            // Odd triangles reverse their winding; the last (first) vertex stays last (first).
            for (std::size_t i = 0; i + 2 < n; ++i) {
                if (i % 2 == 0) out.push_back({i, i + 1, i + 2});
                else if (last) out.push_back({i + 1, i, i + 2});
                else out.push_back({i, i + 2, i + 1});
            }
            break;
        case Primitive::triangleFan:
            // Last: (v0, vi+1, vi+2) keeps vi+2 last. First: the provoking vertex is vi+1 (not
            // the centre), so the triangle is rotated to start there: (vi+1, vi+2, v0).
            for (std::size_t i = 0; i + 2 < n; ++i) {
                if (last) out.push_back({0, i + 1, i + 2});
                else out.push_back({i + 1, i + 2, 0});
            }
            break;
        case Primitive::quads:
            for (std::size_t i = 0; i + 3 < n; i += 4) out.push_back({i, i + 1, i + 2, i + 3});
            break;
        case Primitive::quadStrip:
            // Quad k is the polygon (v2k, v2k+1, v2k+3, v2k+2); its provoking vertex is v2k+3
            // (last) or v2k (first), so under `last` the polygon is rotated to end at v2k+3.
            for (std::size_t i = 0; i + 3 < n; i += 2) {
                if (last) out.push_back({i + 2, i, i + 1, i + 3});
                else out.push_back({i, i + 1, i + 3, i + 2});
            }
            break;
        case Primitive::polygon:
            if (n >= 3) {
                out.emplace_back();
                for (std::size_t i = 0; i < n; ++i) out.back().push_back(i);
            }
            break;
    }
    return out;
}

// The primitive a list of pieces is drawn as once expanded.
Primitive independentOf(Primitive p) {
    switch (p) {
        case Primitive::triangleStrip:
        case Primitive::triangleFan: return Primitive::triangles;
        case Primitive::quadStrip: return Primitive::quads;
        default: return p;
    }
}

glm::dvec3 unit(const glm::dvec3& v) { return safeNormalize(v); }

// (v1 − v0) × (v2 − v0) of the piece's first three vertices: the face normal, not normalized.
glm::dvec3 crossOfFirstThree(const std::vector<glm::dvec3>& p, const std::vector<std::size_t>& piece) {
    return glm::cross(p[piece[1]] - p[piece[0]], p[piece[2]] - p[piece[0]]);
}

// Newell's area vector of the piece (normals.h: centroid-shifted, stable far from the origin).
glm::dvec3 newell(const std::vector<glm::dvec3>& p, const std::vector<std::size_t>& piece) {
    std::vector<glm::dvec3> points;
    for (std::size_t i : piece) points.push_back(p[i]);
    return newellNormal<double>(std::span<const glm::dvec3>(points));
}

struct PositionLess {
    bool operator()(const glm::dvec3& a, const glm::dvec3& b) const {
        if (a.x != b.x) return a.x < b.x;
        if (a.y != b.y) return a.y < b.y;
        return a.z < b.z;
    }
};

// Smooth normals: at each distinct position (identical positions welded), the sum over the
// triangles touching it of the face normal weighted by the triangle's area (|cross| = 2·area, so
// the unnormalized cross product) or by the triangle's angle at that corner. Quads and polygons
// contribute the triangles of a fan from their first vertex.
std::vector<glm::dvec3> smoothNormals(const std::vector<glm::dvec3>& p,
                                      const std::vector<std::vector<std::size_t>>& ps, bool angleWeighted) {
    std::map<glm::dvec3, glm::dvec3, PositionLess> sum;
    for (const auto& piece : ps) {
        for (std::size_t k = 1; k + 1 < piece.size(); ++k) {
            const std::size_t tri[3] = {piece[0], piece[k], piece[k + 1]};
            const glm::dvec3 cross = glm::cross(p[tri[1]] - p[tri[0]], p[tri[2]] - p[tri[0]]);
            for (int c = 0; c < 3; ++c) {
                const glm::dvec3& v = p[tri[c]];
                glm::dvec3 w = cross;
                if (angleWeighted) {
                    const glm::dvec3 e1 = unit(p[tri[(c + 1) % 3]] - v), e2 = unit(p[tri[(c + 2) % 3]] - v);
                    w = unit(cross) * std::acos(std::clamp(glm::dot(e1, e2), -1.0, 1.0));
                }
                sum[v] += w;
            }
        }
    }
    std::vector<glm::dvec3> n(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
        auto it = sum.find(p[i]);
        n[i] = it == sum.end() ? glm::dvec3(0.0) : unit(it->second);
    }
    return n;
}

const char* primitiveName(Primitive p) {
    switch (p) {
        case Primitive::points: return "points";
        case Primitive::triangles: return "triangles";
        case Primitive::triangleStrip: return "triangle_strip";
        case Primitive::triangleFan: return "triangle_fan";
        case Primitive::quads: return "quads";
        case Primitive::quadStrip: return "quad_strip";
        case Primitive::polygon: return "polygon";
    }
    return "?";
}

// For each vertex of the object, which state of vertexMaterials() lights it: the number of
// material changes at or before it.
std::vector<std::uint32_t> materialIndexOf(const ObjectDesc& obj) {
    std::vector<std::uint32_t> out(obj.vertices.size(), 0);
    std::uint32_t state = 0;
    std::size_t next = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
        while (next < obj.materialChanges.size() && obj.materialChanges[next].vertex <= i) {
            ++next;
            state = std::uint32_t(next);
        }
        out[i] = state;
    }
    return out;
}

// Explicit geometry: vertices with normals given or computed per `normalSource`.
void explicitGeometry(const ObjectDesc& obj, ProvokingVertex pv, DrawBatch& batch) {
    const std::size_t n = obj.vertices.size();
    if (!obj.colors.empty() && obj.colors.size() != n)
        throw std::invalid_argument("object: " + std::to_string(obj.colors.size()) + " colours for " +
                                    std::to_string(n) + " vertices");
    const Color objectColor = obj.color.value_or(Color(1.0));
    auto colorOf = [&](std::size_t i) { return obj.colors.empty() ? objectColor : obj.colors[i]; };
    const std::vector<std::uint32_t> materialOf =
        obj.materialChanges.empty() ? std::vector<std::uint32_t>{} : materialIndexOf(obj);
    // Each vertex as it is emitted, with the material state it is lit with.
    if (obj.texture && obj.texcoords.size() != n)
        throw std::invalid_argument("object: " + std::to_string(obj.texcoords.size()) + " texture coordinates for " +
                                    std::to_string(n) + " vertices");
    auto vertex = [&](std::size_t i, const glm::dvec3& normal) {
        if (!materialOf.empty()) batch.materialOf.push_back(materialOf[i]);
        return Vertex{obj.vertices[i], normal, colorOf(i), obj.texture ? obj.texcoords[i] : glm::dvec2(0.0)};
    };
    batch.primitive = obj.primitive;
    switch (obj.normalSource) {
        case NormalSource::given: {
            if (obj.normals.size() != n)
                throw std::invalid_argument("object: " + std::to_string(obj.normals.size()) +
                                            " normals for " + std::to_string(n) + " vertices");
            for (std::size_t i = 0; i < n; ++i) batch.vertices.push_back(vertex(i, obj.normals[i]));
            return;
        }
        case NormalSource::face:
        case NormalSource::newell: {
            if (obj.primitive == Primitive::points)
                throw std::invalid_argument("object: points have no face to take a normal from");
            // One normal per piece: a shared vertex of a strip or fan needs a different normal
            // in each triangle, so strips and fans are expanded into independent pieces.
            batch.primitive = independentOf(obj.primitive);
            for (const auto& piece : pieces(obj.primitive, n, pv)) {
                const glm::dvec3 normal = unit(obj.normalSource == NormalSource::face
                                                   ? crossOfFirstThree(obj.vertices, piece)
                                                   : newell(obj.vertices, piece));
                for (std::size_t i : piece) batch.vertices.push_back(vertex(i, normal));
            }
            return;
        }
        case NormalSource::smooth:
        case NormalSource::smoothAngle: {
            if (obj.primitive == Primitive::points)
                throw std::invalid_argument("object: points have no faces to average");
            const auto normals = smoothNormals(obj.vertices, pieces(obj.primitive, n, pv),
                                               obj.normalSource == NormalSource::smoothAngle);
            for (std::size_t i = 0; i < n; ++i) batch.vertices.push_back(vertex(i, normals[i]));
            return;
        }
        default:
            throw std::invalid_argument(std::string("object: parametric and implicit normals need a "
                                                    "built-in surface, not explicit ") +
                                        primitiveName(obj.primitive));
    }
}

}  // namespace

glm::dmat4 projectionMatrix(const Camera& camera, int width, int height) {
    const auto& q = camera.params;
    switch (camera.projection) {
        case Camera::Projection::ortho: return ortho(q[0], q[1], q[2], q[3], q[4], q[5]);
        case Camera::Projection::frustum: return frustum(q[0], q[1], q[2], q[3], q[4], q[5]);
        case Camera::Projection::perspective: {
            // gluPerspective: f = cot(fovy/2); the frustum's x scale is f/aspect.
            const double aspect = double(width) / double(height);
            const double f = 1.0 / std::tan(radians(q[0]) / 2.0);
            const double n = q[1], fa = q[2];
            return rows({f / aspect, 0, 0, 0,  //
                         0, f, 0, 0,           //
                         0, 0, (fa + n) / (n - fa), 2 * fa * n / (n - fa), //
                         0, 0, -1, 0});
        }
    }
    throw std::invalid_argument("camera: unknown projection");
}

glm::dmat4 viewMatrix(const Camera& camera) {
    if (!camera.lookAt) return glm::dmat4(1.0);
    // gluLookAt: F = centre − eye; s = F̂ × up, normalized; u = ŝ × F̂; M = [s; u; −F̂] then
    // glTranslate(−eye).
    const glm::dvec3 f = unit(camera.center - camera.eye);
    const glm::dvec3 s = unit(glm::cross(f, camera.up));
    const glm::dvec3 u = glm::cross(s, f);
    if (glm::length(f) == 0.0 || glm::length(s) == 0.0)
        throw std::invalid_argument("camera: eye equals centre, or up is parallel to the view direction");
    const glm::dmat4 m = rows({s.x, s.y, s.z, 0, u.x, u.y, u.z, 0, -f.x, -f.y, -f.z, 0, 0, 0, 0, 1});
    glm::dmat4 t(1.0);
    t[3] = glm::dvec4(-camera.eye, 1.0);
    return m * t;
}

glm::dmat4 transformMatrix(const std::vector<TransformOp>& ops) {
    glm::dmat4 m(1.0);
    for (const TransformOp& op : ops) {
        glm::dmat4 t(1.0);
        switch (op.kind) {
            case TransformOp::Kind::translate: t[3] = glm::dvec4(op.v, 1.0); break;
            case TransformOp::Kind::rotate: t = rotation(op.angleDeg, op.v); break;
            case TransformOp::Kind::scale:
                t[0][0] = op.v.x;
                t[1][1] = op.v.y;
                t[2][2] = op.v.z;
                break;
        }
        m = m * t;  // glTranslate/glRotate/glScale post-multiply the current matrix
    }
    return m;
}

glm::dmat4 lightModelview(const LightDesc& desc, const glm::dmat4& view, const std::vector<ObjectDesc>& objects) {
    switch (desc.space) {
        case LightSpace::eye: return glm::dmat4(1.0);
        case LightSpace::world: return view;
        case LightSpace::object:
            if (desc.object >= objects.size())
                throw std::invalid_argument("light: attached to object " + std::to_string(desc.object) + " of " +
                                            std::to_string(objects.size()));
            return view * transformMatrix(objects[desc.object].transform);
    }
    throw std::invalid_argument("light: unknown space");
}

Light lightUnder(const LightDesc& desc, const glm::dmat4& modelview) {
    // GL 2.1 §2.14.2: the position is transformed by the modelview matrix, the spot direction by
    // its upper left 3×3 (not the inverse transpose: a non-uniform scale skews it, as in GL).
    Light light = desc.light;
    light.positionEye = modelview * desc.position;
    light.spotDirectionEye = glm::dmat3(modelview) * desc.spotDirection;
    return light;
}

Light lightToEye(const LightDesc& desc, const glm::dmat4& view, const std::vector<ObjectDesc>& objects) {
    return lightUnder(desc, lightModelview(desc, view, objects));
}

FaceMaterials faceMaterials(const SceneDesc& scene, const ObjectDesc& object) {
    return {object.frontMaterial.value_or(scene.frontMaterial),
            object.backMaterial ? *object.backMaterial
                                : (object.frontMaterial ? *object.frontMaterial : scene.backMaterial)};
}

std::vector<FaceMaterials> vertexMaterials(const SceneDesc& scene, const ObjectDesc& object) {
    std::vector<FaceMaterials> out{faceMaterials(scene, object)};
    for (const MaterialChange& c : object.materialChanges) {
        FaceMaterials next = out.back();
        // glMaterial(face, …): the faces it names take each value given.
        const auto apply = [&](Material& m) {
            if (c.ambient) m.ambient = *c.ambient;
            if (c.diffuse) m.diffuse = *c.diffuse;
            if (c.specular) m.specular = *c.specular;
            if (c.emission) m.emission = *c.emission;
            if (c.shininess) m.shininess = *c.shininess;
        };
        if (c.face != Face::back) apply(next.front);
        if (c.face != Face::front) apply(next.back);
        out.push_back(next);
    }
    return out;
}

ExpandedScene expandScene(const SceneDesc& scene) {
    if (scene.width <= 0 || scene.height <= 0) throw std::invalid_argument("scene: size must be positive");
    if (scene.lights.size() > std::size_t(kMaxLights))
        throw std::invalid_argument("scene: at most 8 lights");
    ExpandedScene out;
    out.projection = projectionMatrix(scene.camera, scene.width, scene.height);
    out.view = viewMatrix(scene.camera);
    for (const LightDesc& l : scene.lights) {
        out.lightModelviews.push_back(lightModelview(l, out.view, scene.objects));
        out.lightsEye.push_back(lightUnder(l, out.lightModelviews.back()));
    }

    for (const ObjectDesc& obj : scene.objects) {
        DrawBatch batch;
        batch.modelview = out.view * transformMatrix(obj.transform);
        const FaceMaterials materials = faceMaterials(scene, obj);
        batch.front = materials.front;
        batch.back = materials.back;
        batch.draw = obj.draw;
        batch.perVertexColor = !obj.colors.empty();
        if (!obj.materialChanges.empty()) {
            if (obj.surface) throw std::invalid_argument("object: material changes need explicit vertices");
            batch.materials = vertexMaterials(scene, obj);
        }
        if (obj.surface) {
            if (!obj.colors.empty())
                throw std::invalid_argument("object: per-vertex colours need explicit vertices");
            const Mesh mesh = tessellate(*obj.surface, obj.normalSource);
            batch.primitive = mesh.primitive;
            if (obj.texture && mesh.texcoords.size() != mesh.positions.size())
                throw std::invalid_argument("object: a texture on a surface needs its parametrization (u, v), and "
                                            "metaballs have none");
            const Color c = obj.color.value_or(Color(1.0));
            for (std::size_t i = 0; i < mesh.positions.size(); ++i)
                batch.vertices.push_back(Vertex{mesh.positions[i], mesh.normals[i], c,
                                                obj.texture ? mesh.texcoords[i] : glm::dvec2(0.0)});
        } else {
            explicitGeometry(obj, scene.provokingVertex, batch);
        }
        if (batch.draw == DrawMode::points) batch.primitive = Primitive::points;
        if (obj.texture) {
            // The reference textures the fragments of smooth and Phong triangles only.
            if (scene.shadeModel == ShadeModel::flat || batch.primitive == Primitive::points)
                throw std::invalid_argument("object: a texture on flat-shaded geometry or on points is not implemented");
            batch.texture = obj.texture;
        }
        out.batches.push_back(std::move(batch));
    }
    return out;
}

}  // namespace glint
