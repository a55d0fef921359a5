#include "glint/suite/expectations.h"

#include "glint/reference/policy.h"
#include "glint/suite/backend.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <initializer_list>
#include <string_view>

namespace glint::suite {
namespace fs = std::filesystem;
namespace {

constexpr std::array kKinds{ExpectationKind::skip, ExpectationKind::deviation, ExpectationKind::fail,
                            ExpectationKind::flake};

// The kind a top-level table name stands for, if any.
std::optional<ExpectationKind> kindNamed(std::string_view name) {
    for (const ExpectationKind k : kKinds)
        if (name == toString(k)) return k;
    return std::nullopt;
}

std::string where(const std::string& path, const toml::source_region& r) {
    return fmt::format("{}:{}:{}", path, r.begin.line, r.begin.column);
}

[[noreturn]] void fail(const std::string& path, const toml::source_region& r, const std::string& message) {
    throw ExpectationsError(fmt::format("{}: {}", where(path, r), message));
}

std::string requireString(const toml::table& t, const char* key, const std::string& path, const std::string& ctx) {
    const toml::node* n = t.get(key);
    if (!n) fail(path, t.source(), fmt::format("{}.{}: expected a string, key is missing", ctx, key));
    const auto* s = n->as_string();
    if (!s || s->get().empty()) fail(path, n->source(), fmt::format("{}.{}: expected a non-empty string", ctx, key));
    return s->get();
}

// An optional string key that must be one of `names`.
std::optional<std::string> optionalChoice(const toml::table& t, const char* key, const std::vector<std::string>& names,
                                          const std::string& path, const std::string& ctx) {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    const auto* s = n->as_string();
    if (!s || std::find(names.begin(), names.end(), s->get()) == names.end())
        fail(path, n->source(), fmt::format("{}.{}: expected one of {}", ctx, key, fmt::join(names, ", ")));
    return s->get();
}

// `p` is `scene` or ends with "/" + scene.
bool pathNames(const std::string& scenePath, const std::string& scene) {
    const std::string p = fs::path(scenePath).lexically_normal().generic_string();
    if (p == scene) return true;
    return p.size() > scene.size() && p.compare(p.size() - scene.size(), scene.size(), scene) == 0 &&
           p[p.size() - scene.size() - 1] == '/';
}

}  // namespace

const char* toString(ExpectationKind kind) {
    switch (kind) {
        case ExpectationKind::deviation: return "deviation";
        case ExpectationKind::fail: return "fail";
        case ExpectationKind::flake: return "flake";
        case ExpectationKind::skip: return "skip";
    }
    return "?";
}

bool Expectation::covers(const SceneDesc& s, const std::string& backendName) const {
    if (!pathNames(s.path, scene)) return false;
    if (framebuffer && *framebuffer != s.framebuffer) return false;
    if (!backend.empty() && backend != backendName) return false;
    if (drawPath && *drawPath != s.drawPath) return false;
    if (draw && std::none_of(s.objects.begin(), s.objects.end(), [&](const ObjectDesc& o) { return o.draw == *draw; }))
        return false;
    return true;
}

const Expectation* Expectations::find(const SceneDesc& scene, const std::string& backend) const {
    for (const ExpectationKind kind : kKinds)
        for (const Expectation& e : entries)
            if (e.kind == kind && e.covers(scene, backend)) return &e;
    return nullptr;
}

void Expectations::add(const Expectations& more) {
    files.insert(files.end(), more.files.begin(), more.files.end());
    entries.insert(entries.end(), more.entries.begin(), more.entries.end());
}

fs::path defaultScenesDir() { return fs::path(GLINT_SOURCE_DIR) / "scenes"; }

Expectations loadExpectations(const std::string& path, const fs::path& scenesDir) {
    Expectations e;
    if (!fs::exists(path)) return e;
    e.files.push_back(path);
    toml::table root;
    try {
        root = toml::parse_file(path);
    } catch (const toml::parse_error& err) {
        throw ExpectationsError(fmt::format("{}: {}", where(path, err.source()), err.description()));
    }
    for (const auto& [key, node] : root) {
        if (!kindNamed(key.str()))
            fail(path, key.source(),
                 fmt::format("{}: unknown key, expected [[deviation]], [[fail]], [[flake]] or [[skip]] tables",
                             key.str()));
        if (!node.is_array_of_tables())
            fail(path, node.source(), fmt::format("{}: expected an array of tables ([[{}]])", key.str(), key.str()));
    }
    const auto policies = Policy::profileNames();
    const std::vector<std::string> framebuffers{"float", "rgba8"}, draws{"triangles", "points"},
        drawPaths{"immediate", "arrays", "elements", "vbo"};
    const std::vector<std::string> backends = backendNames();
    for (const auto& [key, node] : root) {
        const ExpectationKind kind = *kindNamed(key.str());
        const bool deviation = kind == ExpectationKind::deviation;
        const toml::array& list = *node.as_array();
        for (std::size_t i = 0; i < list.size(); ++i) {
            const toml::table& t = *list[i].as_table();
            const std::string ctx = fmt::format("{}[{}]", key.str(), i);
            for (const auto& [k, v] : t) {
                const std::string_view name = k.str();
                const bool common =
                    name == "scene" || name == "reason" || name == "framebuffer" || name == "draw" || name == "backend" ||
                                    name == "draw_path";
                if (common || (deviation && (name == "policy" || name == "source"))) continue;
                fail(path, k.source(),
                     fmt::format("{}.{}: unknown key, expected scene, reason{}, framebuffer, draw, draw_path or backend", ctx,
                                 name, deviation ? ", policy, source" : ""));
            }
            Expectation x;
            x.kind = kind;
            x.scene = requireString(t, "scene", path, ctx);
            x.reason = requireString(t, "reason", path, ctx);
            if (deviation) {
                x.policy = requireString(t, "policy", path, ctx);
                x.source = requireString(t, "source", path, ctx);
                if (std::find(policies.begin(), policies.end(), x.policy) == policies.end())
                    fail(path, t.get("policy")->source(),
                         fmt::format("{}.policy: expected one of {}, got '{}'", ctx, fmt::join(policies, ", "),
                                     x.policy));
            }
            if (const auto f = optionalChoice(t, "framebuffer", framebuffers, path, ctx))
                x.framebuffer = *f == "rgba8" ? FramebufferFormat::rgba8 : FramebufferFormat::float32;
            if (const auto d = optionalChoice(t, "draw", draws, path, ctx))
                x.draw = *d == "points" ? DrawMode::points : DrawMode::triangles;
            if (const auto b = optionalChoice(t, "backend", backends, path, ctx)) x.backend = *b;
            if (const auto d = optionalChoice(t, "draw_path", drawPaths, path, ctx))
                x.drawPath = DrawPath(std::find(drawPaths.begin(), drawPaths.end(), *d) - drawPaths.begin());
            // An entry for a scene that does not exist would never apply: a typo, or a scene renamed.
            std::error_code ec;
            if (!fs::is_regular_file(scenesDir / x.scene, ec))
                fail(path, t.get("scene")->source(),
                     fmt::format("{}.scene: expected a scene file below {}, got \"{}\", which is not one", ctx,
                                 scenesDir.string(), x.scene));
            x.where = fmt::format("{}:{}", path, t.source().begin.line);
            e.entries.push_back(std::move(x));
        }
    }
    return e;
}

std::string expectationsPath(const std::string& backend) {
    return fmt::format("{}/suite/expectations/{}.toml", GLINT_SOURCE_DIR, backend);
}

}  // namespace glint::suite
