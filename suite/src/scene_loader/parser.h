// The scene loader's parser, shared by the files that read each section of the format
// (scenes/README.md): scene.cpp the top level and [tolerance], camera.cpp [camera], lights.cpp
// [light_model] and [[light]], materials.cpp [material] and [color_material], objects.cpp
// [[object]] with its transforms and explicit geometry, surfaces.cpp an object's `surface`, textures.cpp its `texture`.
//
// One Parser walks the document table by table. Each table first has its keys checked against the
// list it admits (unknown keys fail with a "did you mean" for near misses), then each key is
// converted by a typed reader that knows its key path and source position. The SceneDesc is a
// local until the last check has passed, so a failure leaves nothing behind.
//
// All of a file's errors are reported, not only the first (a compiler's habit: fix them in one
// pass). The readers stay simple: each throws its SceneError at the first thing wrong (fail,
// expected), and the section parsers wrap each independent reading — one key's value, one array
// element, one [[light]] key — in collect(), which records the error and lets the parser go on to
// the next reading. Where one reading is meaningless without another (a vertex count needs every
// vertex, a surface's keys need its kind, a look-at check needs eye, center and up), the dependent
// one runs only when the readings it needs succeeded: the loader stops collecting there, so that
// no error is a consequence of another. Three places stop everything after them: a TOML syntax
// error (toml++ stops at the first; no document exists), and, in parseScene, the scene budget and
// the effects check, which need the whole scene and run only on a file without errors.
//
// Internal to glint_suite: scene_loader.h is the interface.
#pragma once

#include "glint/suite/format.h"
#include "glint/suite/scene_loader.h"

#include <fmt/format.h>

#ifndef TOML_EXCEPTIONS
#define TOML_EXCEPTIONS 1  // parse errors arrive as toml::parse_error
#endif
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace glint::suite::loader {

using Keys = std::span<const std::string_view>;

// Optimal string alignment distance (Levenshtein plus adjacent transposition), so that both
// `difuse` and `diffsue` are one edit from `diffuse`.
[[nodiscard]] std::size_t editDistance(std::string_view a, std::string_view b);
// The closest candidate within two edits, or "" when none is that close.
[[nodiscard]] std::string_view nearest(std::string_view word, Keys candidates);
[[nodiscard]] std::string quotedList(Keys items, std::string_view quote);
[[nodiscard]] std::string number(double v);
// What a node is, for the "got ..." half of a message.
[[nodiscard]] std::string describe(const toml::node& n);

template <class E>
struct Option {
    std::string_view name;
    E value;
};

// A TOML table with the dotted path that leads to it ("" for the document root).
struct Table {
    const toml::table& t;
    std::string path;

    [[nodiscard]] const toml::node* operator[](std::string_view key) const { return t.get(key); }
    [[nodiscard]] std::string at(std::string_view key) const {
        return path.empty() ? std::string(key) : fmt::format("{}.{}", path, key);
    }
};

inline std::string indexed(const std::string& key, std::size_t i) { return fmt::format("{}[{}]", key, i); }

inline bool before(const toml::source_position& a, const toml::source_position& b) {
    return a.line != b.line ? a.line < b.line : a.column < b.column;
}

class Parser {
public:
    explicit Parser(std::string file) : file_(std::move(file)) {}

    SceneDesc scene(const toml::table& root);

private:
public:
    // The errors collect() recorded, in the order found (parseScene sorts them into file order).
    [[nodiscard]] std::vector<SceneError> takeErrors() { return std::move(errors_); }
    // Every error found; more than errors_ holds when over kMaxStoredErrors.
    [[nodiscard]] std::size_t errorCount() const { return errorCount_; }

private:
    // --- failure -------------------------------------------------------------------------------
    // Runs `read`, one independent reading; a SceneError it throws is recorded and collect returns
    // false, so that the caller goes on with the next reading (and skips those that need this one).
    template <class F>
    bool collect(F&& read) const {
        try {
            read();
            return true;
        } catch (SceneError& e) {
            record(std::move(e));
            return false;
        }
    }
    // A scene file of 1 MiB could hold some 100 000 errors: the first kMaxStoredErrors found are
    // kept (at most kMaxListedErrors of them are printed), the rest only counted.
    static constexpr std::size_t kMaxStoredErrors = 1000;
    void record(SceneError e) const {
        if (++errorCount_ <= kMaxStoredErrors) errors_.push_back(std::move(e));
    }
    void record(const toml::source_region& where, const std::string& key, const std::string& message) const {
        record(SceneError(file_, int(where.begin.line), int(where.begin.column), key, message));
    }
    [[noreturn]] void fail(const toml::source_region& where, const std::string& key,
                           const std::string& message) const {
        throw SceneError(file_, int(where.begin.line), int(where.begin.column), key, message);
    }
    [[noreturn]] void fail(const toml::node& n, const std::string& key, const std::string& message) const {
        fail(n.source(), key, message);
    }
    [[noreturn]] void expected(const toml::node& n, const std::string& key, std::string_view what) const {
        fail(n, key, fmt::format("expected {}, got {}", what, describe(n)));
    }

    // Unknown keys are errors (pbrt's rule: an unused parameter is a mistake). Each unknown key is
    // recorded (they are independent of each other and of the known keys, which are still read),
    // with the nearest admitted key when it is a near miss. Returns whether every key is admitted:
    // code that reasons about which keys a table has (a transform entry's one key) must stop when
    // not — checkKeys no longer throws (found by both fuzz targets: `{ rotatg = [...] }` was taken
    // for a `scale` entry and dereferenced as one).
    bool checkKeys(const Table& table, std::initializer_list<std::string_view> list, std::string_view what) const {
        const Keys allowed(list.begin(), list.size());
        bool admitted = true;
        for (auto&& [k, v] : table.t) {
            (void)v;
            if (std::find(allowed.begin(), allowed.end(), k.str()) != allowed.end()) continue;
            const std::string_view guess = nearest(k.str(), allowed);
            const std::string hint = guess.empty() ? fmt::format(" (admitted: {})", quotedList(allowed, "`"))
                                                   : fmt::format("; did you mean `{}`?", guess);
            // The key is untrusted text: cut and with control characters escaped, as values are.
            const std::string shown = escapeForTerminal(k.str(), 40);
            record(k.source(), table.at(shown), fmt::format("expected a key of {}, got unknown key `{}`{}", what, shown, hint));
            admitted = false;
        }
        return admitted;
    }

    // --- scalars -------------------------------------------------------------------------------
    double real(const toml::node& n, const std::string& key) const {
        if (const auto* i = n.as_integer()) return double(i->get());
        if (const auto* f = n.as_floating_point()) {
            if (!std::isfinite(f->get())) expected(n, key, "a finite number");
            return f->get();
        }
        expected(n, key, "a number");
    }
    double realIn(const toml::node& n, const std::string& key, double lo, double hi) const {
        const double v = real(n, key);
        if (!(v >= lo && v <= hi)) fail(n, key, fmt::format("expected a number in [{}, {}], got {}", lo, hi, number(v)));
        return v;
    }
    double positive(const toml::node& n, const std::string& key) const {
        const double v = real(n, key);
        if (!(v > 0)) fail(n, key, fmt::format("expected a number > 0, got {}", number(v)));
        return v;
    }
    std::int64_t integer(const toml::node& n, const std::string& key) const {
        if (const auto* i = n.as_integer()) return i->get();
        expected(n, key, "an integer");
    }
    int integerIn(const toml::node& n, const std::string& key, int lo, int hi) const {
        const std::int64_t v = integer(n, key);
        if (v < lo || v > hi) fail(n, key, fmt::format("expected an integer in [{}, {}], got {}", lo, hi, v));
        return int(v);
    }
    bool boolean(const toml::node& n, const std::string& key) const {
        if (const auto* b = n.as_boolean()) return b->get();
        expected(n, key, "a boolean (true or false)");
    }
    std::string string(const toml::node& n, const std::string& key) const {
        if (const auto* s = n.as_string()) return s->get();
        expected(n, key, "a string");
    }
    std::string nonEmptyString(const toml::node& n, const std::string& key) const {
        std::string s = string(n, key);
        if (s.find_first_not_of(" \t\r\n") == std::string::npos) expected(n, key, "a non-empty string");
        return s;
    }
    template <class E>
    E choice(const toml::node& n, const std::string& key, std::initializer_list<Option<E>> options) const {
        std::vector<std::string_view> names;
        for (const auto& o : options) names.push_back(o.name);
        const auto* s = n.as_string();
        if (!s) expected(n, key, "a string");
        for (const auto& o : options)
            if (o.name == s->get()) return o.value;
        std::string list;
        for (std::string_view name : names) list += (list.empty() ? "\"" : ", \"") + std::string(name) + "\"";
        std::string_view guess;
        std::size_t best = 3;
        for (std::string_view name : names)
            if (const std::size_t d = editDistance(s->get(), name); d < best) best = d, guess = name;
        fail(n, key, fmt::format("expected one of {}, got {}{}", list, describe(n),
                                 guess.empty() ? "" : fmt::format("; did you mean \"{}\"?", guess)));
    }

    // --- arrays --------------------------------------------------------------------------------
    const toml::array& array(const toml::node& n, const std::string& key, std::string_view what) const {
        if (const auto* a = n.as_array()) return *a;
        expected(n, key, what);
    }
    // `lo`..`hi` finite numbers; `shape` names them for the message, e.g. "[x, y, z]".
    std::vector<double> reals(const toml::node& n, const std::string& key, std::size_t lo, std::size_t hi,
                              std::string_view shape) const {
        const std::string what = lo == hi ? fmt::format("an array of {} numbers {}", lo, shape)
                                          : fmt::format("an array of {} {} {} numbers {}", lo, hi == lo + 1 ? "or" : "to", hi, shape);
        const toml::array& a = array(n, key, what);
        if (a.size() < lo || a.size() > hi) expected(n, key, what);
        std::vector<double> out;
        for (std::size_t i = 0; i < a.size(); ++i) out.push_back(real(a[i], indexed(key, i)));
        return out;
    }
    glm::dvec3 vec3(const toml::node& n, const std::string& key) const {
        const auto v = reals(n, key, 3, 3, "[x, y, z]");
        return {v[0], v[1], v[2]};
    }
    glm::dvec3 nonZeroVec3(const toml::node& n, const std::string& key) const {
        const glm::dvec3 v = vec3(n, key);
        if (v == glm::dvec3(0.0)) fail(n, key, "expected a non-zero vector, got [0, 0, 0]");
        return v;
    }
    // Colours take 3 or 4 components; 3 means alpha 1, which is what glColor3f does.
    Color color(const toml::node& n, const std::string& key) const {
        const auto v = reals(n, key, 3, 4, "[r, g, b] or [r, g, b, a]");
        return {v[0], v[1], v[2], v.size() == 4 ? v[3] : 1.0};
    }
    // glClearColor clamps to [0, 1] (GL 2.1 §4.2.3): an out-of-range background would silently
    // become another colour, so it is refused.
    Color unitColor(const toml::node& n, const std::string& key) const {
        const Color c = color(n, key);
        const toml::array& a = *n.as_array();
        for (std::size_t i = 0; i < a.size(); ++i)
            if (!(c[int(i)] >= 0.0 && c[int(i)] <= 1.0))
                fail(a[i], indexed(key, i), fmt::format("expected a colour component in [0, 1], got {}", number(c[int(i)])));
        return c;
    }
    const toml::table& table(const toml::node& n, const std::string& key, std::string_view what) const {
        if (const auto* t = n.as_table()) return *t;
        expected(n, key, what);
    }
    // `[[name]]`: an array whose elements are all tables.
    const toml::array& arrayOfTables(const toml::node& n, const std::string& key) const {
        const std::string what = fmt::format("an array of tables ([[{}]])", key);
        const toml::array& a = array(n, key, what);
        for (std::size_t i = 0; i < a.size(); ++i)
            if (!a[i].is_table()) expected(a[i], indexed(key, i), "a table");
        return a;
    }
    // The checked state types (state.h) throw RangeError on their own; the loader tests each range
    // first for a message with the GL name, and this turns any check it missed into a positioned
    // error rather than an escaped exception.
    template <class F>
    auto checked(const toml::node& n, const std::string& key, F&& make) const {
        try {
            return make();
        } catch (const RangeError& e) {
            fail(n, key, e.what());
        }
    }

    // GL_SHININESS and GL_SPOT_EXPONENT: [0, 128] (GL 2.1 §2.14.2). Checked here for the message
    // with the GL name; the Exponent constructor checks the same range again.
    Exponent exponent(const toml::node& n, const std::string& key, std::string_view glName) const {
        const double v = real(n, key);
        if (!(v >= 0 && v <= 128)) fail(n, key, fmt::format("expected {} in [0, 128], got {}", glName, number(v)));
        return checked(n, key, [&] { return Exponent(v); });
    }

    // --- tables --------------------------------------------------------------------------------
    void camera(const Table& t, Camera& cam) const;
    void lightModel(const Table& t, LightModel& lm) const;
    // `objectCount`: the scene's [[object]]s, which a light with space = "object" indexes.
    LightDesc light(const Table& t, int index, std::size_t objectCount) const;
    void material(const Table& t, Material& front, Material& back) const;
    // Reads each material key of `t` once into `m` and, when given, into `also` as well.
    void materialKeys(const Table& t, Material& m, Material* also = nullptr) const;
    void colorMaterial(const Table& t, ColorMaterial& cm) const;
    ObjectDesc object(const Table& t, const SceneDesc& scene) const;
    // [[object]]'s `material_changes`: glMaterial calls between its vertices.
    std::vector<MaterialChange> materialChanges(const toml::node& n, const std::string& key, std::size_t vertexCount) const;
    // `keysKnown`: the [[object]] table has no unknown key. When it has one, a key the object
    // lacks may be that one misspelt, so "expected X, got none" is not said (here and wherever a
    // table's checkKeys failed): the unknown key's error is the one to fix.
    // Returns whether the vertex count is known (every vertex read).
    bool explicitGeometry(const Table& t, ObjectDesc& obj, bool lighting, bool keysKnown) const;
    SurfaceDesc surface(const Table& t, ObjectDesc& obj, bool keysKnown) const;
    std::vector<TransformOp> transform(const toml::node& n, const std::string& key) const;
    // textures.cpp: [[object]]'s `texture` and `texcoords`, after its geometry has been read.
    void objectTexture(const Table& t, ObjectDesc& obj, const SceneDesc& scene) const;
    std::array<std::uint8_t, 4> texel(const toml::node& n, const std::string& key) const;
    Tolerance tolerance(const Table& t) const;

    std::string file_;
    mutable std::vector<SceneError> errors_;
    mutable std::size_t errorCount_ = 0;
    // Top-level keys that [[object]]s depend on and that failed to read: an object's checks that
    // need them (normals may be omitted only when unlit; material_changes not with phong) are
    // skipped rather than judged against a default the file did not mean.
    bool lightingUnknown_ = false, shadeModelUnknown_ = false;
    // `object` is present but not an array of tables: a light's `object` index has no count to be
    // checked against.
    bool objectCountUnknown_ = false;
};

// budget.cpp: throws SceneError at the object that takes `scene` past `budget`.
void checkBudget(const toml::table& root, const SceneDesc& scene, const std::string& file, const SceneBudget& budget);

}  // namespace glint::suite::loader
