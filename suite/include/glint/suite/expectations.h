// Known deviations of a GL implementation from the specification, one file per backend
// (suite/expectations/<backend>.toml). Each names the scene, the reason, the source that explains
// it, and the Policy profile that models the deviation; the harness *checks* every entry: the scene
// must fail under the spec policy and match under the deviation's policy.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace glint::suite {

struct Deviation {
    std::string scene;   // path relative to scenes/, e.g. "spot/cutoff_90.toml"
    std::string policy;  // a Policy profile name
    std::string reason;
    std::string source;  // "repository: path" of the code or spec clause
};

struct Expectations {
    std::string path;
    std::vector<Deviation> deviations;
    // The entry whose scene is `scenePath` or a path ending in "/" + scene; nullptr if none.
    [[nodiscard]] const Deviation* find(const std::string& scenePath) const;
};

// Throws std::runtime_error with file:line:col on a malformed file; an absent file is no
// expectations. Policy names are validated against Policy::profileNames().
[[nodiscard]] Expectations loadExpectations(const std::string& path);

// suite/expectations/<backend>.toml in the source tree.
[[nodiscard]] std::string expectationsPath(const std::string& backend);

}  // namespace glint::suite
