// Scene loader: TOML (toml++) → SceneDesc. See scene_loader.h for the contract and
// scenes/README.md for every key; scene_loader/parser.h for how the parser is built.
#include "glint/suite/scene_loader.h"

#include "scene_loader/parser.h"

#include "glint/reference/effects.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>
#include <system_error>
#include <utility>

namespace glint::suite {

namespace {

std::string formatError(const std::string& file, int line, int column, const std::string& key,
                        const std::string& message) {
    if (line <= 0) return fmt::format("{}: {}", file, message);
    if (key.empty()) return fmt::format("{}:{}:{}: {}", file, line, column, message);
    return fmt::format("{}:{}:{}: {}: {}", file, line, column, key, message);
}

// `effects`, when the scene states it, must name exactly the effects deriveEffects finds in the
// scene (reference/src/effects.cpp): a list that says more or less than the scene does is a silent
// mistake of its author. The error shows the derived set, ready to paste.
void checkEffects(const SceneDesc& scene, const toml::table& root, const std::string& file) {
    const toml::node* node = root.get("effects");
    if (!node || !node->is_array()) return;
    const toml::array& listedNodes = *node->as_array();
    std::vector<std::string> listed;
    for (std::size_t i = 0; i < scene.effects.size(); ++i) {
        if (!effectFromName(scene.effects[i])) {
            const toml::source_region& at = listedNodes[i].source();
            throw SceneError(file, int(at.begin.line), int(at.begin.column), fmt::format("effects[{}]", i),
                             fmt::format("expected one of {}, got \"{}\"", fmt::join(effectNames(), ", "), scene.effects[i]));
        }
        listed.push_back(scene.effects[i]);
    }
    const std::vector<std::string> derived = deriveEffects(scene).names();  // in vocabulary order
    std::sort(listed.begin(), listed.end(),
              [](const std::string& a, const std::string& b) { return *effectFromName(a) < *effectFromName(b); });
    if (listed == derived) return;
    std::vector<std::string> missing, extra;
    std::set_difference(derived.begin(), derived.end(), listed.begin(), listed.end(), std::back_inserter(missing),
                        [](const std::string& a, const std::string& b) { return *effectFromName(a) < *effectFromName(b); });
    std::set_difference(listed.begin(), listed.end(), derived.begin(), derived.end(), std::back_inserter(extra),
                        [](const std::string& a, const std::string& b) { return *effectFromName(a) < *effectFromName(b); });
    const toml::source_region& at = node->source();
    throw SceneError(file, int(at.begin.line), int(at.begin.column), "effects",
                     fmt::format("expected the effects derived from the scene, effects = [{}]; listed but not derived: [{}], "
                                 "derived but not listed: [{}]",
                                 derived.empty() ? "" : fmt::format("\"{}\"", fmt::join(derived, "\", \"")),
                                 fmt::join(extra, ", "), fmt::join(missing, ", ")));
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

std::string listErrors(const std::vector<SceneError>& errors, std::size_t total) {
    if (errors.empty()) throw std::logic_error("SceneError: no errors to combine");
    std::string out;
    const std::size_t listed = std::min(errors.size(), kMaxListedErrors);
    for (std::size_t i = 0; i < listed; ++i) out += (i ? "\n" : "") + std::string(errors[i].what());
    const std::size_t more = std::max(total, errors.size()) - listed;
    if (more) out += fmt::format("\n{}: and {} more error{}", errors[0].file(), more, more == 1 ? "" : "s");
    return out;
}

}  // namespace

SceneError::SceneError(std::vector<SceneError> errors, std::size_t total)
    : std::runtime_error(listErrors(errors, total)),
      file_(errors[0].file_),
      line_(errors[0].line_),
      column_(errors[0].column_),
      key_(errors[0].key_),
      message_(errors[0].message_),
      total_(std::max(total, errors.size())) {
    if (errors.size() > 1 || total_ > 1) all_ = std::make_shared<const std::vector<SceneError>>(std::move(errors));
}

std::string SceneError::indented(std::string_view indent) const {
    std::string out;
    for (const char c : std::string_view(what())) {
        out += c;
        if (c == '\n') out += indent;
    }
    return out;
}

std::vector<SceneError> SceneError::errors() const {
    if (all_) return *all_;
    return {*this};
}

SceneDesc parseScene(std::string_view text, const std::string& sourceName, const SceneBudget& budget) {
    toml::table root;
    try {
        root = toml::parse(text, std::string_view(sourceName));
    } catch (const toml::parse_error& e) {
        // toml++ also reports invalid UTF-8 here, with its position.
        throw SceneError(sourceName, int(e.source().begin.line), int(e.source().begin.column), "",
                         fmt::format("TOML syntax: {}", e.description()));
    }
    // A file with no key at all (empty, or only comments) is no scene: it would draw nothing and pass.
    if (root.empty())
        throw SceneError(sourceName, "expected a scene, got a file with no keys (empty or only comments)");
    loader::Parser parser(sourceName);
    SceneDesc scene = parser.scene(root);
    std::vector<SceneError> errors = parser.takeErrors();
    if (!errors.empty()) {
        // In file order, as a compiler lists them; errors of the same place keep the order found.
        std::stable_sort(errors.begin(), errors.end(), [](const SceneError& a, const SceneError& b) {
            return a.line() != b.line() ? a.line() < b.line() : a.column() < b.column();
        });
        if (errors.size() == 1 && parser.errorCount() == 1) throw errors[0];
        throw SceneError(std::move(errors), parser.errorCount());
    }
    // The loader stops collecting here: the budget adds up every object and the effects check
    // derives the effects of the whole scene, so both need a scene read without errors.
    loader::checkBudget(root, scene, sourceName, budget);
    checkEffects(scene, root, sourceName);
    return scene;
}

SceneDesc loadScene(const std::string& path, const SceneBudget& budget) {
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
    return parseScene(text, path, budget);
}

}  // namespace glint::suite
