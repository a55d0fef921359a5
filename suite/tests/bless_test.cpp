// Fault test (issue 8): `glint bless --overwrite` killed with SIGKILL at several instants leaves
// every golden whole — each image and each sidecar is the old one or the new one, never a part,
// and never the old image with the new sidecar (the image is renamed into place first) — and the
// next complete run repairs any new-image/old-sidecar pair and removes the stale temporaries.
// Hidden from the unit run ([.]); ctest label `golden`.
#include "glint/suite/golden.h"

#include "glint/suite/image_io.h"

#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fcntl.h>
#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;
namespace gs = glint::suite;

namespace {

// Starts `glint bless --overwrite`; with `lines`, its stdout is a pipe returned there (bless
// flushes a line per scene, after that scene's files are in place), else /dev/null.
pid_t spawnBless(const std::string& cli, const fs::path& scenes, const fs::path& golden, int* lines = nullptr) {
    int fds[2] = {-1, -1};
    if (lines && pipe(fds) != 0) return -1;
    const pid_t pid = fork();
    if (pid == 0) {
        const int devnull = open("/dev/null", O_WRONLY);
        dup2(lines ? fds[1] : devnull, STDOUT_FILENO);
        dup2(devnull, STDERR_FILENO);
        if (lines) close(fds[0]);
        const std::string s = scenes.string(), g = golden.string();
        execl(cli.c_str(), cli.c_str(), "bless", s.c_str(), "--overwrite", "--golden-dir", g.c_str(), "--threads", "1",
              static_cast<char*>(nullptr));
        _exit(127);
    }
    if (lines) {
        close(fds[1]);
        *lines = fds[0];
    }
    return pid;
}

// Blocks until `n` newline characters have been read from fd (or it closes).
// Reads until bless has reported n scenes. Lines about stale temporaries it removed (what an
// earlier kill left) come first and are not scene lines.
void readLines(int fd, int n) {
    char c = 0;
    std::string line;
    while (n > 0 && read(fd, &c, 1) == 1) {
        if (c != '\n') {
            line += c;
            continue;
        }
        if (line.rfind("removed stale temporary", 0) != 0) --n;
        line.clear();
    }
}

int waitFor(pid_t pid) {
    int st = 0;
    waitpid(pid, &st, 0);
    return st;
}

std::vector<std::string> keysOf(const fs::path& scenes) {
    std::vector<std::string> keys;
    for (const auto& e : fs::recursive_directory_iterator(scenes))
        if (e.path().extension() == ".toml") keys.push_back(gs::sceneKey(e.path().string()));
    std::sort(keys.begin(), keys.end());
    return keys;
}

std::vector<fs::path> temporaries(const fs::path& dir) {
    static const std::regex re(R"(^\..+\.tmp[0-9]+\.(exr|json)$)");
    std::vector<fs::path> out;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (std::regex_match(e.path().filename().string(), re)) out.push_back(e.path());
    return out;
}

// The old state: every golden replaced by a tinted image (+0.25 red), with a matching sidecar.
void writeOld(const fs::path& golden, const std::map<std::string, glint::Image>& oldImages) {
    for (const auto& [key, img] : oldImages) gs::writeGolden(golden, key, img, "old");
}

}  // namespace

TEST_CASE("golden.bless.sigkill_leaves_every_golden_old_or_new", "[.][golden][fault]") {
    const char* cliEnv = std::getenv("GLINT_CLI");
    REQUIRE(cliEnv != nullptr);  // set by the ctest entry (golden/CMakeLists.txt)
    const std::string cli = cliEnv;
    const fs::path root = fs::temp_directory_path() / fmt::format("glint-bless-kill-{}", getpid());
    fs::remove_all(root);
    const fs::path scenes = root / "scenes", golden = root / "golden";
    fs::create_directories(root);
    fs::copy(fs::path(GLINT_SOURCE_DIR) / "scenes", scenes, fs::copy_options::recursive);
    const std::vector<std::string> keys = keysOf(scenes);
    REQUIRE(keys.size() >= 20);

    // The new state: a complete bless.
    REQUIRE(WEXITSTATUS(waitFor(spawnBless(cli, scenes, golden))) == 0);
    std::map<std::string, std::string> newHash, oldHash;
    std::map<std::string, glint::Image> oldImages;
    for (const std::string& k : keys) {
        const gs::GoldenLookup g = gs::readGolden(golden, k);
        REQUIRE(g.state == gs::GoldenState::present);
        newHash[k] = g.golden->meta.hash;
        glint::Image tinted = g.golden->image;
        for (glm::vec4& p : tinted.pixels) p.r += 0.25f;
        oldHash[k] = gs::hashHex(gs::goldenHash(tinted));
        REQUIRE(oldHash[k] != newHash[k]);
        oldImages[k] = std::move(tinted);
    }

    // Kill points: after the N-th scene line (its files are in place), then a little later, so the
    // signal lands anywhere in the next scene's render or in one of its two writes.
    int interruptedMidway = 0;
    pid_t deadPid = 0;
    const int n = int(keys.size());
    for (const auto& [afterLines, delayUs] : {std::pair{0, 0}, {1, 0}, {3, 300}, {n / 8, 1000}, {n / 3, 100}, {n / 2, 2000},
                                             {3 * n / 4, 500}, {n - 1, 0}}) {
        writeOld(golden, oldImages);
        int out = -1;
        const pid_t pid = spawnBless(cli, scenes, golden, &out);
        REQUIRE(pid > 0);
        readLines(out, afterLines);
        std::this_thread::sleep_for(std::chrono::microseconds(delayUs));
        kill(pid, SIGKILL);
        waitFor(pid);
        close(out);
        deadPid = pid;
        int imagesNew = 0;
        for (const std::string& k : keys) {
            CAPTURE(afterLines, delayUs, k);
            glint::Image img;
            REQUIRE_NOTHROW(img = gs::readImage(gs::goldenImagePath(golden, k).string()));  // whole, never truncated
            const std::string imgHash = gs::hashHex(gs::goldenHash(img));
            gs::GoldenMeta meta;
            REQUIRE_NOTHROW(meta = gs::readGoldenMeta(gs::goldenMetaPath(golden, k)));
            const bool imgOld = imgHash == oldHash[k], imgNew = imgHash == newHash[k];
            const bool metaOld = meta.hash == oldHash[k], metaNew = meta.hash == newHash[k];
            CHECK((imgOld || imgNew));
            CHECK((metaOld || metaNew));
            CHECK_FALSE((imgOld && metaNew));  // the sidecar never runs ahead of its image
            imagesNew += imgNew ? 1 : 0;
        }
        UNSCOPED_INFO("killed after " << afterLines << " lines + " << delayUs << " us: " << imagesNew << " of " << n << " images new");
        CHECK(imagesNew >= afterLines);  // every scene it reported is in place
        if (imagesNew > 0 && imagesNew < n) ++interruptedMidway;
    }
    // The kills must have landed inside the run, or the checks above proved nothing.
    CHECK(interruptedMidway >= 5);

    // A temporary of a writer that is gone, planted so the cleanup is exercised even if no kill
    // happened to land between a temporary's creation and its rename.
    const fs::path planted = golden / "lighting" / fmt::format(".diffuse.tmp{}.exr", deadPid);
    { std::ofstream(planted) << "half an image"; }

    // The next complete run: every golden new and consistent, and no temporaries left.
    REQUIRE(WEXITSTATUS(waitFor(spawnBless(cli, scenes, golden))) == 0);
    for (const std::string& k : keys) {
        CAPTURE(k);
        const gs::GoldenLookup g = gs::readGolden(golden, k);
        INFO(g.problem);
        REQUIRE(g.state == gs::GoldenState::present);
        CHECK(g.golden->meta.hash == newHash[k]);
    }
    CHECK(temporaries(golden).empty());
    CHECK_FALSE(fs::exists(planted));
    fs::remove_all(root);
}
