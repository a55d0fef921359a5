// The vector and matrix types of the reference, templated on the scalar, and the one normalization
// every component shares. GLM does the arithmetic; this header only names its types for a scalar
// T and converts the double-precision scene values into them.
#pragma once

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

namespace glint {

template <class T> using Vec3 = glm::vec<3, T, glm::defaultp>;
template <class T> using Vec4 = glm::vec<4, T, glm::defaultp>;
template <class T> using Mat3 = glm::mat<3, 3, T, glm::defaultp>;
template <class T> using Mat4 = glm::mat<4, 4, T, glm::defaultp>;

template <class T> [[nodiscard]] constexpr Vec3<T> vec3Of(const glm::dvec3& v) { return Vec3<T>(T(v.x), T(v.y), T(v.z)); }
template <class T> [[nodiscard]] constexpr Vec4<T> vec4Of(const glm::dvec4& v) { return Vec4<T>(T(v.x), T(v.y), T(v.z), T(v.w)); }

// Unit vector along v; the zero vector for a zero or non-finite input instead of NaN. Dividing by
// the largest component first keeps ‖v‖² from overflowing (‖v‖ = 1e30 in float) or underflowing
// to zero (denormal components), so any finite non-zero v gets its true direction. Each component
// is tested for finiteness: std::max drops a NaN that is not its first argument, so testing only
// `largest` would let (1, NaN, 0) through as NaN.
template <class T> [[nodiscard]] Vec3<T> safeNormalize(const Vec3<T>& v) {
    if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z))) return Vec3<T>(T(0));
    const T largest = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    if (!(largest > T(0))) return Vec3<T>(T(0));
    const Vec3<T> scaled = v / largest;
    return scaled / glm::length(scaled);
}

}  // namespace glint
