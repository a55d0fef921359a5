#include "glint/suite/expectations.h"

#include "glint/reference/policy.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace glint::suite {
namespace {

std::string where(const std::string& path, const toml::source_region& r) {
    return fmt::format("{}:{}:{}", path, r.begin.line, r.begin.column);
}

std::string requireString(const toml::table& t, const char* key, const std::string& path,
                          const std::string& ctx) {
    const toml::node* n = t.get(key);
    if (!n) throw std::runtime_error(fmt::format("{}: {}.{}: expected a string, key is missing", where(path, t.source()), ctx, key));
    const auto* s = n->as_string();
    if (!s || s->get().empty())
        throw std::runtime_error(fmt::format("{}: {}.{}: expected a non-empty string", where(path, n->source()), ctx, key));
    return s->get();
}

}  // namespace

const Deviation* Expectations::find(const std::string& scenePath) const {
    const std::string p = std::filesystem::path(scenePath).lexically_normal().generic_string();
    for (const Deviation& d : deviations) {
        if (p == d.scene) return &d;
        if (p.size() > d.scene.size() && p.compare(p.size() - d.scene.size(), d.scene.size(), d.scene) == 0 &&
            p[p.size() - d.scene.size() - 1] == '/')
            return &d;
    }
    return nullptr;
}

Expectations loadExpectations(const std::string& path) {
    Expectations e;
    e.path = path;
    if (!std::filesystem::exists(path)) return e;
    toml::table root;
    try {
        root = toml::parse_file(path);
    } catch (const toml::parse_error& err) {
        throw std::runtime_error(fmt::format("{}: {}", where(path, err.source()), err.description()));
    }
    for (const auto& [key, node] : root) {
        if (key.str() != "deviation")
            throw std::runtime_error(fmt::format("{}: {}: unknown key, expected [[deviation]] tables", where(path, node.source()), key.str()));
    }
    const toml::array* list = root["deviation"].as_array();
    if (!list) return e;
    const auto names = Policy::profileNames();
    for (std::size_t i = 0; i < list->size(); ++i) {
        const toml::table* t = (*list)[i].as_table();
        const std::string ctx = fmt::format("deviation[{}]", i);
        if (!t) throw std::runtime_error(fmt::format("{}: {}: expected a table", where(path, (*list)[i].source()), ctx));
        for (const auto& [key, node] : *t) {
            const std::string k(key.str());
            if (k != "scene" && k != "policy" && k != "reason" && k != "source")
                throw std::runtime_error(fmt::format("{}: {}.{}: unknown key, expected scene, policy, reason or source", where(path, node.source()), ctx, k));
        }
        Deviation d{requireString(*t, "scene", path, ctx), requireString(*t, "policy", path, ctx),
                    requireString(*t, "reason", path, ctx), requireString(*t, "source", path, ctx)};
        if (std::find(names.begin(), names.end(), d.policy) == names.end())
            throw std::runtime_error(fmt::format("{}: {}.policy: expected one of spec, mesa-llvmpipe, mesa-softpipe, got '{}'", where(path, t->get("policy")->source()), ctx, d.policy));
        e.deviations.push_back(std::move(d));
    }
    return e;
}

std::string expectationsPath(const std::string& backend) {
    return fmt::format("{}/suite/expectations/{}.toml", GLINT_SOURCE_DIR, backend);
}

}  // namespace glint::suite
