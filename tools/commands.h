// The subcommands of `glint`. Each adds itself to the app and sets `exitCode` when it runs.
// Exit codes (DESIGN.md): 0 pass, 1 conformance failure / images differ, 2 usage or input
// error, 3 backend unavailable.
#pragma once

#include <CLI/CLI.hpp>

namespace glint::cli {

enum ExitCode : int { kPass = 0, kFail = 1, kInputError = 2, kBackendUnavailable = 3 };

void addCheckCommand(CLI::App& app, int& exitCode);
void addDiffCommand(CLI::App& app, int& exitCode);
void addRenderCommand(CLI::App& app, int& exitCode);
void addBenchCommand(CLI::App& app, int& exitCode);

}  // namespace glint::cli
