#include "glint/suite/golden.h"

#include "glint/suite/check.h"
#include "glint/suite/format.h"
#include "glint/suite/image_io.h"
#include "glint/suite/scene_loader.h"
#include "json.h"

#include <fmt/format.h>

#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <regex>
#include <signal.h>
#include <sstream>
#include <unistd.h>

namespace glint::suite {
namespace fs = std::filesystem;

namespace {

constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ull, kFnvPrime = 0x100000001b3ull;

void fnvBytes(std::uint64_t& h, std::uint32_t word) {
    for (int i = 0; i < 4; ++i) {
        h ^= (word >> (8 * i)) & 0xffu;
        h *= kFnvPrime;
    }
}

// The float's bits mapped onto a line where adjacent floats are adjacent integers and −0 = +0.
std::int64_t ordinal(float f) {
    std::int32_t i = 0;
    std::memcpy(&i, &f, sizeof i);
    return i < 0 ? std::int64_t(std::numeric_limits<std::int32_t>::min()) - std::int64_t(i) : std::int64_t(i);
}

// ".<stem>.tmp<pid>-<6 random>.<ext>": the temporaries of writeImage and writeFileAtomically
// (detail/temporary_file.h); ".<stem>.tmp<pid>.<ext>", without the random part, is what glint
// wrote before, still cleaned up.
const std::regex& temporaryPattern() {
    static const std::regex re(R"(^\..+\.tmp([0-9]+)(-[A-Za-z0-9]{6})?\.(exr|json)$)");
    return re;
}

// `digits` is a decimal pid of any length: one beyond pid_t's range names no process at all.
bool processRuns(const std::string& digits) {
    pid_t pid = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), pid);
    if (ec != std::errc() || end != digits.data() + digits.size() || pid <= 0) return false;
    return ::kill(pid, 0) == 0 || errno == EPERM;
}

// A sidecar's integer: decimal digits only (no sign, fraction or exponent: 64.9 and 6.4e1 are
// refused, not truncated), within the loader's framebuffer side limit.
int sidecarSide(const fs::path& file, const char* key, const std::string& text) {
    int v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    const bool digitsOnly = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
    if (!digitsOnly || ec != std::errc() || end != text.data() + text.size() || v < 1 || v > kMaxFramebufferSide)
        throw GoldenError(fmt::format("{}: expected \"{}\" to be an integer from 1 to {}, got {}", file.string(), key,
                                      kMaxFramebufferSide, escapeForTerminal(text)));
    return v;
}

}  // namespace

std::uint64_t goldenHash(const Image& image) {
    std::uint64_t h = kFnvOffset;
    fnvBytes(h, std::uint32_t(image.width));
    fnvBytes(h, std::uint32_t(image.height));
    for (const glm::vec4& p : image.pixels) {
        for (int c = 0; c < 4; ++c) {
            std::uint32_t bits = 0;
            std::memcpy(&bits, &p[c], sizeof bits);
            fnvBytes(h, bits);
        }
    }
    return h;
}

std::string hashHex(std::uint64_t hash) { return fmt::format("{:016x}", hash); }

std::int64_t ulpDistance(float a, float b) {
    if (std::isnan(a) || std::isnan(b)) {
        std::uint32_t ia = 0, ib = 0;
        std::memcpy(&ia, &a, 4);
        std::memcpy(&ib, &b, 4);
        return ia == ib ? 0 : std::numeric_limits<std::int64_t>::max();
    }
    const std::int64_t d = ordinal(a) - ordinal(b);
    return d < 0 ? -d : d;
}

std::string sceneKey(const std::string& scenePath) {
    const fs::path p = fs::path(scenePath).lexically_normal();
    std::vector<std::string> parts;
    for (const auto& part : p.parent_path()) parts.push_back(part.string());
    for (std::size_t i = parts.size(); i-- > 0;) {
        if (parts[i] == "scenes") {
            fs::path key;
            for (std::size_t j = i + 1; j < parts.size(); ++j) key /= parts[j];
            return (key / p.stem()).generic_string();
        }
    }
    return (p.parent_path().filename() / p.stem()).generic_string();
}

std::optional<std::string> sceneKeyProblem(const std::string& key) {
    if (key.empty()) return std::string("expected a scene key, got an empty one");
    const fs::path p(key);
    if (p.is_absolute() || p.has_root_name() || p.has_root_directory())
        return fmt::format("expected a relative scene key, got the absolute \"{}\"", escapeForTerminal(key));
    for (const auto& part : p)
        if (part == ".." || part == ".")
            return fmt::format("expected a scene key below the golden directory, got \"{}\" (a \"{}\" component): "
                               "name the scene by a path without \"..\", or keep it in a scenes/ tree",
                               escapeForTerminal(key), part.string());
    return std::nullopt;
}

fs::path goldenImagePath(const fs::path& goldenDir, const std::string& key) { return goldenDir / (key + ".exr"); }
fs::path goldenMetaPath(const fs::path& goldenDir, const std::string& key) { return goldenDir / (key + ".json"); }
fs::path defaultGoldenDir() { return fs::path(GLINT_SOURCE_DIR) / "golden"; }

Policy goldenPolicy() { return Policy::conformant(implementationPolicy("osmesa")); }

void writeGoldenMeta(const fs::path& file, const GoldenMeta& meta) {
    JsonWriter w;
    w.beginObject();
    w.key("scene").value(meta.scene);
    w.key("version").value(meta.version);
    w.key("policy").value(meta.policy);
    w.key("width").value(meta.width);
    w.key("height").value(meta.height);
    w.key("hash_algorithm").value(meta.hashName);
    w.key("hash").value(meta.hash);
    w.endObject();
    writeFileAtomically(file, w.str() + "\n");
}

GoldenMeta readGoldenMeta(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw GoldenError(fmt::format("{}: cannot open", file.string()));
    std::stringstream ss;
    ss << in.rdbuf();
    std::map<std::string, JsonScalar> fields;
    try {
        fields = parseFlatJsonObject(ss.str());
    } catch (const std::runtime_error& e) {
        throw GoldenError(fmt::format("{}: {}", file.string(), e.what()));
    }
    auto str = [&](const char* k) {
        const auto it = fields.find(k);
        if (it == fields.end() || !it->second.isString) throw GoldenError(fmt::format("{}: expected a string \"{}\"", file.string(), k));
        return it->second.text;
    };
    auto integer = [&](const char* k) {
        const auto it = fields.find(k);
        if (it == fields.end() || it->second.isString) throw GoldenError(fmt::format("{}: expected a number \"{}\"", file.string(), k));
        return sidecarSide(file, k, it->second.text);
    };
    GoldenMeta m;
    m.scene = str("scene");
    m.version = str("version");
    m.policy = str("policy");
    m.width = integer("width");
    m.height = integer("height");
    m.hashName = str("hash_algorithm");
    m.hash = str("hash");
    return m;
}

GoldenLookup readGolden(const fs::path& goldenDir, const std::string& key) {
    GoldenLookup r;
    if (const auto problem = sceneKeyProblem(key)) {
        r.problem = *problem;
        return r;
    }
    const fs::path img = goldenImagePath(goldenDir, key), meta = goldenMetaPath(goldenDir, key);
    std::error_code ec;
    if (!fs::exists(img, ec)) {
        r.problem = fmt::format("{}: no golden image", img.string());
        return r;
    }
    Golden g;
    try {
        g.image = readImage(img.string());
    } catch (const ImageError& e) {
        r.state = GoldenState::inconsistent;
        r.problem = e.what();
        return r;
    }
    r.state = GoldenState::inconsistent;
    try {
        g.meta = readGoldenMeta(meta);
    } catch (const GoldenError& e) {
        r.problem = fs::exists(meta, ec) ? std::string(e.what()) : fmt::format("{}: no sidecar beside the image", meta.string());
        r.golden = std::move(g);
        return r;
    }
    const std::string actual = hashHex(goldenHash(g.image));
    const std::string policy = goldenPolicy().name;
    if (g.meta.scene != key) {
        r.problem = fmt::format("{}: records scene \"{}\", expected \"{}\"", meta.string(), escapeForTerminal(g.meta.scene), key);
    } else if (g.meta.policy != policy) {
        r.problem = fmt::format("{}: records policy \"{}\", goldens are rendered under \"{}\"", meta.string(),
                                escapeForTerminal(g.meta.policy), policy);
    } else if (g.meta.hashName != kGoldenHashName) {
        r.problem = fmt::format("{}: hash algorithm \"{}\", expected \"{}\"", meta.string(), g.meta.hashName, kGoldenHashName);
    } else if (g.meta.width != g.image.width || g.meta.height != g.image.height) {
        r.problem = fmt::format("{}: records {}x{}, the image is {}x{}", meta.string(), g.meta.width,
                                g.meta.height, g.image.width, g.image.height);
    } else if (g.meta.hash != actual) {
        r.problem = fmt::format("{}: records hash {}, the image hashes to {} (an interrupted bless?)",
                                meta.string(), g.meta.hash, actual);
    } else {
        r.state = GoldenState::present;
    }
    r.golden = std::move(g);
    return r;
}

void writeGolden(const fs::path& goldenDir, const std::string& key, const Image& image, const std::string& policyName) {
    if (const auto problem = sceneKeyProblem(key)) throw GoldenError(*problem);
    const fs::path img = goldenImagePath(goldenDir, key);
    fs::create_directories(img.parent_path());
    writeImage(image, img.string());
    GoldenMeta m;
    m.scene = key;
    m.version = GLINT_VERSION;
    m.policy = policyName;
    m.width = image.width;
    m.height = image.height;
    m.hash = hashHex(goldenHash(image));
    writeGoldenMeta(goldenMetaPath(goldenDir, key), m);
}

std::vector<fs::path> staleTemporaries(const fs::path& goldenDir) {
    std::vector<fs::path> out;
    std::error_code ec;
    if (!fs::is_directory(goldenDir, ec)) return out;
    for (const auto& e : fs::recursive_directory_iterator(goldenDir, ec)) {
        if (!e.is_regular_file()) continue;
        const std::string name = e.path().filename().string();
        std::smatch m;
        if (std::regex_match(name, m, temporaryPattern()) && !processRuns(m[1].str()))
            out.push_back(e.path());
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<fs::path> removeStaleTemporaries(const fs::path& goldenDir) {
    std::vector<fs::path> removed;
    for (const fs::path& p : staleTemporaries(goldenDir)) {
        std::error_code ec;
        if (fs::remove(p, ec)) removed.push_back(p);
    }
    return removed;
}

GoldenDiff diffGolden(const Image& render, const Image& golden) {
    GoldenDiff d;
    if (render.width != golden.width || render.height != golden.height) {
        d.sizeMatches = false;
        return d;
    }
    double sum = 0;
    for (int y = 0; y < render.height; ++y) {
        for (int x = 0; x < render.width; ++x) {
            const glm::vec4 a = render.at(x, y), b = golden.at(x, y);
            for (int c = 0; c < 4; ++c) {
                const double e = std::abs(double(a[c]) - double(b[c]));
                sum += e;
                d.maxError = std::max(d.maxError, e);
                const std::int64_t u = ulpDistance(a[c], b[c]);
                if (u > d.maxUlps) {
                    d.maxUlps = u;
                    d.worstX = x;
                    d.worstY = y;
                    d.worstRender = a;
                    d.worstGolden = b;
                }
            }
        }
    }
    const double n = 4.0 * double(render.pixels.size());
    d.meanError = n > 0 ? sum / n : 0.0;
    return d;
}

const char* toString(MovedSide s) {
    switch (s) {
        case MovedSide::notJudged: return "not judged";
        case MovedSide::reference: return "reference moved";
        case MovedSide::gl: return "GL moved";
        case MovedSide::noGolden: return "no golden";
    }
    return "?";
}

GoldenJudgement judgeGolden(const SceneDesc& asWritten, const fs::path& goldenDir) {
    GoldenJudgement j;
    const std::string key = sceneKey(asWritten.path);
    const GoldenLookup g = readGolden(goldenDir, key);
    if (g.state != GoldenState::present) {
        j.side = MovedSide::noGolden;
        j.detail = fmt::format("{}; create it with: glint bless {}", g.problem, shellQuote(asWritten.path));
        return j;
    }
    const std::string golden = goldenImagePath(goldenDir, key).string();
    j.diff = diffGolden(render(asWritten, goldenPolicy()).color, g.golden->image);
    if (j.diff.withinBound()) {
        j.side = MovedSide::gl;
        j.detail =
            fmt::format("the reference still equals its golden {} ({} ulps apart at most), so GL's output changed",
                        golden, j.diff.maxUlps);
        return j;
    }
    j.side = MovedSide::reference;
    if (!j.diff.sizeMatches) {
        j.detail = fmt::format("the reference's size differs from its golden {}", golden);
        return j;
    }
    j.detail =
        fmt::format("the reference differs from its golden {} by up to {:.3g} ({} ulps) at ({}, {}): ref {} golden {}",
                    golden, j.diff.maxError, j.diff.maxUlps, j.diff.worstX, j.diff.worstY,
                    formatColor(j.diff.worstRender), formatColor(j.diff.worstGolden));
    return j;
}

}  // namespace glint::suite
