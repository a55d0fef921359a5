// Test support: one lit point whose GL 2.1 value is computed by hand, for the GL backend tests.
#pragma once

#include "glint/reference/geometry.h"
#include "glint/reference/scene.h"

#include <catch2/catch.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace glint::test {

// One lit point at eye (1.5, 1.5, 0) in a 4×4 float framebuffer under glOrtho(0, 4, 0, 4, −10, 10):
// window (1.5, 1.5), pixel (1, 1), which is not its mirror image (1, 2), so the row order counts.
struct PointScene {
    SceneDesc scene;
    ExpandedScene expanded;
};

inline PointScene litPoint(ShadeModel shade) {
    PointScene p;
    SceneDesc& s = p.scene;
    s.width = s.height = 4;
    s.framebuffer = FramebufferFormat::float32;
    s.background = Color(0, 0, 0, 1);
    s.shadeModel = shade;
    s.lighting = true;
    Light light = Light::defaults(0);
    light.ambient = Color(0.1, 0.2, 0.3, 1);
    light.diffuse = Color(0.9, 0.6, 0.3, 1);
    light.specular = Color(0.5, 0.5, 0.5, 1);
    light.positionEye = glm::dvec4(1.5, 1.5, 2, 1);    // 2 above the point: VP = (0, 0, 1), d = 2
    light.spotDirectionEye = glm::dvec3(0, 0.6, -0.8);  // −VP·ŝ = 0.8 > cos 45° = 0.707: inside
    light.spotCutoff = SpotCutoff(45);
    light.spotExponent = Exponent(2);
    light.attenuation = Attenuation(1, 0.5, 0.25);
    s.lights.push_back({.light = light, .position = light.positionEye, .spotDirection = light.spotDirectionEye});
    Material m;
    m.ambient = Color(0.2, 0.2, 0.2, 1);
    m.diffuse = Color(0.8, 0.8, 0.8, 0.7);
    m.specular = Color(1, 1, 1, 1);
    m.emission = Color(0.05, 0, 0, 1);
    m.shininess = Exponent(2);
    s.frontMaterial = s.backMaterial = m;

    p.expanded.projection = glm::ortho(0.0, 4.0, 0.0, 4.0, -10.0, 10.0);
    p.expanded.lightsEye = {light};
    p.expanded.lightModelviews = {glm::dmat4(1.0)};  // set under the identity: eye space
    DrawBatch b;
    b.primitive = Primitive::points;
    b.draw = DrawMode::points;
    b.front = b.back = m;
    b.vertices.push_back(Vertex{{1.5, 1.5, 0}, {0.6, 0, 0.8}, Color(1, 1, 1, 1)});
    p.expanded.batches.push_back(b);
    return p;
}

// The GL 2.1 §2.14.1 value of litPoint, by hand. n = (0.6, 0, 0.8), VP = (0, 0, 1), infinite
// viewer: ĥ = normalize(VP + (0,0,1)) = (0, 0, 1).
//   e_cm + a_cm·a_cs            = (0.05, 0, 0) + 0.2·0.2          = (0.09, 0.04, 0.04)
//   a_cm·a_cl                   = 0.2·(0.1, 0.2, 0.3)             = (0.02, 0.04, 0.06)
//   (n ⊙ VP)·d_cm·d_cl          = 0.8·0.8·(0.9, 0.6, 0.3)         = (0.576, 0.384, 0.192)
//   (n ⊙ ĥ)^2·s_cm·s_cl         = 0.8²·1·0.5                      = 0.32
//   bracket                     = (0.916, 0.744, 0.572)
//   att = 1/(1 + 0.5·2 + 0.25·2²) = 1/3;  spot = 0.8² = 0.64;  att·spot = 0.64/3
//   c = (0.09 + 0.916·0.64/3, 0.04 + 0.744·0.64/3, 0.04 + 0.572·0.64/3), alpha = d_cm alpha 0.7
inline const glm::vec4 kLitPoint{0.09f + 0.58624f / 3.0f, 0.04f + 0.15872f, 0.04f + 0.36608f / 3.0f, 0.7f};

inline void requireOnlyPixel(const Image& img, int px, int py, glm::vec4 expected, float tol, glm::vec4 background) {
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const glm::vec4 got = img.at(x, y);
            INFO("pixel (" << x << ", " << y << "): got (" << got.r << ", " << got.g << ", " << got.b << ", "
                           << got.a << ")");
            if (x == px && y == py) {
                INFO("expected (" << expected.r << ", " << expected.g << ", " << expected.b << ", " << expected.a
                                  << ") within " << tol);
                for (int c = 0; c < 4; ++c) CHECK(std::abs(got[c] - expected[c]) <= tol);
            } else {
                CHECK(got == background);
            }
        }
}

}  // namespace glint::test
