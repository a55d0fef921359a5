// The JUnit XML form of a report, for CI: one <testsuite> per scene category (the scene key's
// first component), one <testcase> per check, named so that a CI page groups them as the scene
// tree does. The failure message is compare.h's describe(): the worst pixel, its allowed interval
// and τ with its reason.
#include "glint/suite/format.h"
#include "glint/suite/report.h"

#include "json.h"

#include <fmt/format.h>

#include <map>

namespace glint::suite {
namespace {

std::string category(const std::string& key) {
    const std::size_t slash = key.find('/');
    return slash == std::string::npos ? std::string("scenes") : key.substr(0, slash);
}

std::string testName(const std::string& key) {
    const std::size_t slash = key.find('/');
    return slash == std::string::npos ? key : key.substr(slash + 1);
}

std::string expectationText(const ReportEntry& e) {
    if (e.expectationKind.empty()) return "";
    return fmt::format("expectation ([[{}]] at {}): {}", e.expectationKind, e.expectationWhere, e.deviationReason);
}

// The <testcase> element's body: empty for a plain pass.
std::string testcaseBody(const ReportEntry& e) {
    const std::string outcome = toString(e.outcome);
    switch (e.outcome) {
        case Outcome::pass: return "";
        case Outcome::skip: return fmt::format("<skipped message=\"{}\"/>", escapeMarkup(expectationText(e)));
        case Outcome::xfailVerified:
        case Outcome::xfail:
        case Outcome::flake: {
            std::string out = outcome + ": " + expectationText(e);
            if (!e.error.empty()) out += "\nbackend error: " + e.error;
            else out += "\n" + describe(e.result);
            return fmt::format("<system-out>{}</system-out>", escapeMarkup(out));
        }
        case Outcome::backendError:
        case Outcome::crash:
        case Outcome::timeout: return fmt::format("<error type=\"{}\" message=\"{}\"/>", outcome, escapeMarkup(e.error));
        case Outcome::xpass:
            return fmt::format(
                "<failure type=\"{}\" message=\"{}\"/>", outcome,
                escapeMarkup("the expected failure no longer reproduces; remove the expectation. " + expectationText(e)));
        case Outcome::fail: break;
    }
    std::string message = describe(e.result);
    if (e.golden.side != MovedSide::notJudged)
        message += fmt::format("; which side moved: {}: {}", toString(e.golden.side), e.golden.detail);
    return fmt::format("<failure type=\"{}\" message=\"{}\">{}</failure>", outcome, escapeMarkup(message),
                       escapeMarkup("reproduce: " + e.command));
}

}  // namespace

std::string reportJunit(const Report& report) {
    struct Suite {
        std::vector<const ReportEntry*> entries;
        int failures = 0, errors = 0, skipped = 0;
        double seconds = 0;
    };
    std::map<std::string, Suite> suites;  // by category, in name order
    int failures = 0, errors = 0, skipped = 0;
    for (const ReportEntry& e : report.entries) {
        Suite& s = suites[category(e.sceneKey)];
        s.entries.push_back(&e);
        s.seconds += (e.referenceMs + e.glMs) / 1000.0;
        const bool error = e.outcome == Outcome::backendError || e.outcome == Outcome::crash || e.outcome == Outcome::timeout;
        const bool skip = e.outcome == Outcome::skip;
        const bool failure = !isSuccess(e.outcome) && !error;
        s.failures += failure;
        s.errors += error;
        s.skipped += skip;
        failures += failure;
        errors += error;
        skipped += skip;
    }
    std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    out += fmt::format(
        "<testsuites name=\"glint check\" tests=\"{}\" failures=\"{}\" errors=\"{}\" skipped=\"{}\" time=\"{:.3f}\">\n",
        report.entries.size(), failures, errors, skipped, report.totalMs / 1000.0);
    for (const auto& [name, s] : suites) {
        out += fmt::format(
            "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"{}\" skipped=\"{}\" time=\"{:.3f}\" timestamp=\"{}\">\n",
            escapeMarkup(name), s.entries.size(), s.failures, s.errors, s.skipped, s.seconds, escapeMarkup(report.started));
        for (const ReportEntry* e : s.entries) {
            const std::string classname = fmt::format("glint.{}.{}.{}", e->backend, e->framebuffer, name);
            const std::string body = testcaseBody(*e);
            out += fmt::format("    <testcase classname=\"{}\" name=\"{}\" file=\"{}\" time=\"{:.3f}\"", escapeMarkup(classname),
                               escapeMarkup(testName(e->sceneKey)), escapeMarkup(e->scenePath), (e->referenceMs + e->glMs) / 1000.0);
            out += body.empty() ? std::string("/>\n") : ">" + body + "</testcase>\n";
        }
        out += "  </testsuite>\n";
    }
    out += "</testsuites>\n";
    return out;
}

void writeJunitReport(const std::filesystem::path& file, const Report& report) {
    if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
    writeFileAtomically(file, reportJunit(report));
}

}  // namespace glint::suite
