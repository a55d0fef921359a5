// The built-in surfaces as formulas: each parametric one as φ(u, v) with its analytic partials
// ∂φ/∂u, ∂φ/∂v, and each as an implicit f(x) = 0 with its analytic gradient ∇f; central
// differences of both for the numerical normal methods. Pure, templated on the scalar.
//
// Conventions shared by every surface, so that the analytic normals point outward:
//   - u is the longitude about the z axis, u ∈ [0, 2π), increasing counter-clockwise seen from +z;
//   - sphere, ellipsoid, superquadric: v is the latitude, v ∈ [−π/2, π/2] (south pole to north);
//     torus: v is the angle round the tube, v ∈ [0, 2π), v = 0 on the outer equator;
//   - ∂φ/∂u × ∂φ/∂v points outward, so a (u, v) cell wound counter-clockwise in the parameter
//     plane is counter-clockwise seen from outside;
//   - f < 0 inside, f > 0 outside, so ∇f points outward.
//
// Not implemented here: the tessellation (surfaces.cpp); the parametric normal at the poles,
// where ∂φ/∂u = 0 and the cross product vanishes (the tessellator substitutes the limit normal
// ±ẑ); superquadric exponents outside (0, 2), where Barr's normal and ∇f are singular on the
// coordinate planes.
#pragma once

#include "glint/reference/vecmath.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>

namespace glint {

template <class T> struct Partials {
    Vec3<T> du{T(0)};  // ∂φ/∂u
    Vec3<T> dv{T(0)};  // ∂φ/∂v
};

// sgn(x)·|x|^ε: Barr's signed power, which keeps a superquadric's octants symmetric.
template <class T> [[nodiscard]] T signedPow(T x, T epsilon) {
    if (x == T(0)) return T(0);
    return std::copysign(std::pow(std::abs(x), epsilon), x);
}

// d/dx sgn(x)|x|^ε = ε|x|^(ε−1): +∞ at x = 0 for ε < 1, 0 for ε > 1 (a true property of the
// surface's parametrization there, not a guard — see Superquadric::normalDirection).
template <class T> [[nodiscard]] T signedPowDerivative(T x, T epsilon) {
    return epsilon * std::pow(std::abs(x), epsilon - T(1));
}

// Sphere of radius r: φ = r (cos v cos u, cos v sin u, sin v), f = ‖x‖² − r².
template <class T> struct Sphere {
    T radius = T(1);

    [[nodiscard]] Vec3<T> point(T u, T v) const {
        return radius * Vec3<T>(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
    }
    [[nodiscard]] Partials<T> partials(T u, T v) const {
        return {radius * Vec3<T>(-std::cos(v) * std::sin(u), std::cos(v) * std::cos(u), T(0)),
                radius * Vec3<T>(-std::sin(v) * std::cos(u), -std::sin(v) * std::sin(u), std::cos(v))};
    }
    // ∂φ/∂u × ∂φ/∂v = r² cos v · (point / r): outward, zero at the poles.
    [[nodiscard]] Vec3<T> normalDirection(T u, T v) const {
        const Partials<T> d = partials(u, v);
        return glm::cross(d.du, d.dv);
    }
    [[nodiscard]] T value(const Vec3<T>& x) const { return glm::dot(x, x) - radius * radius; }
    [[nodiscard]] Vec3<T> gradient(const Vec3<T>& x) const { return T(2) * x; }
};

// Ellipsoid with semi-axes a = radii: φ = (a_x cos v cos u, a_y cos v sin u, a_z sin v),
// f = Σ (x_k / a_k)² − 1.
template <class T> struct Ellipsoid {
    Vec3<T> radii{T(1)};

    [[nodiscard]] Vec3<T> point(T u, T v) const {
        return radii * Vec3<T>(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
    }
    [[nodiscard]] Partials<T> partials(T u, T v) const {
        return {radii * Vec3<T>(-std::cos(v) * std::sin(u), std::cos(v) * std::cos(u), T(0)),
                radii * Vec3<T>(-std::sin(v) * std::cos(u), -std::sin(v) * std::sin(u), std::cos(v))};
    }
    [[nodiscard]] Vec3<T> normalDirection(T u, T v) const {
        const Partials<T> d = partials(u, v);
        return glm::cross(d.du, d.dv);
    }
    [[nodiscard]] T value(const Vec3<T>& x) const {
        const Vec3<T> q = x / radii;
        return glm::dot(q, q) - T(1);
    }
    [[nodiscard]] Vec3<T> gradient(const Vec3<T>& x) const { return T(2) * x / (radii * radii); }
};

// Torus about the z axis, centre circle of radius R, tube of radius r:
//   φ = ((R + r cos v) cos u, (R + r cos v) sin u, r sin v),
//   f = (‖x‖² + R² − r²)² − 4R²(x² + y²)
// — the quartic rather than (√(x² + y²) − R)² + z² − r², which has no square root to guard on the
// z axis and the same zero set.
template <class T> struct Torus {
    T majorRadius = T(0.7);  // R
    T minorRadius = T(0.3);  // r

    [[nodiscard]] Vec3<T> point(T u, T v) const {
        const T ring = majorRadius + minorRadius * std::cos(v);
        return Vec3<T>(ring * std::cos(u), ring * std::sin(u), minorRadius * std::sin(v));
    }
    [[nodiscard]] Partials<T> partials(T u, T v) const {
        const T ring = majorRadius + minorRadius * std::cos(v);
        return {Vec3<T>(-ring * std::sin(u), ring * std::cos(u), T(0)),
                minorRadius * Vec3<T>(-std::sin(v) * std::cos(u), -std::sin(v) * std::sin(u), std::cos(v))};
    }
    // = r (R + r cos v) (cos v cos u, cos v sin u, sin v): never zero for R > r.
    [[nodiscard]] Vec3<T> normalDirection(T u, T v) const {
        const Partials<T> d = partials(u, v);
        return glm::cross(d.du, d.dv);
    }
    [[nodiscard]] T value(const Vec3<T>& x) const {
        const T s = glm::dot(x, x) + majorRadius * majorRadius - minorRadius * minorRadius;
        return s * s - T(4) * majorRadius * majorRadius * (x.x * x.x + x.y * x.y);
    }
    // ∇f = 4s·x − 8R²(x, y, 0), s = ‖x‖² + R² − r².
    [[nodiscard]] Vec3<T> gradient(const Vec3<T>& x) const {
        const T s = glm::dot(x, x) + majorRadius * majorRadius - minorRadius * minorRadius;
        const T k = T(8) * majorRadius * majorRadius;
        return T(4) * s * x - k * Vec3<T>(x.x, x.y, T(0));
    }
};

// Barr's superquadric ellipsoid (1981), semi-axes a = radii, exponents ε1 (latitude), ε2
// (longitude), with S(·) = sgn(·)|·|^ε the signed power:
//   φ = (a_x S(cos v, ε1) S(cos u, ε2), a_y S(cos v, ε1) S(sin u, ε2), a_z S(sin v, ε1)),
//   f = (|x/a_x|^(2/ε2) + |y/a_y|^(2/ε2))^(ε2/ε1) + |z/a_z|^(2/ε1) − 1.
// ε1 = ε2 = 1 is the ellipsoid; ε < 1 squarer, 1 < ε < 2 pinched.
template <class T> struct Superquadric {
    Vec3<T> radii{T(1)};
    T epsilon1 = T(1);
    T epsilon2 = T(1);

    [[nodiscard]] Vec3<T> point(T u, T v) const {
        const T cv = signedPow(std::cos(v), epsilon1);
        return radii * Vec3<T>(cv * signedPow(std::cos(u), epsilon2),
                               cv * signedPow(std::sin(u), epsilon2), signedPow(std::sin(v), epsilon1));
    }
    // Infinite or zero where a sine or cosine vanishes and ε ≠ 1 (see signedPowDerivative); use
    // away from the lines u = kπ/2, v = 0, v = ±π/2.
    [[nodiscard]] Partials<T> partials(T u, T v) const {
        const T cu = std::cos(u), su = std::sin(u), cv = std::cos(v), sv = std::sin(v);
        const T pcv = signedPow(cv, epsilon1);
        const T dcv = signedPowDerivative(cv, epsilon1);
        return {radii * Vec3<T>(pcv * signedPowDerivative(cu, epsilon2) * -su,
                                pcv * signedPowDerivative(su, epsilon2) * cu, T(0)),
                radii * Vec3<T>(dcv * -sv * signedPow(cu, epsilon2), dcv * -sv * signedPow(su, epsilon2),
                                signedPowDerivative(sv, epsilon1) * cv)};
    }
    // ∂φ/∂u × ∂φ/∂v = λ(u, v) · n_B with Barr's normal vector
    //   n_B = (S(cos v, 2−ε1) S(cos u, 2−ε2) / a_x, S(cos v, 2−ε1) S(sin u, 2−ε2) / a_y, S(sin v, 2−ε1) / a_z)
    // and λ = a_x a_y a_z ε1 ε2 |sin v|^(ε1−1) |cos v|^(2ε1−1) |sin u cos u|^(ε2−1) ≥ 0 (expand the
    // cross product: every component carries the same factor). λ is 0 or ∞ on the lines where a
    // sine or cosine vanishes, so the cross product itself would give 0 or ∞·0 = NaN there on the
    // tessellation grid; n_B is its direction and finite everywhere for ε ∈ (0, 2).
    [[nodiscard]] Vec3<T> normalDirection(T u, T v) const {
        const T cv = signedPow(std::cos(v), T(2) - epsilon1);
        return Vec3<T>(cv * signedPow(std::cos(u), T(2) - epsilon2) / radii.x,
                       cv * signedPow(std::sin(u), T(2) - epsilon2) / radii.y,
                       signedPow(std::sin(v), T(2) - epsilon1) / radii.z);
    }
    [[nodiscard]] T value(const Vec3<T>& x) const {
        const Vec3<T> q = glm::abs(x / radii);
        const T g = std::pow(q.x, T(2) / epsilon2) + std::pow(q.y, T(2) / epsilon2);
        return std::pow(g, epsilon2 / epsilon1) + std::pow(q.z, T(2) / epsilon1) - T(1);
    }
    // With p = 2/ε2, g = |x/a_x|^p + |y/a_y|^p:
    //   ∂f/∂x = (2/ε1) g^(ε2/ε1 − 1) |x/a_x|^(p−1) sgn(x) / a_x,   ∂f/∂z = (2/ε1)|z/a_z|^(2/ε1 − 1) sgn(z) / a_z.
    // On the z axis g = 0 and g^(ε2/ε1 − 1)|x|^(p−1) ~ ρ^(2/ε1 − 1) → 0 for ε1 < 2: the limit 0
    // is returned instead of 0·∞.
    [[nodiscard]] Vec3<T> gradient(const Vec3<T>& x) const {
        const Vec3<T> q = glm::abs(x / radii);
        const T p = T(2) / epsilon2;
        const T g = std::pow(q.x, p) + std::pow(q.y, p);
        Vec3<T> grad(T(0));
        if (g > T(0)) {
            const T outer = (T(2) / epsilon1) * std::pow(g, epsilon2 / epsilon1 - T(1));
            grad.x = std::copysign(outer * std::pow(q.x, p - T(1)), x.x) / radii.x;
            grad.y = std::copysign(outer * std::pow(q.y, p - T(1)), x.y) / radii.y;
        }
        grad.z = std::copysign((T(2) / epsilon1) * std::pow(q.z, T(2) / epsilon1 - T(1)), x.z) / radii.z;
        return grad;
    }
};

// Metaballs: the field F(x) = Σ_i r_i² / ‖x − c_i‖², the surface F = τ (the threshold), written
// f = τ − F so that f < 0 inside. One ball alone is the sphere of radius r/√τ.
template <class T> struct MetaballField {
    struct Ball {
        Vec3<T> center{T(0)};
        T radius = T(0.5);
    };
    std::span<const Ball> balls;
    T threshold = T(1);

    // ‖x − c‖² is floored at (1e-9 r)² so that a sample exactly on a centre gives a huge finite
    // field (inside) rather than r²/0 = ∞, whose interpolation along an edge would be ∞/∞ = NaN.
    [[nodiscard]] static T squaredDistance(const Ball& b, const Vec3<T>& x) {
        const Vec3<T> d = x - b.center;
        const T floor = T(1e-9) * b.radius;
        return std::max(glm::dot(d, d), floor * floor);
    }
    [[nodiscard]] T value(const Vec3<T>& x) const {
        T field = T(0);
        for (const Ball& b : balls) field += b.radius * b.radius / squaredDistance(b, x);
        return threshold - field;
    }
    // ∇f = −∇F = Σ 2 r_i² (x − c_i) / ‖x − c_i‖⁴.
    [[nodiscard]] Vec3<T> gradient(const Vec3<T>& x) const {
        Vec3<T> grad(T(0));
        for (const Ball& b : balls) {
            const T d2 = squaredDistance(b, x);
            grad += (T(2) * b.radius * b.radius / (d2 * d2)) * (x - b.center);
        }
        return grad;
    }
};

// Central differences: error h²/6 · φ''' (per component) for the partials, h²/6 · ∂³f for the
// gradient, plus rounding of order ε·|φ|/h.
template <class T, class Surface>
[[nodiscard]] Partials<T> numericPartials(const Surface& s, T u, T v, T hu, T hv) {
    return {(s.point(u + hu, v) - s.point(u - hu, v)) / (T(2) * hu),
            (s.point(u, v + hv) - s.point(u, v - hv)) / (T(2) * hv)};
}

template <class T, class Field>
[[nodiscard]] Vec3<T> numericGradient(const Field& f, const Vec3<T>& x, T h) {
    const T twoH = T(2) * h;
    return Vec3<T>((f.value(x + Vec3<T>(h, 0, 0)) - f.value(x - Vec3<T>(h, 0, 0))) / twoH,
                   (f.value(x + Vec3<T>(0, h, 0)) - f.value(x - Vec3<T>(0, h, 0))) / twoH,
                   (f.value(x + Vec3<T>(0, 0, h)) - f.value(x - Vec3<T>(0, 0, h))) / twoH);
}

// The step that balances the truncation error h²·|f'''|/6 against rounding ε·|f|/h: h = ε^(1/3)
// times the length scale of the surface (about 6e-6 for double at unit scale).
template <class T> [[nodiscard]] T balancedStep(T lengthScale) {
    return std::cbrt(std::numeric_limits<T>::epsilon()) * lengthScale;
}

}  // namespace glint
