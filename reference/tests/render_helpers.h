// Scenes for the renderer tests: a window-aligned ortho camera (object x, y = window x, y, exact in
// float for power-of-two sizes), lighting off unless a test turns it on.
#pragma once

#include "glint/reference/render.h"
#include "glint/reference/scene.h"

#include <glm/glm.hpp>

#include <cmath>
#include <vector>

namespace glint::test {

inline SceneDesc windowScene(int width, int height) {
    SceneDesc s;
    s.width = width;
    s.height = height;
    s.lighting = false;
    s.depthTest = false;
    s.camera.projection = Camera::Projection::ortho;
    s.camera.params = {0, double(width), 0, double(height), -1, 1};
    return s;
}

inline ObjectDesc object(Primitive p, std::vector<glm::dvec3> vertices, std::vector<Color> colors = {}) {
    ObjectDesc o;
    o.primitive = p;
    o.vertices = std::move(vertices);
    o.normals.assign(o.vertices.size(), glm::dvec3(0, 0, 1));
    o.colors = std::move(colors);
    return o;
}

inline std::size_t index(const RefImage& img, int x, int y) {
    return std::size_t(y) * std::size_t(img.color.width) + std::size_t(x);
}

inline std::vector<glm::vec4> candidatesOf(const RefImage& img, int x, int y) {
    const std::size_t i = index(img, x, y);
    return {img.candidates.begin() + img.candidateBegin[i], img.candidates.begin() + img.candidateBegin[i + 1]};
}

}  // namespace glint::test

namespace glint::test {

// A UV sphere as explicit independent triangles with the exact normals (the position over the
// radius): `slices` around z... around y, `stacks` from pole to pole. Built here so that the tests
// need no tessellation code.
inline ObjectDesc uvSphere(double radius, int slices, int stacks) {
    const double pi = 3.14159265358979323846;
    auto at = [&](int i, int j) {
        const double phi = 2 * pi * i / slices, theta = pi * j / stacks;
        return glm::dvec3(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
    };
    ObjectDesc o;
    o.primitive = Primitive::triangles;
    for (int j = 0; j < stacks; ++j)
        for (int i = 0; i < slices; ++i) {
            const glm::dvec3 a = at(i, j), b = at(i, j + 1), c = at(i + 1, j + 1), d = at(i + 1, j);
            for (const glm::dvec3& n : {a, b, c, a, c, d}) {
                o.vertices.push_back(radius * n);
                o.normals.push_back(n);
            }
        }
    return o;
}

}  // namespace glint::test
