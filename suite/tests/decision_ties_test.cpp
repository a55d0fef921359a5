// Ties of the lighting equation's decisions (reference/src/pipeline/decisions.h): a vertex whose
// spot cone, specular gate or VP can flip within GL's error makes the pixels it influences
// ambiguous between the outcomes, never a FAIL; a perturbation beyond the bound still fails.
//
// Each "GL" image is the reference rendering of the scene perturbed the way GL's rounding may
// perturb it (or further, for the negative controls), so the outcome GL may pick is drawn by an
// independent evaluation of the other side of the decision.
#include "glint/suite/compare.h"

#include "glint/reference/render.h"
#include "glint/suite/scene_loader.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using namespace glint;
using namespace glint::suite;

namespace {

SceneDesc hardScene(const std::string& name) {
    return loadScene(std::string(GLINT_SOURCE_DIR) + "/scenes/hard/" + name + ".toml");
}

CompareResult against(const SceneDesc& scene, const SceneDesc& perturbed, const Policy& policy) {
    const RefImage ref = render(scene, policy);
    return compare(ref, render(perturbed, policy).color, deriveTolerance(scene, policy));
}

// Every normal of object 0 turned by `angle` about the y axis.
SceneDesc normalsTurned(SceneDesc scene, double angle) {
    for (glm::dvec3& n : scene.objects[0].normals)
        n = glm::dvec3(std::cos(angle) * n.x + std::sin(angle) * n.z, n.y, -std::sin(angle) * n.x + std::cos(angle) * n.z);
    return scene;
}

}  // namespace

TEST_CASE("suite.decisions.spot_cone_through_vertices_is_a_tie", "[unit]") {
    const SceneDesc scene = hardScene("spot_cutoff_45_through_vertices");
    for (const char* profile : {"mesa-llvmpipe", "mesa-softpipe"}) {
        const Policy policy = Policy::conformant(*Policy::profile(profile));
        INFO(profile);
        // The cone an ulp of cos wider or narrower: the vertices on it lit or dark.
        for (double cutoff : {44.9999, 45.0001}) {
            SceneDesc gl = scene;
            gl.lights[0].light.spotCutoff = SpotCutoff(cutoff);
            const CompareResult r = against(scene, gl, policy);
            INFO("cutoff " << cutoff << ": " << describe(r));
            CHECK(r.verdict == Verdict::pass);
        }
        // Negative control: at 49° the vertices (±1, ±0.5), whose cosine is 0.667 (48.2°), are lit.
        SceneDesc wider = scene;
        wider.lights[0].light.spotCutoff = SpotCutoff(49.0);
        const CompareResult r = against(scene, wider, policy);
        INFO("cutoff 49: " << describe(r));
        CHECK(r.verdict == Verdict::fail);
    }
}

TEST_CASE("suite.decisions.specular_gate_within_the_normal_bound_is_a_tie", "[unit]") {
    // hard/grazing_light_plane: the middle column's n·VP is 0 exactly; GL's normal turned by
    // 2^-24 rad (an ulp) may light its specular term. Turned by 1e-3 rad, the next columns too.
    const SceneDesc scene = hardScene("grazing_light_plane");
    const Policy policy = Policy::conformant(*Policy::profile("mesa-llvmpipe"));
    for (double angle : {0x1p-24, -0x1p-24}) {
        const CompareResult r = against(scene, normalsTurned(scene, angle), policy);
        INFO("turned " << angle << ": " << describe(r));
        CHECK(r.verdict == Verdict::pass);
    }
    const CompareResult r = against(scene, normalsTurned(scene, -3e-3), policy);
    INFO("turned -3e-3: " << describe(r));
    CHECK(r.verdict == Verdict::fail);
}

TEST_CASE("suite.decisions.vertex_on_a_positional_light_is_a_tie", "[unit]") {
    // hard/vertex_at_light: the centre vertex lies on the light; with the light 1e-7 above it
    // that vertex is fully lit, a value GL may give it; 0.05 above, every vertex moves.
    const SceneDesc scene = hardScene("vertex_at_light");
    const Policy policy = Policy::conformant(*Policy::profile("mesa-llvmpipe"));
    SceneDesc above = scene;
    above.lights[0].position.z = 1e-7;
    const CompareResult r = against(scene, above, policy);
    INFO("1e-7 above: " << describe(r));
    CHECK(r.verdict == Verdict::pass);
    CHECK(r.pixels.ambiguous > 0);
    SceneDesc further = scene;
    further.lights[0].position.z = 0.05;
    const CompareResult f = against(scene, further, policy);
    INFO("0.05 above: " << describe(f));
    CHECK(f.verdict == Verdict::fail);
}

TEST_CASE("suite.decisions.exact_decisions_stay_decidable", "[unit]") {
    // spot/cutoff_90: the boundary vertices' cosine is 0 exactly in float (a zero component times
    // anything), so the spec's inclusive and Mesa's strict boundary still differ: no ranges, and
    // the deviation stays checkable. Scenes far from every threshold get none either.
    for (const char* name : {"spot/cutoff_90", "lighting/diffuse", "spot/cutoff_15", "shading/gouraud_sphere"}) {
        const SceneDesc scene = loadScene(std::string(GLINT_SOURCE_DIR) + "/scenes/" + name + ".toml");
        const RefImage ref = render(scene, Policy::conformant(*Policy::profile("mesa-llvmpipe")));
        INFO(name);
        CHECK(ref.ranges.empty());
    }
}

TEST_CASE("suite.compare.range_passes_inside_and_fails_outside", "[unit]") {
    RefImage ref;
    ref.color = Image{2, 1, {glm::vec4(0.2f, 0.2f, 0.2f, 1.0f), glm::vec4(0.2f, 0.2f, 0.2f, 1.0f)}};
    ref.coverage.assign(2, Coverage::interior);
    ref.candidateBegin.assign(3, 0);
    ref.ranges.push_back({1, glm::vec4(0.2f, 0.2f, 0.2f, 1.0f), glm::vec4(0.6f, 0.5f, 0.4f, 1.0f)});
    PixelTolerance tol;
    tol.abs = 1e-5f;
    Image gl = ref.color;
    gl.pixels[1] = glm::vec4(0.5f, 0.3f, 0.4f, 1.0f);  // inside the range
    CompareResult r = compare(ref, gl, tol);
    INFO(describe(r));
    CHECK(r.verdict == Verdict::pass);
    CHECK(r.pixels.ambiguous == 1);
    gl.pixels[1] = glm::vec4(0.5f, 0.3f, 0.41f, 1.0f);  // blue beyond it
    CHECK(compare(ref, gl, tol).verdict == Verdict::fail);
    gl.pixels[1] = ref.color.pixels[1];
    gl.pixels[0] = glm::vec4(0.5f, 0.3f, 0.4f, 1.0f);  // the pixel without a range
    CHECK(compare(ref, gl, tol).verdict == Verdict::fail);
    ref.ranges.push_back({0, glm::vec4(0.0f), glm::vec4(1.0f)});  // out of order
    CHECK_THROWS_AS(compare(ref, gl, tol), std::invalid_argument);
}
