// The glint command line: wires up the subcommands (one file each) and maps errors to exit codes.
#include "commands.h"

#include <fmt/format.h>

#include <exception>

int main(int argc, char** argv) {
    CLI::App app{"glint: a conformance suite for OpenGL local illumination"};
    app.require_subcommand(1);
    app.set_version_flag("--version", fmt::format("glint {} (reference version)\nbuilt against {}", GLINT_VERSION,
                                                  glint::cli::kGlStack));
    app.footer("Exit codes: 0 pass, 1 conformance failure / images differ / golden changed, 2 usage or input error,\n"
               "3 backend unavailable. `glint COMMAND --help` describes each command.");
    int exitCode = glint::cli::kPass;
    glint::cli::addBlessCommand(app, exitCode);
    glint::cli::addCheckCommand(app, exitCode);
    glint::cli::addCompareCommand(app, exitCode);
    glint::cli::addDiffCommand(app, exitCode);
    glint::cli::addGoldenCommand(app, exitCode);
    glint::cli::addRenderCommand(app, exitCode);
    glint::cli::addBenchCommand(app, exitCode);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : glint::cli::kInputError;
    } catch (const std::exception& e) {
        fmt::print(stderr, "glint: {}\n", e.what());
        return glint::cli::kInputError;
    }
    return exitCode;
}
