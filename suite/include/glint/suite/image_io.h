// Reading and writing images through OpenImageIO. EXR is written as 32-bit float RGBA with
// lossless ZIP compression; PNG as 8-bit RGBA, rounded to nearest. Files are written to a
// temporary name in the same directory and renamed into place, so a reader never sees half a file.
#pragma once

#include "glint/reference/image.h"

#include <stdexcept>
#include <string>

namespace glint::suite {

class ImageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Row 0 of `image` is the bottom row (GL order); files are stored top-down as usual.
void writeImage(const Image& image, const std::string& path);
// Throws ImageError with the reason (missing, unreadable, truncated, not RGB/RGBA). RGB files get
// alpha 1; `channels`, when given, receives the file's own channel count.
[[nodiscard]] Image readImage(const std::string& path, int* channels = nullptr);

}  // namespace glint::suite
