#include "glint/suite/staging.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <regex>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

namespace glint::suite {
namespace fs = std::filesystem;

namespace {

bool processRuns(const std::string& digits) {
    pid_t pid = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), pid);
    if (ec != std::errc() || end != digits.data() + digits.size() || pid <= 0) return false;
    return ::kill(pid, 0) == 0 || errno == EPERM;
}

std::string escapeRegex(const std::string& s) {
    static const std::regex special(R"([.^$|()\[\]{}*+?\\])");
    return std::regex_replace(s, special, R"(\$&)");
}

// Staging directories of `dir` left by processes that no longer run.
void removeStaleStaging(const fs::path& dir) {
    const fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
    const std::regex re("^\\." + escapeRegex(dir.filename().string()) + R"(\.(tmp|old)([0-9]+)-[A-Za-z0-9]{6}$)");
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(parent, ec)) {
        std::smatch m;
        const std::string name = e.path().filename().string();
        std::error_code statError;
        if (e.is_symlink(statError) || !e.is_directory(statError)) continue;
        if (std::regex_match(name, m, re) && !processRuns(m[2].str())) fs::remove_all(e.path(), statError);
    }
}

fs::path uniqueBeside(const fs::path& dir, const char* kind) {
    const fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
    std::string pattern = (parent / fmt::format(".{}.{}{}-XXXXXX", dir.filename().string(), kind, ::getpid())).string();
    if (!::mkdtemp(pattern.data()))
        throw std::runtime_error(fmt::format("{}: cannot create a directory beside it: {}", dir.string(), std::strerror(errno)));
    return pattern;
}

}  // namespace

fs::path makeStagingDirectory(const fs::path& dir, const std::vector<std::string>& replaceable) {
    const fs::path normal = dir.lexically_normal();
    const fs::path target = normal.filename().empty() ? normal.parent_path() : normal;
    // The old directory is replaced as a whole: only when it holds nothing but what a run writes,
    // never a directory of other files given by mistake (`--report .`).
    std::error_code ec;
    if (fs::exists(fs::symlink_status(target, ec))) {
        if (!fs::is_directory(fs::symlink_status(target, ec)))
            throw std::runtime_error(fmt::format("{}: expected a directory (or none), got another kind of file", target.string()));
        for (const auto& e : fs::directory_iterator(target, ec)) {
            const std::string name = e.path().filename().string();
            if (std::find(replaceable.begin(), replaceable.end(), name) == replaceable.end())
                throw std::runtime_error(fmt::format(
                    "{}: expected an empty directory or an earlier report, got one holding {} (not replaced: "
                    "choose another directory)", target.string(), e.path().string()));
        }
        if (ec) throw std::runtime_error(fmt::format("{}: cannot read the directory: {}", target.string(), ec.message()));
    }
    if (target.has_parent_path()) fs::create_directories(target.parent_path());
    removeStaleStaging(target);
    return uniqueBeside(target, "tmp");
}

void commitStagingDirectory(const fs::path& staged, const fs::path& dir) {
    const fs::path normal = dir.lexically_normal();
    const fs::path target = normal.filename().empty() ? normal.parent_path() : normal;
    // The report is for others to read: the mode a plain mkdir would have given it.
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::chmod(staged.c_str(), 0777 & ~mask);
    std::error_code ec;
    fs::path old;
    if (fs::exists(fs::symlink_status(target, ec))) {
        old = uniqueBeside(target, "old");
        if (::rename(target.c_str(), old.c_str()) != 0) {
            const int e = errno;
            ::rmdir(old.c_str());
            throw std::runtime_error(fmt::format("{}: cannot move the old directory aside: {}", target.string(), std::strerror(e)));
        }
    }
    if (::rename(staged.c_str(), target.c_str()) != 0) {
        const int e = errno;
        if (!old.empty()) ::rename(old.c_str(), target.c_str());
        throw std::runtime_error(fmt::format("{}: cannot rename the new directory into place: {}", target.string(), std::strerror(e)));
    }
    if (!old.empty()) fs::remove_all(old, ec);
}

}  // namespace glint::suite
