// Matrices as GL builds them, lights as glLightfv stores them, normals of explicit geometry.
#include "glint/reference/geometry.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace glint;

namespace {

void requireNear(const glm::dvec4& a, const glm::dvec4& b, double eps = 1e-12) {
    CAPTURE(a.x, a.y, a.z, a.w, b.x, b.y, b.z, b.w);
    for (int i = 0; i < 4; ++i) REQUIRE(a[i] == Approx(b[i]).margin(eps));
}

}  // namespace

TEST_CASE("reference.geometry.projections_map_the_frustum_corners", "[unit]") {
    // glOrtho(l, r, b, t, n, f) maps (l, b, −n) to (−1, −1, −1) and (r, t, −f) to (1, 1, 1).
    Camera c;
    c.params = {-2, 6, -1, 3, 1, 9};
    requireNear(projectionMatrix(c, 8, 8) * glm::dvec4(-2, -1, -1, 1), {-1, -1, -1, 1});
    requireNear(projectionMatrix(c, 8, 8) * glm::dvec4(6, 3, -9, 1), {1, 1, 1, 1});
    // glFrustum: the near-plane corner (r, t, −n) goes to (n, n, −n, n): NDC (1, 1, −1); a point on
    // the far plane at (r·f/n, b·f/n, −f) to NDC (1, −1, 1).
    c.projection = Camera::Projection::frustum;
    c.params = {-1, 2, -1, 1, 2, 10};
    requireNear(projectionMatrix(c, 8, 8) * glm::dvec4(2, 1, -2, 1), {2, 2, -2, 2});
    const glm::dvec4 far = projectionMatrix(c, 8, 8) * glm::dvec4(10, -5, -10, 1);
    requireNear(far / far.w, {1, -1, 1, 1});
    // gluPerspective(90°, aspect 2, 1, 3): f = cot 45° = 1; (x, y, z) = (2, 1, −1) is the
    // near-plane corner: NDC (2/2, 1, −1).
    c.projection = Camera::Projection::perspective;
    c.params = {90, 1, 3, 0, 0, 0};
    const glm::dvec4 p = projectionMatrix(c, 200, 100) * glm::dvec4(2, 1, -1, 1);
    requireNear(p / p.w, {1, 1, -1, 1});
}

TEST_CASE("reference.geometry.look_at_puts_the_eye_at_the_origin_looking_down_minus_z", "[unit]") {
    Camera c;
    c.lookAt = true;
    c.eye = {3, 0, 0};
    c.center = {0, 0, 0};
    c.up = {0, 5, 0};  // gluLookAt does not need a unit up
    const glm::dmat4 v = viewMatrix(c);
    requireNear(v * glm::dvec4(3, 0, 0, 1), {0, 0, 0, 1});
    requireNear(v * glm::dvec4(0, 0, 0, 1), {0, 0, -3, 1});   // the centre, 3 ahead
    requireNear(v * glm::dvec4(3, 1, 0, 1), {0, 1, 0, 1});    // up stays up
    requireNear(v * glm::dvec4(3, 0, -1, 1), {1, 0, 0, 1});   // looking down −x, −z world is to the right
}

TEST_CASE("reference.geometry.transforms_post_multiply_in_list_order", "[unit]") {
    // [translate (1,0,0), rotate 90° about (0,0,7)] = T·R: the point (1,0,0) is rotated to (0,1,0)
    // first, then translated to (1,1,0). The axis is normalized (length 7 here).
    const std::vector<TransformOp> ops = {{TransformOp::Kind::translate, {1, 0, 0}, 0},
                                          {TransformOp::Kind::rotate, {0, 0, 7}, 90},
                                          {TransformOp::Kind::scale, {2, 3, 4}, 0}};
    // With the scale last: (0.5, 0, 0) → scale (1, 0, 0) → rotate (0, 1, 0) → translate (1, 1, 0).
    requireNear(transformMatrix(ops) * glm::dvec4(0.5, 0, 0, 1), {1, 1, 0, 1});
}

TEST_CASE("reference.geometry.light_position_and_spot_direction_follow_the_modelview", "[unit]") {
    // Under a view that translates by (0, 0, −5) and rotates 90° about y, a world-space light at
    // (1, 0, 0, 1) is transformed with the translation; its spot direction only by the 3×3.
    Camera c;
    c.lookAt = true;
    c.eye = {0, 0, 5};
    c.center = {0, 0, 0};
    const glm::dmat4 view = viewMatrix(c);  // translate (0, 0, −5)
    LightDesc d;
    d.position = {1, 0, 0, 1};
    d.spotDirection = {0, 0, -1};
    d.space = LightSpace::world;
    const Light w = lightToEye(d, view);
    requireNear(w.positionEye, {1, 0, -5, 1});
    requireNear(glm::dvec4(w.spotDirectionEye, 0), {0, 0, -1, 0});  // no translation
    d.space = LightSpace::eye;
    requireNear(lightToEye(d, view).positionEye, {1, 0, 0, 1});
}

TEST_CASE("reference.geometry.face_normals_expand_a_strip_per_triangle", "[unit]") {
    // A strip folded along x = 1: the first triangle in z = 0, the second rises in z. With face
    // normals each triangle gets its own normal, so the strip becomes independent triangles, the
    // odd one wound (v2, v1, v3) under the last-vertex convention (its last vertex, v3, stays last)
    // and its normal still pointing to the same side as the first one's.
    SceneDesc s;
    ObjectDesc o;
    o.primitive = Primitive::triangleStrip;
    o.vertices = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 1}};
    o.normalSource = NormalSource::face;
    s.objects.push_back(o);
    const ExpandedScene e = expandScene(s);
    REQUIRE(e.batches.size() == 1);
    const DrawBatch& b = e.batches[0];
    REQUIRE(b.primitive == Primitive::triangles);
    REQUIRE(b.vertices.size() == 6);
    // Triangle 0: (v1 − v0) × (v2 − v0) = (0,1,0) × (1,0,0) = (0, 0, −1).
    requireNear(glm::dvec4(b.vertices[0].normal, 0), {0, 0, -1, 0});
    // Triangle 1 = (v2, v1, v3): (v1 − v2) × (v3 − v2) = (−1,1,0) × (0,1,1) = (1, 1, −1)/√3.
    const double r = 1 / std::sqrt(3.0);
    requireNear(glm::dvec4(b.vertices[3].normal, 0), {r, r, -r, 0});
    REQUIRE(b.vertices[3].position == glm::dvec3(1, 0, 0));
    REQUIRE(b.vertices[5].position == glm::dvec3(1, 1, 1));
}

TEST_CASE("reference.geometry.smooth_normals_weld_and_weight_by_area", "[unit]") {
    // Two triangles sharing the edge (0,0,0)–(1,0,0) at a right angle: in z = 0,
    // (1,0,0) × (0,1,0) = (0,0,1) (|·| = 2·area = 1); in y = 0, (0,0,2) × (1,0,0) = (0,2,0)
    // (2·area = 2). Area weighting sums the unnormalized cross products at each welded position:
    // (0, 2, 1)/√5 at both ends of the shared edge; (0,1,0) touches only the first: (0, 0, 1).
    SceneDesc s;
    ObjectDesc o;
    o.primitive = Primitive::triangles;
    o.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {0, 0, 2}, {1, 0, 0}};
    o.normalSource = NormalSource::smooth;
    s.objects.push_back(o);
    const DrawBatch b = expandScene(s).batches[0];
    const glm::dvec3 expected = glm::normalize(glm::dvec3(0, 2, 1));
    requireNear(glm::dvec4(b.vertices[0].normal, 0), glm::dvec4(expected, 0));
    requireNear(glm::dvec4(b.vertices[3].normal, 0), glm::dvec4(expected, 0));  // welded
    requireNear(glm::dvec4(b.vertices[2].normal, 0), {0, 0, 1, 0});            // only in one face
}

// [material] on an object sets both faces (glMaterial(GL_FRONT_AND_BACK)); [material.back]
// overrides the back; an object with neither takes the scene's two. Distinct shininess values
// name each source, so a wrong pick shows which rule failed.
TEST_CASE("reference.geometry.face_materials_resolve_object_then_scene", "[unit]") {
    constexpr double kSceneFront = 1, kSceneBack = 2, kObjectFront = 3, kObjectBack = 4;
    SceneDesc scene;
    scene.frontMaterial.shininess = Exponent(kSceneFront);
    scene.backMaterial.shininess = Exponent(kSceneBack);
    Material objectFront, objectBack;
    objectFront.shininess = Exponent(kObjectFront);
    objectBack.shininess = Exponent(kObjectBack);

    ObjectDesc none;
    FaceMaterials m = faceMaterials(scene, none);
    CHECK(m.front.shininess.value() == kSceneFront);
    CHECK(m.back.shininess.value() == kSceneBack);

    ObjectDesc frontOnly;
    frontOnly.frontMaterial = objectFront;
    m = faceMaterials(scene, frontOnly);
    CHECK(m.front.shininess.value() == kObjectFront);
    CHECK(m.back.shininess.value() == kObjectFront);

    ObjectDesc both = frontOnly;
    both.backMaterial = objectBack;
    m = faceMaterials(scene, both);
    CHECK(m.front.shininess.value() == kObjectFront);
    CHECK(m.back.shininess.value() == kObjectBack);

    ObjectDesc backOnly;
    backOnly.backMaterial = objectBack;
    m = faceMaterials(scene, backOnly);
    CHECK(m.front.shininess.value() == kSceneFront);
    CHECK(m.back.shininess.value() == kObjectBack);

    // expandScene() draws with the same pair.
    scene.objects = {both};
    scene.objects[0].surface = SurfaceDesc{};
    scene.objects[0].normalSource = NormalSource::parametric;
    const ExpandedScene ex = expandScene(scene);
    REQUIRE(ex.batches.size() == 1);
    CHECK(ex.batches[0].front.shininess.value() == kObjectFront);
    CHECK(ex.batches[0].back.shininess.value() == kObjectBack);
}
