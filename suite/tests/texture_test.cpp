// The texture scenes (scenes/texture/) against llvmpipe, and the negative controls that show each
// capability of the reference's texture stage can fail: GL renders the scene as written, the
// reference renders it with one capability broken, and the comparison must fail —
// - the texture ignored (every textured scene);
// - GL_MODULATE and GL_REPLACE swapped (the lit and the coloured scenes, where the two differ);
// - the wrap modes swapped (the repeat and clamp scenes);
// - the specular term added before texturing (separate specular read as single colour, and the
//   converse for single_color_specular);
// - texture coordinates interpolated screen-linearly, the floor of the non-perspective s
//   (Policy::texcoordInterpolation, the perspective scenes).
#include "glint/reference/geometry.h"
#include "glint/suite/backend.h"
#include "glint/suite/check.h"
#include "glint/suite/scene_loader.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace glint;
using namespace glint::suite;

namespace {

const fs::path kScenes = fs::path(GLINT_SOURCE_DIR) / "scenes" / "texture";

Backend& llvmpipe() {
    static std::unique_ptr<Backend> backend = makeBackend("osmesa");
    return *backend;
}

std::vector<fs::path> textureScenes() {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(kScenes))
        if (e.path().extension() == ".toml") out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

struct Verdicts {
    Verdict right, wrong;
};

// GL draws `name` as written on `path`; the reference draws it right, and as `mutate` leaves the
// scene and policy.
Verdicts compareMutated(const std::string& name, const std::function<void(SceneDesc&, Policy&)>& mutate,
                        DrawPath path = DrawPath::immediate) {
    SceneDesc scene = loadScene((kScenes / name).string());
    scene.drawPath = path;
    const Policy policy = Policy::conformant(implementationPolicy("osmesa"));
    SceneDesc mutated = scene;
    Policy mutatedPolicy = policy;
    mutate(mutated, mutatedPolicy);
    const ExpandedScene expanded = expandScene(scene);
    const GlImage image = llvmpipe().render(scene, expanded);
    RefImage right, wrong;
    render(scene, expanded, policy, {}, right);
    render(mutated, expandScene(mutated), mutatedPolicy, {}, wrong);
    const CompareResult good = compare(right, image.color, deriveTolerance(scene, policy));
    const CompareResult bad = compare(wrong, image.color, deriveTolerance(mutated, mutatedPolicy));
    INFO(name << " [path " << int(path) << "]: right max " << good.maxError << ", mutated max " << bad.maxError
              << " (tau " << bad.tolerance << ")");
    return {good.verdict, bad.verdict};
}

void requireCaught(const std::string& name, const std::function<void(SceneDesc&, Policy&)>& mutate) {
    CAPTURE(name);
    const Verdicts v = compareMutated(name, mutate);
    CHECK(v.right == Verdict::pass);
    CHECK(v.wrong != Verdict::pass);
}

}  // namespace

TEST_CASE("suite.texture.every_scene_passes_on_every_draw_path", "[unit]") {
    const std::vector<fs::path> scenes = textureScenes();
    REQUIRE(scenes.size() >= 6);
    for (const fs::path& p : scenes)
        for (DrawPath path : {DrawPath::immediate, DrawPath::arrays, DrawPath::elements, DrawPath::vbo}) {
            CAPTURE(p.string(), int(path));
            SceneDesc scene = loadScene(p.string());
            scene.drawPath = path;
            const SceneCheck c = checkScene(scene, llvmpipe(), implementationPolicy("osmesa"), Expectations{});
            INFO("max " << c.result.maxError << " tau " << c.result.tolerance << " " << c.error);
            CHECK(c.outcome == Outcome::pass);
        }
}

TEST_CASE("suite.texture.a_reference_that_ignores_the_texture_fails", "[unit]") {
    for (const fs::path& p : textureScenes())
        requireCaught(p.filename().string(), [](SceneDesc& s, Policy&) {
            for (ObjectDesc& o : s.objects) o.texture.reset();
        });
}

TEST_CASE("suite.texture.a_reference_that_swaps_modulate_and_replace_fails", "[unit]") {
    // Not the unlit white scenes (repeat, clamp, perspective_plane): there Cf = 1 and the two agree.
    for (const char* name : {"checker_quad_modulate.toml", "checker_sphere_gouraud.toml", "checker_sphere_phong.toml",
                             "replace_quad.toml", "separate_specular.toml", "perspective_modulate_colors.toml"})
        requireCaught(name, [](SceneDesc& s, Policy&) {
            for (ObjectDesc& o : s.objects)
                if (o.texture)
                    o.texture->env = o.texture->env == TextureEnv::modulate ? TextureEnv::replace : TextureEnv::modulate;
        });
}

TEST_CASE("suite.texture.a_reference_that_swaps_repeat_and_clamp_fails", "[unit]") {
    for (const char* name : {"repeat_quad.toml", "clamp_to_edge_quad.toml"})
        requireCaught(name, [](SceneDesc& s, Policy&) {
            for (ObjectDesc& o : s.objects)
                if (o.texture)
                    o.texture->wrapS = o.texture->wrapS == TextureWrap::repeat ? TextureWrap::clampToEdge
                                                                               : TextureWrap::repeat;
        });
}

TEST_CASE("suite.texture.a_reference_that_adds_specular_before_texturing_fails", "[unit]") {
    // Single colour is the specular sum inside the primary colour, which the texture then
    // modulates: exactly "specular before texturing".
    requireCaught("separate_specular.toml",
                  [](SceneDesc& s, Policy&) { s.lightModel.colorControl = ColorControl::single; });
    requireCaught("single_color_specular.toml",
                  [](SceneDesc& s, Policy&) { s.lightModel.colorControl = ColorControl::separateSpecular; });
}

TEST_CASE("suite.texture.a_reference_with_screen_linear_coordinates_fails_the_perspective_scenes", "[unit]") {
    for (const char* name : {"perspective_plane.toml", "perspective_modulate_colors.toml"})
        requireCaught(name, [](SceneDesc&, Policy& p) { p.texcoordInterpolation = Interpolation::linear; });
}

TEST_CASE("suite.texture.only_pixels_near_a_texel_boundary_are_ambiguous", "[unit]") {
    // texel_edges_on_pixel_centres puts u = s·64 exactly on an integer at every pixel centre:
    // every pixel is within its bound of a boundary, so each has both texels as candidates. The
    // same quad with s shifted by a quarter texel puts every centre 0.25 texel from a boundary,
    // far outside the bound (~1e-5 texel): no pixel may be ambiguous, so the ambiguity is the
    // derived bound at work, not a blanket allowance.
    const SceneDesc scene = loadScene((kScenes / "texel_edges_on_pixel_centres.toml").string());
    SceneDesc shifted = scene;
    for (glm::dvec2& st : shifted.objects.at(0).texcoords) st.x += 0.25 / 64;
    const Policy policy = Policy::conformant(implementationPolicy("osmesa"));
    const auto ambiguous = [&](const SceneDesc& s) {
        RefImage ref;
        render(s, expandScene(s), policy, {}, ref);
        return std::count(ref.coverage.begin(), ref.coverage.end(), Coverage::ambiguous);
    };
    CHECK(ambiguous(scene) == 64 * 64);
    CHECK(ambiguous(shifted) == 0);
}
