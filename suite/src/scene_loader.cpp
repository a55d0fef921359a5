// Scene loader: TOML (toml++) → SceneDesc. See scene_loader.h for the contract and
// scenes/README.md for every key.
//
// Structure: one Parser walks the document table by table. Each table first has its keys checked
// against the list it admits (unknown keys fail with a "did you mean" for near misses), then each
// key is converted by a typed reader that knows its key path and source position. The SceneDesc is
// a local until the last check has passed, so a failure leaves nothing behind.
#include "glint/suite/scene_loader.h"

#include <fmt/format.h>

#ifndef TOML_EXCEPTIONS
#define TOML_EXCEPTIONS 1  // parse errors arrive as toml::parse_error
#endif
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <span>
#include <system_error>
#include <utility>
#include <vector>

namespace glint::suite {

namespace {

std::string formatError(const std::string& file, int line, int column, const std::string& key,
                        const std::string& message) {
    if (line <= 0) return fmt::format("{}: {}", file, message);
    if (key.empty()) return fmt::format("{}:{}:{}: {}", file, line, column, message);
    return fmt::format("{}:{}:{}: {}: {}", file, line, column, key, message);
}

}  // namespace

SceneError::SceneError(std::string file, int line, int column, std::string key, const std::string& message)
    : std::runtime_error(formatError(file, line, column, key, message)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      key_(std::move(key)),
      message_(message) {}

SceneError::SceneError(std::string file, const std::string& message)
    : std::runtime_error(formatError(file, 0, 0, "", message)), file_(std::move(file)), message_(message) {}

namespace {

using Keys = std::span<const std::string_view>;

// Optimal string alignment distance (Levenshtein plus adjacent transposition), so that both
// `difuse` and `diffsue` are one edit from `diffuse`.
std::size_t editDistance(std::string_view a, std::string_view b) {
    const std::size_t n = a.size(), m = b.size();
    std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
    for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= n; ++i)
        for (std::size_t j = 1; j <= m; ++j) {
            const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[n][m];
}

// The closest candidate within two edits, or "" when none is that close.
std::string_view nearest(std::string_view word, Keys candidates) {
    std::string_view best;
    std::size_t bestDistance = 3;
    for (std::string_view c : candidates) {
        const std::size_t dist = editDistance(word, c);
        if (dist < bestDistance) {
            best = c;
            bestDistance = dist;
        }
    }
    return best;
}

std::string quotedList(Keys items, std::string_view quote) {
    std::string out;
    for (std::string_view s : items) {
        if (!out.empty()) out += ", ";
        out += fmt::format("{}{}{}", quote, s, quote);
    }
    return out;
}

std::string number(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return fmt::format("{}", v);
}

// What a node is, for the "got ..." half of a message.
std::string describe(const toml::node& n) {
    switch (n.type()) {
        case toml::node_type::string: {
            std::string s(n.as_string()->get());
            if (s.size() > 40) s = s.substr(0, 40) + "...";
            return fmt::format("string \"{}\"", s);
        }
        case toml::node_type::integer: return fmt::format("integer {}", n.as_integer()->get());
        case toml::node_type::floating_point: return "float " + number(n.as_floating_point()->get());
        case toml::node_type::boolean: return n.as_boolean()->get() ? "boolean true" : "boolean false";
        case toml::node_type::array: {
            const std::size_t count = n.as_array()->size();
            return fmt::format("an array of {} element{}", count, count == 1 ? "" : "s");
        }
        case toml::node_type::table: return "a table";
        case toml::node_type::date: return "a date";
        case toml::node_type::time: return "a time";
        case toml::node_type::date_time: return "a date-time";
        case toml::node_type::none: break;
    }
    return "nothing";
}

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

std::string indexed(const std::string& key, std::size_t i) { return fmt::format("{}[{}]", key, i); }

bool before(const toml::source_position& a, const toml::source_position& b) {
    return a.line != b.line ? a.line < b.line : a.column < b.column;
}

class Parser {
public:
    explicit Parser(std::string file) : file_(std::move(file)) {}

    SceneDesc scene(const toml::table& root);

private:
    // --- failure -------------------------------------------------------------------------------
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

    // Unknown keys are errors (pbrt's rule: an unused parameter is a mistake). The first unknown
    // key in file order is reported, with the nearest admitted key when it is a near miss.
    void checkKeys(const Table& table, std::initializer_list<std::string_view> list, std::string_view what) const {
        const Keys allowed(list.begin(), list.size());
        const toml::key* first = nullptr;
        for (auto&& [k, v] : table.t) {
            (void)v;
            if (std::find(allowed.begin(), allowed.end(), k.str()) != allowed.end()) continue;
            if (!first || before(k.source().begin, first->source().begin)) first = &k;
        }
        if (!first) return;
        const std::string_view guess = nearest(first->str(), allowed);
        const std::string hint = guess.empty() ? fmt::format(" (admitted: {})", quotedList(allowed, "`"))
                                               : fmt::format("; did you mean `{}`?", guess);
        fail(first->source(), table.at(first->str()),
             fmt::format("expected a key of {}, got unknown key `{}`{}", what, first->str(), hint));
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
    LightDesc light(const Table& t, int index) const;
    void material(const Table& t, Material& front, Material& back) const;
    void materialKeys(const Table& t, Material& m) const;
    void colorMaterial(const Table& t, ColorMaterial& cm) const;
    ObjectDesc object(const Table& t, const SceneDesc& scene) const;
    void explicitGeometry(const Table& t, ObjectDesc& obj, bool lighting) const;
    SurfaceDesc surface(const Table& t, ObjectDesc& obj) const;
    std::vector<TransformOp> transform(const toml::node& n, const std::string& key) const;
    Tolerance tolerance(const Table& t) const;

    std::string file_;
};

SceneDesc Parser::scene(const toml::table& root) {
    const Table top{root, ""};
    checkKeys(top,
              {"description", "size", "framebuffer", "background", "shade_model", "lighting", "normalize",
               "rescale_normal", "depth_test", "front_face", "cull_face", "provoking_vertex", "effects", "camera",
               "light_model", "light", "material", "color_material", "object", "tolerance"},
              "the scene's top level");

    SceneDesc s;
    s.path = file_;
    if (const auto* n = top["description"]) s.description = string(*n, "description");
    if (const auto* n = top["size"]) {
        const toml::array& a = array(*n, "size", "an array of 2 integers [width, height]");
        if (a.size() != 2) expected(*n, "size", "an array of 2 integers [width, height]");
        // The side limit is the loader's, not GL's: say so, so that 100000 is not read as a GL bound.
        const auto side = [&](const toml::node& v, const std::string& key) {
            const std::int64_t i = integer(v, key);
            if (i < 1 || i > kMaxFramebufferSide)
                fail(v, key, fmt::format("expected a side of 1 to {} pixels (the loader's framebuffer limit), got {}",
                                         kMaxFramebufferSide, i));
            return int(i);
        };
        s.width = side(a[0], "size[0]");
        s.height = side(a[1], "size[1]");
        const std::int64_t pixels = std::int64_t(s.width) * s.height;
        if (pixels > kMaxFramebufferPixels)
            fail(*n, "size",
                 fmt::format("expected width × height ≤ {} pixels (the loader's framebuffer limit), got {} × {} = {}",
                             kMaxFramebufferPixels, s.width, s.height, pixels));
    }
    if (const auto* n = top["framebuffer"])
        s.framebuffer = choice<FramebufferFormat>(*n, "framebuffer",
                                                  {{"float", FramebufferFormat::float32}, {"rgba8", FramebufferFormat::rgba8}});
    if (const auto* n = top["background"]) s.background = unitColor(*n, "background");
    if (const auto* n = top["shade_model"])
        s.shadeModel = choice<ShadeModel>(
            *n, "shade_model", {{"flat", ShadeModel::flat}, {"smooth", ShadeModel::smooth}, {"phong", ShadeModel::phong}});
    if (const auto* n = top["lighting"]) s.lighting = boolean(*n, "lighting");
    if (const auto* n = top["normalize"]) s.normalize = boolean(*n, "normalize");
    if (const auto* n = top["rescale_normal"]) s.rescaleNormal = boolean(*n, "rescale_normal");
    if (const auto* n = top["depth_test"]) s.depthTest = boolean(*n, "depth_test");
    if (const auto* n = top["front_face"])
        s.frontFace = choice<FrontFace>(*n, "front_face", {{"ccw", FrontFace::ccw}, {"cw", FrontFace::cw}});
    if (const auto* n = top["cull_face"])
        s.cullFace = choice<CullFace>(*n, "cull_face",
                                      {{"none", CullFace::none},
                                       {"front", CullFace::front},
                                       {"back", CullFace::back},
                                       {"front_and_back", CullFace::frontAndBack}});
    if (const auto* n = top["provoking_vertex"])
        s.provokingVertex = choice<ProvokingVertex>(
            *n, "provoking_vertex", {{"last", ProvokingVertex::last}, {"first", ProvokingVertex::first}});
    if (const auto* n = top["effects"]) {
        const toml::array& a = array(*n, "effects", "an array of strings");
        for (std::size_t i = 0; i < a.size(); ++i) {
            std::string e = nonEmptyString(a[i], indexed("effects", i));
            if (std::find(s.effects.begin(), s.effects.end(), e) != s.effects.end())
                fail(a[i], indexed("effects", i), fmt::format("expected each effect once, got \"{}\" again", e));
            s.effects.push_back(std::move(e));
        }
    }
    if (const auto* n = top["camera"])
        camera({table(*n, "camera", "a table ([camera])"), "camera"}, s.camera);
    if (const auto* n = top["light_model"])
        lightModel({table(*n, "light_model", "a table ([light_model])"), "light_model"}, s.lightModel);
    if (const auto* n = top["light"]) {
        const toml::array& a = arrayOfTables(*n, "light");
        for (std::size_t i = 0; i < a.size(); ++i) {
            if (i == std::size_t(kMaxLights))
                fail(a[i], indexed("light", i),
                     fmt::format("expected at most {} lights (GL_LIGHT0..GL_LIGHT7), got {}", kMaxLights, a.size()));
            s.lights.push_back(light({*a[i].as_table(), indexed("light", i)}, int(i)));
        }
    }
    if (const auto* n = top["material"])
        material({table(*n, "material", "a table ([material])"), "material"}, s.frontMaterial, s.backMaterial);
    if (const auto* n = top["color_material"])
        colorMaterial({table(*n, "color_material", "a table ([color_material])"), "color_material"}, s.colorMaterial);
    if (const auto* n = top["object"]) {
        const toml::array& a = arrayOfTables(*n, "object");
        for (std::size_t i = 0; i < a.size(); ++i) s.objects.push_back(object({*a[i].as_table(), indexed("object", i)}, s));
    }
    if (const auto* n = top["tolerance"]) s.tolerance = tolerance({table(*n, "tolerance", "a table ([tolerance])"), "tolerance"});
    return s;
}

void Parser::camera(const Table& t, Camera& cam) const {
    checkKeys(t, {"ortho", "frustum", "perspective", "eye", "center", "up"}, "[camera]");
    const toml::node* projection = nullptr;
    std::string projectionKey;
    for (std::string_view k : {"ortho", "frustum", "perspective"}) {
        const toml::node* n = t[k];
        if (!n) continue;
        if (projection) {
            const toml::node* later = before(n->source().begin, projection->source().begin) ? projection : n;
            fail(*later, t.at(later == n ? k : projectionKey),
                 fmt::format("expected one projection (ortho, frustum or perspective), got both `{}` and `{}`",
                             projectionKey, k));
        }
        projection = n;
        projectionKey = std::string(k);
    }
    if (projection) {
        const std::string key = t.at(projectionKey);
        if (projectionKey == "perspective") {
            // gluPerspective(fovy, aspect, n, f): fovy strictly inside (0, 180) or cot(fovy/2) is
            // infinite or zero; n, f as glFrustum.
            const auto v = reals(*projection, key, 3, 3, "[fovy, near, far]");
            const toml::array& a = *projection->as_array();
            if (!(v[0] > 0 && v[0] < 180))
                fail(a[0], indexed(key, 0), fmt::format("expected fovy in (0, 180) degrees, got {}", number(v[0])));
            if (!(v[1] > 0)) fail(a[1], indexed(key, 1), fmt::format("expected near > 0, got {}", number(v[1])));
            if (!(v[2] > 0)) fail(a[2], indexed(key, 2), fmt::format("expected far > 0, got {}", number(v[2])));
            if (v[1] == v[2]) fail(a[2], indexed(key, 2), fmt::format("expected far ≠ near, got both {}", number(v[1])));
            cam.projection = Camera::Projection::perspective;
            cam.params = {v[0], v[1], v[2], 0, 0, 0};
        } else {
            // glOrtho / glFrustum: INVALID_VALUE when l = r, b = t or n = f; glFrustum also when
            // n ≤ 0 or f ≤ 0 (GL 2.1 §2.11.1).
            const bool frustum = projectionKey == "frustum";
            const auto v = reals(*projection, key, 6, 6, "[left, right, bottom, top, near, far]");
            const toml::array& a = *projection->as_array();
            if (v[0] == v[1]) fail(a[1], indexed(key, 1), fmt::format("expected right ≠ left, got both {}", number(v[0])));
            if (v[2] == v[3]) fail(a[3], indexed(key, 3), fmt::format("expected top ≠ bottom, got both {}", number(v[2])));
            if (frustum && !(v[4] > 0)) fail(a[4], indexed(key, 4), fmt::format("expected near > 0, got {}", number(v[4])));
            if (frustum && !(v[5] > 0)) fail(a[5], indexed(key, 5), fmt::format("expected far > 0, got {}", number(v[5])));
            if (v[4] == v[5]) fail(a[5], indexed(key, 5), fmt::format("expected far ≠ near, got both {}", number(v[4])));
            cam.projection = frustum ? Camera::Projection::frustum : Camera::Projection::ortho;
            std::copy(v.begin(), v.end(), cam.params.begin());
        }
    }
    const toml::node* eye = t["eye"];
    const toml::node* center = t["center"];
    const toml::node* up = t["up"];
    if (eye) cam.eye = vec3(*eye, t.at("eye"));
    if (center) cam.center = vec3(*center, t.at("center"));
    if (up) cam.up = vec3(*up, t.at("up"));
    if (eye || center || up) {
        cam.lookAt = true;
        // gluLookAt normalizes center − eye and up × forward: both must be non-zero.
        const glm::dvec3 forward = cam.center - cam.eye;
        if (forward == glm::dvec3(0.0))
            fail(center ? *center : *eye, t.at(center ? "center" : "eye"), "expected center ≠ eye, got the same point");
        const double sine = glm::length(glm::cross(forward, cam.up)) / (glm::length(forward) * glm::length(cam.up));
        if (!(sine > 1e-9))
            fail(up ? up->source() : t.t.source(), t.at("up"),
                 "expected `up` not parallel to center − eye (gluLookAt has no frame), got a parallel or zero vector");
    }
}

void Parser::lightModel(const Table& t, LightModel& lm) const {
    checkKeys(t, {"ambient", "local_viewer", "two_side", "color_control"}, "[light_model]");
    if (const auto* n = t["ambient"]) lm.ambient = color(*n, t.at("ambient"));
    if (const auto* n = t["local_viewer"]) lm.localViewer = boolean(*n, t.at("local_viewer"));
    if (const auto* n = t["two_side"]) lm.twoSide = boolean(*n, t.at("two_side"));
    if (const auto* n = t["color_control"])
        lm.colorControl = choice<ColorControl>(
            *n, t.at("color_control"),
            {{"single", ColorControl::single}, {"separate_specular", ColorControl::separateSpecular}});
}

LightDesc Parser::light(const Table& t, int index) const {
    checkKeys(t,
              {"position", "space", "ambient", "diffuse", "specular", "spot_direction", "spot_exponent", "spot_cutoff",
               "attenuation"},
              "[[light]]");
    LightDesc d;
    d.light = Light::defaults(index);
    Light& l = d.light;
    if (const auto* n = t["position"]) {
        const std::string key = t.at("position");
        const auto v = reals(*n, key, 4, 4, "[x, y, z, w]");
        l.positionEye = {v[0], v[1], v[2], v[3]};
        // A directional light is its direction: (0, 0, 0, 0) has none, and VP would be 0/0.
        if (v[3] == 0 && v[0] == 0 && v[1] == 0 && v[2] == 0)
            fail(*n, key, "expected a non-zero direction for a directional light (w = 0), got [0, 0, 0, 0]");
    }
    if (const auto* n = t["space"])
        d.space = choice<LightSpace>(*n, t.at("space"), {{"eye", LightSpace::eye}, {"world", LightSpace::world}});
    if (const auto* n = t["ambient"]) l.ambient = color(*n, t.at("ambient"));
    if (const auto* n = t["diffuse"]) l.diffuse = color(*n, t.at("diffuse"));
    if (const auto* n = t["specular"]) l.specular = color(*n, t.at("specular"));
    // The spot direction is normalized by the lighting equation: a zero vector has no direction.
    if (const auto* n = t["spot_direction"]) l.spotDirectionEye = nonZeroVec3(*n, t.at("spot_direction"));
    if (const auto* n = t["spot_exponent"]) l.spotExponent = exponent(*n, t.at("spot_exponent"), "GL_SPOT_EXPONENT");
    if (const auto* n = t["spot_cutoff"]) {
        const std::string key = t.at("spot_cutoff");
        const double v = real(*n, key);
        if (!((v >= 0 && v <= 90) || v == 180))
            fail(*n, key, fmt::format("expected GL_SPOT_CUTOFF in [0, 90] or exactly 180, got {}", number(v)));
        l.spotCutoff = checked(*n, key, [&] { return SpotCutoff(v); });
    }
    if (const auto* n = t["attenuation"]) {
        const std::string key = t.at("attenuation");
        const auto v = reals(*n, key, 3, 3, "[constant, linear, quadratic]");
        const toml::array& a = *n->as_array();
        for (std::size_t i = 0; i < 3; ++i)
            if (!(v[i] >= 0))
                fail(a[i], indexed(key, i), fmt::format("expected an attenuation coefficient ≥ 0, got {}", number(v[i])));
        l.attenuation = checked(*n, key, [&] { return Attenuation(v[0], v[1], v[2]); });
    }
    return d;
}

void Parser::materialKeys(const Table& t, Material& m) const {
    if (const auto* n = t["ambient"]) m.ambient = color(*n, t.at("ambient"));
    if (const auto* n = t["diffuse"]) m.diffuse = color(*n, t.at("diffuse"));
    if (const auto* n = t["specular"]) m.specular = color(*n, t.at("specular"));
    if (const auto* n = t["emission"]) m.emission = color(*n, t.at("emission"));
    if (const auto* n = t["shininess"]) m.shininess = exponent(*n, t.at("shininess"), "GL_SHININESS");
}

// The keys of a material table are glMaterial(GL_FRONT_AND_BACK, ...) calls, those of its `back`
// sub-table glMaterial(GL_BACK, ...) calls issued after them. `front` and `back` come in holding
// the state those calls modify (GL's defaults, or the scene's material for an object).
void Parser::material(const Table& t, Material& front, Material& back) const {
    checkKeys(t, {"ambient", "diffuse", "specular", "emission", "shininess", "back"}, fmt::format("[{}]", t.path));
    materialKeys(t, front);
    materialKeys(t, back);
    if (const auto* n = t["back"]) {
        const Table b{table(*n, t.at("back"), fmt::format("a table ([{}.back])", t.path)), t.at("back")};
        checkKeys(b, {"ambient", "diffuse", "specular", "emission", "shininess"}, fmt::format("[{}]", b.path));
        materialKeys(b, back);
    }
}

void Parser::colorMaterial(const Table& t, ColorMaterial& cm) const {
    checkKeys(t, {"face", "mode"}, "[color_material]");
    cm.enabled = true;
    if (const auto* n = t["face"])
        cm.face = choice<Face>(*n, t.at("face"),
                               {{"front", Face::front}, {"back", Face::back}, {"front_and_back", Face::frontAndBack}});
    if (const auto* n = t["mode"])
        cm.mode = choice<ColorMaterialMode>(*n, t.at("mode"),
                                            {{"emission", ColorMaterialMode::emission},
                                             {"ambient", ColorMaterialMode::ambient},
                                             {"diffuse", ColorMaterialMode::diffuse},
                                             {"specular", ColorMaterialMode::specular},
                                             {"ambient_and_diffuse", ColorMaterialMode::ambientAndDiffuse}});
}

std::vector<TransformOp> Parser::transform(const toml::node& n, const std::string& key) const {
    const toml::array& a = array(n, key, "an array of { translate | rotate | scale = [...] } tables");
    std::vector<TransformOp> ops;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const std::string k = indexed(key, i);
        const Table op{table(a[i], k, "a table { translate | rotate | scale = [...] }"), k};
        checkKeys(op, {"translate", "rotate", "scale"}, "a transform");
        if (op.t.size() != 1)
            fail(a[i], k, fmt::format("expected exactly one of translate, rotate, scale per entry, got {} keys", op.t.size()));
        TransformOp t;
        if (const auto* v = op["translate"]) {
            t.kind = TransformOp::Kind::translate;
            t.v = vec3(*v, op.at("translate"));
        } else if (const auto* r = op["rotate"]) {
            t.kind = TransformOp::Kind::rotate;
            const auto p = reals(*r, op.at("rotate"), 4, 4, "[angle_deg, x, y, z]");
            t.angleDeg = p[0];
            t.v = {p[1], p[2], p[3]};
            // glRotate normalizes the axis; a zero axis has no rotation to normalize to.
            if (t.v == glm::dvec3(0.0)) fail(*r, op.at("rotate"), "expected a non-zero rotation axis, got [0, 0, 0]");
        } else {
            const auto* s = op["scale"];
            t.kind = TransformOp::Kind::scale;
            t.v = vec3(*s, op.at("scale"));
            // A zero factor makes the modelview singular: its inverse transpose, which transforms
            // normals, does not exist.
            const toml::array& c = *s->as_array();
            for (int j = 0; j < 3; ++j)
                if (t.v[j] == 0)
                    fail(c[std::size_t(j)], indexed(op.at("scale"), std::size_t(j)),
                         "expected a non-zero scale factor (a singular modelview has no normal matrix), got 0");
        }
        ops.push_back(t);
    }
    return ops;
}

ObjectDesc Parser::object(const Table& t, const SceneDesc& scene) const {
    checkKeys(t,
              {"primitive", "vertices", "normals", "colors", "color", "transform", "surface", "radius", "radii",
               "major_radius", "minor_radius", "exponents", "balls", "threshold", "grid", "segments", "normal", "draw",
               "material"},
              "[[object]]");
    ObjectDesc obj;
    const toml::node* vertices = t["vertices"];
    const toml::node* surf = t["surface"];
    if (vertices && surf) {
        const toml::node* later = before(vertices->source().begin, surf->source().begin) ? surf : vertices;
        fail(*later, t.at(later == surf ? "surface" : "vertices"),
             "expected either `vertices` (explicit geometry) or `surface`, got both");
    }
    if (!vertices && !surf)
        fail(t.t.source(), t.path, "expected `vertices` (explicit geometry) or `surface`, got neither");

    if (const auto* n = t["color"]) obj.color = color(*n, t.at("color"));
    if (const auto* n = t["transform"]) obj.transform = transform(*n, t.at("transform"));
    if (const auto* n = t["draw"])
        obj.draw = choice<DrawMode>(*n, t.at("draw"), {{"triangles", DrawMode::triangles}, {"points", DrawMode::points}});
    if (const auto* n = t["material"]) {
        Material front = scene.frontMaterial, back = scene.backMaterial;
        material({table(*n, t.at("material"), fmt::format("a table ([{}.material])", t.path)), t.at("material")}, front,
                 back);
        obj.frontMaterial = front;
        obj.backMaterial = back;
    }
    if (vertices)
        explicitGeometry(t, obj, scene.lighting);
    else
        obj.surface = surface(t, obj);
    return obj;
}

void Parser::explicitGeometry(const Table& t, ObjectDesc& obj, bool lighting) const {
    for (std::string_view k : {"radius", "radii", "major_radius", "minor_radius", "exponents", "balls", "threshold",
                               "grid", "segments"})
        if (const auto* n = t[k]) fail(*n, t.at(k), fmt::format("expected `{}` only with a `surface`, got it with `vertices`", k));

    if (const auto* n = t["primitive"])
        obj.primitive = choice<Primitive>(*n, t.at("primitive"),
                                          {{"points", Primitive::points},
                                           {"triangles", Primitive::triangles},
                                           {"triangle_strip", Primitive::triangleStrip},
                                           {"triangle_fan", Primitive::triangleFan},
                                           {"quads", Primitive::quads},
                                           {"quad_strip", Primitive::quadStrip},
                                           {"polygon", Primitive::polygon}});

    const toml::node& vn = *t["vertices"];
    const std::string vkey = t.at("vertices");
    const toml::array& va = array(vn, vkey, "an array of [x, y, z] vertices");
    for (std::size_t i = 0; i < va.size(); ++i) obj.vertices.push_back(vec3(va[i], indexed(vkey, i)));
    const std::size_t count = obj.vertices.size();
    if (count == 0) fail(vn, vkey, "expected at least one vertex, got an empty array");

    // What glBegin(mode) can draw completely (GL 2.1 §2.6.1): a count that leaves vertices over
    // would have GL silently drop them, so the scene is wrong.
    const auto requireCount = [&](bool ok, std::string_view rule, std::string_view prim) {
        if (!ok) fail(vn, vkey, fmt::format("expected {} for primitive \"{}\", got {} vertices", rule, prim, count));
    };
    switch (obj.primitive) {
        case Primitive::points: break;
        case Primitive::triangles: requireCount(count % 3 == 0, "a multiple of 3 vertices", "triangles"); break;
        case Primitive::triangleStrip: requireCount(count >= 3, "at least 3 vertices", "triangle_strip"); break;
        case Primitive::triangleFan: requireCount(count >= 3, "at least 3 vertices", "triangle_fan"); break;
        case Primitive::quads: requireCount(count % 4 == 0, "a multiple of 4 vertices", "quads"); break;
        case Primitive::quadStrip: requireCount(count >= 4 && count % 2 == 0, "an even number of vertices, at least 4,", "quad_strip"); break;
        case Primitive::polygon: requireCount(count >= 3, "at least 3 vertices", "polygon"); break;
    }

    const toml::node* normals = t["normals"];
    const toml::node* method = t["normal"];
    if (normals) {
        const std::string key = t.at("normals");
        const toml::array& a = array(*normals, key, "an array of [x, y, z] normals, one per vertex");
        if (a.size() != count)
            fail(*normals, key, fmt::format("expected {} normals (one per vertex), got {}", count, a.size()));
        for (std::size_t i = 0; i < a.size(); ++i) obj.normals.push_back(vec3(a[i], indexed(key, i)));
        obj.normalSource = NormalSource::given;
        // `normals` means normal = "given"; naming another method too is a contradiction.
        if (method && !(method->is_string() && method->as_string()->get() == "given"))
            fail(*method, t.at("normal"),
                 fmt::format("expected no `normal` (or \"given\") with a `normals` array, got {}", describe(*method)));
    } else if (method) {
        obj.normalSource = choice<NormalSource>(*method, t.at("normal"),
                                                {{"face", NormalSource::face},
                                                 {"newell", NormalSource::newell},
                                                 {"smooth", NormalSource::smooth},
                                                 {"smooth_angle", NormalSource::smoothAngle},
                                                 {"given", NormalSource::given}});
        if (obj.normalSource == NormalSource::given)
            fail(*method, t.at("normal"), "expected a `normals` array with normal = \"given\", got none");
        if (obj.primitive == Primitive::points)
            fail(*method, t.at("normal"),
                 fmt::format("expected `normals` for primitive \"points\" (points have no faces to compute "
                             "normals from), got normal = \"{}\"",
                             method->as_string()->get()));
    } else if (!lighting) {
        // Unlit geometry needs no normals: GL's current normal keeps its initial (0, 0, 1).
        obj.normals.assign(count, glm::dvec3(0.0, 0.0, 1.0));
        obj.normalSource = NormalSource::given;
    } else {
        fail(t.t.source(), t.path,
             "expected `normals` (one per vertex) or `normal` = \"face\" | \"newell\" | \"smooth\" | "
             "\"smooth_angle\", got neither (only unlit scenes, lighting = false, may omit them)");
    }

    if (const auto* n = t["colors"]) {
        const std::string key = t.at("colors");
        if (obj.color) fail(*n, key, "expected either `color` (one for the object) or `colors` (per vertex), got both");
        const toml::array& a = array(*n, key, "an array of colours, one per vertex");
        if (a.size() != count) fail(*n, key, fmt::format("expected {} colours (one per vertex), got {}", count, a.size()));
        for (std::size_t i = 0; i < a.size(); ++i) obj.colors.push_back(color(a[i], indexed(key, i)));
    }
}

SurfaceDesc Parser::surface(const Table& t, ObjectDesc& obj) const {
    for (std::string_view k : {"primitive", "normals", "colors"})
        if (const auto* n = t[k])
            fail(*n, t.at(k), fmt::format("expected `{}` only with explicit `vertices`, got it with a `surface`", k));

    SurfaceDesc s;
    const toml::node& sn = *t["surface"];
    s.kind = choice<SurfaceKind>(sn, t.at("surface"),
                                 {{"sphere", SurfaceKind::sphere},
                                  {"torus", SurfaceKind::torus},
                                  {"ellipsoid", SurfaceKind::ellipsoid},
                                  {"superquadric", SurfaceKind::superquadric},
                                  {"metaballs", SurfaceKind::metaballs}});
    const std::string kindName(sn.as_string()->get());

    // Each surface admits its own shape keys; another surface's key is an unused parameter.
    static constexpr std::string_view sphereKeys[] = {"radius", "segments"};
    static constexpr std::string_view torusKeys[] = {"major_radius", "minor_radius", "segments"};
    static constexpr std::string_view ellipsoidKeys[] = {"radii", "segments"};
    static constexpr std::string_view superquadricKeys[] = {"radii", "exponents", "segments"};
    static constexpr std::string_view metaballKeys[] = {"balls", "threshold", "grid"};
    std::span<const std::string_view> own;
    switch (s.kind) {
        case SurfaceKind::sphere: own = sphereKeys; break;
        case SurfaceKind::torus: own = torusKeys; break;
        case SurfaceKind::ellipsoid: own = ellipsoidKeys; break;
        case SurfaceKind::superquadric: own = superquadricKeys; break;
        case SurfaceKind::metaballs: own = metaballKeys; break;
    }
    for (std::string_view k : {"radius", "radii", "major_radius", "minor_radius", "exponents", "balls", "threshold",
                               "grid", "segments"})
        if (const auto* n = t[k]; n && std::find(own.begin(), own.end(), k) == own.end())
            fail(*n, t.at(k),
                 fmt::format("expected a key of surface \"{}\" ({}), got `{}`", kindName, quotedList(own, "`"), k));

    if (const auto* n = t["radius"]) s.radius = positive(*n, t.at("radius"));
    if (const auto* n = t["major_radius"]) s.majorRadius = positive(*n, t.at("major_radius"));
    if (const auto* n = t["minor_radius"]) s.minorRadius = positive(*n, t.at("minor_radius"));
    if (const auto* n = t["radii"]) {
        const std::string key = t.at("radii");
        s.radii = vec3(*n, key);
        const toml::array& a = *n->as_array();
        for (int i = 0; i < 3; ++i)
            if (!(s.radii[i] > 0))
                fail(a[std::size_t(i)], indexed(key, std::size_t(i)), fmt::format("expected a radius > 0, got {}", number(s.radii[i])));
    }
    if (const auto* n = t["exponents"]) {
        const std::string key = t.at("exponents");
        const auto v = reals(*n, key, 2, 2, "[e1, e2]");
        const toml::array& a = *n->as_array();
        for (std::size_t i = 0; i < 2; ++i)
            if (!(v[i] > 0)) fail(a[i], indexed(key, i), fmt::format("expected an exponent > 0, got {}", number(v[i])));
        s.exponents = {v[0], v[1]};
    }
    if (const auto* n = t["segments"]) {
        const std::string key = t.at("segments");
        const toml::array& a = array(*n, key, "an array of 2 integers [u, v]");
        if (a.size() != 2) expected(*n, key, "an array of 2 integers [u, v]");
        for (std::size_t i = 0; i < 2; ++i) s.segments[i] = integerIn(a[i], indexed(key, i), kMinSegments, kMaxSegments);
    }
    if (const auto* n = t["threshold"]) s.threshold = positive(*n, t.at("threshold"));
    if (const auto* n = t["grid"]) s.gridResolution = integerIn(*n, t.at("grid"), kMinGrid, kMaxGrid);
    // What the tessellator can build (found by fuzzing: it threw past the loader): a ring torus,
    // and superquadric exponents below 2, where Barr's surface is still convex enough to have a
    // normal everywhere.
    if (s.kind == SurfaceKind::torus && !(s.majorRadius > s.minorRadius)) {
        const toml::node* n = t["minor_radius"] ? t["minor_radius"] : t["major_radius"];
        const std::string key = t.at(t["minor_radius"] ? "minor_radius" : "major_radius");
        const std::string message = fmt::format(
            "expected major_radius > minor_radius (a ring torus; a horn or spindle torus intersects itself), got "
            "major_radius {} and minor_radius {}", number(s.majorRadius), number(s.minorRadius));
        if (n) fail(*n, key, message);
        fail(t.t.source(), t.path, message);
    }
    if (s.kind == SurfaceKind::superquadric && t["exponents"]) {
        const toml::array& a = *t["exponents"]->as_array();
        for (std::size_t i = 0; i < 2; ++i)
            if (!(s.exponents[i] < 2))
                fail(a[i], indexed(t.at("exponents"), i),
                     fmt::format("expected an exponent < 2 (the tessellator's range is (0, 2)), got {}", number(s.exponents[i])));
    }
    if (s.kind == SurfaceKind::metaballs) {
        const toml::node* bn = t["balls"];
        if (!bn) fail(t.t.source(), t.path, "expected `balls` for surface \"metaballs\", got none");
        const std::string key = t.at("balls");
        const toml::array& a = array(*bn, key, "an array of { center = [x, y, z], radius = r } tables");
        if (a.empty()) fail(*bn, key, "expected at least one ball, got an empty array");
        for (std::size_t i = 0; i < a.size(); ++i) {
            const std::string k = indexed(key, i);
            const Table b{table(a[i], k, "a table { center = [x, y, z], radius = r }"), k};
            checkKeys(b, {"center", "radius"}, "a metaball");
            Metaball ball;
            if (const auto* c = b["center"]) ball.center = vec3(*c, b.at("center"));
            else fail(a[i], k, "expected `center` in each ball, got none");
            if (const auto* r = b["radius"]) ball.radius = positive(*r, b.at("radius"));
            else fail(a[i], k, "expected `radius` in each ball, got none");
            s.balls.push_back(ball);
        }
    }

    // Metaballs are implicit only: there is no parametrization to differentiate.
    obj.normalSource = s.kind == SurfaceKind::metaballs ? NormalSource::implicit : NormalSource::parametric;
    if (const auto* n = t["normal"]) {
        if (s.kind == SurfaceKind::metaballs)
            obj.normalSource = choice<NormalSource>(*n, t.at("normal"),
                                                    {{"implicit", NormalSource::implicit},
                                                     {"implicit_numeric", NormalSource::implicitNumeric},
                                                     {"face", NormalSource::face},
                                                     {"newell", NormalSource::newell},
                                                     {"smooth", NormalSource::smooth}});
        else
            obj.normalSource = choice<NormalSource>(*n, t.at("normal"),
                                                    {{"parametric", NormalSource::parametric},
                                                     {"parametric_numeric", NormalSource::parametricNumeric},
                                                     {"implicit", NormalSource::implicit},
                                                     {"implicit_numeric", NormalSource::implicitNumeric},
                                                     {"face", NormalSource::face},
                                                     {"newell", NormalSource::newell},
                                                     {"smooth", NormalSource::smooth},
                                                     {"smooth_angle", NormalSource::smoothAngle}});
    }
    return s;
}

Tolerance Parser::tolerance(const Table& t) const {
    checkKeys(t, {"abs", "reason"}, "[tolerance]");
    Tolerance tol;
    const toml::node* abs = t["abs"];
    const toml::node* reason = t["reason"];
    // A tolerance override must explain itself in the report (DESIGN.md, "Tolerance model").
    if (!reason) fail(t.t.source(), t.path, "expected a `reason` for the tolerance override, got none");
    if (!abs) fail(t.t.source(), t.path, "expected `abs` (the per-channel bound), got none");
    tol.abs = real(*abs, t.at("abs"));
    if (!(tol.abs >= 0)) fail(*abs, t.at("abs"), fmt::format("expected a bound ≥ 0, got {}", number(tol.abs)));
    tol.reason = nonEmptyString(*reason, t.at("reason"));
    return tol;
}

}  // namespace

SceneDesc parseScene(std::string_view text, const std::string& sourceName) {
    toml::table root;
    try {
        root = toml::parse(text, std::string_view(sourceName));
    } catch (const toml::parse_error& e) {
        // toml++ also reports invalid UTF-8 here, with its position.
        throw SceneError(sourceName, int(e.source().begin.line), int(e.source().begin.column), "",
                         fmt::format("TOML syntax: {}", e.description()));
    }
    return Parser(sourceName).scene(root);
}

SceneDesc loadScene(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (ec || !fs::exists(status)) {
        if (ec && ec != std::errc::no_such_file_or_directory)
            throw SceneError(path, fmt::format("expected a readable scene file, got {}", ec.message()));
        throw SceneError(path, "expected a scene file, got no such file");
    }
    if (fs::is_directory(status)) throw SceneError(path, "expected a scene file, got a directory");
    if (!fs::is_regular_file(status)) throw SceneError(path, "expected a regular scene file, got a special file");
    const std::uintmax_t bytes = fs::file_size(path, ec);
    if (ec) throw SceneError(path, fmt::format("expected a readable scene file, got {}", ec.message()));
    if (bytes > kMaxSceneFileBytes)
        throw SceneError(path, fmt::format("expected a scene file of at most {} bytes (1 MiB), got {} bytes",
                                           kMaxSceneFileBytes, bytes));
    std::ifstream in(path, std::ios::binary);
    if (!in) throw SceneError(path, "expected a readable scene file, got one that cannot be opened");
    std::string text;
    text.reserve(std::size_t(bytes));
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) throw SceneError(path, "expected a readable scene file, got a read error");
    // The size was checked before reading; a file that grew since is refused the same way.
    if (text.size() > kMaxSceneFileBytes)
        throw SceneError(path, fmt::format("expected a scene file of at most {} bytes (1 MiB), got {} bytes",
                                           kMaxSceneFileBytes, text.size()));
    return parseScene(text, path);
}

}  // namespace glint::suite
