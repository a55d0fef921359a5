// What a backend is expected to do where it does not simply pass, one file per backend
// (suite/expectations/<backend>.toml) plus any given with `glint check --expectations FILE`.
// Four kinds of entry, in the same TOML:
//   [[deviation]]  a known deviation from the specification that a reference Policy profile
//                  models: the scene must fail under the spec policy and match under `policy`
//                  (XFAIL-verified), the strongest claim an entry can make;
//   [[fail]]       a known failure: XFAIL; a pass is XPASS-stale, which fails the run so that the
//                  stale entry gets removed;
//   [[flake]]      either outcome accepted: a failure is FLAKE, a pass PASS;
//   [[skip]]       not run: SKIP, with the reason.
// Every entry names its `scene` (relative to scenes/, which must exist) and a `reason`; a
// deviation also its `policy` and `source`. Optional `framebuffer` ("float" | "rgba8", as
// checked), `draw` ("triangles" | "points": a scene with an object drawn that way) and `backend`
// narrow the checks it applies to. An unknown key, kind or scene is an ExpectationsError with
// `file:line:col`.
//
// A delta (suite/expectations/mesa-25/: another Mesa's set) is such a file with a top-level
// `base = "PATH"` (a full file, relative to the delta's directory) and [[removed]] tables, each
// naming one entry of the base by its `kind` ("deviation" | "fail" | "flake" | "skip"), `scene` and
// scope (`framebuffer`, `draw`, `draw_path`, `backend`: all of the entry's, none more), with the
// `reason` the other Mesa no longer needs it and the `source` that shows it (the fix, cited). Its
// set is its own entries, then the base's less the removed: of two entries of one kind that cover a
// check, the delta's applies. A removal that names no entry of the base (or one removed already)
// and an entry of the delta with the scope of a base entry it does not remove (whatever the kinds:
// one of the two would never apply) are ExpectationsErrors with `file:line:col`; to change a base
// entry, remove it and add the new one.
#pragma once

#include "glint/reference/scene.h"

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace glint::suite {

class ExpectationsError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

enum class ExpectationKind { deviation, fail, flake, skip };
// The entry's table name: "deviation", "fail", "flake", "skip".
[[nodiscard]] const char* toString(ExpectationKind kind);

struct Expectation {
    std::string scene;   // path relative to scenes/, e.g. "spot/cutoff_90.toml"
    std::string policy;  // deviation: a Policy profile name
    std::string reason;
    std::string source;  // deviation: "repository: path" of the code or spec clause
    ExpectationKind kind = ExpectationKind::deviation;
    std::optional<FramebufferFormat> framebuffer;  // only checks with this framebuffer
    std::optional<DrawMode> draw;                  // only scenes with an object drawn this way
    std::optional<DrawPath> drawPath;              // only checks drawn by this path (glint check --draw)
    std::string backend;                           // only this backend; empty: any
    std::string where;                             // "file:line" of the entry

    // Whether the entry applies to `scene` (as checked) on `backend`.
    [[nodiscard]] bool covers(const SceneDesc& scene, const std::string& backend) const;
};

struct Expectations {
    std::vector<std::string> files;  // the files the entries come from, in entry order (a delta, then its base)
    std::vector<Expectation> entries;
    std::string base;                // loaded from a delta: its base file; empty otherwise
    // The entry that applies to this check: a skip first, then a deviation, a fail, a flake (the
    // first of a kind in file order); nullptr if none.
    [[nodiscard]] const Expectation* find(const SceneDesc& scene, const std::string& backend) const;
    // Appends another file's entries.
    void add(const Expectations& more);
};

// The source tree's scenes/, which entries' scenes are relative to.
[[nodiscard]] std::filesystem::path defaultScenesDir();

// Throws ExpectationsError with file:line:col on a malformed file or an entry whose scene is not
// below `scenesDir`, or a delta that does not apply to its base; an absent file is no expectations. Policy names are validated against
// Policy::profileNames(), backends against backendNames().
[[nodiscard]] Expectations loadExpectations(const std::string& path,
                                            const std::filesystem::path& scenesDir = defaultScenesDir());

// An entry's kind and scope as a delta's [[removed]] table names it: `[[fail]] scene = "...", draw_path = "vbo"`.
[[nodiscard]] std::string describe(const Expectation& e);
// Whether two entries have the same scene and scope (their kinds aside).
[[nodiscard]] bool sameScope(const Expectation& a, const Expectation& b);

// suite/expectations/<backend>.toml in the source tree.
[[nodiscard]] std::string expectationsPath(const std::string& backend);

}  // namespace glint::suite
