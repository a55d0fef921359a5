// The glint command line. Subcommands live in their own files; this one wires them up.
#include <CLI/CLI.hpp>

#include <cstdio>

int main(int argc, char** argv) {
    CLI::App app{"glint: a conformance suite for OpenGL local illumination"};
    app.require_subcommand(1);
    CLI11_PARSE(app, argc, argv);
    return 0;
}
