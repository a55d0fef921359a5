// Reports of a conformance run, built from SceneCheck (check.h) and nothing else: a static HTML
// page (DIR/index.html plus PNG files beside it; no network, no framework, a few lines of plain
// JS for the verdict filter, the flicker view and the data-loaded flag), a JSON document with the
// same data (schema: suite/report/README.md) and a JUnit XML file for CI. makeReportEntry builds
// an entry from a SceneCheck; the rest of this file only formats and writes.
//
// Not done here: running checks, or deciding verdicts (compare.h and check.h do).
#pragma once

#include "glint/reference/render.h"
#include "glint/suite/check.h"
#include "glint/suite/golden.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace glint::suite {

// The coverage-class mask's colours (RefImage::coverage), also the HTML legend's.
inline constexpr glm::vec4 kMaskBackground{0.0f, 0.0f, 0.0f, 1.0f};
inline constexpr glm::vec4 kMaskInterior{0.25f, 0.45f, 0.85f, 1.0f};
inline constexpr glm::vec4 kMaskAmbiguous{1.0f, 0.75f, 0.0f, 1.0f};
[[nodiscard]] Image coverageMask(const RefImage& ref);

struct ReportImages {  // file names relative to the report directory; empty when not written
    std::string reference, gl, difference, mask;
};

struct ReportEntry {
    std::string scenePath, sceneKey, description, sceneText;
    std::string backend, framebuffer;  // framebuffer as checked ("float" | "rgba8")
    Outcome outcome = Outcome::fail;
    CompareResult result;
    PixelTolerance tolerance;
    std::string policy;                // the conformant policy's name
    std::optional<CompareResult> deviationResult;
    std::string expectationKind, expectationWhere;  // "deviation" | "fail" | "flake" | "skip", "file:line"
    std::string deviationPolicy, deviationReason, deviationSource;  // the expectation's; policy and
                                                                    // source only for a deviation
    std::string error;  // the backend's words when it failed (BACKEND-ERROR, or XFAIL/FLAKE)
    std::string renderer, glVersion;
    int subpixelBits = 0;
    double referenceMs = 0, glMs = 0;
    std::string command;               // a shell command that reproduces this one check
    GoldenJudgement golden;
    ReportImages images;
};

struct Report {
    std::string glintVersion = GLINT_VERSION;
    std::string glStack;      // what glint was built against (--version's second line)
    std::string invocation;   // the command line of the run
    std::string started;      // UTC, ISO 8601
    double totalMs = 0;
    std::vector<ReportEntry> entries;
    // A report written while the run goes on (glint check rewrites its staged index.html after
    // each scene): `checksDone` of `checksPlanned` checks so far, shown as a partial report. Input
    // errors count as done but have no entry.
    bool partial = false;
    std::size_t checksDone = 0, checksPlanned = 0;
};

// The entry for one check of `scene` as checked (its framebuffer may be a run's override) on
// `backend`, the CLI's name for it; reads the scene file for the entry's text. The golden
// judgement (judgeGolden) and the images (writeReportImages) are the caller's to add.
[[nodiscard]] ReportEntry makeReportEntry(const SceneDesc& scene, const std::string& backend, const SceneCheck& check);
// The entry's anchor in index.html, also its images' stem: "<key, '/' → '.'>.<backend>.<framebuffer>".
[[nodiscard]] std::string reportAnchor(const ReportEntry& entry);

// Fills entry.images: writes <dir>/images/<key with '/' → '.'>.{ref,gl,diff,mask}.png (diff only
// when the sizes agree; nothing for a backend error). The heat map is heatmap() at τ.
void writeReportImages(const std::filesystem::path& dir, const SceneCheck& check, ReportEntry& entry);

[[nodiscard]] std::string reportJson(const Report& report);
[[nodiscard]] std::string reportHtml(const Report& report);
// DIR/index.html, written atomically (and DIR/legend.png when missing); the images must already be
// there (writeReportImages). Called after each scene with a partial Report, so that a run killed
// mid-way leaves a page of what it had checked.
void writeHtmlReport(const std::filesystem::path& dir, const Report& report);
void writeJsonReport(const std::filesystem::path& file, const Report& report);
// JUnit XML (report_junit.cpp): a <testsuite> per scene category, a <testcase> per check with
// classname "glint.<backend>.<framebuffer>.<category>" and the scene's name below its category;
// FAIL and XPASS-stale are <failure> (the message is compare.h's describe() of the worst pixel,
// its interval and τ), BACKEND-ERROR <error>, SKIP <skipped>, and XFAIL, XFAIL-verified and FLAKE
// pass with their expectation in <system-out>.
[[nodiscard]] std::string reportJunit(const Report& report);
void writeJunitReport(const std::filesystem::path& file, const Report& report);

// The JSON document's schema version ("schema" key); bump on incompatible changes.
inline constexpr int kReportSchemaVersion = 1;

}  // namespace glint::suite
