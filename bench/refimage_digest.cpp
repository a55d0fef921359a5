// glint_refimage_digest: a digest of everything the reference renders for each scene, to show
// that a change meant to be behaviour-preserving (a speed-up, a refactoring) is: run it before
// and after, and diff the two outputs. Not a test; a developer's instrument.
//
// Per scene, profile (Policy::profile, and its conformant() twin where it differs), framebuffer
// (float32, rgba8), shade model (flat, smooth, phong: the scene's own one overridden), pipeline
// (specialized, general) and thread count, one line with a 64-bit FNV-1a hash of each part of the
// RefImage separately — colour, coverage, candidates (with their CSR offsets), the unrounded
// values, the per-pixel sensitivity and the decision ranges — so that a diff says which part
// moved, not only that something did.
//
//   glint_refimage_digest [--threads 2] [--shade flat,smooth,phong]
//                         [--profiles spec,mesa-llvmpipe,mesa-softpipe] PATH...
//
// (the defaults in brackets: about 40 s for scenes/ on an idle 2-core machine; --threads 1,3 adds the
// determinism across thread counts, --profiles any of Policy::profileNames()).
//
// A PATH is a scene file or a directory searched for *.toml (sorted). A file that does not load
// is reported as such (its error on stderr) and does not stop the run.

#include "glint/reference/render.h"
#include "glint/reference/policy.h"
#include "glint/suite/scene_loader.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>
#include <type_traits>
#include <vector>

namespace {

using namespace glint;

class Fnv1a {
public:
    void bytes(const void* data, std::size_t size) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < size; ++i) {
            state_ ^= p[i];
            state_ *= 0x100000001b3ULL;
        }
    }
    template <class T>
    void vector(const std::vector<T>& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        const std::uint64_t n = v.size();
        bytes(&n, sizeof n);
        bytes(v.data(), v.size() * sizeof(T));
    }
    [[nodiscard]] std::uint64_t value() const { return state_; }

private:
    std::uint64_t state_ = 0xcbf29ce484222325ULL;
};

template <class... V>
std::uint64_t digest(const V&... vectors) {
    Fnv1a h;
    (h.vector(vectors), ...);
    return h.value();
}

std::vector<std::filesystem::path> scenePaths(const std::vector<std::string>& args) {
    std::vector<std::filesystem::path> out;
    for (const auto& arg : args) {
        if (std::filesystem::is_directory(arg)) {
            std::vector<std::filesystem::path> found;
            for (const auto& entry : std::filesystem::recursive_directory_iterator(arg))
                if (entry.is_regular_file() && entry.path().extension() == ".toml") found.push_back(entry.path());
            std::sort(found.begin(), found.end());
            out.insert(out.end(), found.begin(), found.end());
        } else {
            out.emplace_back(arg);
        }
    }
    return out;
}

struct NamedPolicy {
    std::string label;
    Policy policy;
};

std::vector<NamedPolicy> policies(const std::vector<std::string>& names) {
    std::vector<NamedPolicy> out;
    for (const auto& name : names) {
        auto profile = Policy::profile(name);
        if (!profile) throw std::runtime_error(fmt::format("unknown profile '{}' (one of: {})", name,
                                                           fmt::join(Policy::profileNames(), ", ")));
        out.push_back({name, *profile});
        if (name != "spec") out.push_back({name + "/conformant", Policy::conformant(*profile)});
    }
    return out;
}

const char* shadeName(ShadeModel m) {
    switch (m) {
        case ShadeModel::flat: return "flat";
        case ShadeModel::smooth: return "smooth";
        case ShadeModel::phong: return "phong";
    }
    return "?";
}

}  // namespace

int main(int argc, char** argv) try {
    CLI::App app{"Digest of every part of the reference's RefImage per scene, profile, framebuffer, shading, "
                 "pipeline and thread count: diff the output before and after a change"};
    std::vector<std::string> paths;
    std::vector<int> threads{2};
    std::vector<std::string> shades{"flat", "smooth", "phong"};
    std::vector<std::string> profileNames{"spec", "mesa-llvmpipe", "mesa-softpipe"};
    app.add_option("paths", paths, "scene files or directories")->required();
    app.add_option("--threads", threads, "thread counts")->delimiter(',');
    app.add_option("--shade", shades, "shade models to force")
        ->delimiter(',')
        ->check(CLI::IsMember({"flat", "smooth", "phong"}));
    app.add_option("--profiles", profileNames, "policy profiles")->delimiter(',');
    CLI11_PARSE(app, argc, argv);

    const auto named = policies(profileNames);
    int failed = 0;
    Renderer renderer;
    RefImage image;
    for (const auto& path : scenePaths(paths)) {
        SceneDesc scene;
        try {
            scene = suite::loadScene(path);
        } catch (const std::exception& e) {
            fmt::print("{} does-not-load\n", path.string());
            fmt::print(stderr, "{}\n", e.what());
            ++failed;
            continue;
        }
        for (const auto& shade : shades) {
            scene.shadeModel = shade == "flat" ? ShadeModel::flat : shade == "smooth" ? ShadeModel::smooth : ShadeModel::phong;
            for (const auto format : {FramebufferFormat::float32, FramebufferFormat::rgba8}) {
                scene.framebuffer = format;
                for (const auto& [label, policy] : named)
                    for (const bool general : {false, true})
                        for (const int t : threads) {
                            const std::string config =
                                fmt::format("{} {} {} {} {} t{}", path.string(), label,
                                            format == FramebufferFormat::rgba8 ? "rgba8" : "float",
                                            shadeName(scene.shadeModel), general ? "general" : "specialized", t);
                            try {
                                renderer.render(scene, policy, {t, general}, image);
                            } catch (const std::exception& e) {
                                // A combination the reference refuses (a texture forced to flat shading):
                                // what it says is part of the digest.
                                fmt::print("{} refused: {}\n", config, e.what());
                                continue;
                            }
                            fmt::print("{} color {:016x} coverage {:016x} candidates {:016x} unrounded {:016x} "
                                       "sensitivity {:016x} ranges {:016x}\n",
                                       config,
                                       digest(image.color.pixels), digest(image.coverage),
                                       digest(image.candidateBegin, image.candidates),
                                       digest(image.unrounded, image.unroundedCandidates), digest(image.sensitivity, image.candidateSensitivity),
                                       digest(image.ranges));
                        }
            }
        }
    }
    return failed == 0 ? 0 : 1;
} catch (const std::exception& e) {
    fmt::print(stderr, "glint_refimage_digest: {}\n", e.what());
    return 2;
}
