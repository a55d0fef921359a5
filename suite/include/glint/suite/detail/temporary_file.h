// Temporaries for atomic writes, shared by glint_suite (writeFileAtomically) and the image I/O
// module (writeImage), which links no glint library: hence header-only.
//
// A temporary is ".<stem>.tmp<pid>-<6 random letters or digits><ext>" in the target's directory,
// created with open(O_CREAT | O_EXCL | O_NOFOLLOW): the call fails on any existing name, a symbolic
// link (dangling or not) included, so a link planted in an output or golden directory can never
// redirect the write to its target, and the random part makes the name unpredictable. The caller
// writes through the returned descriptor only, then renames the temporary onto the target
// (renameIntoPlace), which replaces a link at the target name itself rather than following it.
// The pid lets staleTemporaries (golden.h) tell a dead writer's leftovers from a live one's.
//
// Not done here: fsync (a crash of the machine may lose the new file; the old one stays whole).
#pragma once

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace glint::suite::detail {

struct TemporaryFile {
    int fd = -1;
    std::filesystem::path path;
};

// Throws std::runtime_error naming `target` and the reason (errno's text).
inline TemporaryFile createTemporaryBeside(const std::filesystem::path& target) {
    static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";
    std::random_device entropy;
    std::uniform_int_distribution<int> pick(0, int(sizeof kAlphabet) - 2);
    const std::filesystem::path dir = target.parent_path();
    int lastError = 0;
    // Another name on a collision (EEXIST); 100 collisions in a row mean something else is wrong.
    for (int attempt = 0; attempt < 100; ++attempt) {
        std::string suffix(6, 'x');
        for (char& c : suffix) c = kAlphabet[pick(entropy)];
        TemporaryFile t;
        t.path = dir / fmt::format(".{}.tmp{}-{}{}", target.stem().string(), ::getpid(), suffix,
                                   target.extension().string());
        t.fd = ::open(t.path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
        if (t.fd >= 0) return t;
        lastError = errno;
        if (lastError != EEXIST) break;
    }
    throw std::runtime_error(
        fmt::format("{}: cannot create a temporary beside it: {}", target.string(), std::strerror(lastError)));
}

// rename(2) of `tmp` onto `target`; on failure removes `tmp` and throws std::runtime_error with
// rename's own reason (kept before the cleanup can overwrite errno).
inline void renameIntoPlace(const std::filesystem::path& tmp, const std::filesystem::path& target) {
    if (::rename(tmp.c_str(), target.c_str()) == 0) return;
    const int renameError = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error(
        fmt::format("{}: cannot rename into place: {}", target.string(), std::strerror(renameError)));
}

}  // namespace glint::suite::detail
