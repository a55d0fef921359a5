// libFuzzer target: the whole load-and-render path. Every scene the loader accepts must expand and
// render under every policy profile without a crash, a sanitizer report or an exception.
//
// Per-input time budget: the size is clamped to at most 32 × 32 and the tessellation to at most
// 8 × 8 segments and an 8³ metaball grid, and the loader's scene budget (SceneBudget) is lowered
// to kFuzzPrimitives, so one execution stays in the millisecond range whatever the input asks
// for; `tools/run fuzz` adds libFuzzer's -timeout as the backstop. The loader's own limits (8192²,
// 1024 segments, 256³, the default budget) are exercised, unclamped, by scene_loader_fuzz.
//
// The custom mutator teaches the fuzzer the class of issue 19: valid scenes with extreme values.
// Half of the mutations are libFuzzer's own (with fuzz/scene.dict); the others replace one number
// of the text with an extreme magnitude (1e±300, 3e9, denormals, values near the int64 and
// fixed-point limits), or repeat an [[object]] table many times (overlapping coplanar copies).
#include "glint/reference/geometry.h"
#include "glint/reference/policy.h"
#include "glint/reference/render.h"
#include "glint/suite/scene_loader.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <string_view>

namespace {

constexpr std::int64_t kFuzzPrimitives = 4096;

constexpr std::array<std::string_view, 22> kExtremes{
    "1e300",  "-1e300", "1e-300", "-1e-300", "1e308",  "-1.7976931348623157e308", "4.9e-324", "2.2250738585072014e-308",
    "3e9",    "-3e9",   "1e12",   "-1e12",   "1e18",   "9.3e18", "2147483647.5", "-2147483648.5", "65536.0001",
    "1e-12",  "1e15",   "-0.0",   "0.5e-7",  "1e200"};

bool isNumberChar(char c) { return (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E'; }

// Replaces the n-th number of `text` (counted modulo how many there are) with `value`.
bool replaceNumber(std::string& text, std::size_t n, std::string_view value) {
    std::vector<std::pair<std::size_t, std::size_t>> numbers;
    for (std::size_t i = 0; i < text.size();) {
        const bool starts = (text[i] >= '0' && text[i] <= '9') || ((text[i] == '-' || text[i] == '.') && i + 1 < text.size() &&
                                                                   text[i + 1] >= '0' && text[i + 1] <= '9');
        if (!starts || (i > 0 && (std::isalnum(static_cast<unsigned char>(text[i - 1])) || text[i - 1] == '_'))) {
            ++i;
            continue;
        }
        std::size_t j = i;
        while (j < text.size() && isNumberChar(text[j])) ++j;
        numbers.emplace_back(i, j - i);
        i = j;
    }
    if (numbers.empty()) return false;
    const auto [at, len] = numbers[n % numbers.size()];
    text.replace(at, len, value);
    return true;
}

// Appends `copies` copies of the first [[object]] table (up to the next table header).
bool repeatObject(std::string& text, std::size_t copies) {
    const std::size_t begin = text.find("[[object]]");
    if (begin == std::string::npos) return false;
    std::size_t end = text.find("\n[", begin + 10);
    const std::string block = text.substr(begin, end == std::string::npos ? std::string::npos : end + 1 - begin);
    std::string out = text;
    if (!out.empty() && out.back() != '\n') out += '\n';
    for (std::size_t i = 0; i < copies; ++i) out += block + (block.back() == '\n' ? "" : "\n");
    text = std::move(out);
    return true;
}

}  // namespace

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t maxSize);

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t maxSize,
                                               unsigned int seed) {
    std::minstd_rand rng(seed);
    if (rng() % 2 == 0) return LLVMFuzzerMutate(data, size, maxSize);
    std::string text(reinterpret_cast<const char*>(data), size);
    const bool changed = rng() % 4 != 0 ? replaceNumber(text, rng(), kExtremes[rng() % kExtremes.size()])
                                        : repeatObject(text, 1 + rng() % 1000);
    if (!changed || text.size() > maxSize) return LLVMFuzzerMutate(data, size, maxSize);
    std::memcpy(data, text.data(), text.size());
    return text.size();
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    glint::SceneDesc scene;
    try {
        scene = glint::suite::parseScene(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.toml",
                                         glint::suite::SceneBudget{kFuzzPrimitives});
    } catch (const glint::suite::SceneError&) {
        return 0;
    }
    scene.width = std::min(scene.width, 32);
    scene.height = std::min(scene.height, 32);
    for (glint::ObjectDesc& o : scene.objects) {
        if (!o.surface) continue;
        o.surface->segments[0] = std::min(o.surface->segments[0], 8);
        o.surface->segments[1] = std::min(o.surface->segments[1], 8);
        o.surface->gridResolution = std::min(o.surface->gridResolution, 8);
    }
    (void)glint::expandScene(scene);
    for (const std::string& name : glint::Policy::profileNames())
        (void)glint::render(scene, *glint::Policy::profile(name), glint::RenderOptions{1});
    return 0;
}
