#include "glint/suite/run_compare.h"

#include "glint/suite/format.h"
#include "glint/suite/report.h"
#include "json.h"

#include <fmt/format.h>

#include <array>
#include <fstream>
#include <map>
#include <sstream>

namespace glint::suite {
namespace {

std::string keyOf(const RunCheck& c) { return c.scene + " [" + c.backend + " " + c.framebuffer + "]"; }

std::string text(const JsonValue& scene, std::string_view key, const std::string& file, std::size_t index) {
    const JsonValue* v = scene.get(key);
    if (!v || v->type != JsonValue::Type::string)
        throw RunReadError(fmt::format("{}: scenes[{}].{}: expected a string", file, index, key));
    return v->string;
}

// "PASS 0.0012 / τ 0.0039 (0.31 τ)" or "SKIP".
std::string summary(const RunCheck& c) {
    if (!c.maxError) return c.outcome;
    return fmt::format("{} max {:.3g} (tau {:.3g}, {:.2f} tau)", c.outcome, *c.maxError, c.tolerance,
                       c.tolerance > 0 ? *c.maxError / c.tolerance : 0.0);
}

constexpr std::array kGroups{RunChange::regression, RunChange::fix, RunChange::added, RunChange::removed,
                             RunChange::changed};

}  // namespace

const char* toString(RunChange c) {
    switch (c) {
        case RunChange::regression: return "regression";
        case RunChange::fix: return "fix";
        case RunChange::added: return "new";
        case RunChange::removed: return "removed";
        case RunChange::changed: return "changed";
    }
    return "?";
}

Run readRun(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in)
        throw RunReadError(
            fmt::format("{}: expected a readable JSON report of glint check, got no such file", file.string()));
    std::stringstream ss;
    ss << in.rdbuf();
    JsonValue doc;
    try {
        doc = parseJson(ss.str());
    } catch (const std::runtime_error& e) {
        throw RunReadError(fmt::format("{}: {}", file.string(), e.what()));
    }
    const JsonValue* schema = doc.get("schema");
    if (!schema || schema->type != JsonValue::Type::number || schema->number != kReportSchemaVersion)
        throw RunReadError(
            fmt::format("{}: expected a glint check report of schema {}", file.string(), kReportSchemaVersion));
    Run run;
    run.file = file.string();
    if (const JsonValue* v = doc.get("invocation")) run.invocation = v->string;
    if (const JsonValue* v = doc.get("glint_version")) run.glintVersion = v->string;
    const JsonValue* scenes = doc.get("scenes");
    if (!scenes || scenes->type != JsonValue::Type::array)
        throw RunReadError(fmt::format("{}: scenes: expected an array", file.string()));
    for (std::size_t i = 0; i < scenes->array.size(); ++i) {
        const JsonValue& s = scenes->array[i];
        RunCheck c;
        c.scene = text(s, "scene", run.file, i);
        c.backend = text(s, "backend", run.file, i);
        c.framebuffer = text(s, "framebuffer", run.file, i);
        c.outcome = text(s, "outcome", run.file, i);
        const JsonValue* success = s.get("success");
        if (!success || success->type != JsonValue::Type::boolean)
            throw RunReadError(fmt::format("{}: scenes[{}].success: expected a boolean", run.file, i));
        c.success = success->boolean;
        if (const JsonValue* r = s.get("result"); r && r->type == JsonValue::Type::object)
            if (const JsonValue* m = r->get("max_error"); m && m->type == JsonValue::Type::number)
                c.maxError = m->number;
        if (const JsonValue* t = s.get("tolerance"))
            if (const JsonValue* a = t->get("abs"); a && a->type == JsonValue::Type::number) c.tolerance = a->number;
        run.checks.push_back(std::move(c));
    }
    return run;
}

std::vector<CheckChange> compareRuns(const Run& before, const Run& after) {
    std::map<std::string, const RunCheck*> old, now;
    for (const RunCheck& c : before.checks) old[keyOf(c)] = &c;
    for (const RunCheck& c : after.checks) now[keyOf(c)] = &c;
    std::vector<CheckChange> found;
    for (const RunCheck& c : after.checks) {
        const auto it = old.find(keyOf(c));
        if (it == old.end()) {
            found.push_back({RunChange::added, std::nullopt, c});
            continue;
        }
        const RunCheck& o = *it->second;
        if (o.success && !c.success) found.push_back({RunChange::regression, o, c});
        else if (!o.success && c.success) found.push_back({RunChange::fix, o, c});
        else if (o.outcome != c.outcome || o.maxError != c.maxError) found.push_back({RunChange::changed, o, c});
    }
    for (const RunCheck& c : before.checks)
        if (!now.count(keyOf(c))) found.push_back({RunChange::removed, c, std::nullopt});
    std::vector<CheckChange> grouped;
    for (const RunChange g : kGroups)
        for (const CheckChange& c : found)
            if (c.change == g) grouped.push_back(c);
    return grouped;
}

std::string describeChanges(const Run& before, const Run& after, const std::vector<CheckChange>& changes) {
    std::string out = fmt::format("old {} ({} checks)\nnew {} ({} checks)\n", before.file, before.checks.size(),
                                  after.file, after.checks.size());
    std::map<RunChange, int> counts;
    for (const RunChange g : kGroups) {
        bool heading = false;
        for (const CheckChange& c : changes) {
            if (c.change != g) continue;
            if (!heading) out += fmt::format("{}:\n", toString(g));
            heading = true;
            ++counts[g];
            const RunCheck& id = c.after ? *c.after : *c.before;
            out += fmt::format("  {}  {} -> {}\n", keyOf(id), c.before ? summary(*c.before) : "(absent)",
                               c.after ? summary(*c.after) : "(absent)");
        }
    }
    out += fmt::format("{} regressions, {} fixes, {} new, {} removed, {} changed\n", counts[RunChange::regression],
                       counts[RunChange::fix], counts[RunChange::added], counts[RunChange::removed],
                       counts[RunChange::changed]);
    return out;
}

std::string changesHtml(const Run& before, const Run& after, const std::vector<CheckChange>& changes) {
    std::string s =
        "<!DOCTYPE html>\n<html lang=en><head><meta charset=utf-8><title>glint compare</title>\n<style>"
        "body{font-family:sans-serif;margin:1.5em}table{border-collapse:collapse}td,th{padding:2px 8px;"
        "border-bottom:1px solid #ddd;text-align:left}.regression{color:#b00020}.fix{color:#1b7a1b}"
        "</style></head>\n<body>\n<h1>glint compare</h1>\n";
    s += fmt::format(
        "<p>old <code>{}</code> ({} checks; <code>{}</code>)<br>new <code>{}</code> ({} checks; <code>{}</code>)</p>\n",
        escapeMarkup(before.file), before.checks.size(), escapeMarkup(before.invocation), escapeMarkup(after.file), after.checks.size(),
        escapeMarkup(after.invocation));
    for (const RunChange g : kGroups) {
        std::string rows;
        int n = 0;
        for (const CheckChange& c : changes) {
            if (c.change != g) continue;
            ++n;
            const RunCheck& id = c.after ? *c.after : *c.before;
            rows += fmt::format("<tr class={}><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                                toString(g), escapeMarkup(id.scene), escapeMarkup(id.backend), escapeMarkup(id.framebuffer),
                                escapeMarkup(c.before ? summary(*c.before) : "(absent)"),
                                escapeMarkup(c.after ? summary(*c.after) : "(absent)"));
        }
        s += fmt::format("<h2 id={0} class={0}>{0}: {1}</h2>\n", toString(g), n);
        if (n)
            s += "<table><thead><tr><th>scene</th><th>backend</th><th>framebuffer</th><th>old</th><th>new</th></tr>"
                 "</thead><tbody>\n" +
                 rows + "</tbody></table>\n";
    }
    s += "</body></html>\n";
    return s;
}

void writeChangesHtml(const std::filesystem::path& dir, const Run& before, const Run& after,
                      const std::vector<CheckChange>& changes) {
    std::filesystem::create_directories(dir);
    writeFileAtomically(dir / "index.html", changesHtml(before, after, changes));
}

}  // namespace glint::suite
