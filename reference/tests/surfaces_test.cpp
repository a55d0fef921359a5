// Built-in surfaces (surface_math.h) and their tessellation (surfaces.h): analytic derivatives
// against central differences, parametric normals against implicit gradients, orientation and
// closure of the meshes, metaballs against the closed-form sphere, and the convergence order of
// every normal method as the tessellation is refined.
#include "glint/reference/normals.h"
#include "glint/reference/surface_math.h"
#include "glint/reference/surfaces.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace glint;

namespace {

constexpr double pi = std::numbers::pi;

double angleBetween(const glm::dvec3& a, const glm::dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

SurfaceDesc sphereDesc(double radius, int nu, int nv) {
    SurfaceDesc d;
    d.kind = SurfaceKind::sphere;
    d.radius = radius;
    d.segments = {nu, nv};
    return d;
}
SurfaceDesc torusDesc(double majorRadius, double minorRadius, int nu, int nv) {
    SurfaceDesc d;
    d.kind = SurfaceKind::torus;
    d.majorRadius = majorRadius;
    d.minorRadius = minorRadius;
    d.segments = {nu, nv};
    return d;
}
SurfaceDesc ellipsoidDesc(glm::dvec3 radii, int nu, int nv) {
    SurfaceDesc d;
    d.kind = SurfaceKind::ellipsoid;
    d.radii = radii;
    d.segments = {nu, nv};
    return d;
}
SurfaceDesc superquadricDesc(glm::dvec3 radii, double e1, double e2, int nu, int nv) {
    SurfaceDesc d;
    d.kind = SurfaceKind::superquadric;
    d.radii = radii;
    d.exponents = {e1, e2};
    d.segments = {nu, nv};
    return d;
}
SurfaceDesc metaballsDesc(std::vector<Metaball> balls, double threshold, int resolution) {
    SurfaceDesc d;
    d.kind = SurfaceKind::metaballs;
    d.balls = std::move(balls);
    d.threshold = threshold;
    d.gridResolution = resolution;
    return d;
}

// The exact outward unit normal at a point on the surface, from the implicit gradient.
std::function<glm::dvec3(const glm::dvec3&)> exactNormal(const SurfaceDesc& d) {
    switch (d.kind) {
        case SurfaceKind::sphere: return [](const glm::dvec3& x) { return glm::normalize(x); };
        case SurfaceKind::ellipsoid: {
            const Ellipsoid<double> e{d.radii};
            return [e](const glm::dvec3& x) { return glm::normalize(e.gradient(x)); };
        }
        case SurfaceKind::torus: {
            const Torus<double> t{d.majorRadius, d.minorRadius};
            return [t](const glm::dvec3& x) { return glm::normalize(t.gradient(x)); };
        }
        case SurfaceKind::superquadric: {
            const Superquadric<double> q{d.radii, d.exponents[0], d.exponents[1]};
            return [q](const glm::dvec3& x) { return glm::normalize(q.gradient(x)); };
        }
        case SurfaceKind::metaballs: break;
    }
    std::vector<MetaballField<double>::Ball> balls;
    for (const Metaball& b : d.balls) balls.push_back({b.center, b.radius});
    return [balls, threshold = d.threshold](const glm::dvec3& x) {
        const MetaballField<double> f{balls, threshold};
        return glm::normalize(f.gradient(x));
    };
}

double maxVertexAngleError(const Mesh& mesh, const std::function<glm::dvec3(const glm::dvec3&)>& exact) {
    double worst = 0;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
        worst = std::max(worst, angleBetween(mesh.normals[i], exact(mesh.positions[i])));
    return worst;
}

const char* nameOf(NormalSource s) {
    switch (s) {
        case NormalSource::given: return "given";
        case NormalSource::face: return "face";
        case NormalSource::newell: return "newell";
        case NormalSource::smooth: return "smooth";
        case NormalSource::smoothAngle: return "smooth_angle";
        case NormalSource::parametric: return "parametric";
        case NormalSource::parametricNumeric: return "parametric_numeric";
        case NormalSource::implicit: return "implicit";
        case NormalSource::implicitNumeric: return "implicit_numeric";
    }
    return "?";
}

// log2(e(h)/e(h/2)) for each consecutive pair.
std::vector<double> observedOrders(const std::vector<double>& errors) {
    std::vector<double> orders;
    for (std::size_t i = 0; i + 1 < errors.size(); ++i) orders.push_back(std::log2(errors[i] / errors[i + 1]));
    return orders;
}

std::string describe(const std::string& what, const std::vector<int>& ns, const std::vector<double>& errors) {
    std::ostringstream s;
    s << what << ":" << std::setprecision(3);
    const std::vector<double> orders = observedOrders(errors);
    for (std::size_t i = 0; i < errors.size(); ++i) {
        s << " n=" << ns[i] << " e=" << std::scientific << errors[i] << std::defaultfloat;
        if (i < orders.size()) s << " [p=" << std::fixed << orders[i] << std::defaultfloat << "]";
    }
    return s.str();
}

const std::vector<int> kSegments{8, 16, 32, 64, 128};

// Max vertex angular error of `source` on the surface made by `make(n)` for each n.
std::vector<double> errorsOf(const std::function<SurfaceDesc(int)>& make, NormalSource source) {
    std::vector<double> errors;
    for (int n : kSegments) {
        const SurfaceDesc d = make(n);
        errors.push_back(maxVertexAngleError(tessellate(d, source), exactNormal(d)));
    }
    return errors;
}

// The same for Newell's normal of each vertex's link (normals.h), on the indexed mesh.
std::vector<double> linkNewellErrorsOf(const std::function<SurfaceDesc(int)>& make) {
    std::vector<double> errors;
    for (int n : kSegments) {
        const SurfaceDesc d = make(n);
        const IndexedMesh mesh = tessellateIndexed(d);
        const auto normals = linkNewellNormals<double>(mesh.positions, mesh.triangles);
        const auto exact = exactNormal(d);
        double worst = 0;
        for (std::size_t i = 0; i < normals.size(); ++i)
            worst = std::max(worst, angleBetween(normals[i], exact(mesh.positions[i])));
        errors.push_back(worst);
    }
    return errors;
}

}  // namespace

// --- derivatives ----------------------------------------------------------------------------

TEST_CASE("reference.surfaces.analytic_partials_match_central_differences", "[unit]") {
    // Central differences err by h²/6 · φ''' per component: halving h must divide the error by 4
    // (observed order 2 within ±0.1 — the next term, h⁴/120 · φ⁽⁵⁾, is 1e-6 of it at h = 0.01),
    // and for the sphere, where every third derivative of φ is bounded by r, the error is at
    // most √3 · r h²/6. Points avoid the superquadric's singular lines u = kπ/2, v = 0.
    const Sphere<double> sphere{1.5};
    const Ellipsoid<double> ellipsoid{glm::dvec3(1.0, 0.6, 0.4)};
    const Torus<double> torus{0.7, 0.3};
    const Superquadric<double> superquadric{glm::dvec3(1.0, 0.8, 0.6), 0.6, 1.4};
    const std::vector<glm::dvec2> params{{0.3, 0.2}, {1.1, -0.7}, {2.5, 1.0}, {4.0, -1.2}, {5.5, 0.45}};
    const auto check = [&](const auto& surface, const char* name, double sphereBound) {
        for (const glm::dvec2 uv : params) {
            const Partials<double> exact = surface.partials(uv.x, uv.y);
            double e[2] = {};
            for (int k = 0; k < 2; ++k) {
                const double h = k == 0 ? 1e-2 : 5e-3;
                const Partials<double> num = numericPartials(surface, uv.x, uv.y, h, h);
                e[k] = std::max(glm::length(num.du - exact.du), glm::length(num.dv - exact.dv));
                if (sphereBound > 0) CHECK(e[k] <= std::sqrt(3.0) * sphereBound * h * h / 6);
            }
            const double order = std::log2(e[0] / e[1]);
            CAPTURE(name, uv.x, uv.y, e[0], e[1], order);
            CHECK(order == Approx(2.0).margin(0.1));
        }
    };
    check(sphere, "sphere", sphere.radius);
    check(ellipsoid, "ellipsoid", 0);
    check(torus, "torus", 0);
    check(superquadric, "superquadric", 0);
}

TEST_CASE("reference.surfaces.analytic_gradient_matches_central_differences", "[unit]") {
    // As for the partials: ∇f by central differences with h = 1e-3 and 5e-4 must show order 2.
    // Points are off the surfaces (∇f is defined everywhere it is smooth) and off the
    // superquadric's coordinate planes, where |x|^(2/ε) has no third derivative.
    const std::vector<MetaballField<double>::Ball> balls{{glm::dvec3(0.2, 0, 0), 0.5},
                                                         {glm::dvec3(-0.3, 0.1, 0.2), 0.4}};
    const MetaballField<double> metaballs{balls, 1.2};
    const Sphere<double> sphere{1.5};
    const Ellipsoid<double> ellipsoid{glm::dvec3(1.0, 0.6, 0.4)};
    const Torus<double> torus{0.7, 0.3};
    const Superquadric<double> superquadric{glm::dvec3(1.0, 0.8, 0.6), 0.6, 1.4};
    const std::vector<glm::dvec3> points{{0.5, 0.3, 0.2}, {-0.4, 0.7, -0.3}, {0.9, -0.2, 0.45}, {-0.6, -0.6, 0.1}};
    // The sphere and ellipsoid are quadrics: f''' = 0, central differences are exact and only
    // rounding, ~ε·|f|/h ≈ 1e-13, remains — no order to fit, so their error itself is bounded.
    const auto check = [&](const auto& field, const char* name, bool quadric) {
        for (const glm::dvec3& x : points) {
            const glm::dvec3 exact = field.gradient(x);
            const double e0 = glm::length(numericGradient(field, x, 1e-3) - exact);
            const double e1 = glm::length(numericGradient(field, x, 5e-4) - exact);
            const double order = std::log2(e0 / e1);
            CAPTURE(name, x.x, x.y, x.z, exact.x, exact.y, exact.z, e0, e1, order);
            if (quadric) {
                CHECK(e0 < 1e-11 * glm::length(exact));
                CHECK(e1 < 1e-11 * glm::length(exact));
            } else {
                CHECK(e0 < 1e-4 * glm::length(exact));
                CHECK(order == Approx(2.0).margin(0.1));
            }
        }
    };
    check(sphere, "sphere", true);
    check(ellipsoid, "ellipsoid", true);
    check(torus, "torus", false);
    check(superquadric, "superquadric", false);
    check(metaballs, "metaballs", false);
}

TEST_CASE("reference.surfaces.parametric_normal_parallel_to_implicit_gradient", "[unit]") {
    // On the surface the two independent derivations must agree in direction (and side): the
    // angle between ∂φ/∂u × ∂φ/∂v (Barr's normal for the superquadric) and ∇f(φ(u, v)) is zero to
    // rounding, and φ(u, v) satisfies f = 0.
    const Sphere<double> sphere{1.5};
    const Ellipsoid<double> ellipsoid{glm::dvec3(1.0, 0.6, 0.4)};
    const Torus<double> torus{0.7, 0.3};
    const Superquadric<double> superquadric{glm::dvec3(1.0, 0.8, 0.6), 0.6, 1.4};
    const auto check = [&](const auto& s, const char* name, bool torusDomain) {
        double worstAngle = 0, worstValue = 0;
        for (int i = 0; i < 24; ++i) {
            for (int j = 1; j < 12; ++j) {  // the poles, where the cross product is 0, excluded
                const double u = 2 * pi * (i + 0.37) / 24;
                const double v = torusDomain ? 2 * pi * (j + 0.21) / 12 : -pi / 2 + pi * (j + 0.21) / 12.5;
                const glm::dvec3 x = s.point(u, v);
                worstAngle = std::max(worstAngle, angleBetween(s.normalDirection(u, v), s.gradient(x)));
                worstValue = std::max(worstValue, std::abs(s.value(x)));
            }
        }
        CAPTURE(name, worstAngle, worstValue);
        CHECK(worstAngle < 1e-12);
        CHECK(worstValue < 1e-14);
    };
    check(sphere, "sphere", false);
    check(ellipsoid, "ellipsoid", false);
    check(torus, "torus", true);
    check(superquadric, "superquadric", false);
}

TEST_CASE("reference.surfaces.superquadric_cross_product_is_barr_normal", "[unit]") {
    // Away from the singular lines ∂φ/∂u × ∂φ/∂v = λ·n_B with λ > 0 (surface_math.h): the cross
    // of the analytic partials and Barr's closed-form normal have the same direction.
    const Superquadric<double> q{glm::dvec3(1.0, 0.8, 0.6), 0.5, 1.6};
    double worst = 0;
    for (double u : {0.2, 1.0, 2.0, 3.5, 5.0})
        for (double v : {-1.2, -0.5, 0.3, 1.1}) {
            const Partials<double> p = q.partials(u, v);
            worst = std::max(worst, angleBetween(glm::cross(p.du, p.dv), q.normalDirection(u, v)));
        }
    CAPTURE(worst);
    CHECK(worst < 1e-12);
}

TEST_CASE("reference.surfaces.central_differences_of_trig_surfaces_are_direction_exact", "[unit]") {
    // Why parametricNumeric does not converge with the grid on the sphere, ellipsoid and torus:
    // (sin(u + h) − sin(u − h))/2h = cos u · sin(h)/h, and likewise for cos, so each numerical
    // partial is the analytic one times sin(h)/h (both coordinates of φ are products of one
    // trigonometric factor per parameter) — the cross product keeps its direction exactly for
    // any h. Even at h = 0.5 the angle is rounding only.
    const Sphere<double> sphere{1.0};
    const Torus<double> torus{0.7, 0.3};
    double worst = 0;
    for (double u : {0.1, 1.3, 3.0, 4.4})
        for (double v : {-1.0, -0.2, 0.6, 1.3}) {
            for (double h : {0.5, 0.1}) {
                const Partials<double> ps = numericPartials(sphere, u, v, h, h);
                const Partials<double> pt = numericPartials(torus, u, v, h, h);
                worst = std::max(worst, angleBetween(glm::cross(ps.du, ps.dv), sphere.normalDirection(u, v)));
                worst = std::max(worst, angleBetween(glm::cross(pt.du, pt.dv), torus.normalDirection(u, v)));
            }
        }
    CAPTURE(worst);
    CHECK(worst < 1e-14);
}

// --- tessellation ---------------------------------------------------------------------------

TEST_CASE("reference.surfaces.tessellated_normals_are_outward_unit_finite", "[unit]") {
    // Every surface × every applicable method: finite, unit length, and on the outer side of the
    // exact tangent plane (n · ∇f > 0) at every output position.
    const std::vector<std::pair<std::string, SurfaceDesc>> surfaces{
        {"sphere", sphereDesc(0.8, 24, 12)},
        {"torus", torusDesc(0.7, 0.3, 24, 12)},
        {"ellipsoid", ellipsoidDesc(glm::dvec3(1.0, 0.5, 0.3), 24, 12)},
        {"superquadric_square", superquadricDesc(glm::dvec3(1.0, 0.8, 0.6), 0.3, 0.4, 24, 12)},
        {"superquadric_pinched", superquadricDesc(glm::dvec3(1.0, 0.8, 0.6), 1.7, 1.5, 24, 12)},
        {"metaballs", metaballsDesc({{glm::dvec3(-0.3, 0, 0), 0.5}, {glm::dvec3(0.35, 0.1, 0), 0.4}}, 1.5, 24)},
    };
    for (const auto& [name, desc] : surfaces) {
        const auto exact = exactNormal(desc);
        for (NormalSource source : {NormalSource::face, NormalSource::newell, NormalSource::smooth,
                                    NormalSource::smoothAngle, NormalSource::parametric,
                                    NormalSource::parametricNumeric, NormalSource::implicit,
                                    NormalSource::implicitNumeric}) {
            const bool parametric = source == NormalSource::parametric || source == NormalSource::parametricNumeric;
            if (desc.kind == SurfaceKind::metaballs && parametric) continue;
            const Mesh mesh = tessellate(desc, source);
            REQUIRE(mesh.positions.size() == mesh.normals.size());
            REQUIRE(mesh.positions.size() % 3 == 0);
            REQUIRE(!mesh.positions.empty());
            std::size_t bad = 0;
            double worstLength = 0, worstDot = 1;
            for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
                const glm::dvec3 n = mesh.normals[i];
                const bool finite = std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z);
                const double dot = glm::dot(n, exact(mesh.positions[i]));
                worstLength = std::max(worstLength, std::abs(glm::length(n) - 1));
                worstDot = std::min(worstDot, dot);
                if (!finite || std::abs(glm::length(n) - 1) > 1e-12 || !(dot > 0)) ++bad;
            }
            CAPTURE(name, nameOf(source), worstLength, worstDot, mesh.positions.size());
            CHECK(bad == 0);
        }
    }
}

TEST_CASE("reference.surfaces.meshes_are_closed_and_consistently_wound", "[unit]") {
    // A closed, consistently wound mesh uses every directed edge once and its reverse once. Its
    // signed volume Σ a · (b × c)/6 is then positive exactly when the triangles face outward,
    // and it approaches the closed form (4/3 π r³, 2π²Rr², 4/3 π abc; a lone metaball: the
    // sphere of radius r/√τ) — within 2% at these resolutions. For the convex sphere and
    // ellipsoid the vertices lie on the surface, so the polyhedron is inscribed: from below.
    // (Marching-tetrahedra vertices are off the surface, and the torus is not convex: no side.)
    struct Case {
        std::string name;
        SurfaceDesc desc;
        double volume;  // 0: no closed form checked
        bool inscribed;
    };
    const std::vector<Case> cases{
        {"sphere", sphereDesc(0.8, 48, 24), 4.0 / 3 * pi * 0.512, true},
        {"torus", torusDesc(0.7, 0.3, 48, 24), 2 * pi * pi * 0.7 * 0.09, false},
        {"ellipsoid", ellipsoidDesc(glm::dvec3(1.0, 0.5, 0.3), 48, 24), 4.0 / 3 * pi * 0.15, true},
        {"superquadric", superquadricDesc(glm::dvec3(1.0, 0.8, 0.6), 0.3, 1.5, 48, 24), 0, false},
        {"metaballs_one", metaballsDesc({{glm::dvec3(0.1, -0.2, 0.05), 0.6}}, 1.44, 24), 4.0 / 3 * pi * 0.125, false},
        {"metaballs_three",
         metaballsDesc({{glm::dvec3(-0.4, 0, 0), 0.5}, {glm::dvec3(0.4, 0, 0), 0.5}, {glm::dvec3(0, 0.5, 0.1), 0.3}},
                       2.0, 32),
         0, false},
    };
    for (const Case& c : cases) {
        const IndexedMesh mesh = tessellateIndexed(c.desc);
        std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
        double volume = 0;
        for (std::size_t t = 0; t < mesh.triangles.size(); t += 3) {
            const std::uint32_t a = mesh.triangles[t], b = mesh.triangles[t + 1], cc = mesh.triangles[t + 2];
            ++directed[{a, b}];
            ++directed[{b, cc}];
            ++directed[{cc, a}];
            volume += glm::dot(mesh.positions[a], glm::cross(mesh.positions[b], mesh.positions[cc])) / 6;
        }
        std::size_t unmatched = 0;
        for (const auto& [edge, count] : directed) {
            const auto reverse = directed.find({edge.second, edge.first});
            if (count != 1 || reverse == directed.end() || reverse->second != 1) ++unmatched;
        }
        CAPTURE(c.name, mesh.triangles.size() / 3, unmatched, volume, c.volume);
        CHECK(unmatched == 0);
        CHECK(volume > 0);
        if (c.volume > 0) {
            CHECK(std::abs(volume - c.volume) < 0.02 * c.volume);
            if (c.inscribed) CHECK(volume < c.volume);
        }
    }
}

TEST_CASE("reference.surfaces.poles_get_the_limit_normal_and_no_degenerate_triangles", "[unit][stability]") {
    // At the poles ∂φ/∂u = 0: parametric methods must give ±ẑ there (the documented limit), and
    // the pole rows must be fans of nu non-degenerate triangles: 2·nu·(nv − 1) triangles in all.
    const int nu = 16, nv = 8;
    for (const SurfaceDesc& d : {sphereDesc(0.8, nu, nv), ellipsoidDesc(glm::dvec3(1.0, 0.5, 0.3), nu, nv),
                                 superquadricDesc(glm::dvec3(1.0, 0.8, 0.6), 0.4, 1.6, nu, nv)}) {
        for (NormalSource source : {NormalSource::parametric, NormalSource::parametricNumeric,
                                    NormalSource::implicit, NormalSource::implicitNumeric}) {
            const Mesh mesh = tessellate(d, source);
            CHECK(mesh.positions.size() == std::size_t(3 * 2 * nu * (nv - 1)));
            std::size_t poles = 0, zeroArea = 0;
            for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
                const glm::dvec3 p = mesh.positions[i];
                if (p.x == 0 && p.y == 0) {
                    ++poles;
                    CAPTURE(nameOf(source), p.z, mesh.normals[i].x, mesh.normals[i].y, mesh.normals[i].z);
                    CHECK(glm::length(mesh.normals[i] - glm::dvec3(0, 0, p.z > 0 ? 1 : -1)) < 1e-12);
                }
                if (i % 3 == 0 &&
                    faceNormal(mesh.positions[i], mesh.positions[i + 1], mesh.positions[i + 2]) == glm::dvec3(0.0))
                    ++zeroArea;
            }
            CHECK(poles == std::size_t(2 * nu));  // one corner of each pole-fan triangle
            CHECK(zeroArea == 0);
        }
    }
}

TEST_CASE("reference.surfaces.metaballs_reject_parametric_normals", "[unit]") {
    const SurfaceDesc d = metaballsDesc({{glm::dvec3(0), 0.5}}, 1.0, 8);
    for (NormalSource source : {NormalSource::parametric, NormalSource::parametricNumeric}) {
        try {
            (void)tessellate(d, source);
            FAIL("no exception for parametric normals on metaballs");
        } catch (const std::invalid_argument& e) {
            const std::string what = e.what();
            CAPTURE(what);
            CHECK(what.find("metaballs") != std::string::npos);
            CHECK(what.find("implicit") != std::string::npos);
        }
    }
    CHECK_NOTHROW(tessellate(d, NormalSource::implicit));
}

TEST_CASE("reference.surfaces.invalid_parameters_are_rejected", "[unit]") {
    CHECK_THROWS_AS(tessellate(sphereDesc(0.0, 8, 4), NormalSource::face), std::invalid_argument);
    CHECK_THROWS_AS(tessellate(sphereDesc(1.0, 2, 4), NormalSource::face), std::invalid_argument);
    CHECK_THROWS_AS(tessellate(sphereDesc(1.0, 8, 1), NormalSource::face), std::invalid_argument);
    CHECK_THROWS_AS(tessellate(torusDesc(0.3, 0.3, 8, 8), NormalSource::face), std::invalid_argument);
    CHECK_THROWS_AS(tessellate(ellipsoidDesc(glm::dvec3(1, -1, 1), 8, 4), NormalSource::face),
                    std::invalid_argument);
    CHECK_THROWS_AS(tessellate(superquadricDesc(glm::dvec3(1), 2.0, 1.0, 8, 4), NormalSource::face),
                    std::invalid_argument);
    CHECK_THROWS_AS(tessellate(metaballsDesc({}, 1.0, 8), NormalSource::implicit), std::invalid_argument);
    CHECK_THROWS_AS(tessellate(metaballsDesc({{glm::dvec3(0), 0.5}}, 0.0, 8), NormalSource::implicit),
                    std::invalid_argument);
    CHECK_THROWS_AS(tessellate(metaballsDesc({{glm::dvec3(0), 0.5}}, 1.0, 1), NormalSource::implicit),
                    std::invalid_argument);
    CHECK_THROWS_AS(tessellate(sphereDesc(1.0, 8, 4), NormalSource::given), std::invalid_argument);
}

// --- metaballs ------------------------------------------------------------------------------

TEST_CASE("reference.surfaces.one_metaball_is_a_sphere_of_radius_r_over_sqrt_tau", "[unit]") {
    // F = r²/‖x − c‖² = τ ⇔ ‖x − c‖ = r/√τ: with r = 0.6, τ = 1.44 the radius is 0.5. Each vertex
    // is the root of f's linear interpolant along a grid edge, so its distance from the sphere is
    // a second-order interpolation error, bounded by the cell size here; refining the grid must
    // show it: the observed order of the max radial error is printed and checked.
    const glm::dvec3 centre(0.1, -0.2, 0.05);
    const double r = 0.6, tau = 1.44, expected = r / std::sqrt(tau);
    std::vector<double> errors;
    const std::vector<int> resolutions{8, 16, 32, 64};
    for (int n : resolutions) {
        const SurfaceDesc d = metaballsDesc({{centre, r}}, tau, n);
        const Mesh mesh = tessellate(d, NormalSource::implicit);
        const double cell = 2 * 1.1 * expected / n;  // the grid spans c ± 1.1·D, D = r/√τ
        double worst = 0, worstNormal = 0;
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
            const glm::dvec3 radial = mesh.positions[i] - centre;
            worst = std::max(worst, std::abs(glm::length(radial) - expected));
            // ∇f = 2r²(x − c)/‖x − c‖⁴ is radial: the implicit normal is exact at any position.
            worstNormal = std::max(worstNormal, angleBetween(mesh.normals[i], radial));
        }
        CAPTURE(n, worst, cell, worstNormal);
        CHECK(worst < cell);
        CHECK(worstNormal < 1e-13);
        errors.push_back(worst);
    }
    const std::string line = describe("metaball radial error", resolutions, errors);
    std::cout << line << '\n';
    const std::vector<double> orders = observedOrders(errors);
    INFO(line);
    // Second order, but the worst vertex changes with how the sphere meets the grid (which
    // edges it crosses nearly tangentially), so the pairwise orders scatter: observed 1.85, 2.03,
    // 1.95 for 8 → 64. The band ±0.2 covers that scatter and excludes first order.
    CHECK(orders.back() == Approx(2.0).margin(0.2));
}

// --- convergence ----------------------------------------------------------------------------

TEST_CASE("reference.surfaces.vertex_normals_converge_at_second_order", "[unit]") {
    // Max angular error over all vertices against the exact normal, segments n = 8 … 128 with
    // [n, n] cells (sphere and torus); the observed order p = log2(e(n)/e(2n)) is printed and its
    // value on the finest pair (64 → 128, the asymptotic regime) checked.
    const auto sphere = [](int n) { return sphereDesc(1.0, n, n); };
    const auto torus = [](int n) { return torusDesc(0.7, 0.3, n, n); };
    struct Expectation {
        std::string name;
        std::vector<double> errors;
        double order, margin;
    };
    std::vector<Expectation> cases{
        // Angle weighting, Newell of the link and area weighting on the torus: the stencil of
        // the diagonal-split grid is centrally symmetric about every vertex, so the O(h) terms of
        // the neighbouring face normals cancel and O(h²) remains.
        {"sphere smooth_angle", errorsOf(sphere, NormalSource::smoothAngle), 2.0, 0.15},
        {"torus smooth_angle", errorsOf(torus, NormalSource::smoothAngle), 2.0, 0.15},
        {"torus smooth (area)", errorsOf(torus, NormalSource::smooth), 2.0, 0.15},
        {"torus link newell", linkNewellErrorsOf(torus), 2.0, 0.15},
        // Area weighting on the sphere: first order. The faces round a vertex of row j from the
        // pole have areas ∝ j − ½ on the pole side and ∝ j + ½ on the equator side, so the
        // weighted mean of their normals (tilted by about ±Δv/2) is pulled towards the equator
        // by a fixed fraction of Δv/j. In row 1 that is a fixed fraction of Δv = π/n — measured
        // e ≈ 0.52/n at n = 128, about Δv/6 — which halves, not quarters, as n doubles; away
        // from the poles (j ∝ n) the pull is second order. Angle weighting has no such bias:
        // a vertex's angles on the pole side and on the equator side are both ≈ π.
        {"sphere smooth (area)", errorsOf(sphere, NormalSource::smooth), 1.0, 0.15},
        // Newell of the link is the area-weighted sum (normals.h): the same first order.
        {"sphere link newell", linkNewellErrorsOf(sphere), 1.0, 0.15},
    };
    for (Expectation& c : cases) {
        const std::string line = describe(c.name, kSegments, c.errors);
        std::cout << line << '\n';
        const std::vector<double> orders = observedOrders(c.errors);
        INFO(line);
        CHECK(orders.back() == Approx(c.order).margin(c.margin));
    }
}

TEST_CASE("reference.surfaces.numeric_parametric_normals_are_exact_on_trig_surfaces", "[unit]") {
    // parametricNumeric uses the grid spacing as the difference step, yet on the sphere and torus
    // its error does not fall with n: it is rounding at every n (see
    // central_differences_of_trig_surfaces_are_direction_exact) — no order to fit; the rounding
    // grows like ε/h ∝ n (3.6e-15 at n = 128 on the sphere), far below the bound. On the
    // superquadric, whose φ is not a product of sines and cosines, the step matters: away from
    // its singular lines the error of the grid-spaced difference is O(h²).
    for (const auto& [name, make] : std::vector<std::pair<std::string, std::function<SurfaceDesc(int)>>>{
             {"sphere", [](int n) { return sphereDesc(1.0, n, n); }},
             {"torus", [](int n) { return torusDesc(0.7, 0.3, n, n); }}}) {
        const std::vector<double> errors = errorsOf(make, NormalSource::parametricNumeric);
        const std::string line = describe(name + " parametric_numeric", kSegments, errors);
        std::cout << line << '\n';
        INFO(line);
        for (double e : errors) CHECK(e < 1e-13);
    }
    // The superquadric ε1 = 0.6, ε2 = 1.4 at fixed parameters (u, v) = (0.5, 0.4), (2.2, −0.8),
    // with the steps the grid would use for n = 8 … 128.
    const Superquadric<double> q{glm::dvec3(1.0, 0.8, 0.6), 0.6, 1.4};
    std::vector<double> errors;
    for (int n : kSegments) {
        double worst = 0;
        for (const glm::dvec2 uv : {glm::dvec2(0.5, 0.4), glm::dvec2(2.2, -0.8)}) {
            const Partials<double> p = numericPartials(q, uv.x, uv.y, 2 * pi / n, pi / n);
            worst = std::max(worst, angleBetween(glm::cross(p.du, p.dv), q.normalDirection(uv.x, uv.y)));
        }
        errors.push_back(worst);
    }
    const std::string line = describe("superquadric parametric_numeric (fixed points)", kSegments, errors);
    std::cout << line << '\n';
    INFO(line);
    CHECK(observedOrders(errors).back() == Approx(2.0).margin(0.15));
}

TEST_CASE("reference.surfaces.face_normals_converge_at_first_order", "[unit]") {
    // A triangle's normal is the exact normal somewhere inside it, O(h) away from each corner:
    // against the exact normal at its corners the error is first order — the price of flat
    // normals that smooth normals (second order) do not pay.
    for (const auto& [name, make] : std::vector<std::pair<std::string, std::function<SurfaceDesc(int)>>>{
             {"sphere", [](int n) { return sphereDesc(1.0, n, n); }},
             {"torus", [](int n) { return torusDesc(0.7, 0.3, n, n); }}}) {
        for (NormalSource source : {NormalSource::face, NormalSource::newell}) {
            const std::vector<double> errors = errorsOf(make, source);
            const std::string line = describe(name + " " + nameOf(source), kSegments, errors);
            std::cout << line << '\n';
            INFO(line);
            CHECK(observedOrders(errors).back() == Approx(1.0).margin(0.1));
        }
    }
}
