#include "glint/suite/format.h"

#include <fmt/format.h>

namespace glint::suite {

std::string formatColor(const glm::vec4& c) {
    return fmt::format("({:.9g}, {:.9g}, {:.9g}, {:.9g})", c.r, c.g, c.b, c.a);
}

const char* framebufferName(FramebufferFormat format) { return format == FramebufferFormat::rgba8 ? "rgba8" : "float"; }

std::string escapeMarkup(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (const char c : text) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            case '\'': out += "&apos;"; break;
            default:
                if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t' && c != '\r') break;
                out += c;
        }
    }
    return out;
}

std::string escapeForTerminal(std::string_view text, std::size_t maxBytes) {
    const bool cut = text.size() > maxBytes;
    if (cut) {
        // Cut at a UTF-8 character boundary: never in the middle of a multi-byte sequence.
        std::size_t end = maxBytes;
        while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0u) == 0x80u) --end;
        text = text.substr(0, end);
    }
    std::string out;
    out.reserve(text.size() + 16);
    for (const char ch : text) {
        const auto c = static_cast<unsigned char>(ch);
        if (c < 0x20 || c == 0x7f) out += fmt::format("\\x{:02x}", unsigned(c));
        else out += ch;
    }
    if (cut) out += "...";
    return out;
}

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
