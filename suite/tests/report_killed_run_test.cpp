// `glint check --report DIR` killed mid-run (issue 19, defect 11): the old report stays whole in
// DIR, the run's own report is in its staging directory beside DIR (staging.h) as far as it got —
// index.html rewritten after each scene, marked partial, with the images of the scenes done — and
// nothing else is left: no temporary in DIR or beside it, no worker process. The next run removes
// the dead run's staging directory. The run is stopped where it cannot go on: glint_fault_cli's
// GLINT_TEST_HANG_SCENE (support/cli_gl_error_injection.cpp) never returns from drawing the last
// scene, and the test sends SIGKILL once the staged page shows the two scenes before it.
#include "subprocess.h"

#include <catch2/catch.hpp>

#include <csignal>
#include <dirent.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path kSourceDir = GLINT_SOURCE_DIR;

std::string scene(const char* relative) { return (kSourceDir / "scenes" / relative).string(); }

// Every path below `dir`, relative, sorted; with each regular file's bytes when `contents`.
std::vector<std::string> tree(const fs::path& dir, bool contents = false) {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        std::string line = fs::relative(e.path(), dir).string();
        if (contents && e.is_regular_file()) line += "\n" + glint::test::slurp(e.path());
        out.push_back(line);
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<std::string> names(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
}

// The children of `pid` (its workers), from /proc.
std::vector<pid_t> childrenOf(pid_t pid) {
    std::vector<pid_t> out;
    for (const auto& e : fs::directory_iterator("/proc")) {
        const std::string name = e.path().filename().string();
        if (name.find_first_not_of("0123456789") != std::string::npos) continue;
        std::ifstream stat(e.path() / "stat");
        std::string line;
        std::getline(stat, line);
        // pid (comm) state ppid ...: comm may hold spaces, so read after the last ')'.
        const std::size_t close = line.rfind(')');
        if (close == std::string::npos) continue;
        std::istringstream rest(line.substr(close + 1));
        char state = 0;
        pid_t ppid = 0;
        rest >> state >> ppid;
        if (ppid == pid) out.push_back(pid_t(std::stol(name)));
    }
    return out;
}

// Whether `pid` still runs (a zombie has stopped running: nothing of it is left but its entry).
bool running(pid_t pid) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(stat, line)) return false;
    const std::size_t close = line.rfind(')');
    return close != std::string::npos && close + 2 < line.size() && line[close + 2] != 'Z';
}

pid_t spawn(std::vector<std::string> args, const std::vector<std::string>& env, const fs::path& out) {
    const pid_t pid = glint::test::spawnProcess(std::move(args), env, out, out);
    REQUIRE(pid >= 0);
    return pid;
}

}  // namespace

TEST_CASE("cli.check.a_killed_report_run_leaves_the_old_report_and_its_partial_page", "[unit]") {
    const fs::path dir = fs::temp_directory_path() / ("glint-killed-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path report = dir / "report";
    const std::vector<std::string> done = {scene("lighting/positional.toml"), scene("lighting/shininess_10.toml")};
    const std::string hung = scene("shading/gouraud_sphere.toml");

    for (const char* jobs : {"0", "1"}) {
        DYNAMIC_SECTION("--jobs " << jobs) {
            // The old report: a finished run of two other scenes.
            const glint::test::ProcessResult old = glint::test::runGlint(
                {"check", scene("lighting/diffuse.toml"), scene("lighting/emission.toml"), "--report", report.string()});
            REQUIRE(old.exitCode == 0);
            const std::vector<std::string> before = tree(report, true);
            REQUIRE_FALSE(before.empty());

            const pid_t pid = spawn({GLINT_FAULT_CLI, "check", done[0], done[1], hung, "--report", report.string(), "--jobs",
                                     jobs, "--timeout", "600"},
                                    {"GLINT_TEST_HANG_SCENE=shading/gouraud_sphere.toml"}, dir.parent_path() / "killed.log");
            // The staging directory is ".report.tmp<pid>-XXXXXX" (staging.h).
            const std::string prefix = ".report.tmp" + std::to_string(pid) + "-";
            fs::path staged;
            std::string page;
            const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
            while (std::chrono::steady_clock::now() < deadline) {
                for (const std::string& n : names(dir))
                    if (n.rfind(prefix, 0) == 0) staged = dir / n;
                if (!staged.empty() && fs::exists(staged / "index.html")) {
                    page = glint::test::slurp(staged / "index.html");
                    if (page.find("2 of 3 checks done") != std::string::npos) break;
                }
                std::this_thread::sleep_for(std::chrono::milliseconds(50));
            }
            const std::vector<pid_t> workers = childrenOf(pid);
            ::kill(pid, SIGKILL);
            int status = 0;
            ::waitpid(pid, &status, 0);
            CAPTURE(page.size(), glint::test::slurp(dir.parent_path() / "killed.log"));
            REQUIRE(WIFSIGNALED(status));
            REQUIRE_FALSE(staged.empty());

            // The old report, byte for byte; beside it the staging directory and nothing else.
            CHECK(tree(report, true) == before);
            CHECK(names(dir) == std::vector<std::string>{staged.filename().string(), "report"});  // sorted: "." first
            // The staged page: partial, the two scenes done and not the one it hung in; each image
            // it shows is there, and no temporary is.
            page = glint::test::slurp(staged / "index.html");
            CHECK_THAT(page, Catch::Contains("<title>glint check (partial)</title>") &&
                                 Catch::Contains("Partial report: 2 of 3 checks done"));
            CHECK_THAT(page, Catch::Contains("id=\"lighting.positional.") && Catch::Contains("id=\"lighting.shininess_10.") &&
                                 !Catch::Contains("id=\"shading.gouraud_sphere."));
            std::size_t shown = 0;
            for (std::size_t at = page.find("src=\"images/"); at != std::string::npos; at = page.find("src=\"images/", at + 1)) {
                const std::size_t from = at + 5, to = page.find('"', from);
                const std::string file = page.substr(from, to - from);
                INFO(file);
                CHECK(fs::is_regular_file(staged / file));
                ++shown;
            }
            CHECK(shown >= 6);  // reference, GL, difference of each scene at least
            for (const std::string& p : tree(dir)) {
                const std::size_t slash = p.find('/');
                INFO(p);
                CHECK((slash == std::string::npos || p.find(".tmp", slash) == std::string::npos));
            }
            // The killed run's worker went with it (it was hanging in the scene).
            for (const pid_t w : workers) {
                for (int i = 0; i < 100 && running(w); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
                CHECK_FALSE(running(w));
            }
            if (std::string(jobs) == "1") CHECK_FALSE(workers.empty());

            // The next run puts its report in place and removes what the dead one left.
            const glint::test::ProcessResult next = glint::test::runGlint({"check", done[0], "--report", report.string()});
            CHECK(next.exitCode == 0);
            CHECK(names(dir) == std::vector<std::string>{"report"});
            const std::string finished = glint::test::slurp(report / "index.html");
            CHECK_THAT(finished, !Catch::Contains("(partial)") && !Catch::Contains("Partial report") &&
                                     Catch::Contains("id=\"lighting.positional."));
            fs::remove_all(report);
        }
    }
    fs::remove(dir.parent_path() / "killed.log");
    fs::remove_all(dir);
}
