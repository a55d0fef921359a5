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

constexpr std::array<const char*, 4> kDrawPaths{"immediate", "arrays", "elements", "vbo"};

// The optional `framebuffer`, `draw`, `draw_path` and `backend` of an entry or a removal.
void readScope(const toml::table& t, const std::string& path, const std::string& ctx, Expectation& x) {
    static const std::vector<std::string> framebuffers{"float", "rgba8"}, draws{"triangles", "points"},
        drawPaths(kDrawPaths.begin(), kDrawPaths.end());
    const std::vector<std::string> backends = backendNames();
    if (const auto f = optionalChoice(t, "framebuffer", framebuffers, path, ctx))
        x.framebuffer = *f == "rgba8" ? FramebufferFormat::rgba8 : FramebufferFormat::float32;
    if (const auto d = optionalChoice(t, "draw", draws, path, ctx))
        x.draw = *d == "points" ? DrawMode::points : DrawMode::triangles;
    if (const auto b = optionalChoice(t, "backend", backends, path, ctx)) x.backend = *b;
    if (const auto d = optionalChoice(t, "draw_path", drawPaths, path, ctx))
        x.drawPath = DrawPath(std::find(drawPaths.begin(), drawPaths.end(), *d) - drawPaths.begin());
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

namespace {

// An entry and where its table begins.
struct Located {
    Expectation x;
    toml::source_region region;
    std::string ctx;  // "fail[0]"
};

// The entries of a full file's (or a delta's own) [[deviation]], [[fail]], [[flake]] and [[skip]]
// tables, in file order within each kind.
std::vector<Located> readEntries(const toml::table& root, const std::string& path, const fs::path& scenesDir) {
    std::vector<Located> entries;
    const auto policies = Policy::profileNames();
    const std::vector<std::string> backends = backendNames();
    for (const auto& [key, node] : root) {
        const std::optional<ExpectationKind> named = kindNamed(key.str());
        if (!named) continue;
        const ExpectationKind kind = *named;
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
            readScope(t, path, ctx, x);
            // An entry for a scene that does not exist would never apply: a typo, or a scene renamed.
            std::error_code ec;
            if (!fs::is_regular_file(scenesDir / x.scene, ec))
                fail(path, t.get("scene")->source(),
                     fmt::format("{}.scene: expected a scene file below {}, got \"{}\", which is not one", ctx,
                                 scenesDir.string(), x.scene));
            x.where = fmt::format("{}:{}", path, t.source().begin.line);
            entries.push_back({std::move(x), t.source(), ctx});
        }
    }
    return entries;
}

toml::table parseFile(const std::string& path) {
    try {
        return toml::parse_file(path);
    } catch (const toml::parse_error& err) {
        throw ExpectationsError(fmt::format("{}: {}", where(path, err.source()), err.description()));
    }
}

// A delta's top-level keys: `base`, [[removed]] and the four kinds; a full file's: the four kinds.
void checkTopLevel(const toml::table& root, const std::string& path, bool delta) {
    for (const auto& [key, node] : root) {
        if (key.str() == "base" && delta) continue;
        if (key.str() == "removed" && delta) {
            if (!node.is_array_of_tables())
                fail(path, node.source(), "removed: expected an array of tables ([[removed]])");
            continue;
        }
        if (!kindNamed(key.str()))
            fail(path, key.source(),
                 fmt::format("{}: unknown key, expected [[deviation]], [[fail]], [[flake]] or [[skip]] tables{}",
                             key.str(),
                             delta ? ", [[removed]] tables or base"
                                   : key.str() == "removed" ? " ([[removed]] only in a delta, a file with base = \"FILE\")"
                                                            : ""));
        if (!node.is_array_of_tables())
            fail(path, node.source(), fmt::format("{}: expected an array of tables ([[{}]])", key.str(), key.str()));
    }
}

// One [[removed]] table: the kind and scope of the base's entry it names, and why.
struct Removal {
    Expectation named;  // kind, scene and scope; reason and source are the removal's own
    std::string ctx;
    toml::source_region region;
};

Removal readRemoval(const toml::table& t, std::size_t i, const std::string& path) {
    Removal r;
    r.ctx = fmt::format("removed[{}]", i);
    r.region = t.source();
    for (const auto& [k, v] : t) {
        const std::string_view name = k.str();
        if (name == "kind" || name == "scene" || name == "reason" || name == "source" || name == "framebuffer" ||
            name == "draw" || name == "draw_path" || name == "backend")
            continue;
        fail(path, k.source(),
             fmt::format("{}.{}: unknown key, expected kind, scene, reason, source, framebuffer, draw, draw_path or "
                         "backend",
                         r.ctx, name));
    }
    const std::vector<std::string> kinds{"deviation", "fail", "flake", "skip"};
    if (!t.get("kind")) fail(path, t.source(), fmt::format("{}.kind: expected one of {}, key is missing", r.ctx, fmt::join(kinds, ", ")));
    r.named.kind = *kindNamed(*optionalChoice(t, "kind", kinds, path, r.ctx));
    r.named.scene = requireString(t, "scene", path, r.ctx);
    r.named.reason = requireString(t, "reason", path, r.ctx);
    r.named.source = requireString(t, "source", path, r.ctx);
    readScope(t, path, r.ctx, r.named);
    return r;
}

}  // namespace

std::string describe(const Expectation& e) {
    std::string s = fmt::format("[[{}]] scene = \"{}\"", toString(e.kind), e.scene);
    if (e.framebuffer) s += fmt::format(", framebuffer = \"{}\"", *e.framebuffer == FramebufferFormat::rgba8 ? "rgba8" : "float");
    if (e.draw) s += fmt::format(", draw = \"{}\"", *e.draw == DrawMode::points ? "points" : "triangles");
    if (e.drawPath) s += fmt::format(", draw_path = \"{}\"", kDrawPaths[static_cast<std::size_t>(*e.drawPath)]);
    if (!e.backend.empty()) s += fmt::format(", backend = \"{}\"", e.backend);
    return s;
}

bool sameScope(const Expectation& a, const Expectation& b) {
    return a.scene == b.scene && a.framebuffer == b.framebuffer && a.draw == b.draw && a.drawPath == b.drawPath &&
           a.backend == b.backend;
}

Expectations loadExpectations(const std::string& path, const fs::path& scenesDir) {
    Expectations e;
    if (!fs::exists(path)) return e;
    const toml::table root = parseFile(path);
    const toml::node* baseNode = root.get("base");
    checkTopLevel(root, path, baseNode != nullptr);
    if (!baseNode) {
        e.files.push_back(path);
        for (Located& l : readEntries(root, path, scenesDir)) e.entries.push_back(std::move(l.x));
        return e;
    }

    // A delta: the base's entries less the removed, after the delta's own.
    const auto* baseName = baseNode->as_string();
    if (!baseName || baseName->get().empty())
        fail(path, baseNode->source(), "base: expected the path of an expectations file, relative to this file's directory");
    const std::string basePath = (fs::path(path).parent_path() / baseName->get()).lexically_normal().string();
    std::error_code ec;
    if (!fs::is_regular_file(basePath, ec))
        fail(path, baseNode->source(),
             fmt::format("base: expected an expectations file, relative to this file's directory, got \"{}\" ({}), "
                         "which is not one",
                         baseName->get(), basePath));
    const toml::table baseRoot = parseFile(basePath);
    if (baseRoot.get("base"))
        fail(path, baseNode->source(),
             fmt::format("base: expected a full expectations file, got \"{}\", itself a delta (it names a base)",
                         baseName->get()));
    checkTopLevel(baseRoot, basePath, false);
    std::vector<Located> base = readEntries(baseRoot, basePath, scenesDir);
    std::vector<bool> removedBy(base.size(), false);
    std::vector<std::string> removedWhere(base.size());

    if (const toml::array* list = root.get_as<toml::array>("removed")) {
        for (std::size_t i = 0; i < list->size(); ++i) {
            const Removal r = readRemoval(*(*list)[i].as_table(), i, path);
            std::vector<std::size_t> matches;
            for (std::size_t j = 0; j < base.size(); ++j)
                if (base[j].x.kind == r.named.kind && sameScope(base[j].x, r.named)) matches.push_back(j);
            if (matches.empty()) {
                std::vector<std::string> ofScene;
                for (const Located& b : base)
                    if (b.x.scene == r.named.scene)
                        ofScene.push_back(fmt::format("line {}: {}", b.region.begin.line, describe(b.x)));
                fail(path, r.region,
                     fmt::format("{}: expected an entry of the base {}, got {}, which it does not have ({})", r.ctx,
                                 basePath, describe(r.named),
                                 ofScene.empty() ? std::string("it has no entry for that scene")
                                                 : fmt::format("its entries for that scene: {}", fmt::join(ofScene, "; "))));
            }
            // The base has one entry per kind and scope at most (a second would never apply).
            const std::size_t j = matches.front();
            if (removedBy[j])
                fail(path, r.region,
                     fmt::format("{}: expected an entry of the base not removed yet, got {} (line {} of the base), "
                                 "removed already by {}",
                                 r.ctx, describe(r.named), base[j].region.begin.line, removedWhere[j]));
            removedBy[j] = true;
            removedWhere[j] = fmt::format("{} at {}:{}", r.ctx, path, r.region.begin.line);
        }
    }

    std::vector<Located> added = readEntries(root, path, scenesDir);
    for (const Located& a : added)
        for (std::size_t j = 0; j < base.size(); ++j)
            if (!removedBy[j] && sameScope(a.x, base[j].x))
                fail(path, a.region,
                     fmt::format("{}: expected a scope that no entry of the base has, got {}, the scope of {} "
                                 "({}); to change that entry, name it in a [[removed]] table too",
                                 a.ctx, describe(a.x), base[j].x.where, describe(base[j].x)));
    e.files = {path, basePath};
    for (Located& a : added) e.entries.push_back(std::move(a.x));
    for (std::size_t j = 0; j < base.size(); ++j)
        if (!removedBy[j]) e.entries.push_back(std::move(base[j].x));
    e.base = basePath;
    return e;
}

std::string expectationsPath(const std::string& backend) {
    return fmt::format("{}/suite/expectations/{}.toml", GLINT_SOURCE_DIR, backend);
}

}  // namespace glint::suite
