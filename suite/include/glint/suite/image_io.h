// Reading and writing images through OpenImageIO. EXR is written as 32-bit float RGBA with
// lossless ZIP compression; PNG as 8-bit RGBA, rounded to nearest. Files are written to a
// temporary in the same directory (created exclusively, never through a symbolic link:
// detail/temporary_file.h) and renamed into place, so a reader never sees half a file.
#pragma once

#include "glint/reference/image.h"

#include <cstdint>
#include <stdexcept>
#include <string>

namespace glint::suite {

class ImageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The most pixels readImage accepts, checked against the file's header before anything is
// allocated: the scene loader's framebuffer limit (scene_loader.h, kMaxFramebufferPixels), the
// largest image glint itself writes.
inline constexpr std::int64_t kMaxImagePixels = 16'777'216;

// Row 0 of `image` is the bottom row (GL order); files are stored top-down as usual.
void writeImage(const Image& image, const std::string& path);
// Throws ImageError with the reason (missing, unreadable, truncated, not RGB/RGBA, larger than
// kMaxImagePixels). RGB files get
// alpha 1; `channels`, when given, receives the file's own channel count.
[[nodiscard]] Image readImage(const std::string& path, int* channels = nullptr);

}  // namespace glint::suite
