#include "glint/suite/fill_convention.h"

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>

#include <array>

namespace glint::suite {
namespace {

constexpr int kSize = 8;
// The probed centre: pixel (4, 4). Every other vertex coordinate is on the half-pixel grid too,
// exact in float and in 8-bit subpixel fixed point, so no snapping moves an edge off the centre.
constexpr double kCx = 4.5, kCy = 4.5;

// One triangle of half-extent ½ pixel with one axis-aligned edge through the centre; its other
// vertices reach no other pixel centre. Counter-clockwise in window coordinates.
std::array<glm::dvec3, 3> probeTriangle(char edge) {
    switch (edge) {
        case 'L': return {glm::dvec3(kCx, kCy - 0.5, 0), {kCx + 0.5, kCy, 0}, {kCx, kCy + 0.5, 0}};  // x ≥ cx
        case 'R': return {glm::dvec3(kCx, kCy - 0.5, 0), {kCx, kCy + 0.5, 0}, {kCx - 0.5, kCy, 0}};  // x ≤ cx
        case 'T': return {glm::dvec3(kCx - 0.5, kCy, 0), {kCx, kCy - 0.5, 0}, {kCx + 0.5, kCy, 0}};  // y ≤ cy
        default: return {glm::dvec3(kCx - 0.5, kCy, 0), {kCx + 0.5, kCy, 0}, {kCx, kCy + 0.5, 0}};   // 'B': y ≥ cy
    }
}

bool covers(Backend& backend, char edge, bool clockwise, std::string& renderer) {
    SceneDesc scene;
    scene.width = scene.height = kSize;
    scene.framebuffer = FramebufferFormat::float32;
    scene.background = Color(0, 0, 0, 1);
    scene.shadeModel = ShadeModel::flat;
    scene.lighting = false;
    scene.depthTest = false;
    scene.cullFace = CullFace::none;

    ExpandedScene expanded;
    // Window coordinates = object coordinates: glOrtho(0, 8, 0, 8, -1, 1) on an 8×8 viewport.
    expanded.projection = glm::ortho(0.0, double(kSize), 0.0, double(kSize), -1.0, 1.0);
    DrawBatch batch;
    batch.primitive = Primitive::triangles;
    auto tri = probeTriangle(edge);
    if (clockwise) std::swap(tri[1], tri[2]);
    for (const glm::dvec3& p : tri) batch.vertices.push_back(Vertex{p, {0, 0, 1}, Color(1, 1, 1, 1)});
    expanded.batches.push_back(batch);

    const GlImage out = backend.render(scene, expanded);
    renderer = out.renderer;
    return out.color.at(int(kCx), int(kCy)).r > 0.5f;
}

const char* toString(FillConvention c) {
    switch (c) {
        case FillConvention::topLeft: return "topLeft";
        case FillConvention::bottomLeft: return "bottomLeft";
        case FillConvention::topRight: return "topRight";
        case FillConvention::bottomRight: return "bottomRight";
    }
    return "?";
}

}  // namespace

FillConventionProbe detectFillConvention(Backend& backend) {
    FillConventionProbe p;
    const auto probe = [&](char edge) {
        const bool ccw = covers(backend, edge, false, p.renderer);
        const bool cw = covers(backend, edge, true, p.renderer);
        if (ccw != cw) p.windingIndependent = false;
        return ccw && cw;
    };
    p.top = probe('T');
    p.left = probe('L');
    p.bottom = probe('B');
    p.right = probe('R');
    // A rule owns exactly one of each pair of opposite edges (two triangles sharing an edge
    // produce the fragment once).
    if (p.windingIndependent && p.left != p.right && p.top != p.bottom) {
        if (p.left) p.convention = p.top ? FillConvention::topLeft : FillConvention::bottomLeft;
        else p.convention = p.top ? FillConvention::topRight : FillConvention::bottomRight;
    }
    return p;
}

std::string FillConventionProbe::describe() const {
    std::string owners;
    for (auto [owns, name] : {std::pair{top, "top"}, {left, "left"}, {bottom, "bottom"}, {right, "right"}})
        if (owns) owners += owners.empty() ? name : std::string(", ") + name;
    return fmt::format("{}: centres on {} edges are covered (window frame, y up){}; convention {}", renderer,
                       owners.empty() ? "no" : owners, windingIndependent ? "" : " — windings disagree",
                       convention ? toString(*convention) : "none of policy.h's");
}

}  // namespace glint::suite
