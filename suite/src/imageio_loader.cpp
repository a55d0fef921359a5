#include "glint/suite/detail/imageio_module.h"
#include "glint/suite/image_diff.h"
#include "glint/suite/image_io.h"

#include <dlfcn.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <mutex>

namespace glint::suite {
namespace detail {

const ImageIoModule& imageIoModule() {
    static const ImageIoModule* module = nullptr;
    static std::string failure;
    static std::once_flag once;
    std::call_once(once, [] {
        const char* override = std::getenv("GLINT_IMAGEIO_MODULE");
        const std::string path = override && *override ? override : GLINT_IMAGEIO_MODULE;
        void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            failure = fmt::format("cannot load the image I/O module {}: {}", path, dlerror());
            return;
        }
        using Entry = const ImageIoModule* (*)();
        auto entry = reinterpret_cast<Entry>(dlsym(handle, "glint_imageio_module"));
        if (!entry) {
            failure = fmt::format("{}: no glint_imageio_module entry point", path);
            return;
        }
        const ImageIoModule* m = entry();
        if (m->abiVersion != kImageIoAbiVersion) {
            failure = fmt::format("{}: module ABI {} does not match glint's {}", path, m->abiVersion, kImageIoAbiVersion);
            return;
        }
        module = m;  // kept open for the life of the process
    });
    if (!module) throw ImageError(failure);
    return *module;
}

}  // namespace detail

void writeImage(const Image& image, const std::string& path) {
    std::string error;
    if (!detail::imageIoModule().writeImage(image, path, error)) throw ImageError(error);
}

Image readImage(const std::string& path, int* channels) {
    std::string error;
    Image image;
    int c = 0;
    if (!detail::imageIoModule().readImage(path, image, c, error)) throw ImageError(error);
    if (channels) *channels = c;
    return image;
}

DiffStats diffImages(const Image& a, const Image& b, double threshold) {
    return detail::imageIoModule().diffImages(a, b, threshold);
}

Image heatmap(const Image& a, const Image& b, double tolerance) { return detail::imageIoModule().heatmap(a, b, tolerance); }

long long nonFiniteCount(const Image& image) {
    long long n = 0;
    for (const glm::vec4& p : image.pixels)
        for (int c = 0; c < 4; ++c) n += std::isfinite(p[c]) ? 0 : 1;
    return n;
}

}  // namespace glint::suite
