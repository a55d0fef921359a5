// Tessellation of the built-in surfaces and their normals (surfaces.h says what each method does
// and what is not implemented).
#include "glint/reference/surfaces.h"

#include "glint/reference/normals.h"
#include "glint/reference/surface_math.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <variant>

namespace glint {
namespace {

constexpr double pi = std::numbers::pi;

// The indexed mesh plus what the parametric normals need at each vertex.
struct Tessellation {
    IndexedMesh mesh;
    std::vector<glm::dvec2> parameters;  // (u, v) of each vertex (parametric surfaces only)
    std::vector<int> pole;               // −1 south pole, +1 north pole, 0 elsewhere
    double du = 0, dv = 0;               // the grid spacing in u and v
};

void require(bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("tessellate: " + what);
}

bool positiveFinite(double x) { return std::isfinite(x) && x > 0; }

// Sphere, ellipsoid, superquadric: rows j = 0 … nv of latitude, row 0 and row nv one pole vertex
// each, the other rows nu vertices (u = 2π is u = 0).
template <class Surface> Tessellation tessellateLatLong(const Surface& s, int nu, int nv) {
    require(nu >= 3 && nv >= 2, "a sphere-like surface needs segments >= [3, 2], got [" +
                                    std::to_string(nu) + ", " + std::to_string(nv) + "]");
    Tessellation t;
    t.du = 2 * pi / nu;
    t.dv = pi / nv;
    const auto index = [&](int i, int j) -> std::uint32_t {
        if (j == 0) return 0;
        if (j == nv) return std::uint32_t(1 + (nv - 1) * nu);
        return std::uint32_t(1 + (j - 1) * nu + i % nu);
    };
    const auto add = [&](double u, double v, int pole) {
        glm::dvec3 p = s.point(u, v);
        // cos(±π/2) is 6e-17, not 0: place the pole exactly on the axis.
        if (pole != 0) p = glm::dvec3(0, 0, s.point(0, pole * pi / 2).z);
        t.mesh.positions.push_back(p);
        t.parameters.emplace_back(u, v);
        t.pole.push_back(pole);
    };
    add(0, -pi / 2, -1);
    for (int j = 1; j < nv; ++j)
        for (int i = 0; i < nu; ++i) add(i * t.du, -pi / 2 + j * t.dv, 0);
    add(0, pi / 2, +1);
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            const std::uint32_t a = index(i, j), b = index(i + 1, j), c = index(i + 1, j + 1),
                                d = index(i, j + 1);
            // At the south pole a = b, at the north pole c = d: that triangle has zero area.
            if (j != 0) t.mesh.triangles.insert(t.mesh.triangles.end(), {a, b, c});
            if (j != nv - 1) t.mesh.triangles.insert(t.mesh.triangles.end(), {a, c, d});
        }
    }
    return t;
}

Tessellation tessellateTorus(const Torus<double>& s, int nu, int nv) {
    require(nu >= 3 && nv >= 3, "a torus needs segments >= [3, 3], got [" + std::to_string(nu) +
                                    ", " + std::to_string(nv) + "]");
    Tessellation t;
    t.du = 2 * pi / nu;
    t.dv = 2 * pi / nv;
    const auto index = [&](int i, int j) { return std::uint32_t((j % nv) * nu + i % nu); };
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            t.mesh.positions.push_back(s.point(i * t.du, j * t.dv));
            t.parameters.emplace_back(i * t.du, j * t.dv);
            t.pole.push_back(0);
        }
    }
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            const std::uint32_t a = index(i, j), b = index(i + 1, j), c = index(i + 1, j + 1),
                                d = index(i, j + 1);
            t.mesh.triangles.insert(t.mesh.triangles.end(), {a, b, c, a, c, d});
        }
    }
    return t;
}

struct MetaballGrid {
    std::vector<MetaballField<double>::Ball> balls;
    double threshold = 1;
    glm::dvec3 lo{0.0}, hi{0.0};
    double reach = 0;  // D = √(Σ r² / τ)

    // Built on use: the field views `balls`, which a copy of the grid would leave dangling.
    [[nodiscard]] MetaballField<double> field() const { return {balls, threshold}; }
};

MetaballGrid metaballGrid(const SurfaceDesc& desc) {
    require(!desc.balls.empty(), "metaballs need at least one ball");
    require(positiveFinite(desc.threshold), "metaballs threshold must be > 0");
    MetaballGrid g;
    double sumSquares = 0;
    for (const Metaball& b : desc.balls) {
        require(positiveFinite(b.radius), "metaball radius must be > 0");
        require(std::isfinite(b.center.x) && std::isfinite(b.center.y) && std::isfinite(b.center.z),
                "metaball centre must be finite");
        g.balls.push_back({b.center, b.radius});
        sumSquares += b.radius * b.radius;
    }
    g.threshold = desc.threshold;
    g.reach = std::sqrt(sumSquares / desc.threshold);
    // 1.1·D: a lone ball's surface is exactly at D, which must not lie on the grid's boundary.
    g.lo = g.hi = desc.balls.front().center;
    for (const Metaball& b : desc.balls) {
        g.lo = glm::min(g.lo, b.center);
        g.hi = glm::max(g.hi, b.center);
    }
    g.lo -= glm::dvec3(1.1 * g.reach);
    g.hi += glm::dvec3(1.1 * g.reach);
    return g;
}

// Marching tetrahedra over the grid (surfaces.h describes the split, placement and winding).
Tessellation marchTetrahedra(const MetaballGrid& g, int n) {
    require(n >= 2, "metaballs gridResolution must be >= 2, got " + std::to_string(n));
    require(n <= 1024, "metaballs gridResolution must be <= 1024, got " + std::to_string(n));
    const std::size_t side = std::size_t(n) + 1;
    const glm::dvec3 cell = (g.hi - g.lo) / double(n);
    const auto gridPoint = [&](std::size_t i, std::size_t j, std::size_t k) {
        return g.lo + cell * glm::dvec3(double(i), double(j), double(k));
    };
    const MetaballField<double> field = g.field();
    std::vector<double> f(side * side * side);
    for (std::size_t k = 0; k < side; ++k)
        for (std::size_t j = 0; j < side; ++j)
            for (std::size_t i = 0; i < side; ++i) f[i + side * (j + side * k)] = field.value(gridPoint(i, j, k));
    const auto pointOf = [&](std::size_t id) {
        return gridPoint(id % side, (id / side) % side, id / (side * side));
    };

    Tessellation t;
    std::unordered_map<std::uint64_t, std::uint32_t> edgeVertex;
    const auto vertexOn = [&](std::size_t a, std::size_t b) {
        if (a > b) std::swap(a, b);  // one canonical computation per edge, so shared bit-exactly
        const std::uint64_t key = std::uint64_t(a) * std::uint64_t(side * side * side) + b;
        const auto [it, inserted] = edgeVertex.try_emplace(key, std::uint32_t(t.mesh.positions.size()));
        if (inserted) {
            const double s = f[a] / (f[a] - f[b]);  // f[a], f[b] of opposite sides: no 0/0
            const glm::dvec3 pa = pointOf(a), pb = pointOf(b);
            t.mesh.positions.push_back(pa + s * (pb - pa));
        }
        return it->second;
    };
    const auto emit = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, const glm::dvec3& outward) {
        if (a == b || b == c || a == c) return;
        const glm::dvec3 normal = faceNormal(t.mesh.positions[a], t.mesh.positions[b], t.mesh.positions[c]);
        if (normal == glm::dvec3(0.0)) return;
        if (glm::dot(normal, outward) < 0) std::swap(b, c);
        t.mesh.triangles.insert(t.mesh.triangles.end(), {a, b, c});
    };

    // The six Kuhn tetrahedra: 0 → e_a → e_a + e_b → (1,1,1) for each permutation (a, b, c) of
    // the axes, corners numbered by bits x = 1, y = 2, z = 4.
    constexpr std::array<std::array<int, 4>, 6> tetrahedra{{{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7},
                                                            {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}}};
    for (std::size_t k = 0; k < std::size_t(n); ++k) {
        for (std::size_t j = 0; j < std::size_t(n); ++j) {
            for (std::size_t i = 0; i < std::size_t(n); ++i) {
                std::array<std::size_t, 8> corner{};
                for (std::size_t c = 0; c < 8; ++c)
                    corner[c] = (i + (c & 1)) + side * ((j + ((c >> 1) & 1)) + side * (k + ((c >> 2) & 1)));
                for (const auto& tet : tetrahedra) {
                    std::array<std::size_t, 4> in{}, out{};
                    std::size_t nIn = 0, nOut = 0;
                    glm::dvec3 meanIn(0.0), meanOut(0.0);
                    for (int c : tet) {
                        const std::size_t id = corner[std::size_t(c)];
                        if (f[id] < 0) {
                            in[nIn++] = id;
                            meanIn += pointOf(id);
                        } else {
                            out[nOut++] = id;
                            meanOut += pointOf(id);
                        }
                    }
                    if (nIn == 0 || nOut == 0) continue;
                    const glm::dvec3 outward = meanOut / double(nOut) - meanIn / double(nIn);
                    if (nIn == 1 || nOut == 1) {
                        const std::size_t apex = nIn == 1 ? in[0] : out[0];
                        const std::array<std::size_t, 4>& others = nIn == 1 ? out : in;
                        emit(vertexOn(apex, others[0]), vertexOn(apex, others[1]),
                             vertexOn(apex, others[2]), outward);
                    } else {
                        // Two in (a, b), two out (c, d): the crossing edges ac, ad, bd, bc form a
                        // planar quad in that cyclic order (consecutive ones share a face).
                        const std::uint32_t ac = vertexOn(in[0], out[0]), ad = vertexOn(in[0], out[1]),
                                            bd = vertexOn(in[1], out[1]), bc = vertexOn(in[1], out[0]);
                        emit(ac, ad, bd, outward);
                        emit(ac, bd, bc, outward);
                    }
                }
            }
        }
    }
    t.pole.assign(t.mesh.positions.size(), 0);
    return t;
}

// The surface's formulas, validated, and its length scale L (for the implicit difference step).
struct Formulas {
    std::variant<Sphere<double>, Ellipsoid<double>, Torus<double>, Superquadric<double>, MetaballGrid> surface;
    double lengthScale = 1;
};

Formulas formulasOf(const SurfaceDesc& d) {
    const auto requireRadii = [&] {
        require(positiveFinite(d.radii.x) && positiveFinite(d.radii.y) && positiveFinite(d.radii.z),
                "radii must be > 0");
    };
    switch (d.kind) {
        case SurfaceKind::sphere:
            require(positiveFinite(d.radius), "sphere radius must be > 0");
            return {Sphere<double>{d.radius}, d.radius};
        case SurfaceKind::ellipsoid:
            requireRadii();
            return {Ellipsoid<double>{d.radii}, std::max({d.radii.x, d.radii.y, d.radii.z})};
        case SurfaceKind::torus:
            require(positiveFinite(d.minorRadius) && positiveFinite(d.majorRadius) &&
                        d.majorRadius > d.minorRadius,
                    "torus needs majorRadius > minorRadius > 0 (a horn or spindle torus "
                    "self-intersects)");
            return {Torus<double>{d.majorRadius, d.minorRadius}, d.majorRadius + d.minorRadius};
        case SurfaceKind::superquadric:
            requireRadii();
            for (double e : d.exponents)
                require(std::isfinite(e) && e > 0 && e < 2,
                        "superquadric exponents must lie in (0, 2), where its normal is defined");
            return {Superquadric<double>{d.radii, d.exponents[0], d.exponents[1]},
                    std::max({d.radii.x, d.radii.y, d.radii.z})};
        case SurfaceKind::metaballs: {
            MetaballGrid g = metaballGrid(d);
            const double reach = g.reach;
            return {std::move(g), reach};
        }
    }
    throw std::invalid_argument("tessellate: unknown surface kind");
}

Tessellation tessellateFormulas(const Formulas& formulas, const SurfaceDesc& d) {
    return std::visit(
        [&](const auto& s) -> Tessellation {
            using S = std::decay_t<decltype(s)>;
            if constexpr (std::is_same_v<S, MetaballGrid>) {
                return marchTetrahedra(s, d.gridResolution);
            } else if constexpr (std::is_same_v<S, Torus<double>>) {
                return tessellateTorus(s, d.segments[0], d.segments[1]);
            } else {
                return tessellateLatLong(s, d.segments[0], d.segments[1]);
            }
        },
        formulas.surface);
}

// One normal per vertex from the surface's formulas.
// Parametric sources never reach here for metaballs (tessellate rejects them first).
std::vector<glm::dvec3> vertexNormals(const Formulas& formulas, const Tessellation& t,
                                      NormalSource source) {
    return std::visit(
        [&](const auto& s) -> std::vector<glm::dvec3> {
            using S = std::decay_t<decltype(s)>;
            std::vector<glm::dvec3> normals(t.mesh.positions.size());
            const auto field = [&] {
                if constexpr (std::is_same_v<S, MetaballGrid>) return s.field();
                else return s;
            }();
            const double h = balancedStep(formulas.lengthScale);
            for (std::size_t i = 0; i < normals.size(); ++i) {
                const glm::dvec3& x = t.mesh.positions[i];
                if (source == NormalSource::implicit) {
                    normals[i] = safeNormalize(field.gradient(x));
                } else if (source == NormalSource::implicitNumeric) {
                    normals[i] = safeNormalize(numericGradient(field, x, h));
                } else if constexpr (!std::is_same_v<S, MetaballGrid>) {
                    if (t.pole[i] != 0) {
                        normals[i] = glm::dvec3(0, 0, t.pole[i]);  // the limit normal (surfaces.h)
                        continue;
                    }
                    const glm::dvec2 uv = t.parameters[i];
                    if (source == NormalSource::parametric) {
                        normals[i] = safeNormalize(s.normalDirection(uv.x, uv.y));
                    } else {
                        const Partials<double> p = numericPartials(s, uv.x, uv.y, t.du, t.dv);
                        normals[i] = safeNormalize(glm::cross(p.du, p.dv));
                    }
                }
            }
            return normals;
        },
        formulas.surface);
}

// Mesh::texcoords: each triangle's corners, with the seam u = 2π (and the torus's v = 2π) written
// as 2π where the triangle closes it, and a pole's u the mean of the other two corners'.
std::vector<glm::dvec2> cornerTexcoords(const Tessellation& t, bool torus) {
    std::vector<glm::dvec2> out;
    out.reserve(t.mesh.triangles.size());
    const auto& tri = t.mesh.triangles;
    for (std::size_t k = 0; k + 2 < tri.size(); k += 3) {
        std::array<glm::dvec2, 3> p{};
        std::array<bool, 3> pole{};
        for (std::size_t c = 0; c < 3; ++c) {
            p[c] = t.parameters[tri[k + c]];
            pole[c] = t.pole[tri[k + c]] != 0;
        }
        // A cell's corners lie within one grid step of each other: a spread above π is the seam.
        for (int axis = 0; axis < (torus ? 2 : 1); ++axis) {
            double lo = 1e300, hi = -1e300;
            for (std::size_t c = 0; c < 3; ++c)
                if (!pole[c]) lo = std::min(lo, p[c][axis]), hi = std::max(hi, p[c][axis]);
            if (hi - lo > pi)
                for (std::size_t c = 0; c < 3; ++c)
                    if (!pole[c] && p[c][axis] < pi) p[c][axis] += 2 * pi;
        }
        for (std::size_t c = 0; c < 3; ++c) {
            if (!pole[c]) continue;
            double sum = 0;
            for (std::size_t o = 0; o < 3; ++o)
                if (o != c) sum += p[o].x;
            p[c].x = sum / 2;
        }
        for (const glm::dvec2& uv : p)
            out.emplace_back(uv.x / (2 * pi), torus ? uv.y / (2 * pi) : (uv.y + pi / 2) / pi);
    }
    return out;
}

}  // namespace

IndexedMesh tessellateIndexed(const SurfaceDesc& surface) {
    return tessellateFormulas(formulasOf(surface), surface).mesh;
}

Mesh tessellate(const SurfaceDesc& surface, NormalSource source) {
    if (source == NormalSource::given)
        throw std::invalid_argument("tessellate: a built-in surface has no given normals; name a "
                                    "normal method");
    const Formulas formulas = formulasOf(surface);
    if (surface.kind == SurfaceKind::metaballs &&
        (source == NormalSource::parametric || source == NormalSource::parametricNumeric))
        throw std::invalid_argument(
            "tessellate: metaballs are an implicit surface only; parametric normals do not exist "
            "for them (use implicit, implicit_numeric, face, newell, smooth or smooth_angle)");
    const Tessellation t = tessellateFormulas(formulas, surface);
    const std::vector<glm::dvec3>& positions = t.mesh.positions;
    const std::vector<std::uint32_t>& triangles = t.mesh.triangles;

    Mesh mesh;
    mesh.primitive = Primitive::triangles;
    mesh.positions.reserve(triangles.size());
    mesh.normals.reserve(triangles.size());
    for (std::uint32_t index : triangles) mesh.positions.push_back(positions[index]);
    if (!t.parameters.empty()) mesh.texcoords = cornerTexcoords(t, surface.kind == SurfaceKind::torus);

    switch (source) {
        case NormalSource::face:
        case NormalSource::newell:
            for (std::size_t k = 0; k < triangles.size(); k += 3) {
                const std::span<const glm::dvec3> corners(mesh.positions.data() + k, 3);
                const glm::dvec3 n = safeNormalize(source == NormalSource::face
                                                       ? faceNormal(corners[0], corners[1], corners[2])
                                                       : newellNormal(corners));
                mesh.normals.insert(mesh.normals.end(), {n, n, n});
            }
            break;
        case NormalSource::smooth:
        case NormalSource::smoothAngle: {
            const std::vector<glm::dvec3> perVertex =
                smoothNormals<double>(positions, triangles,
                                      source == NormalSource::smooth ? VertexWeighting::area
                                                                     : VertexWeighting::angle);
            for (std::uint32_t index : triangles) mesh.normals.push_back(perVertex[index]);
            break;
        }
        default: {
            const std::vector<glm::dvec3> perVertex = vertexNormals(formulas, t, source);
            for (std::uint32_t index : triangles) mesh.normals.push_back(perVertex[index]);
            break;
        }
    }
    return mesh;
}

}  // namespace glint
