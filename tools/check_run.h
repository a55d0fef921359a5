// glint check's parts: one scene's check as the run prints and reports it (check.cpp), and the
// worker processes that run those checks isolated from the run and from each other
// (check_workers.cpp). The run itself (scene order, output, reports, exit code) is check.cpp's.
#pragma once

#include "glint/reference/policy.h"
#include "glint/suite/backend.h"
#include "glint/suite/check.h"
#include "glint/suite/expectations.h"
#include "glint/suite/report.h"
#include "glint/suite/scene_loader.h"

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace glint::cli {

struct CheckArgs {
    std::vector<std::string> paths{"scenes"};
    std::string backend = "osmesa", framebuffer, reportDir, jsonFile, junitFile, goldenDir;
    std::vector<std::string> expectationFiles;  // --expectations, beside the backend's own file
    std::string expectationsDir;                // --expectations-dir: where the backend's own file is
    std::string perturbScene;                   // test hook, hidden: see PerturbedBackend
    std::string draw = "immediate";             // --draw: a DrawPath, or all four
    suite::SceneBudget budget;                  // --max-primitives
    int jobs = 0;                               // worker processes; 0: check in this process
    double timeoutSeconds = 60;                 // per scene, in a worker
    int workerFd = -1;                          // in a worker: where its results go
};

// One check of the run: a scene file drawn on GL by one path (--draw all gives each scene four).
struct CheckItem {
    std::string path;
    DrawPath draw = DrawPath::immediate;
};

// The backend as a check's lines and report name it: "osmesa", or "osmesa/vbo" for a path other
// than immediate.
[[nodiscard]] std::string backendLabel(const std::string& backend, DrawPath draw);

// What a run shares with every scene's check, in whichever process checks it.
struct CheckSetup {
    CheckArgs args;
    suite::Expectations expectations;  // the backend's file, then each --expectations file
    Policy implementation;
    std::string indexFile;  // DIR/index.html of --report, or empty
    std::string reportStage;  // where --report's files are written until the run ends (staging.h), or empty
    bool reporting = false;  // any of --report, --json, --junit
};

// What one scene gives the run.
struct SceneOutcome {
    bool inputError = false;  // the scene file did not load (INPUT-ERROR)
    suite::Outcome outcome = suite::Outcome::fail;
    std::string text;         // its lines on stdout, without the last newline
    std::string diagnostics;  // what its worker wrote on stderr while checking it
    std::optional<suite::ReportEntry> entry;  // when the run reports (CheckSetup::reporting)
};

// The run's backend: suite::makeBackend(args.backend), with --perturb-gl's tint when asked for.
// Throws suite::BackendUnavailable.
[[nodiscard]] std::unique_ptr<suite::Backend> makeCheckBackend(const CheckArgs& args);

// Loads, checks and reports one scene. `loaded`, when given, gets the scene's report entry as it
// stands before anything is rendered (outcome CRASH): what the run reports if this check never
// finishes.
[[nodiscard]] SceneOutcome checkOneScene(const CheckItem& item, const CheckSetup& setup, suite::Backend& backend,
                                         const std::function<void(const suite::ReportEntry&)>& loaded = {});

// The outcome of a scene whose worker died (CRASH) or ran out of time (TIMEOUT): `what` says how,
// `stderrTail` is the worker's last stderr lines; `loaded` is checkOneScene's early entry, absent
// when the worker was lost before the scene had loaded.
[[nodiscard]] SceneOutcome lostScene(const CheckItem& item, const CheckSetup& setup, suite::Outcome lost,
                                     const std::string& what, const std::string& stderrTail,
                                     std::optional<suite::ReportEntry> loaded);

// This process as a worker (a fork of the run): creates the backend once, then checks each scene
// the run sends on stdin and sends back its SceneOutcome on setup.args.workerFd, until stdin closes.
[[nodiscard]] int runWorker(const CheckSetup& setup);

struct WorkerRun {
    int exitCode = 0;  // 0, or kBackendUnavailable when no worker could create the backend
    std::string renderer, glVersion;  // the workers' GL_RENDERER and GL_VERSION
};
// Checks `items` in setup.args.jobs worker processes, each a fork of this process (which must
// have created no GL context and no thread) that keeps one backend (one GL context) for all the
// scenes it is given, one scene at a time. A worker
// that dies, or gives no result within setup.args.timeoutSeconds, costs its scene (lostScene) and
// is replaced. `emit` gets every check's outcome in the order of `items`, whatever the number of workers.
[[nodiscard]] WorkerRun checkInWorkers(const std::vector<CheckItem>& items, const CheckSetup& setup,
                                       const std::function<void(std::size_t, SceneOutcome&&)>& emit);

}  // namespace glint::cli
