#include "glint/suite/format.h"

#include <fmt/format.h>

namespace glint::suite {

std::string formatColor(const glm::vec4& c) {
    return fmt::format("({:.9g}, {:.9g}, {:.9g}, {:.9g})", c.r, c.g, c.b, c.a);
}

const char* framebufferName(FramebufferFormat format) { return format == FramebufferFormat::rgba8 ? "rgba8" : "float"; }

std::string shellQuote(const std::string& arg) {
    if (!arg.empty() &&
        arg.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_./=+:,") ==
            std::string::npos)
        return arg;
    std::string q = "'";
    for (const char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

}  // namespace glint::suite
