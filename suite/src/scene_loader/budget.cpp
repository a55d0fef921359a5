// The scene-wide budget (scene_loader.h, SceneBudget): every object is within its own limits, but
// twenty maximal spheres in a 1 KB file are 42 million triangles and some 48 GB of memory. The
// loader adds up what each object will draw, in file order, and refuses the scene at the object
// that takes the sum past the budget, naming it, the sum and the budget.
#include "parser.h"

namespace glint::suite {

std::int64_t primitiveCount(const ObjectDesc& o) {
    if (o.surface) {
        const SurfaceDesc& s = *o.surface;
        if (s.kind == SurfaceKind::metaballs) {
            // Not known before the grid is marched; bounded by two triangles per tetrahedron, six
            // tetrahedra per cell (surfaces.h).
            const std::int64_t n = s.gridResolution;
            return 12 * n * n * n;
        }
        // Two triangles per (u, v) cell (the pole rows have one: this is an upper bound by 2u).
        return 2 * std::int64_t(s.segments[0]) * std::int64_t(s.segments[1]);
    }
    const auto n = std::int64_t(o.vertices.size());
    switch (o.primitive) {
        case Primitive::points: return n;
        case Primitive::triangles: return n / 3;
        case Primitive::triangleStrip:
        case Primitive::triangleFan:
        case Primitive::polygon: return std::max<std::int64_t>(n - 2, 0);
        case Primitive::quads: return 2 * (n / 4);
        case Primitive::quadStrip: return std::max<std::int64_t>(n - 2, 0);
    }
    return n;
}

namespace loader {

void checkBudget(const toml::table& root, const SceneDesc& scene, const std::string& file, const SceneBudget& budget) {
    const toml::array* objects = root["object"].as_array();
    std::int64_t total = 0;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const std::int64_t own = primitiveCount(scene.objects[i]);
        total += own;
        if (total <= budget.maxPrimitives) continue;
        const toml::source_position at =
            objects && i < objects->size() ? (*objects)[i].source().begin : toml::source_position{};
        throw SceneError(
            file, int(at.line), int(at.column), indexed("object", i),
            fmt::format("expected the scene's objects to draw at most {} triangles and points together (the loader's "
                        "scene budget; --max-primitives N raises it), got {} with this object, which draws {}{}",
                        budget.maxPrimitives, total, own,
                        scene.objects[i].surface && scene.objects[i].surface->kind == SurfaceKind::metaballs
                            ? " (a metaball grid is counted at its bound, 12 per cell)"
                            : ""));
    }
}

}  // namespace loader
}  // namespace glint::suite
