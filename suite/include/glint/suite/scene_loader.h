// The scene loader: the only parser of scene files. A TOML scene (format: scenes/README.md)
// becomes a validated SceneDesc with GL's defaults applied, or a SceneError — never half a scene.
//
// Every error names the file, the line and column of the offending key or value, the dotted key
// path (`light[2].spot_cutoff`, `object[0].normals[3]`) and what was expected:
//     scenes/spot/x.toml:14:15: light[0].spot_cutoff: expected a spot cutoff in [0, 90] or exactly 180, got 95
// A file's independent errors are all reported, one such line each in file order (at most
// kMaxListedErrors, then `FILE: and N more errors`); the loader stops collecting only where an
// error makes the rest meaningless (scene_loader/parser.h says where).
// Errors about the file itself (missing, a directory, too large) have no line or key:
//     scenes/x.toml: expected a scene file of at most 1048576 bytes (1 MiB), got 2097152 bytes
//
// Not done here: anything that needs the geometry made concrete (degenerate triangles, zero-length
// given normals, light at a vertex). Those are legal GL and are the hard cases the suite tests.
#pragma once

#include "glint/reference/scene.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace glint::suite {

// At most this many of a file's errors are printed; the rest are counted.
inline constexpr std::size_t kMaxListedErrors = 20;

// The errors of one scene file. what() is the full `file:line:col: key: message` line, one per
// error when there are several (joined by '\n', no trailing newline); file(), line(), column(),
// key() and message() are the first one's.
class SceneError : public std::runtime_error {
public:
    SceneError(std::string file, int line, int column, std::string key, const std::string& message);
    // An error about the file as a whole: no position, no key.
    SceneError(std::string file, const std::string& message);
    // A file's several errors, in file order, none of them combined itself; `total` (≥ their
    // number) also counts errors found but not kept.
    SceneError(std::vector<SceneError> errors, std::size_t total);

    // Each error kept, in file order: this one alone when the file had one.
    [[nodiscard]] std::vector<SceneError> errors() const;
    // All errors found (errors().size() or more).
    [[nodiscard]] std::size_t errorCount() const { return total_; }
    // what() with each line after the first indented by `indent`, for a line of a run's output.
    [[nodiscard]] std::string indented(std::string_view indent) const;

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
    std::shared_ptr<const std::vector<SceneError>> all_;  // null for a single error
    std::size_t total_ = 1;
};

// Limits the loader enforces beyond GL's own ranges, so that a typo cannot ask for a 40 GB image
// or an hour of tessellation.
inline constexpr std::uintmax_t kMaxSceneFileBytes = 1u << 20;  // 1 MiB, checked before parsing
inline constexpr int kMaxFramebufferSide = 8192;
inline constexpr std::int64_t kMaxFramebufferPixels = 16'777'216;  // 4096 × 4096
inline constexpr int kMinSegments = 3, kMaxSegments = 1024;
inline constexpr int kMinGrid = 4, kMaxGrid = 256;  // metaballs: marching cells per axis

// The scene-wide budget: what all objects together may draw, in triangles and points (each object
// counted by primitiveCount). Each object's own limits still let a 1 KB file ask for twenty
// 1024 × 1024-segment spheres (42 million triangles, some 48 GB); the default admits one such
// sphere and then some: the reference needs about 1 KB per triangle at its peak, and the largest
// scene the budget admits peaked at 3.8 GB (README, "Limits"). `glint check|render|bless|golden
// --max-primitives N` sets another budget for a scene that really means it.
inline constexpr std::int64_t kDefaultMaxScenePrimitives = 4'194'304;  // 2^22
struct SceneBudget {
    std::int64_t maxPrimitives = kDefaultMaxScenePrimitives;
};

// The triangles (or points, for points) an object draws: explicit geometry by its primitive's
// rule (GL 2.1 §2.6.1), a parametric surface 2 per (u, v) cell (an upper bound: the pole rows have
// one), metaballs 12 per grid cell (an upper bound: two per Kuhn tetrahedron, six per cell).
[[nodiscard]] std::int64_t primitiveCount(const ObjectDesc& object);

// Reads and parses `path`. Throws SceneError: a scene over `budget` names the object that
// crosses it (`object[3]`, at its [[object]] line), the sum and the budget.
[[nodiscard]] SceneDesc loadScene(const std::string& path, const SceneBudget& budget = {});

// Parses scene text; `sourceName` is the file name used in error messages and SceneDesc::path.
// Throws SceneError.
[[nodiscard]] SceneDesc parseScene(std::string_view text, const std::string& sourceName, const SceneBudget& budget = {});

}  // namespace glint::suite
