// The interface between glint_suite and glint_imageio, the module that holds every use of
// OpenImageIO. OpenImageIO pulls in some 270 shared libraries (codecs, OpenCV, GStreamer ...)
// whose loading costs about half a second per process; glint_suite opens the module with dlopen
// only when an image is read or written, so a conformance check that passes, and every test that
// needs no image file, starts in milliseconds. Errors cross the boundary as strings, never as
// exceptions.
#pragma once

#include "glint/reference/image.h"
#include "glint/suite/image_diff.h"

#include <string>

namespace glint::suite::detail {

struct ImageIoModule {
    int abiVersion;
    // Each returns false and fills `error` on failure.
    bool (*writeImage)(const Image& image, const std::string& path, std::string& error);
    bool (*readImage)(const std::string& path, Image& image, int& channels, std::string& error);
    DiffStats (*diffImages)(const Image& a, const Image& b, double threshold);
    Image (*heatmap)(const Image& a, const Image& b, double tolerance);
};

inline constexpr int kImageIoAbiVersion = 1;

// Opens the module on first use (GLINT_IMAGEIO_MODULE overrides its path); throws ImageError
// with dlerror()'s text when it cannot be loaded.
[[nodiscard]] const ImageIoModule& imageIoModule();

}  // namespace glint::suite::detail

extern "C" const glint::suite::detail::ImageIoModule* glint_imageio_module();
