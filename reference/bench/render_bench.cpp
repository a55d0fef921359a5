// Median frame time of the reference renderer on a 512×512 lit sphere (64×64 segments, one
// light with specular) in flat, smooth and Phong shading: tessellate() then the whole pipeline.
#include "glint/reference/render.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

using namespace glint;

int main(int argc, char** argv) {
    const int runs = argc > 1 ? std::max(7, std::atoi(argv[1])) : 9;
    const int threads = argc > 2 ? std::atoi(argv[2]) : 0;
    SceneDesc s;
    s.width = s.height = 512;
    s.camera.projection = Camera::Projection::perspective;
    s.camera.params = {40, 1, 10, 0, 0, 0};
    s.camera.lookAt = true;
    s.camera.eye = {0, 0, 3};
    s.camera.center = {0, 0, 0};
    LightDesc l;
    l.light = Light::defaults(0);
    l.light.positionEye = {1, 1.5, 2, 1};
    s.lights.push_back(l);
    s.frontMaterial.specular = Color(0.7, 0.7, 0.7, 1);
    s.frontMaterial.shininess = Exponent(32);
    ObjectDesc sphere;
    SurfaceDesc surface;
    surface.kind = SurfaceKind::sphere;
    surface.radius = 0.9;
    surface.segments = {64, 64};
    sphere.surface = surface;
    sphere.normalSource = NormalSource::parametric;
    s.objects.push_back(sphere);
    std::printf("512x512 sphere 64x64 segments, 1 light with specular, threads=%d (0 = all), %d runs\n", threads, runs);
    for (ShadeModel m : {ShadeModel::flat, ShadeModel::smooth, ShadeModel::phong}) {
        s.shadeModel = m;
        RefImage img = render(s, Policy{}, {threads});  // warm-up
        std::vector<double> ms;
        for (int r = 0; r < runs; ++r) {
            const auto t0 = std::chrono::steady_clock::now();
            img = render(s, Policy{}, {threads});
            ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        }
        std::sort(ms.begin(), ms.end());
        const auto ambiguous = std::count(img.coverage.begin(), img.coverage.end(), Coverage::ambiguous);
        const auto interior = std::count(img.coverage.begin(), img.coverage.end(), Coverage::interior);
        std::printf("%-6s median %8.2f ms  (min %8.2f, max %8.2f)  interior %ld ambiguous %ld (%.3f%%)\n",
                    m == ShadeModel::flat ? "flat" : m == ShadeModel::smooth ? "smooth" : "phong", ms[ms.size() / 2],
                    ms.front(), ms.back(), long(interior), long(ambiguous),
                    100.0 * double(ambiguous) / double(ambiguous + interior));
    }
    return 0;
}
