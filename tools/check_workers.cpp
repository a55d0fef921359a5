// glint check's worker processes: crash and hang isolation (check_run.h).
//
// A worker is a fork of the run, made before the run has created any GL context or thread, so it
// is a fresh process to the GL driver (gallium chooses its driver at a process's first context)
// and starts without loading the program's libraries again (an exec of glint costs as much as
// its whole start-up, which a one-scene run would pay twice). Its stdin (fd 0) carries the
// scenes to check, one frame each; fd 3 its frames back; fds 1 and 2 both go to one pipe the run
// reads, so that what the driver prints, and an abort's last words, can be shown with the scene
// that caused them. A frame is a 4-byte length and that many bytes; the bytes are the Wire
// encoding below (both ends are one program, so the encoding is a plain memory layout, not a
// portable format).
//
//   run → worker   check index (u64), scene path, DrawPath
//   worker → run   'H' GL_RENDERER, GL_VERSION      once, after the backend is created
//                  'U' message                      the backend is unavailable; the worker exits
//                  'B' index, ReportEntry           the scene loaded: its entry, should it be lost
//                  'R' index, SceneOutcome          the scene's outcome
//
// One scene at a time per worker, so a timeout is one scene's time and a crash one scene's fault.
#include "check_run.h"
#include "commands.h"

#include <fmt/format.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fcntl.h>
#include <poll.h>
#include <stdexcept>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <type_traits>
#include <unistd.h>

namespace glint::cli {
namespace {

using Clock = std::chrono::steady_clock;

template <class T> struct IsVector : std::false_type {};
template <class T> struct IsVector<std::vector<T>> : std::true_type {};
template <class T> struct IsOptional : std::false_type {};
template <class T> struct IsOptional<std::optional<T>> : std::true_type {};

// Every field of each structure a frame carries, once, for both directions. A field added to
// one of these structures must be added here: the static_asserts below fail until it is.
template <class A> void fields(A& a, suite::CoverageCounts& c) { a(c.interior, c.ambiguous, c.background); }
template <class A> void fields(A& a, suite::WorstPixel& p) {
    a(p.x, p.y, p.coverage, p.ref, p.gl, p.allowedLow, p.allowedHigh, p.candidates, p.tau, p.error, p.excess);
}
template <class A> void fields(A& a, suite::CompareResult& r) {
    a(r.verdict, r.refWidth, r.refHeight, r.glWidth, r.glHeight, r.pixels, r.failing, r.worst, r.maxError, r.tolerance,
      r.reason);
}
template <class A> void fields(A& a, suite::PixelTolerance& t) {
    a(t.abs, t.reason, t.framebuffer, t.perPixel, t.base, t.interpolation, t.pow);
}
template <class A> void fields(A& a, suite::GoldenDiff& d) {
    a(d.sizeMatches, d.maxError, d.meanError, d.maxUlps, d.worstX, d.worstY, d.worstRender, d.worstGolden);
}
template <class A> void fields(A& a, suite::GoldenJudgement& g) { a(g.side, g.diff, g.detail); }
template <class A> void fields(A& a, suite::ReportImages& i) { a(i.reference, i.gl, i.difference, i.mask); }
template <class A> void fields(A& a, suite::ReportEntry& e) {
    a(e.scenePath, e.sceneKey, e.description, e.sceneText, e.backend, e.framebuffer, e.outcome, e.result, e.tolerance,
      e.policy, e.deviationResult, e.expectationKind, e.expectationWhere, e.deviationPolicy, e.deviationReason,
      e.deviationSource, e.error, e.renderer, e.glVersion, e.subpixelBits, e.referenceMs, e.glMs, e.command, e.golden,
      e.images);
}
template <class A> void fields(A& a, SceneOutcome& o) { a(o.inputError, o.outcome, o.text, o.diagnostics, o.entry); }
// The layouts the lists above were written for (x86-64, libstdc++).
static_assert(sizeof(suite::ReportEntry) == 1336, "ReportEntry changed: update fields(ReportEntry)");
static_assert(sizeof(suite::CompareResult) == 240, "CompareResult changed: update fields(CompareResult)");
static_assert(sizeof(suite::WorstPixel) == 120, "WorstPixel changed: update fields(WorstPixel)");
static_assert(sizeof(suite::PixelTolerance) == 64, "PixelTolerance changed: update fields(PixelTolerance)");
static_assert(sizeof(SceneOutcome) == 1416, "SceneOutcome changed: update fields(SceneOutcome)");

class WireOut {
public:
    std::string bytes;
    template <class... T> void operator()(const T&... v) { (put(v), ...); }

private:
    template <class T> void put(const T& v) {
        if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T> || std::is_same_v<T, glm::vec4>) {
            bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
        } else if constexpr (std::is_same_v<T, std::string>) {
            put(std::uint64_t(v.size()));
            bytes += v;
        } else if constexpr (IsVector<T>::value) {
            put(std::uint64_t(v.size()));
            for (const auto& x : v) put(x);
        } else if constexpr (IsOptional<T>::value) {
            put(v.has_value());
            if (v) put(*v);
        } else {
            fields(*this, const_cast<T&>(v));  // fields() only reads through a WireOut
        }
    }
};

class WireIn {
public:
    explicit WireIn(std::string_view bytes) : rest_(bytes) {}
    template <class... T> void operator()(T&... v) { (get(v), ...); }

private:
    void take(void* to, std::size_t n) {
        if (rest_.size() < n) throw std::runtime_error("truncated worker frame");
        std::memcpy(to, rest_.data(), n);
        rest_.remove_prefix(n);
    }
    template <class T> void get(T& v) {
        if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T> || std::is_same_v<T, glm::vec4>) {
            take(&v, sizeof v);
        } else if constexpr (std::is_same_v<T, std::string>) {
            std::uint64_t n = 0;
            get(n);
            if (rest_.size() < n) throw std::runtime_error("truncated worker frame");
            v.assign(rest_.data(), n);
            rest_.remove_prefix(n);
        } else if constexpr (IsVector<T>::value) {
            std::uint64_t n = 0;
            get(n);
            v.clear();
            for (std::uint64_t i = 0; i < n; ++i) get(v.emplace_back());
        } else if constexpr (IsOptional<T>::value) {
            bool has = false;
            get(has);
            v.reset();
            if (has) get(v.emplace());
        } else {
            fields(*this, v);
        }
    }
    std::string_view rest_;
};

bool writeAll(int fd, std::string_view bytes) {
    while (!bytes.empty()) {
        const ssize_t n = ::write(fd, bytes.data(), bytes.size());
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        bytes.remove_prefix(std::size_t(n));
    }
    return true;
}

bool sendFrame(int fd, const std::string& payload) {
    const std::uint32_t n = std::uint32_t(payload.size());
    return writeAll(fd, std::string_view(reinterpret_cast<const char*>(&n), sizeof n)) && writeAll(fd, payload);
}

// Blocking: false at end of file.
bool readAll(int fd, char* to, std::size_t n) {
    while (n) {
        const ssize_t got = ::read(fd, to, n);
        if (got < 0 && errno == EINTR) continue;
        if (got <= 0) return false;
        to += got;
        n -= std::size_t(got);
    }
    return true;
}

// A complete frame off the front of `buffer`, if there is one.
std::optional<std::string> takeFrame(std::string& buffer) {
    std::uint32_t n = 0;
    if (buffer.size() < sizeof n) return std::nullopt;
    std::memcpy(&n, buffer.data(), sizeof n);
    if (buffer.size() < sizeof n + n) return std::nullopt;
    std::string frame = buffer.substr(sizeof n, n);
    buffer.erase(0, sizeof n + n);
    return frame;
}

// The last `count` lines of `text`.
std::string lastLines(const std::string& text, std::size_t count) {
    std::vector<std::string> lines;
    std::size_t from = 0;
    while (from < text.size()) {
        const std::size_t to = std::min(text.find('\n', from), text.size());
        lines.push_back(text.substr(from, to - from));
        from = to + 1;
    }
    std::string out;
    for (std::size_t i = lines.size() > count ? lines.size() - count : 0; i < lines.size(); ++i)
        out += (out.empty() ? "" : "\n") + lines[i];
    return out;
}

std::string describeStatus(int status) {
    if (WIFSIGNALED(status)) {
        const int sig = WTERMSIG(status);
        const char* abbrev = sigabbrev_np(sig);
        return fmt::format("worker killed by signal {} (SIG{}: {})", sig, abbrev ? abbrev : "?", strsignal(sig));
    }
    if (WIFEXITED(status)) return fmt::format("worker exited with status {}", WEXITSTATUS(status));
    return "worker lost";
}

struct Worker {
    pid_t pid = -1;
    int cmd = -1, res = -1, err = -1;  // our ends: its stdin, its fd 3, its stdout and stderr
    std::string resBuffer, stderrText;  // unparsed frames; what it wrote on stderr since its scene began
    bool ready = false;                 // its backend is up ('H')
    std::optional<std::size_t> scene;   // the scene it is checking
    std::optional<suite::ReportEntry> loaded;
    Clock::time_point deadline;
};

void closeFd(int& fd) {
    if (fd >= 0) ::close(fd);
    fd = -1;
}

class Pool {
public:
    Pool(const std::vector<CheckItem>& scenes, const CheckSetup& setup) : scenes_(scenes), setup_(setup) {}

    WorkerRun run(const std::function<void(std::size_t, SceneOutcome&&)>& emit) {
        results_.resize(scenes_.size());
        const std::size_t jobs = std::min<std::size_t>(std::size_t(setup_.args.jobs), scenes_.size());
        for (std::size_t i = 0; i < jobs; ++i) spawn();
        std::size_t emitted = 0;
        while (emitted < scenes_.size()) {
            dispatch();
            while (emitted < scenes_.size() && results_[emitted]) {
                emit(emitted, std::move(*results_[emitted]));
                results_[emitted].reset();
                ++emitted;
            }
            if (emitted == scenes_.size()) break;
            if (fatal_) break;
            wait();
        }
        shutdown();
        if (fatal_) {
            fmt::print("glint check: {}\n", *fatal_);
            return {kBackendUnavailable, {}, {}};
        }
        return {0, renderer_, glVersion_};
    }

private:
    void spawn() {
        int cmd[2], res[2], err[2];
        if (::pipe2(cmd, O_CLOEXEC) || ::pipe2(res, O_CLOEXEC) || ::pipe2(err, O_CLOEXEC))
            throw std::runtime_error(fmt::format("pipe: {}", std::strerror(errno)));
        // Nothing buffered may be written twice, by the run and by the worker.
        std::fflush(stdout);
        std::fflush(stderr);
        const pid_t run = ::getpid();
        const pid_t pid = ::fork();
        if (pid < 0) throw std::runtime_error(fmt::format("fork: {}", std::strerror(errno)));
        if (pid == 0) {
            // A worker dies with its run: a run killed outright (SIGKILL, no cleanup) must not
            // leave a worker behind, hung or still drawing. The run may have died before this line.
            ::prctl(PR_SET_PDEATHSIG, SIGKILL);
            if (::getppid() != run) ::_exit(kInputError);
            // Targets 0, 1, 2 first: a source that is fd 3 is then already copied where it
            // belongs before fd 3 is written. The other workers' pipes are closed on the way: they
            // are close-on-exec, which a fork does not do, and a worker holding another's stdin
            // would keep it from seeing its end.
            ::dup2(cmd[0], 0);
            ::dup2(err[1], 1);
            ::dup2(err[1], 2);
            if (res[1] == 3) ::fcntl(3, F_SETFD, 0);
            else ::dup2(res[1], 3);
            for (int fd : {cmd[0], cmd[1], res[0], res[1], err[0], err[1]})
                if (fd > 3) ::close(fd);
            for (Worker& other : workers_)
                for (int fd : {other.cmd, other.res, other.err})
                    if (fd > 3) ::close(fd);
            ::signal(SIGPIPE, SIG_DFL);
            CheckSetup worker = setup_;
            worker.args.workerFd = 3;
            int status = kInputError;
            try {
                status = runWorker(worker);
            } catch (const std::exception& e) {
                fmt::print(stderr, "glint check worker: {}\n", e.what());
            }
            std::fflush(stderr);
            ::_exit(status);  // not exit(): the run's atexit handlers and static objects are the run's
        }
        ::close(cmd[0]);
        ::close(res[1]);
        ::close(err[1]);
        Worker w;
        w.pid = pid;
        w.cmd = cmd[1];
        w.res = res[0];
        w.err = err[0];
        ::fcntl(w.res, F_SETFL, O_NONBLOCK);
        ::fcntl(w.err, F_SETFL, O_NONBLOCK);
        // Starting up (a GL context) gets the same time limit as a scene.
        w.deadline = Clock::now() + limit();
        workers_.push_back(std::move(w));
    }

    Clock::duration limit() const {
        return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(setup_.args.timeoutSeconds));
    }

    void dispatch() {
        for (std::size_t k = 0; k < workers_.size(); ++k) {  // by index: lose() may add a worker
            Worker& w = workers_[k];
            if (next_ >= scenes_.size()) return;
            if (w.pid < 0 || !w.ready || w.scene) continue;
            WireOut out;
            out(std::uint64_t(next_), scenes_[next_].path, scenes_[next_].draw);
            w.scene = next_;
            w.loaded.reset();
            w.stderrText.clear();
            w.deadline = Clock::now() + limit();
            ++next_;
            if (!sendFrame(w.cmd, out.bytes)) lose(w, 0);  // it died already: its exit says how
        }
    }

    void drainStderr(Worker& w) {
        char buf[4096];
        for (;;) {
            const ssize_t n = ::read(w.err, buf, sizeof buf);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) return;
            w.stderrText.append(buf, std::size_t(n));
            // A worker that writes without end keeps its last 64 KiB.
            if (w.stderrText.size() > (1u << 17)) w.stderrText.erase(0, w.stderrText.size() - (1u << 16));
        }
    }

    void handleFrame(Worker& w, const std::string& frame) {
        if (frame.empty()) throw std::runtime_error("empty worker frame");
        WireIn in(std::string_view(frame).substr(1));
        switch (frame[0]) {
            case 'H':
                in(renderer_, glVersion_);
                w.ready = true;
                if (!w.stderrText.empty()) fmt::print(stderr, "{}", w.stderrText);  // what starting up printed
                w.stderrText.clear();
                return;
            case 'U': {
                std::string message;
                in(message);
                fatal_ = "backend unavailable: " + message;
                return;
            }
            case 'B': {
                std::uint64_t index = 0;
                suite::ReportEntry entry;
                in(index, entry);
                if (w.scene == index) w.loaded = std::move(entry);
                return;
            }
            case 'R': {
                std::uint64_t index = 0;
                SceneOutcome o;
                in(index, o);
                if (w.scene != index) throw std::runtime_error("a worker answered for a scene it was not given");
                drainStderr(w);  // what it wrote before its answer is in the pipe by now
                o.diagnostics = std::move(w.stderrText);
                w.stderrText.clear();
                results_[index] = std::move(o);
                w.scene.reset();
                w.loaded.reset();
                return;
            }
            default: throw std::runtime_error("unknown worker frame");
        }
    }

    // The worker is gone or must go: reap it, and give its scene the outcome.
    void lose(Worker& w, int killedForTimeout) {  // 1: for its timeout; 0: it died
        if (killedForTimeout > 0) ::kill(w.pid, SIGKILL);
        int status = 0;
        while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {}
        drainStderr(w);
        closeFd(w.cmd);
        closeFd(w.res);
        closeFd(w.err);
        w.pid = -1;
        // A worker already dying when its time ran out (an abort, a segfault: the exit of a process
        // with a GL driver's threads and mappings takes a while) keeps its own signal, not SIGKILL.
        const bool timedOut = killedForTimeout > 0 && WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
        if (w.scene) {
            const std::size_t i = *w.scene;
            const suite::Outcome outcome = timedOut ? suite::Outcome::timeout : suite::Outcome::crash;
            const std::string what =
                timedOut
                    ? fmt::format("no result within {:g} s (--timeout); worker killed", setup_.args.timeoutSeconds)
                    : describeStatus(status);
            results_[i] = lostScene(scenes_[i], setup_, outcome, what, lastLines(w.stderrText, 10), std::move(w.loaded));
            w.scene.reset();
        } else if (!w.ready && !fatal_) {
            // Lost while starting, before any scene: no worker would fare better.
            fatal_ = fmt::format("a worker could not start the backend ({}){}{}",
                                 timedOut ? "no answer within --timeout" : describeStatus(status),
                                 w.stderrText.empty() ? "" : "; its stderr:\n", w.stderrText);
        }
        if (!fatal_ && next_ < scenes_.size()) spawn();
    }

    void wait() {
        std::vector<pollfd> fds;
        std::vector<std::size_t> owner;
        Clock::time_point soonest = Clock::time_point::max();
        for (std::size_t k = 0; k < workers_.size(); ++k) {
            const Worker& w = workers_[k];
            if (w.pid < 0) continue;
            fds.push_back({w.res, POLLIN, 0});
            fds.push_back({w.err, POLLIN, 0});
            owner.push_back(k);
            owner.push_back(k);
            if (w.scene || !w.ready) soonest = std::min(soonest, w.deadline);
        }
        if (fds.empty()) throw std::runtime_error("no worker left with scenes to check");
        int ms = -1;
        if (soonest != Clock::time_point::max())
            ms = int(std::clamp<long long>(
                std::chrono::duration_cast<std::chrono::milliseconds>(soonest - Clock::now()).count() + 1, 0, 60'000));
        if (::poll(fds.data(), fds.size(), ms) < 0 && errno != EINTR)
            throw std::runtime_error(fmt::format("poll: {}", std::strerror(errno)));
        // stderr first: whatever a worker wrote before its answer belongs to the answer's scene.
        for (std::size_t f = 1; f < fds.size(); f += 2)
            if (fds[f].revents) drainStderr(workers_[owner[f]]);
        for (std::size_t f = 0; f < fds.size(); f += 2) {
            if (!fds[f].revents) continue;
            Worker& w = workers_[owner[f]];
            char buf[65536];
            bool closed = false;
            for (;;) {
                const ssize_t n = ::read(w.res, buf, sizeof buf);
                if (n < 0 && errno == EINTR) continue;
                if (n == 0) closed = true;
                if (n <= 0) break;
                w.resBuffer.append(buf, std::size_t(n));
            }
            while (std::optional<std::string> frame = takeFrame(w.resBuffer)) handleFrame(w, *frame);
            if (closed) lose(w, 0);
        }
        const Clock::time_point now = Clock::now();
        for (std::size_t k = 0; k < workers_.size(); ++k) {
            Worker& w = workers_[k];
            if (w.pid >= 0 && (w.scene || !w.ready) && now >= w.deadline) lose(w, 1);
        }
    }

    // No more scenes: each worker sees end of file on stdin and exits. A worker that exits badly
    // after its last scene (a leak checker, a driver's teardown) changes no outcome; it is said.
    void shutdown() {
        for (Worker& w : workers_) closeFd(w.cmd);
        const Clock::time_point deadline = Clock::now() + std::chrono::seconds(10);
        for (Worker& w : workers_) {
            if (w.pid < 0) continue;
            if (fatal_) ::kill(w.pid, SIGKILL);
            int status = 0;
            pid_t got = 0;
            while ((got = ::waitpid(w.pid, &status, WNOHANG)) == 0 && Clock::now() < deadline) {
                drainStderr(w);
                ::usleep(2000);
            }
            if (got == 0) {
                ::kill(w.pid, SIGKILL);
                ::waitpid(w.pid, &status, 0);
            }
            drainStderr(w);
            const bool clean = got != 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
            if (!w.stderrText.empty()) fmt::print(stderr, "{}", w.stderrText);
            if (!clean && !fatal_)
                fmt::print(stderr, "glint check: a worker ended badly after its last scene: {}\n",
                           got == 0 ? std::string("no exit within 10 s; killed") : describeStatus(status));
            closeFd(w.res);
            closeFd(w.err);
            w.pid = -1;
        }
    }

    const std::vector<CheckItem>& scenes_;
    const CheckSetup& setup_;
    std::deque<Worker> workers_;  // a deque: a worker replaced mid-loop leaves the others in place
    std::vector<std::optional<SceneOutcome>> results_;
    std::size_t next_ = 0;  // the next scene to give out
    std::optional<std::string> fatal_;
    std::string renderer_, glVersion_;
};

}  // namespace

int runWorker(const CheckSetup& setup) {
    const int fd = setup.args.workerFd;
    const auto send = [fd](char type, const auto&... v) {
        WireOut out;
        out.bytes += type;
        out(v...);
        if (!sendFrame(fd, out.bytes)) ::_exit(kInputError);  // the run is gone
    };
    std::unique_ptr<suite::Backend> backend;
    try {
        backend = makeCheckBackend(setup.args);
    } catch (const suite::BackendUnavailable& e) {
        send('U', std::string(e.what()));
        return kBackendUnavailable;
    }
    send('H', backend->renderer(), backend->glVersion());
    for (;;) {
        std::uint32_t n = 0;
        if (!readAll(0, reinterpret_cast<char*>(&n), sizeof n)) return kPass;  // no more scenes
        std::string frame(n, '\0');
        if (!readAll(0, frame.data(), n)) return kPass;
        std::uint64_t index = 0;
        CheckItem item;
        WireIn in(frame);
        in(index, item.path, item.draw);
        SceneOutcome o = checkOneScene(item, setup, *backend, [&](const suite::ReportEntry& e) { send('B', index, e); });
        send('R', index, o);
    }
}

WorkerRun checkInWorkers(const std::vector<CheckItem>& scenes, const CheckSetup& setup,
                         const std::function<void(std::size_t, SceneOutcome&&)>& emit) {
    // A worker that died leaves a pipe that a write would raise SIGPIPE on; the write's error is
    // handled instead (the worker's exit status says what happened).
    struct sigaction ignore {}, previous{};
    ignore.sa_handler = SIG_IGN;
    ::sigaction(SIGPIPE, &ignore, &previous);
    WorkerRun r = Pool(scenes, setup).run(emit);
    ::sigaction(SIGPIPE, &previous, nullptr);
    return r;
}

}  // namespace glint::cli
