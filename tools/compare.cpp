// glint compare OLD.json NEW.json: two runs of glint check (their --json reports) side by side,
// like piglit's summary of two results: regressions, fixes, new, removed and changed checks.
// Exit 1 when any check regressed; --html DIR writes the same as DIR/index.html.
#include "commands.h"

#include "glint/suite/run_compare.h"

#include <fmt/format.h>

#include <filesystem>
#include <memory>

namespace glint::cli {
namespace {

struct CompareArgs {
    std::string before, after, htmlDir;
};

int runCompare(const CompareArgs& args) {
    suite::Run before, after;
    try {
        before = suite::readRun(args.before);
        after = suite::readRun(args.after);
    } catch (const suite::RunReadError& e) {
        fmt::print(stderr, "glint compare: {}\n", e.what());
        return kInputError;
    }
    const std::vector<suite::CheckChange> changes = suite::compareRuns(before, after);
    fmt::print("{}", suite::describeChanges(before, after, changes));
    if (!args.htmlDir.empty()) {
        suite::writeChangesHtml(args.htmlDir, before, after, changes);
        fmt::print("report {}\n", (std::filesystem::path(args.htmlDir) / "index.html").string());
    }
    for (const suite::CheckChange& c : changes)
        if (c.change == suite::RunChange::regression) return kFail;
    return kPass;
}

}  // namespace

void addCompareCommand(CLI::App& app, int& exitCode) {
    auto args = std::make_shared<CompareArgs>();
    CLI::App* cmd = app.add_subcommand(
        "compare", "Compare two runs' JSON reports (glint check --json): regressions, fixes, new, removed, changed");
    cmd->add_option("OLD", args->before, "the earlier run's report")->required();
    cmd->add_option("NEW", args->after, "the later run's report")->required();
    cmd->add_option("--html", args->htmlDir, "also write the comparison as DIR/index.html");
    cmd->footer(
        "Exit codes: 0 no regression, 1 a check that succeeded in OLD does not in NEW, 2 an unreadable report.");
    cmd->callback([args, &exitCode] { exitCode = runCompare(*args); });
}

}  // namespace glint::cli
