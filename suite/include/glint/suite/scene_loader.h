// The scene loader: the only parser of scene files. A TOML scene (format: scenes/README.md)
// becomes a validated SceneDesc with GL's defaults applied, or a SceneError — never half a scene.
//
// Every error names the file, the line and column of the offending key or value, the dotted key
// path (`light[2].spot_cutoff`, `object[0].normals[3]`) and what was expected:
//     scenes/spot/x.toml:14:15: light[0].spot_cutoff: expected a spot cutoff in [0, 90] or exactly 180, got 95
// Errors about the file itself (missing, a directory, too large) have no line or key:
//     scenes/x.toml: expected a scene file of at most 1048576 bytes (1 MiB), got 2097152 bytes
//
// Not done here: anything that needs the geometry made concrete (degenerate triangles, zero-length
// given normals, light at a vertex). Those are legal GL and are the hard cases the suite tests.
#pragma once

#include "glint/reference/scene.h"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace glint::suite {

// One error in one scene file. what() is the full `file:line:col: key: message` line.
class SceneError : public std::runtime_error {
public:
    SceneError(std::string file, int line, int column, std::string key, const std::string& message);
    // An error about the file as a whole: no position, no key.
    SceneError(std::string file, const std::string& message);

    [[nodiscard]] const std::string& file() const { return file_; }
    [[nodiscard]] int line() const { return line_; }      // 1-based; 0 for file-level errors
    [[nodiscard]] int column() const { return column_; }  // 1-based; 0 for file-level errors
    [[nodiscard]] const std::string& key() const { return key_; }  // dotted path; may be empty
    [[nodiscard]] const std::string& message() const { return message_; }  // "expected ..., got ..."

private:
    std::string file_;
    int line_ = 0, column_ = 0;
    std::string key_;
    std::string message_;
};

// Limits the loader enforces beyond GL's own ranges, so that a typo cannot ask for a 40 GB image
// or an hour of tessellation.
inline constexpr std::uintmax_t kMaxSceneFileBytes = 1u << 20;  // 1 MiB, checked before parsing
inline constexpr int kMaxFramebufferSide = 8192;
inline constexpr std::int64_t kMaxFramebufferPixels = 16'777'216;  // 4096 × 4096
inline constexpr int kMinSegments = 3, kMaxSegments = 1024;
inline constexpr int kMinGrid = 4, kMaxGrid = 256;  // metaballs: marching cells per axis

// Reads and parses `path`. Throws SceneError.
[[nodiscard]] SceneDesc loadScene(const std::string& path);

// Parses scene text; `sourceName` is the file name used in error messages and SceneDesc::path.
// Throws SceneError.
[[nodiscard]] SceneDesc parseScene(std::string_view text, const std::string& sourceName);

}  // namespace glint::suite
