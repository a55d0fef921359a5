// The subcommands of `glint`. Each adds itself to the app and sets `exitCode` when it runs.
// Exit codes (DESIGN.md): 0 pass, 1 conformance failure / images differ, 2 usage or input
// error, 3 backend unavailable.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace glint::cli {

enum ExitCode : int { kPass = 0, kFail = 1, kInputError = 2, kBackendUnavailable = 3 };

// What --version prints: the reference version (git describe at configure time) and the GL stack
// glint was built against (pkg-config's osmesa version and the Debian package, at configure time).
inline constexpr const char* kGlStack = GLINT_GL_STACK;

// Scene files as given; directories searched recursively for *.toml, sorted for a stable order.
[[nodiscard]] std::vector<std::string> collectScenes(const std::vector<std::string>& paths);

void addBlessCommand(CLI::App& app, int& exitCode);
void addCheckCommand(CLI::App& app, int& exitCode);
void addCompareCommand(CLI::App& app, int& exitCode);
void addGoldenCommand(CLI::App& app, int& exitCode);
void addDiffCommand(CLI::App& app, int& exitCode);
void addRenderCommand(CLI::App& app, int& exitCode);
void addBenchCommand(CLI::App& app, int& exitCode);

}  // namespace glint::cli
