// How the suite prints values into its messages and reports, so that every tool prints them the
// same way.
#pragma once

#include "glint/reference/scene.h"

#include <glm/vec4.hpp>

#include <string>
#include <string_view>

namespace glint::suite {

// A pixel value as "(r, g, b, a)", each channel with 9 significant digits: enough to round-trip
// every float, so two printed values differ whenever the pixels do.
[[nodiscard]] std::string formatColor(const glm::vec4& color);

// The scene format's name of a framebuffer format: "float" or "rgba8".
[[nodiscard]] const char* framebufferName(FramebufferFormat format);

// Text for an HTML or XML text node or attribute value: the five entities escaped, and the control
// characters XML 1.0 cannot carry (all below U+0020 but tab, LF and CR) dropped.
[[nodiscard]] std::string escapeMarkup(std::string_view text);

// Untrusted text (a key, a file's field) for a one-line terminal message: control characters
// (ESC of a terminal escape, newlines) written as \xNN, and cut to `maxBytes` bytes (at a UTF-8
// character boundary) followed by "..." when longer.
[[nodiscard]] std::string escapeForTerminal(std::string_view text, std::size_t maxBytes = 80);

// An argument quoted for a POSIX shell when it needs to be (for printed commands).
[[nodiscard]] std::string shellQuote(const std::string& arg);

}  // namespace glint::suite
