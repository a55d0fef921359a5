// The draw paths (DrawPath: immediate, arrays, elements, vbo) and lights set under the modelview
// (space = "world" / "object"), each with the negative control that shows it can fail:
// - every path draws the catalogue's shared-vertex scenes as the reference does;
// - a driver that draws one wrong index (glDrawElements, or the element buffer of the vbo path) or
//   drops the last triangle of glDrawArrays is caught;
// - a reference that skipped the light's transform (the object's, or the view's) fails the
//   light_space scenes that GL renders with it;
// - a reference that dropped the material changes between vertices fails those scenes.
#include "glint/reference/geometry.h"
#include "glint/suite/check.h"
#include "support/forwarding_context.h"
#include "glint/suite/gl_context.h"
#include "glint/suite/scene_loader.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace glint;
using namespace glint::suite;

namespace {

const fs::path kScenes = fs::path(GLINT_SOURCE_DIR) / "scenes";

// Which fault the wrapped entry points inject (one context kind per process: globals suffice).
enum class Fault { none, elementIndex, elementBuffer, arraysShort };
Fault gFault = Fault::none;
decltype(GlApi::DrawElements) gDrawElements = nullptr;
decltype(GlApi::DrawArrays) gDrawArrays = nullptr;
decltype(GlApi::BufferData) gBufferData = nullptr;

// The second index of the list points at the next vertex: a wrong corner for one triangle.
std::vector<GLuint> withWrongIndex(const GLuint* indices, std::size_t count) {
    std::vector<GLuint> v(indices, indices + count);
    const GLuint largest = *std::max_element(v.begin(), v.end());
    if (v.size() > 1) v[1] = v[1] == largest ? 0 : v[1] + 1;
    return v;
}

void APIENTRY drawElements(GLenum mode, GLsizei count, GLenum type, const void* indices) {
    if (gFault != Fault::elementIndex || type != GL_UNSIGNED_INT) return gDrawElements(mode, count, type, indices);
    const std::vector<GLuint> wrong = withWrongIndex(static_cast<const GLuint*>(indices), std::size_t(count));
    gDrawElements(mode, count, type, wrong.data());
}

void APIENTRY bufferData(GLenum target, GLsizeiptr size, const void* data, GLenum usage) {
    if (gFault != Fault::elementBuffer || target != GL_ELEMENT_ARRAY_BUFFER || !data)
        return gBufferData(target, size, data, usage);
    const std::vector<GLuint> wrong =
        withWrongIndex(static_cast<const GLuint*>(data), std::size_t(size) / sizeof(GLuint));
    gBufferData(target, size, wrong.data(), usage);
}

void APIENTRY drawArrays(GLenum mode, GLint first, GLsizei count) {
    gDrawArrays(mode, first, gFault == Fault::arraysShort && count > 3 ? count - 3 : count);
}

class FaultyContext final : public test::ForwardingContext {
public:
    explicit FaultyContext(std::unique_ptr<GlContext> inner) : ForwardingContext(std::move(inner)) {
        gDrawElements = api_.DrawElements;
        gDrawArrays = api_.DrawArrays;
        gBufferData = api_.BufferData;
        api_.DrawElements = drawElements;
        api_.DrawArrays = drawArrays;
        api_.BufferData = bufferData;
    }
};

std::unique_ptr<Backend>& faultyLlvmpipe() {
    static std::unique_ptr<Backend> backend = makeGlBackend(std::make_unique<FaultyContext>(makeContext("osmesa")));
    return backend;
}

struct Armed {
    explicit Armed(Fault f) { gFault = f; }
    ~Armed() { gFault = Fault::none; }
    Armed(const Armed&) = delete;
    Armed& operator=(const Armed&) = delete;
};

Outcome check(const std::string& scenePath, DrawPath path, Fault fault = Fault::none) {
    SceneDesc scene = loadScene((kScenes / scenePath).string());
    scene.drawPath = path;
    const Armed armed(fault);
    const SceneCheck c = checkScene(scene, *faultyLlvmpipe(), implementationPolicy("osmesa"), Expectations{});
    INFO(scenePath << " [" << int(path) << "]: max " << c.result.maxError << " tau " << c.result.tolerance << " "
                   << c.error);
    return c.outcome;
}

}  // namespace

TEST_CASE("suite.draw.every_path_matches_the_reference", "[unit]") {
    // Indexed quads split otherwise on llvmpipe (suite/expectations/osmesa.toml): triangles here,
    // and quads only where material changes make every path use glArrayElement.
    for (const char* scene : {"draw/shared_grid.toml", "draw/fan_colors.toml", "shading/flat_triangle_strip_first.toml",
                              "points/two_lights_color_material.toml", "material_changes/flat_provoking.toml",
                              "material_changes/diffuse_strip.toml", "light_space/object_rotated.toml"})
        for (DrawPath path : {DrawPath::immediate, DrawPath::arrays, DrawPath::elements, DrawPath::vbo}) {
            CAPTURE(scene, int(path));
            CHECK(check(scene, path) == Outcome::pass);
        }
}

TEST_CASE("suite.draw.a_wrong_index_is_caught", "[unit]") {
    // One index one vertex off: a triangle of the grid gets a neighbour's corner.
    CHECK(check("draw/shared_grid.toml", DrawPath::elements, Fault::elementIndex) == Outcome::fail);
    CHECK(check("draw/shared_grid.toml", DrawPath::vbo, Fault::elementBuffer) == Outcome::fail);
    // The same faults leave the paths that do not use them alone.
    CHECK(check("draw/shared_grid.toml", DrawPath::immediate, Fault::elementIndex) == Outcome::pass);
    CHECK(check("draw/shared_grid.toml", DrawPath::arrays, Fault::elementBuffer) == Outcome::pass);
}

TEST_CASE("suite.draw.a_dropped_triangle_of_draw_arrays_is_caught", "[unit]") {
    CHECK(check("draw/shared_grid.toml", DrawPath::arrays, Fault::arraysShort) == Outcome::fail);
    CHECK(check("draw/shared_grid.toml", DrawPath::elements, Fault::arraysShort) == Outcome::pass);
}

TEST_CASE("suite.lights.a_reference_without_the_light_transform_fails_the_light_space_scenes", "[unit]") {
    // GL renders the scene as written; the reference renders it with each light's transform
    // skipped: an object light under the view alone (the object's transform forgotten), a world
    // light under the identity (the view forgotten). Each must fail, and the true reference pass.
    std::vector<fs::path> scenes;
    for (const auto& e : fs::directory_iterator(kScenes / "light_space")) scenes.push_back(e.path());
    std::sort(scenes.begin(), scenes.end());
    REQUIRE(scenes.size() >= 8);
    auto& gl = *faultyLlvmpipe();
    for (const fs::path& p : scenes) {
        CAPTURE(p.string());
        const SceneDesc scene = loadScene(p.string());
        SceneDesc skipped = scene;
        for (LightDesc& l : skipped.lights)
            l.space = l.space == LightSpace::object ? LightSpace::world : LightSpace::eye;
        const Policy policy = Policy::conformant(implementationPolicy("osmesa"));
        const ExpandedScene expanded = expandScene(scene);
        const GlImage image = gl.render(scene, expanded);
        RefImage right, wrong;
        render(scene, expanded, policy, {}, right);
        render(skipped, expandScene(skipped), policy, {}, wrong);
        const CompareResult good = compare(right, image.color, deriveTolerance(scene, policy));
        const CompareResult bad = compare(wrong, image.color, deriveTolerance(skipped, policy));
        INFO("with the transform: max " << good.maxError << "; without: max " << bad.maxError << " (tau "
                                        << bad.tolerance << ")");
        CHECK(good.verdict == Verdict::pass);
        CHECK(bad.verdict != Verdict::pass);
    }
}

TEST_CASE("suite.material_changes.a_reference_that_ignores_them_fails", "[unit]") {
    // GL draws each material_changes scene with its glMaterial calls between vertices, on every
    // path; the reference with the changes dropped (one material per batch) must fail each one,
    // and the true reference pass (back_face is a known Mesa failure: osmesa.toml).
    for (const char* name : {"material_changes/diffuse_strip.toml", "material_changes/flat_provoking.toml",
                             "material_changes/specular_shininess.toml"}) {
        const SceneDesc scene = loadScene((kScenes / name).string());
        SceneDesc dropped = scene;
        for (ObjectDesc& o : dropped.objects) o.materialChanges.clear();
        const Policy policy = Policy::conformant(implementationPolicy("osmesa"));
        for (DrawPath path : {DrawPath::immediate, DrawPath::arrays, DrawPath::elements, DrawPath::vbo}) {
            CAPTURE(name, int(path));
            SceneDesc drawn = scene;
            drawn.drawPath = path;
            const ExpandedScene expanded = expandScene(drawn);
            const GlImage image = faultyLlvmpipe()->render(drawn, expanded);
            RefImage right, wrong;
            render(drawn, expanded, policy, {}, right);
            render(dropped, expandScene(dropped), policy, {}, wrong);
            CHECK(compare(right, image.color, deriveTolerance(drawn, policy)).verdict == Verdict::pass);
            CHECK(compare(wrong, image.color, deriveTolerance(dropped, policy)).verdict != Verdict::pass);
        }
    }
}
