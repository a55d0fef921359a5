// A scene directory with a subdirectory that cannot be read: check, bless and golden must refuse
// the run with exit 2 and name that subdirectory (issue 19, defect 11: the exception named no
// path, "filesystem error: cannot increment recursive directory iterator: Permission denied").
//
// Mode 000 stops a normal user but not root, and CI runs the tests as root: root reads any
// directory through two capabilities, CAP_DAC_READ_SEARCH and CAP_DAC_OVERRIDE. So `glint` runs in
// a child that cannot read it either way: as root, the child drops those two capabilities from its
// bounding, permitted, effective and inheritable sets before it executes glint (the bounding set
// keeps execve from granting them back to uid 0); where that is not permitted, it becomes nobody
// (65534). The child works from inside the tree (chdir before dropping anything, relative paths,
// glint executed from a descriptor opened before), so that nothing above the tree need be open to
// it. Before executing glint it checks that `locked` really is unreadable to it and that `.` is
// readable, and reports otherwise (exit 97/98), so the test cannot pass by reading nothing.
#include <catch2/catch.hpp>

#include <dirent.h>
#include <fcntl.h>
#include <grp.h>
#include <linux/capability.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern char** environ;

namespace fs = std::filesystem;

namespace {

constexpr int kStillReadable = 97;  // the child could read `locked`: no test
constexpr int kTreeUnreadable = 98; // the child could not read the tree itself
constexpr int kNoExec = 99;

const char* const kScene = R"(size = [8, 8]
lighting = false
[[object]]
primitive = "triangles"
vertices = [[-1, -1, 0], [1, -1, 0], [0, 1, 0]]
)";

// Drops CAP_DAC_OVERRIDE and CAP_DAC_READ_SEARCH for good (this process and what it executes).
bool dropReadCapabilities() {
    if (::prctl(PR_CAPBSET_DROP, CAP_DAC_OVERRIDE, 0, 0, 0) != 0) return false;
    if (::prctl(PR_CAPBSET_DROP, CAP_DAC_READ_SEARCH, 0, 0, 0) != 0) return false;
    __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
    __user_cap_data_struct data[_LINUX_CAPABILITY_U32S_3]{};
    if (::syscall(SYS_capget, &header, data) != 0) return false;
    for (const int cap : {CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH}) {
        const unsigned bit = 1u << (cap % 32);
        data[cap / 32].effective &= ~bit;
        data[cap / 32].permitted &= ~bit;
        data[cap / 32].inheritable &= ~bit;
    }
    return ::syscall(SYS_capset, &header, data) == 0;
}

struct Result {
    int exitCode = -1;
    std::string out, err;
};

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs glint with `args` in `tree`, unable to read `tree/locked` (see the file's comment).
Result runUnprivileged(const fs::path& tree, const std::vector<std::string>& args, const fs::path& outputs) {
    const int glint = ::open(GLINT_CLI, O_RDONLY | O_CLOEXEC);
    REQUIRE(glint >= 0);
    const fs::path outPath = outputs / "out", errPath = outputs / "err";
    std::vector<std::string> store{GLINT_CLI};
    store.insert(store.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : store) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        // Only async-signal-safe calls from here on.
        const int out = ::open(outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int err = ::open(errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (out < 0 || err < 0 || ::dup2(out, 1) < 0 || ::dup2(err, 2) < 0 || ::chdir(tree.c_str()) != 0) ::_exit(kNoExec);
        if (::geteuid() == 0 && !dropReadCapabilities()) {
            if (::setgroups(0, nullptr) != 0 || ::setgid(65534) != 0 || ::setuid(65534) != 0) ::_exit(kNoExec);
        }
        if (DIR* d = ::opendir("locked")) {
            ::closedir(d);
            ::_exit(kStillReadable);
        }
        if (errno != EACCES) ::_exit(kStillReadable);
        if (DIR* d = ::opendir(".")) ::closedir(d);
        else ::_exit(kTreeUnreadable);
        ::fexecve(glint, argv.data(), environ);
        ::_exit(kNoExec);
    }
    ::close(glint);
    int status = 0;
    ::waitpid(pid, &status, 0);
    Result r;
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurp(outPath);
    r.err = slurp(errPath);
    return r;
}

// The scene tree: tree/ok.toml, tree/locked/hidden.toml with tree/locked at mode 000. The mode is
// given back when the test ends, so that the tree can be removed.
struct LockedTree {
    fs::path root, tree, outputs;
    LockedTree() {
        root = fs::temp_directory_path() / ("glint-unreadable-" + std::to_string(::getpid()));
        fs::remove_all(root);
        tree = root / "tree";
        outputs = root / "outputs";
        fs::create_directories(tree / "locked");
        fs::create_directories(outputs);
        std::ofstream(tree / "ok.toml") << kScene;
        std::ofstream(tree / "locked" / "hidden.toml") << kScene;
        // Readable by all (nobody, in the fallback), but `locked`.
        fs::permissions(tree, fs::perms(0755));
        fs::permissions(tree / "ok.toml", fs::perms(0644));
        fs::permissions(outputs, fs::perms(0777));
        fs::permissions(tree / "locked", fs::perms::none);
    }
    ~LockedTree() {
        std::error_code ec;
        fs::permissions(tree / "locked", fs::perms(0755), ec);
        fs::remove_all(root, ec);
    }
};

}  // namespace

TEST_CASE("cli.scenes.an_unreadable_subdirectory_is_named_and_refused_with_exit_2", "[unit]") {
    const LockedTree t;
    for (const std::vector<std::string>& command :
         {std::vector<std::string>{"check", ".", "--jobs", "0"}, {"golden", "."}, {"bless", ".", "--golden-dir", "gold"}}) {
        const Result r = runUnprivileged(t.tree, command, t.outputs);
        INFO("glint " << command[0] << " . in a tree whose `locked` has mode 000");
        CAPTURE(r.exitCode, r.out, r.err);
        REQUIRE(r.exitCode != kStillReadable);  // the child could read it: this would test nothing
        REQUIRE(r.exitCode != kTreeUnreadable);
        REQUIRE(r.exitCode != kNoExec);
        CHECK(r.exitCode == 2);
        // The directory it could not read, by name, and why.
        CHECK_THAT(r.err, Catch::Contains("./locked: cannot read the directory: Permission denied"));
        // Refused before anything ran or was written.
        CHECK_THAT(r.out, !Catch::Contains("PASS"));
        CHECK_FALSE(fs::exists(t.tree / "gold"));
        CHECK_FALSE(fs::exists(t.tree / "out"));
    }
}
