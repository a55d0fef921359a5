// The tests' main: Catch2's session with the system temporary directory (TMPDIR, which
// std::filesystem::temp_directory_path reads, and so do the glint processes the CLI tests start)
// redirected to a fresh glint-tests-XXXXXX directory of this process. It is removed when every
// test passed, so passing runs leave nothing behind in /tmp; after a failure it is kept, with the
// images and files the failing test wrote, and its path is printed.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

int main(int argc, char** argv) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path system = fs::temp_directory_path(ec);
    std::string dir = ((ec ? fs::path("/tmp") : system) / "glint-tests-XXXXXX").string();
    const bool own = ::mkdtemp(dir.data()) != nullptr;
    if (own) ::setenv("TMPDIR", dir.c_str(), 1);
    const int result = Catch::Session().run(argc, argv);
    // rmdir removes it only when empty: a listing (whose exit code is the number of tests) wrote nothing.
    if (own && (result == 0 || ::rmdir(dir.c_str()) == 0)) fs::remove_all(dir, ec);
    else if (own) std::fprintf(stderr, "test files kept in %s\n", dir.c_str());
    return result;
}
