#include "json.h"

#include "glint/suite/detail/temporary_file.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <unistd.h>

namespace glint::suite {
namespace fs = std::filesystem;

std::string jsonEscape(std::string_view s) {
    std::string out;
    out.reserve(s.size() + 2);
    for (const char ch : s) {
        const auto c = static_cast<unsigned char>(ch);
        switch (c) {
            case '"': out += "\\\""; break;
            case '\\': out += "\\\\"; break;
            case '\n': out += "\\n"; break;
            case '\r': out += "\\r"; break;
            case '\t': out += "\\t"; break;
            default:
                if (c < 0x20) out += fmt::format("\\u{:04x}", unsigned(c));
                else out += ch;
        }
    }
    return out;
}

void JsonWriter::separate() {
    if (afterKey_) {
        afterKey_ = false;
        return;
    }
    if (!first_) out_ += ',';
    if (!stack_.empty()) {
        out_ += '\n';
        out_.append(2 * stack_.size(), ' ');
    }
    first_ = false;
}

JsonWriter& JsonWriter::beginObject() {
    separate();
    out_ += '{';
    stack_ += '{';
    first_ = true;
    return *this;
}
JsonWriter& JsonWriter::endObject() {
    stack_.pop_back();
    if (!first_) {
        out_ += '\n';
        out_.append(2 * stack_.size(), ' ');
    }
    out_ += '}';
    first_ = false;
    return *this;
}
JsonWriter& JsonWriter::beginArray() {
    separate();
    out_ += '[';
    stack_ += '[';
    first_ = true;
    return *this;
}
JsonWriter& JsonWriter::endArray() {
    stack_.pop_back();
    if (!first_) {
        out_ += '\n';
        out_.append(2 * stack_.size(), ' ');
    }
    out_ += ']';
    first_ = false;
    return *this;
}
JsonWriter& JsonWriter::key(std::string_view k) {
    separate();
    out_ += '"' + jsonEscape(k) + "\": ";
    afterKey_ = true;
    return *this;
}
JsonWriter& JsonWriter::value(std::string_view s) {
    separate();
    out_ += '"' + jsonEscape(s) + '"';
    return *this;
}
JsonWriter& JsonWriter::value(double d) {
    separate();
    out_ += std::isfinite(d) ? fmt::format("{:.9g}", d) : "null";
    return *this;
}
JsonWriter& JsonWriter::value(int i) { return value(static_cast<long long>(i)); }
JsonWriter& JsonWriter::value(std::size_t i) { return value(static_cast<long long>(i)); }
JsonWriter& JsonWriter::value(long long i) {
    separate();
    out_ += fmt::format("{}", i);
    return *this;
}
JsonWriter& JsonWriter::value(bool b) {
    separate();
    out_ += b ? "true" : "false";
    return *this;
}
JsonWriter& JsonWriter::null() {
    separate();
    out_ += "null";
    return *this;
}

namespace {

struct Cursor {
    std::string_view s;
    std::size_t i = 0;
    [[noreturn]] void fail(const char* what) const { throw std::runtime_error(fmt::format("JSON offset {}: expected {}", i, what)); }
    void ws() {
        while (i < s.size() && (s[i] == ' ' || s[i] == '\n' || s[i] == '\r' || s[i] == '\t')) ++i;
    }
    bool eat(char c) {
        ws();
        if (i < s.size() && s[i] == c) {
            ++i;
            return true;
        }
        return false;
    }
    std::string string() {
        if (!eat('"')) fail("a string");
        std::string out;
        while (i < s.size() && s[i] != '"') {
            char c = s[i++];
            if (c == '\\') {
                if (i >= s.size()) fail("an escape");
                const char e = s[i++];
                switch (e) {
                    case 'n': c = '\n'; break;
                    case 'r': c = '\r'; break;
                    case 't': c = '\t'; break;
                    case 'u': {
                        // Exactly four hex digits: "\u12g4" or "\u+123" is malformed, not a number to guess.
                        unsigned v = 0;
                        for (int k = 0; k < 4; ++k, ++i) {
                            const char h = i < s.size() ? s[i] : '\0';
                            const unsigned d = h >= '0' && h <= '9'   ? unsigned(h - '0')
                                               : h >= 'a' && h <= 'f' ? unsigned(h - 'a' + 10)
                                               : h >= 'A' && h <= 'F' ? unsigned(h - 'A' + 10)
                                                                      : 16u;
                            if (d == 16u) fail("4 hex digits after \\u");
                            v = v * 16 + d;
                        }
                        if (v > 0x7f) fail("an ASCII \\u escape");
                        c = static_cast<char>(v);
                        break;
                    }
                    default: c = e;
                }
            }
            out += c;
        }
        if (i >= s.size()) fail("a closing quote");
        ++i;
        return out;
    }
};

}  // namespace

std::map<std::string, JsonScalar> parseFlatJsonObject(std::string_view text) {
    Cursor c{text};
    std::map<std::string, JsonScalar> out;
    if (!c.eat('{')) c.fail("'{'");
    if (!c.eat('}')) {
        do {
            const std::string k = c.string();
            if (!c.eat(':')) c.fail("':'");
            c.ws();
            JsonScalar v;
            if (c.i < text.size() && text[c.i] == '"') {
                v.isString = true;
                v.text = c.string();
            } else {
                const std::size_t begin = c.i;
                while (c.i < text.size() && std::string_view("+-.0123456789eEtruefalsn").find(text[c.i]) != std::string_view::npos) ++c.i;
                if (c.i == begin) c.fail("a string, number, true, false or null");
                v.text = std::string(text.substr(begin, c.i - begin));
            }
            out[k] = v;
        } while (c.eat(','));
        if (!c.eat('}')) c.fail("',' or '}'");
    }
    c.ws();
    if (c.i != text.size()) c.fail("the end of the document");
    return out;
}

namespace {

JsonValue parseValue(Cursor& c, int depth) {
    if (depth > 64) c.fail("a document nested at most 64 deep");
    c.ws();
    JsonValue v;
    if (c.i >= c.s.size()) c.fail("a value");
    const char first = c.s[c.i];
    if (first == '"') {
        v.type = JsonValue::Type::string;
        v.string = c.string();
    } else if (c.eat('{')) {
        v.type = JsonValue::Type::object;
        if (!c.eat('}')) {
            do {
                std::string k = c.string();
                if (!c.eat(':')) c.fail("':'");
                v.object.emplace_back(std::move(k), parseValue(c, depth + 1));
            } while (c.eat(','));
            if (!c.eat('}')) c.fail("',' or '}'");
        }
    } else if (c.eat('[')) {
        v.type = JsonValue::Type::array;
        if (!c.eat(']')) {
            do v.array.push_back(parseValue(c, depth + 1));
            while (c.eat(','));
            if (!c.eat(']')) c.fail("',' or ']'");
        }
    } else {
        const std::size_t begin = c.i;
        while (c.i < c.s.size() &&
               std::string_view("+-.0123456789eEtruefalsn").find(c.s[c.i]) != std::string_view::npos)
            ++c.i;
        const std::string word(c.s.substr(begin, c.i - begin));
        if (word == "null") return v;
        if (word == "true" || word == "false") {
            v.type = JsonValue::Type::boolean;
            v.boolean = word == "true";
            return v;
        }
        char* end = nullptr;
        v.number = std::strtod(word.c_str(), &end);
        if (word.empty() || end != word.c_str() + word.size())
            c.fail("a string, number, object, array, true, false or null");
        v.type = JsonValue::Type::number;
    }
    return v;
}

}  // namespace

const JsonValue* JsonValue::get(std::string_view key) const {
    for (const auto& [k, v] : object)
        if (k == key) return &v;
    return nullptr;
}

JsonValue parseJson(std::string_view text) {
    Cursor c{text};
    JsonValue v = parseValue(c, 0);
    c.ws();
    if (c.i != text.size()) c.fail("the end of the document");
    return v;
}

void writeFileAtomically(const fs::path& file, std::string_view text) {
    const detail::TemporaryFile tmp = detail::createTemporaryBeside(file);
    std::size_t done = 0;
    int writeError = 0;
    while (done < text.size()) {
        const ssize_t n = ::write(tmp.fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            writeError = n < 0 ? errno : EIO;
            break;
        }
        done += std::size_t(n);
    }
    if (::close(tmp.fd) != 0 && writeError == 0) writeError = errno;
    if (writeError != 0) {
        ::unlink(tmp.path.c_str());
        throw std::runtime_error(fmt::format("{}: write failed: {}", file.string(), std::strerror(writeError)));
    }
    detail::renameIntoPlace(tmp.path, file);
}

}  // namespace glint::suite
