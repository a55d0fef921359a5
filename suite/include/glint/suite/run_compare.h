// Two runs of glint check side by side (`glint compare OLD.json NEW.json`), read from their JSON
// reports (schema: suite/report/README.md): per check — a scene on a backend and framebuffer — the
// old and the new outcome and max error / τ, grouped as regressions (a success before, not now),
// fixes (the reverse), checks new in the second run, checks removed from it, and checks whose
// outcome name or max error changed without changing success. The renders are deterministic, so
// any change of max error is a change of the implementation or the reference, and is shown.
#pragma once

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace glint::suite {

class RunReadError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// One check of a run as its JSON report records it.
struct RunCheck {
    std::string scene, backend, framebuffer;  // the check's identity
    std::string outcome;                      // PASS, FAIL, ...
    bool success = false;
    std::optional<double> maxError;  // null when nothing was compared (backend error, skip)
    double tolerance = 0;            // τ
};

struct Run {
    std::string file, invocation, glintVersion;
    std::vector<RunCheck> checks;
};

// Throws RunReadError naming the file on an unreadable file, malformed JSON or another schema.
[[nodiscard]] Run readRun(const std::filesystem::path& jsonReport);

enum class RunChange { regression, fix, added, removed, changed };
[[nodiscard]] const char* toString(RunChange c);  // "regression", "fix", "new", "removed", "changed"

struct CheckChange {
    RunChange change = RunChange::changed;
    std::optional<RunCheck> before, after;  // before absent for `added`, after for `removed`
};

// The checks that differ, grouped in RunChange's order, each group in the new run's order (the
// old run's for `removed`). Unchanged checks are left out.
[[nodiscard]] std::vector<CheckChange> compareRuns(const Run& before, const Run& after);

// The terminal text: one line per change, under a heading per group, and a count line.
[[nodiscard]] std::string describeChanges(const Run& before, const Run& after, const std::vector<CheckChange>& changes);
// The same as one static HTML page.
[[nodiscard]] std::string changesHtml(const Run& before, const Run& after, const std::vector<CheckChange>& changes);
// DIR/index.html, written atomically; creates DIR.
void writeChangesHtml(const std::filesystem::path& dir, const Run& before, const Run& after,
                      const std::vector<CheckChange>& changes);

}  // namespace glint::suite
