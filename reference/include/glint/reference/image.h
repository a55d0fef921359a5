// An RGBA float image, the form every renderer's result and every image file takes in glint.
#pragma once

#include <glm/glm.hpp>

#include <cstddef>
#include <vector>

namespace glint {

// RGBA float, rows bottom-up like GL's framebuffer (row 0 is window y = 0).
struct Image {
    int width = 0, height = 0;
    std::vector<glm::vec4> pixels;
    [[nodiscard]] glm::vec4& at(int x, int y) { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
    [[nodiscard]] const glm::vec4& at(int x, int y) const { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

}  // namespace glint
