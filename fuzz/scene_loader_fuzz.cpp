// libFuzzer target: suite::parseScene on arbitrary bytes. The loader's contract is a validated
// SceneDesc or a SceneError; any other exception, a crash or a sanitizer report is a finding.
#include "glint/suite/scene_loader.h"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        (void)glint::suite::parseScene(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.toml");
    } catch (const glint::suite::SceneError&) {
        // the expected way to refuse an input
    }
    return 0;
}
