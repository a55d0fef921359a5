// Private to glint_suite: the little JSON the goldens' sidecars and the reports need (writing any
// document; reading back the flat objects the sidecars are, and whole reports for glint compare),
// and atomic text files. There is no JSON library among the project's dependencies, and these
// shapes do not justify one.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace glint::suite {

// Appends tokens with commas and indentation handled; values are escaped per RFC 8259. Doubles
// are written with 9 significant digits (enough to round-trip a float) and non-finite ones as null.
class JsonWriter {
public:
    JsonWriter& beginObject();
    JsonWriter& endObject();
    JsonWriter& beginArray();
    JsonWriter& endArray();
    JsonWriter& key(std::string_view k);
    JsonWriter& value(std::string_view s);
    JsonWriter& value(const char* s) { return value(std::string_view(s)); }
    JsonWriter& value(double d);
    JsonWriter& value(int i);
    JsonWriter& value(long long i);
    JsonWriter& value(std::size_t i);
    JsonWriter& value(bool b);
    JsonWriter& null();
    [[nodiscard]] const std::string& str() const { return out_; }

private:
    void separate();
    std::string out_;
    std::string stack_;  // '{' or '[' per open container
    bool first_ = true, afterKey_ = false;
};

[[nodiscard]] std::string jsonEscape(std::string_view s);

struct JsonScalar {
    bool isString = false;
    std::string text;  // the string's value, or the literal of a number / true / false / null
};
// Parses `{ "k": scalar, ... }`; throws std::runtime_error with the offset on anything else.
[[nodiscard]] std::map<std::string, JsonScalar> parseFlatJsonObject(std::string_view text);

// Any JSON document, for reading a report back (glint compare).
struct JsonValue {
    enum class Type { null, boolean, number, string, array, object } type = Type::null;
    bool boolean = false;
    double number = 0;
    std::string string;
    std::vector<JsonValue> array;
    std::vector<std::pair<std::string, JsonValue>> object;  // in document order
    // The member `key` of an object; nullptr when absent or not an object.
    [[nodiscard]] const JsonValue* get(std::string_view key) const;
};
// Throws std::runtime_error with the offset on malformed input.
[[nodiscard]] JsonValue parseJson(std::string_view text);

// Writes `text` to a temporary beside `file` (detail/temporary_file.h: created exclusively, never
// through a symbolic link), then renames it onto `file`: a reader, or a process killed at any
// instant, sees the old file or the new one, never a part.
void writeFileAtomically(const std::filesystem::path& file, std::string_view text);

}  // namespace glint::suite
