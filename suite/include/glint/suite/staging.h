// A directory of output files replaced as a whole: `glint check --report DIR` writes every image
// and index.html into a staging directory beside DIR and only then puts it in DIR's place, so a
// run killed at any instant leaves the old report whole (or none), never old pages beside new
// images. The staging directory is ".<name>.tmp<pid>-<6 random>" (mkdtemp: created exclusively,
// mode 0700 until committed); one whose process no longer runs is what a killed run left, and the
// next makeStagingDirectory for the same DIR removes it.
//
// Not done here: the swap is two renames (old away, new in), so a reader may find DIR missing
// for that instant; Linux's renameat2(RENAME_EXCHANGE) would close it but needs both to exist.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace glint::suite {

// Creates the staging directory for `dir` (its parent is created when missing). An existing `dir`
// must hold only entries named in `replaceable` (what a run writes there): any other file is
// refused before anything is written, so that `--report .` cannot replace a working directory.
// Throws std::runtime_error naming `dir` and the reason.
[[nodiscard]] std::filesystem::path makeStagingDirectory(const std::filesystem::path& dir,
                                                         const std::vector<std::string>& replaceable);

// Puts `staged` in `dir`'s place: the old `dir`, when there is one, is renamed aside and removed
// after the new one is in. Throws std::runtime_error naming `dir` and the reason.
void commitStagingDirectory(const std::filesystem::path& staged, const std::filesystem::path& dir);

}  // namespace glint::suite
