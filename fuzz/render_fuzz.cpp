// libFuzzer target: the whole load-and-render path. Every scene the loader accepts must expand and
// render under every policy profile without a crash, a sanitizer report or an exception.
//
// To keep one execution in the millisecond range, the size is clamped to at most 32 × 32 and the
// tessellation to at most 8 × 8 segments and an 8³ metaball grid before rendering; the loader's
// own limits (8192², 1024 segments, 256³) are exercised, unclamped, by scene_loader_fuzz.
#include "glint/reference/geometry.h"
#include "glint/reference/policy.h"
#include "glint/reference/render.h"
#include "glint/suite/scene_loader.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    glint::SceneDesc scene;
    try {
        scene = glint::suite::parseScene(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.toml");
    } catch (const glint::suite::SceneError&) {
        return 0;
    }
    scene.width = std::min(scene.width, 32);
    scene.height = std::min(scene.height, 32);
    for (glint::ObjectDesc& o : scene.objects) {
        if (!o.surface) continue;
        o.surface->segments[0] = std::min(o.surface->segments[0], 8);
        o.surface->segments[1] = std::min(o.surface->segments[1], 8);
        o.surface->gridResolution = std::min(o.surface->gridResolution, 8);
    }
    (void)glint::expandScene(scene);
    for (const std::string& name : glint::Policy::profileNames())
        (void)glint::render(scene, *glint::Policy::profile(name), glint::RenderOptions{1});
    return 0;
}
