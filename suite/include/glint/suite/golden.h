// The golden store: golden/<scene>.exr is the reference's render of scenes/<scene>.toml under the
// conformant llvmpipe policy (check.h: Policy::conformant(implementationPolicy("osmesa"))), and
// golden/<scene>.json its sidecar (version, policy, size, content hash). The tree mirrors scenes/:
// scenes/lighting/diffuse.toml ↔ golden/lighting/diffuse.{exr,json}.
//
// Goldens catch changes in the reference itself. They are written only by `glint bless`, each file
// atomically (a temporary name in the same directory, then rename(2)), image first and sidecar
// second, so an interrupted bless leaves every file whole: at worst a new image beside its old
// sidecar, which readGolden reports as inconsistent and the next bless repairs.
//
// Not done here: rendering for bless and the golden test (their callers render); judgeGolden
// renders the one image it judges.
#pragma once

#include "glint/reference/image.h"
#include "glint/reference/policy.h"
#include "glint/reference/scene.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace glint::suite {

class GoldenError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The hash recorded in every sidecar: 64-bit FNV-1a over the image's float pixels as stored in
// memory by Image (rows bottom-up, RGBA, each float's IEEE-754 bits as 4 little-endian bytes),
// preceded by width and height as 4 little-endian bytes each. Printed as 16 lower-case hex digits.
inline constexpr const char* kGoldenHashName = "fnv1a64:wh-le32+rgba-f32le";
[[nodiscard]] std::uint64_t goldenHash(const Image& image);
[[nodiscard]] std::string hashHex(std::uint64_t hash);

// The golden test's bound, per channel: render and golden at most kGoldenUlps representable floats
// apart (ulpDistance). On one machine the
// reference is bit-exact (its tests prove thread-count independence and it uses no randomness), so
// the bound is 0 there; across CPUs and libm builds it may not be: GL-FACTS says nothing may
// depend on the last bit, and the reference's pow/exp/cos come from libm, whose results glibc
// documents to within a few ulps (1–2 for pow and cos on x86-64), and the compiler may contract
// a·b + c into one FMA. A pixel is a short chain of such operations rounded to float once at the
// end, so 4 ulps of the float result covers those differences while a real change to the
// reference (one term, one normal, one pixel of coverage) is millions of ulps away.
inline constexpr int kGoldenUlps = 4;

// The distance between a and b in float ulps (the count of representable floats between them;
// +0 and −0 are 0 apart). NaN against anything but the same NaN bits is "infinitely" far.
[[nodiscard]] std::int64_t ulpDistance(float a, float b);

struct GoldenMeta {
    std::string version;   // GLINT_VERSION of the glint that wrote it (git describe)
    std::string policy;    // Policy::name the image was rendered under
    std::string scene;     // the scene's key, e.g. "lighting/diffuse"
    int width = 0, height = 0;
    std::string hashName = kGoldenHashName;
    std::string hash;      // hashHex(goldenHash(image))
};

struct Golden {
    Image image;
    GoldenMeta meta;
};

// The scene's key: its path below the nearest ancestor directory named "scenes", without the
// extension ("scenes/lighting/diffuse.toml" → "lighting/diffuse"); for a file outside any scenes/
// tree, its parent directory's name and stem ("x/y/z.toml" → "y/z").
[[nodiscard]] std::string sceneKey(const std::string& scenePath);
// Why `key` cannot name a golden (empty, absolute, or with a ".." or "." component, which would
// reach outside the golden directory: `glint bless ../x.toml` has key "../x"); nullopt when it can.
// readGolden reports such a key as missing, writeGolden throws GoldenError.
[[nodiscard]] std::optional<std::string> sceneKeyProblem(const std::string& key);
[[nodiscard]] std::filesystem::path goldenImagePath(const std::filesystem::path& goldenDir, const std::string& key);
[[nodiscard]] std::filesystem::path goldenMetaPath(const std::filesystem::path& goldenDir, const std::string& key);
// The golden directory of this source tree (GLINT_SOURCE_DIR/golden).
[[nodiscard]] std::filesystem::path defaultGoldenDir();

// The policy goldens are rendered under: the conformant policy of llvmpipe, the default backend.
[[nodiscard]] Policy goldenPolicy();

enum class GoldenState {
    present,       // image and sidecar readable, the image's hash equals the sidecar's
    missing,       // no image (a sidecar alone counts as missing too)
    inconsistent,  // both exist but disagree (hash, size, scene or policy), or the sidecar is unreadable
};

struct GoldenLookup {
    GoldenState state = GoldenState::missing;
    std::optional<Golden> golden;  // present: both files; inconsistent: the image when readable
    std::string problem;           // missing / inconsistent: which file and why
};

[[nodiscard]] GoldenLookup readGolden(const std::filesystem::path& goldenDir, const std::string& key);

// Writes image then sidecar, each atomically; creates directories as needed. Never removes.
void writeGolden(const std::filesystem::path& goldenDir, const std::string& key, const Image& image,
                 const std::string& policyName);
// The sidecar alone (atomically), for an image already in place.
void writeGoldenMeta(const std::filesystem::path& file, const GoldenMeta& meta);
// Throws GoldenError naming the file: malformed JSON (a bad \u escape included), a missing or
// mistyped field, a width or height that is not a plain integer from 1 to kMaxFramebufferSide
// (64.9 and 6.4e1 are refused, not truncated).
[[nodiscard]] GoldenMeta readGoldenMeta(const std::filesystem::path& file);

// Temporaries of writeImage and writeGoldenMeta (".<stem>.tmp<pid>-<random>.<exr|json>",
// detail/temporary_file.h; and the older ".<stem>.tmp<pid>.<exr|json>") under goldenDir
// whose writing process no longer runs: what a killed bless leaves. Removed by removeStaleTemporaries,
// which returns what it removed. Only that naming pattern is ever touched.
[[nodiscard]] std::vector<std::filesystem::path> staleTemporaries(const std::filesystem::path& goldenDir);
std::vector<std::filesystem::path> removeStaleTemporaries(const std::filesystem::path& goldenDir);

struct GoldenDiff {
    bool sizeMatches = true;
    double maxError = 0, meanError = 0;  // absolute, over all channels
    std::int64_t maxUlps = 0;
    int worstX = 0, worstY = 0;          // window coordinates of the largest ulp distance
    glm::vec4 worstRender{0.0f}, worstGolden{0.0f};
    [[nodiscard]] bool identical() const { return sizeMatches && maxUlps == 0; }
    [[nodiscard]] bool withinBound() const { return sizeMatches && maxUlps <= kGoldenUlps; }
};
[[nodiscard]] GoldenDiff diffGolden(const Image& render, const Image& golden);

// Which side of a failed conformance check moved, judged by the reference's golden.
enum class MovedSide {
    notJudged,  // the scene passed, or there was nothing to judge (backend error)
    reference,  // the reference render differs from its golden beyond kGoldenUlps
    gl,         // the reference still equals its golden: GL's output changed
    noGolden,   // no usable golden (missing or inconsistent): cannot say
};
[[nodiscard]] const char* toString(MovedSide s);

struct GoldenJudgement {
    MovedSide side = MovedSide::notJudged;
    GoldenDiff diff;     // reference against golden (reference, gl)
    std::string detail;  // one sentence for the report
};

// On a failure: is the reference still what its golden says? `asWritten` is the scene as its file
// says (its own framebuffer, whatever a run overrides), which is what its golden holds under
// goldenPolicy(); the reference renders it once more that way.
[[nodiscard]] GoldenJudgement judgeGolden(const SceneDesc& asWritten, const std::filesystem::path& goldenDir);

}  // namespace glint::suite
