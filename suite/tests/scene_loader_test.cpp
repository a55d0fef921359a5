// Scene loader tests. Expected values are GL's own (the GL 2.1 state tables 6.9–6.11 for defaults)
// or the literal numbers written in the scene text, never the loader's output fed back to itself.
#include "glint/suite/scene_loader.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using glint::Color;
using glint::suite::loadScene;
using glint::suite::parseScene;
using glint::suite::SceneError;

namespace {

const fs::path kSourceDir = GLINT_SOURCE_DIR;

// The message a scene text fails with, or "" when it loads.
std::string failure(const std::string& text) {
    try {
        (void)parseScene(text, "t.toml");
    } catch (const SceneError& e) {
        return e.what();
    }
    return "";
}

bool same(const Color& a, const Color& b) { return a == b; }

std::string show(const glm::dvec4& v) {
    std::ostringstream s;
    s << "(" << v.x << ", " << v.y << ", " << v.z << ", " << v.w << ")";
    return s.str();
}

fs::path scratch(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / "glint-scene-loader-test";
    fs::create_directories(dir);
    return dir / name;
}

// The smallest loadable scene: one explicit triangle with given normals.
constexpr const char* kTriangle = R"(
[[object]]
vertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
normals = [[0, 0, 1], [0, 0, 1], [0, 0, 1]]
)";

}  // namespace

TEST_CASE("suite.scene_loader.defaults_are_gl_initial_state", "[unit]") {
    const glint::SceneDesc s = parseScene(std::string(kTriangle) + "[[light]]\n[[light]]\n", "defaults.toml");
    CHECK(s.path == "defaults.toml");
    CHECK(s.description.empty());
    CHECK(s.width == 64);
    CHECK(s.height == 64);
    CHECK(s.framebuffer == glint::FramebufferFormat::float32);
    CHECK(same(s.background, Color(0, 0, 0, 1)));
    CHECK(s.shadeModel == glint::ShadeModel::smooth);  // GL_SMOOTH is GL's initial shade model
    CHECK(s.lighting);
    CHECK_FALSE(s.normalize);
    CHECK_FALSE(s.rescaleNormal);
    CHECK(s.depthTest);
    CHECK(s.frontFace == glint::FrontFace::ccw);
    CHECK(s.cullFace == glint::CullFace::none);
    CHECK(s.provokingVertex == glint::ProvokingVertex::last);
    CHECK_FALSE(s.camera.lookAt);
    CHECK_FALSE(s.tolerance.has_value());
    CHECK(s.effects.empty());

    // Table 6.10: GL_LIGHT_MODEL_AMBIENT (0.2, 0.2, 0.2, 1), LOCAL_VIEWER and TWO_SIDE false,
    // COLOR_CONTROL SINGLE_COLOR.
    CHECK(same(s.lightModel.ambient, Color(0.2, 0.2, 0.2, 1)));
    CHECK_FALSE(s.lightModel.localViewer);
    CHECK_FALSE(s.lightModel.twoSide);
    CHECK(s.lightModel.colorControl == glint::ColorControl::single);

    // Table 6.11: light 0 has white diffuse and specular, the others black; all lights ambient
    // (0,0,0,1), position (0,0,1,0), spot direction (0,0,−1), exponent 0, cutoff 180,
    // attenuation (1, 0, 0).
    REQUIRE(s.lights.size() == 2);
    const glint::Light& l0 = s.lights[0].light;
    const glint::Light& l1 = s.lights[1].light;
    CAPTURE(show(l0.diffuse), show(l1.diffuse));
    CHECK(same(l0.diffuse, Color(1, 1, 1, 1)));
    CHECK(same(l0.specular, Color(1, 1, 1, 1)));
    CHECK(same(l1.diffuse, Color(0, 0, 0, 1)));
    CHECK(same(l1.specular, Color(0, 0, 0, 1)));
    for (const glint::LightDesc& d : s.lights) {
        CHECK(d.space == glint::LightSpace::eye);
        CHECK(same(d.light.ambient, Color(0, 0, 0, 1)));
        CHECK(d.position == glm::dvec4(0, 0, 1, 0));
        CHECK(d.spotDirection == glm::dvec3(0, 0, -1));
        CHECK(d.light.spotExponent.value() == 0);
        CHECK(d.light.spotCutoff.degrees() == 180);
        CHECK(d.light.attenuation.constant() == 1);
        CHECK(d.light.attenuation.linear() == 0);
        CHECK(d.light.attenuation.quadratic() == 0);
    }

    // Table 6.9: material ambient (0.2,0.2,0.2,1), diffuse (0.8,0.8,0.8,1), specular and
    // emission (0,0,0,1), shininess 0, both faces.
    for (const glint::Material* m : {&s.frontMaterial, &s.backMaterial}) {
        CHECK(same(m->ambient, Color(0.2, 0.2, 0.2, 1)));
        CHECK(same(m->diffuse, Color(0.8, 0.8, 0.8, 1)));
        CHECK(same(m->specular, Color(0, 0, 0, 1)));
        CHECK(same(m->emission, Color(0, 0, 0, 1)));
        CHECK(m->shininess.value() == 0);
    }
    // GL_COLOR_MATERIAL is disabled initially; face FRONT_AND_BACK, mode AMBIENT_AND_DIFFUSE.
    CHECK_FALSE(s.colorMaterial.enabled);
    CHECK(s.colorMaterial.face == glint::Face::frontAndBack);
    CHECK(s.colorMaterial.mode == glint::ColorMaterialMode::ambientAndDiffuse);

    REQUIRE(s.objects.size() == 1);
    const glint::ObjectDesc& o = s.objects[0];
    CHECK(o.primitive == glint::Primitive::triangles);
    CHECK(o.normalSource == glint::NormalSource::given);
    CHECK(o.draw == glint::DrawMode::triangles);
    CHECK_FALSE(o.color.has_value());
    CHECK(o.colors.empty());
    CHECK_FALSE(o.frontMaterial.has_value());
    CHECK(o.transform.empty());
}

TEST_CASE("suite.scene_loader.every_top_level_key_is_read", "[unit]") {
    const glint::SceneDesc s = parseScene(std::string(R"(
description = "all keys"
size = [128, 32]
framebuffer = "rgba8"
background = [0.25, 0.5, 0.75]
shade_model = "phong"
lighting = false
normalize = true
rescale_normal = true
depth_test = false
front_face = "cw"
cull_face = "front_and_back"
provoking_vertex = "first"
effects = ["gouraud_shading"]

[camera]
frustum = [-2, 2, -1, 1, 0.5, 20]
eye = [0, 0, 3]
up = [0, 1, 0]

[light_model]
ambient = [0.1, 0.2, 0.3, 0.4]
local_viewer = true
two_side = true
color_control = "separate_specular"

[color_material]
face = "back"
mode = "specular"

[tolerance]
abs = 2.5e-4
reason = "llvmpipe pow"
)") + kTriangle,
                                          "all.toml");
    CHECK(s.description == "all keys");
    CHECK(s.width == 128);
    CHECK(s.height == 32);
    CHECK(s.framebuffer == glint::FramebufferFormat::rgba8);
    CAPTURE(show(s.background));
    CHECK(same(s.background, Color(0.25, 0.5, 0.75, 1)));  // three components: alpha 1, as glColor3
    CHECK(s.shadeModel == glint::ShadeModel::phong);
    CHECK_FALSE(s.lighting);
    CHECK(s.normalize);
    CHECK(s.rescaleNormal);
    CHECK_FALSE(s.depthTest);
    CHECK(s.frontFace == glint::FrontFace::cw);
    CHECK(s.cullFace == glint::CullFace::frontAndBack);
    CHECK(s.provokingVertex == glint::ProvokingVertex::first);
    CHECK(s.effects == std::vector<std::string>{"gouraud_shading"});  // unlit phong: what the loader derives

    CHECK(s.camera.projection == glint::Camera::Projection::frustum);
    CHECK(s.camera.params == std::array<double, 6>{-2, 2, -1, 1, 0.5, 20});
    CHECK(s.camera.lookAt);
    CHECK(s.camera.eye == glm::dvec3(0, 0, 3));
    CHECK(s.camera.center == glm::dvec3(0, 0, -1));  // not given: the default centre
    CHECK(s.camera.up == glm::dvec3(0, 1, 0));

    CHECK(same(s.lightModel.ambient, Color(0.1, 0.2, 0.3, 0.4)));
    CHECK(s.lightModel.localViewer);
    CHECK(s.lightModel.twoSide);
    CHECK(s.lightModel.colorControl == glint::ColorControl::separateSpecular);

    CHECK(s.colorMaterial.enabled);  // the table's presence enables GL_COLOR_MATERIAL
    CHECK(s.colorMaterial.face == glint::Face::back);
    CHECK(s.colorMaterial.mode == glint::ColorMaterialMode::specular);

    REQUIRE(s.tolerance.has_value());
    CHECK(s.tolerance->abs == 2.5e-4);
    CHECK(s.tolerance->reason == "llvmpipe pow");
}

TEST_CASE("suite.scene_loader.projections_are_read", "[unit]") {
    const glint::SceneDesc o = parseScene(std::string("[camera]\northo = [-3, 3, -2, 2, 1, -1]\n") + kTriangle, "o");
    CHECK(o.camera.projection == glint::Camera::Projection::ortho);
    CHECK(o.camera.params == std::array<double, 6>{-3, 3, -2, 2, 1, -1});
    CHECK_FALSE(o.camera.lookAt);
    const glint::SceneDesc p = parseScene(std::string("[camera]\nperspective = [45, 0.1, 100]\n") + kTriangle, "p");
    CHECK(p.camera.projection == glint::Camera::Projection::perspective);
    CHECK(p.camera.params[0] == 45);
    CHECK(p.camera.params[1] == 0.1);
    CHECK(p.camera.params[2] == 100);
    // No [camera]: the SceneDesc default, ortho [-1, 1, -1, 1, -10, 10].
    const glint::SceneDesc d = parseScene(kTriangle, "d");
    CHECK(d.camera.projection == glint::Camera::Projection::ortho);
    CHECK(d.camera.params == std::array<double, 6>{-1, 1, -1, 1, -10, 10});
}

TEST_CASE("suite.scene_loader.light_keys_are_read_per_index", "[unit]") {
    const glint::SceneDesc s = parseScene(std::string(R"(
[[light]]
specular = [0, 0, 0]

[[light]]
position = [1, 2, 3, 1]
space = "world"
ambient = [0.1, 0.1, 0.1, 1]
diffuse = [0.5, 0.25, 0.125, 1]
specular = [0.3, 0.3, 0.3]
spot_direction = [0, -1, 0]
spot_exponent = 12.5
spot_cutoff = 45
attenuation = [0.5, 0.25, 0.125]
)") + kTriangle,
                                          "l.toml");
    REQUIRE(s.lights.size() == 2);
    // Light 0 keeps its white diffuse when only specular is set.
    CHECK(same(s.lights[0].light.diffuse, Color(1, 1, 1, 1)));
    CHECK(same(s.lights[0].light.specular, Color(0, 0, 0, 1)));
    const glint::LightDesc& d = s.lights[1];
    CHECK(d.space == glint::LightSpace::world);
    CHECK(d.position == glm::dvec4(1, 2, 3, 1));
    CHECK(same(d.light.ambient, Color(0.1, 0.1, 0.1, 1)));
    CHECK(same(d.light.diffuse, Color(0.5, 0.25, 0.125, 1)));
    CHECK(same(d.light.specular, Color(0.3, 0.3, 0.3, 1)));
    CHECK(d.spotDirection == glm::dvec3(0, -1, 0));
    CHECK(d.light.spotExponent.value() == 12.5);
    CHECK(d.light.spotCutoff.degrees() == 45);
    CHECK(d.light.attenuation.constant() == 0.5);
    CHECK(d.light.attenuation.linear() == 0.25);
    CHECK(d.light.attenuation.quadratic() == 0.125);
}

TEST_CASE("suite.scene_loader.range_boundaries_are_inclusive_as_in_gl", "[unit]") {
    // GL's ranges are closed: 0 and 128 for the exponents, 0, 90 and 180 for the cutoff.
    for (const char* v : {"0", "128"}) {
        CAPTURE(v);
        CHECK(failure(std::string("[material]\nshininess = ") + v + "\n" + kTriangle).empty());
        CHECK(failure(std::string("[[light]]\nspot_exponent = ") + v + "\n" + kTriangle).empty());
    }
    for (const char* v : {"0", "90", "180"}) {
        CAPTURE(v);
        CHECK(failure(std::string("[[light]]\nspot_cutoff = ") + v + "\n" + kTriangle).empty());
    }
    for (const char* v : {"-0.001", "128.001"}) {
        CAPTURE(v);
        CHECK_THAT(failure(std::string("[material]\nshininess = ") + v + "\n" + kTriangle),
                   Catch::Contains("t.toml:2:13: material.shininess: expected GL_SHININESS in [0, 128]"));
    }
    for (const char* v : {"90.5", "179.9", "-1"}) {
        CAPTURE(v);
        CHECK_THAT(failure(std::string("[[light]]\nspot_cutoff = ") + v + "\n" + kTriangle),
                   Catch::Contains("light[0].spot_cutoff: expected GL_SPOT_CUTOFF in [0, 90] or exactly 180"));
    }
    // Eight lights is GL's minimum GL_MAX_LIGHTS and what the loader admits.
    std::string eight;
    for (int i = 0; i < 8; ++i) eight += "[[light]]\n";
    CHECK(failure(eight + kTriangle).empty());
    CHECK_THAT(failure(eight + "[[light]]\n" + kTriangle), Catch::Contains("t.toml:9:1: light[8]: expected at most 8 lights"));
}

TEST_CASE("suite.scene_loader.material_back_overrides_only_its_keys", "[unit]") {
    const glint::SceneDesc s = parseScene(std::string(R"(
[material]
ambient = [0.1, 0.1, 0.1, 1]
diffuse = [1, 0, 0, 1]
specular = [0.5, 0.5, 0.5, 1]
emission = [0, 0.1, 0, 1]
shininess = 30

[material.back]
diffuse = [0, 0, 1, 1]
shininess = 5
)") + kTriangle,
                                          "m.toml");
    CHECK(same(s.frontMaterial.ambient, Color(0.1, 0.1, 0.1, 1)));
    CHECK(same(s.frontMaterial.diffuse, Color(1, 0, 0, 1)));
    CHECK(same(s.frontMaterial.specular, Color(0.5, 0.5, 0.5, 1)));
    CHECK(same(s.frontMaterial.emission, Color(0, 0.1, 0, 1)));
    CHECK(s.frontMaterial.shininess.value() == 30);
    // The back face starts from the front's values and changes only the two keys it names.
    CHECK(same(s.backMaterial.ambient, Color(0.1, 0.1, 0.1, 1)));
    CHECK(same(s.backMaterial.diffuse, Color(0, 0, 1, 1)));
    CHECK(same(s.backMaterial.specular, Color(0.5, 0.5, 0.5, 1)));
    CHECK(same(s.backMaterial.emission, Color(0, 0.1, 0, 1)));
    CHECK(s.backMaterial.shininess.value() == 5);
}

TEST_CASE("suite.scene_loader.object_material_starts_from_the_scene_material", "[unit]") {
    const glint::SceneDesc s = parseScene(R"(
[material]
specular = [1, 1, 1, 1]
shininess = 10

[material.back]
emission = [0.5, 0, 0, 1]

[[object]]
surface = "sphere"

[object.material]
diffuse = [0, 1, 0, 1]

[object.material.back]
shininess = 64

[[object]]
surface = "sphere"
)",
                                          "om.toml");
    REQUIRE(s.objects.size() == 2);
    const glint::ObjectDesc& o = s.objects[0];
    REQUIRE(o.frontMaterial.has_value());
    REQUIRE(o.backMaterial.has_value());
    // Front: the scene's front (specular 1, shininess 10) with the object's diffuse.
    CHECK(same(o.frontMaterial->diffuse, Color(0, 1, 0, 1)));
    CHECK(same(o.frontMaterial->specular, Color(1, 1, 1, 1)));
    CHECK(o.frontMaterial->shininess.value() == 10);
    CHECK(same(o.frontMaterial->emission, Color(0, 0, 0, 1)));
    // Back: the scene's back (its red emission), the object's diffuse for both faces, then 64.
    CHECK(same(o.backMaterial->diffuse, Color(0, 1, 0, 1)));
    CHECK(same(o.backMaterial->emission, Color(0.5, 0, 0, 1)));
    CHECK(o.backMaterial->shininess.value() == 64);
    // An object without [object.material] uses the scene's.
    CHECK_FALSE(s.objects[1].frontMaterial.has_value());
    CHECK_FALSE(s.objects[1].backMaterial.has_value());
}

TEST_CASE("suite.scene_loader.explicit_object_keys_are_read", "[unit]") {
    const glint::SceneDesc s = parseScene(R"(
[[object]]
primitive = "quad_strip"
vertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0, 2, 0], [1, 2, 0]]
normal = "newell"
colors = [[1, 0, 0], [0, 1, 0, 0.5], [0, 0, 1], [1, 1, 0], [0, 1, 1], [1, 0, 1]]
transform = [{ translate = [0, 0, -1] }, { rotate = [30, 0, 1, 0] }, { scale = [1, 2, 3] }]
draw = "points"

[[object]]
primitive = "points"
vertices = [[0.5, 0.5, 0]]
normals = [[0, 0, 2]]
color = [0.2, 0.4, 0.6, 0.8]
)",
                                          "e.toml");
    REQUIRE(s.objects.size() == 2);
    const glint::ObjectDesc& a = s.objects[0];
    CHECK(a.primitive == glint::Primitive::quadStrip);
    CHECK_FALSE(a.surface.has_value());
    REQUIRE(a.vertices.size() == 6);
    CHECK(a.vertices[5] == glm::dvec3(1, 2, 0));
    CHECK(a.normals.empty());
    CHECK(a.normalSource == glint::NormalSource::newell);
    REQUIRE(a.colors.size() == 6);
    CHECK(same(a.colors[0], Color(1, 0, 0, 1)));
    CHECK(same(a.colors[1], Color(0, 1, 0, 0.5)));
    CHECK(a.draw == glint::DrawMode::points);
    // List order is kept: the GL calls are issued in that order.
    REQUIRE(a.transform.size() == 3);
    CHECK(a.transform[0].kind == glint::TransformOp::Kind::translate);
    CHECK(a.transform[0].v == glm::dvec3(0, 0, -1));
    CHECK(a.transform[1].kind == glint::TransformOp::Kind::rotate);
    CHECK(a.transform[1].angleDeg == 30);
    CHECK(a.transform[1].v == glm::dvec3(0, 1, 0));
    CHECK(a.transform[2].kind == glint::TransformOp::Kind::scale);
    CHECK(a.transform[2].v == glm::dvec3(1, 2, 3));

    const glint::ObjectDesc& b = s.objects[1];
    CHECK(b.primitive == glint::Primitive::points);
    CHECK(b.normalSource == glint::NormalSource::given);  // implied by `normals`
    REQUIRE(b.normals.size() == 1);
    CHECK(b.normals[0] == glm::dvec3(0, 0, 2));  // as written: normalization is GL's business
    REQUIRE(b.color.has_value());
    CHECK(same(*b.color, Color(0.2, 0.4, 0.6, 0.8)));
}

TEST_CASE("suite.scene_loader.vertex_counts_that_fit_the_primitive_load", "[unit]") {
    // The smallest and next legal counts per primitive (GL 2.1 §2.6.1).
    struct Case {
        const char* primitive;
        int count;
        bool ok;
    };
    const Case cases[] = {
        {"points", 1, true},        {"triangles", 3, true},      {"triangles", 6, true},     {"triangles", 5, false},
        {"triangle_strip", 3, true}, {"triangle_strip", 4, true}, {"triangle_fan", 3, true},  {"triangle_fan", 2, false},
        {"quads", 4, true},         {"quads", 8, true},          {"quads", 6, false},        {"quad_strip", 4, true},
        {"quad_strip", 6, true},    {"quad_strip", 2, false},    {"quad_strip", 7, false},   {"polygon", 3, true},
        {"polygon", 7, true},
    };
    for (const Case& c : cases) {
        std::string vertices, normals;
        for (int i = 0; i < c.count; ++i) {
            vertices += (i ? ", " : "") + std::string("[") + std::to_string(i) + ", " + std::to_string(i * i % 5) + ", 0]";
            normals += (i ? ", " : "") + std::string("[0, 0, 1]");
        }
        const std::string text = std::string("[[object]]\nprimitive = \"") + c.primitive + "\"\nvertices = [" + vertices +
                                 "]\nnormals = [" + normals + "]\n";
        const std::string msg = failure(text);
        CAPTURE(c.primitive, c.count, msg);
        CHECK(msg.empty() == c.ok);
        if (!c.ok) CHECK_THAT(msg, Catch::Contains("t.toml:3:12: object[0].vertices: expected"));
    }
}

TEST_CASE("suite.scene_loader.surface_keys_and_normal_defaults", "[unit]") {
    const glint::SceneDesc s = parseScene(R"(
[[object]]
surface = "sphere"
radius = 0.8
segments = [24, 12]

[[object]]
surface = "torus"
major_radius = 0.5
minor_radius = 0.1
normal = "parametric_numeric"

[[object]]
surface = "ellipsoid"
radii = [1, 0.5, 0.25]
normal = "implicit"

[[object]]
surface = "superquadric"
radii = [0.5, 0.6, 0.7]
exponents = [0.5, 1.5]
normal = "smooth_angle"
draw = "points"

[[object]]
surface = "metaballs"
balls = [{ center = [0, 0, 0], radius = 0.5 }, { center = [0.5, 0, 0], radius = 0.25 }]
threshold = 0.75
grid = 40
)",
                                          "s.toml");
    REQUIRE(s.objects.size() == 5);
    for (const auto& o : s.objects) REQUIRE(o.surface.has_value());
    const glint::SurfaceDesc& sphere = *s.objects[0].surface;
    CHECK(sphere.kind == glint::SurfaceKind::sphere);
    CHECK(sphere.radius == 0.8);
    CHECK(sphere.segments == std::array<int, 2>{24, 12});
    CHECK(s.objects[0].normalSource == glint::NormalSource::parametric);  // the default for surfaces

    const glint::SurfaceDesc& torus = *s.objects[1].surface;
    CHECK(torus.kind == glint::SurfaceKind::torus);
    CHECK(torus.majorRadius == 0.5);
    CHECK(torus.minorRadius == 0.1);
    CHECK(s.objects[1].normalSource == glint::NormalSource::parametricNumeric);

    const glint::SurfaceDesc& ellipsoid = *s.objects[2].surface;
    CHECK(ellipsoid.kind == glint::SurfaceKind::ellipsoid);
    CHECK(ellipsoid.radii == glm::dvec3(1, 0.5, 0.25));
    CHECK(s.objects[2].normalSource == glint::NormalSource::implicit);

    const glint::SurfaceDesc& sq = *s.objects[3].surface;
    CHECK(sq.kind == glint::SurfaceKind::superquadric);
    CHECK(sq.radii == glm::dvec3(0.5, 0.6, 0.7));
    CHECK(sq.exponents == std::array<double, 2>{0.5, 1.5});
    CHECK(s.objects[3].normalSource == glint::NormalSource::smoothAngle);
    CHECK(s.objects[3].draw == glint::DrawMode::points);

    const glint::SurfaceDesc& mb = *s.objects[4].surface;
    CHECK(mb.kind == glint::SurfaceKind::metaballs);
    REQUIRE(mb.balls.size() == 2);
    CHECK(mb.balls[1].center == glm::dvec3(0.5, 0, 0));
    CHECK(mb.balls[1].radius == 0.25);
    CHECK(mb.threshold == 0.75);
    CHECK(mb.gridResolution == 40);
    // Metaballs have no parametrization: their default is the analytic gradient.
    CHECK(s.objects[4].normalSource == glint::NormalSource::implicit);
}

TEST_CASE("suite.scene_loader.error_carries_position_and_key", "[unit]") {
    try {
        (void)parseScene("size = [64, 64]\n\n[[light]]\n  spot_cutoff = 95\n", "pos.toml");
        FAIL("a cutoff of 95 loaded");
    } catch (const SceneError& e) {
        CHECK(e.file() == "pos.toml");
        CHECK(e.line() == 4);
        CHECK(e.column() == 17);  // the value, after two spaces and `spot_cutoff = `
        CHECK(e.key() == "light[0].spot_cutoff");
        CHECK(e.message() == "expected GL_SPOT_CUTOFF in [0, 90] or exactly 180, got 95");
        CHECK(std::string(e.what()) ==
              "pos.toml:4:17: light[0].spot_cutoff: expected GL_SPOT_CUTOFF in [0, 90] or exactly 180, got 95");
    }
}

TEST_CASE("suite.scene_loader.suggestion_only_for_near_misses", "[unit]") {
    // `shinyness` is one substitution from `shininess`: suggested.
    CHECK_THAT(failure("[material]\nshinyness = 1\n"), Catch::Contains("did you mean `shininess`?"));
    // A transposition counts as one edit.
    CHECK_THAT(failure("[material]\ndiffsue = [1, 1, 1]\n"), Catch::Contains("did you mean `diffuse`?"));
    // Three edits away: no guess, the admitted keys instead.
    const std::string far = failure("[material]\nshine = 1\n");
    CAPTURE(far);
    CHECK_THAT(far, !Catch::Contains("did you mean"));
    CHECK_THAT(far, Catch::Contains("(admitted: `ambient`, `diffuse`, `specular`, `emission`, `shininess`, `back`)"));
}

TEST_CASE("suite.scene_loader.bad_scenes_fail_with_their_expected_message", "[unit]") {
    const fs::path dir = kSourceDir / "suite" / "tests" / "bad_scenes";
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().extension() == ".toml") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    REQUIRE(files.size() >= 30);
    for (const fs::path& file : files) {
        std::ifstream in(file);
        std::string first;
        std::getline(in, first);
        const std::string marker = "# expect: ";
        INFO(file.string());
        REQUIRE(first.rfind(marker, 0) == 0);
        const std::string expected = first.substr(marker.size());
        // Every expectation pins a position: `:line:col:` right after the file name.
        REQUIRE(expected.size() > 4);
        REQUIRE(expected[0] == ':');
        std::string message;
        try {
            (void)loadScene(file.string());
        } catch (const SceneError& e) {
            message = e.what();
        }
        CAPTURE(expected, message);
        CHECK_THAT(message, Catch::StartsWith(file.string() + expected));
        // A file with more than one independent error lists the others on `# expect also: ` lines
        // (at its end, so that they move no position); what() has one line per error.
        std::vector<std::string> lines{file.string() + expected};
        const std::string also = "# expect also: ";
        for (std::string l; std::getline(in, l);)
            if (l.rfind(also, 0) == 0) lines.push_back(file.string() + l.substr(also.size()));
        std::string all;
        for (const std::string& l : lines) all += (all.empty() ? "" : "\n") + l;
        if (lines.size() > 1) CHECK(message == all);
        CHECK(std::count(message.begin(), message.end(), '\n') == std::ptrdiff_t(lines.size() - 1));
    }
}

TEST_CASE("suite.scene_loader.file_errors_name_the_file", "[unit]") {
    CHECK_THROWS_WITH(loadScene("/nonexistent/scene.toml"),
                      "/nonexistent/scene.toml: expected a scene file, got no such file");
    const std::string dir = fs::temp_directory_path().string();
    CHECK_THROWS_WITH(loadScene(dir), dir + ": expected a scene file, got a directory");

    // A file of exactly 1 MiB (a comment padded out) loads; one byte more is refused unread.
    const std::string body = std::string(kTriangle) + "#";
    std::string text = body + std::string(glint::suite::kMaxSceneFileBytes - body.size() - 1, 'x') + "\n";
    REQUIRE(text.size() == glint::suite::kMaxSceneFileBytes);
    const fs::path limit = scratch("limit.toml");
    std::ofstream(limit, std::ios::binary) << text;
    CHECK_NOTHROW(loadScene(limit.string()));
    const fs::path over = scratch("over.toml");
    std::ofstream(over, std::ios::binary) << text << "\n";
    CHECK_THROWS_WITH(loadScene(over.string()),
                      over.string() + ": expected a scene file of at most 1048576 bytes (1 MiB), got 1048577 bytes");
}

TEST_CASE("suite.scene_loader.every_example_scene_loads", "[unit]") {
    const fs::path root = kSourceDir / "scenes";
    int count = 0;
    for (const auto& e : fs::recursive_directory_iterator(root)) {
        if (e.path().extension() != ".toml") continue;
        ++count;
        INFO(e.path().string());
        glint::SceneDesc s;
        REQUIRE_NOTHROW(s = loadScene(e.path().string()));
        CHECK(s.path == e.path().string());
        // Each example isolates one feature and says which in its description.
        CHECK_FALSE(s.description.empty());
        CHECK_FALSE(s.objects.empty());
    }
    CHECK(count >= 10);
}

TEST_CASE("suite.scene_loader.readme_example_loads", "[unit]") {
    // The format reference's own example must stay a valid scene.
    std::ifstream in(kSourceDir / "scenes" / "README.md");
    REQUIRE(in);
    std::string line, example;
    bool inExample = false, inBlock = false;
    while (std::getline(in, line)) {
        if (line == "## Example") inExample = true;
        else if (inExample && !inBlock && line == "```toml") inBlock = true;
        else if (inBlock && line == "```") break;
        else if (inBlock) example += line + "\n";
    }
    REQUIRE_FALSE(example.empty());
    glint::SceneDesc s;
    REQUIRE_NOTHROW(s = parseScene(example, "README.md"));
    CHECK(s.objects.size() == 1);
    CHECK(s.lights.size() == 1);
    CHECK(s.lights[0].light.spotExponent.value() == 10);
    // A real spot: with cutoff 180 GL would ignore the exponent (spot/exponent_ignored_at_180).
    CHECK_FALSE(s.lights[0].light.spotCutoff.isOmni());
}
