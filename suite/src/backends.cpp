// The backends by name: which kind of context, which driver environment, and which GL_RENDERER
// proves the driver is the one asked for.
//
// The environment is set in this process before its first context, because that is when Mesa
// reads it: gallium creates one screen per process and reads GALLIUM_DRIVER then, and the Vulkan
// loader under zink reads VK_ICD_FILENAMES when zink creates its instance. Measured traps (Debian
// 12, Mesa 22.3.6): MESA_LOADER_DRIVER_OVERRIDE=zink alone fails (on Mesa 25.0 an override may
// silently give llvmpipe instead), so the named variants clear it and go through the software
// loader (LIBGL_ALWAYS_SOFTWARE=1) with GALLIUM_DRIVER; OSMesa with GALLIUM_DRIVER=zink
// segfaults, so zink is reached through EGL only.
#include "contexts.h"
#include "gl_common.h"

#include <glint/suite/backend.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <mutex>

namespace glint::suite {
namespace {

enum class ContextKind { osmesa, egl };

struct EnvSetting {
    const char* name;
    const char* value;  // nullptr: unset
};

struct BackendSpec {
    std::string_view name;
    ContextKind kind;
    std::vector<EnvSetting> environment;
    std::string_view rendererPrefix;    // GL_RENDERER must start with this ("": any renderer)
    std::string_view rendererContains;  // … and contain this (case-insensitive; "": no condition)
    std::string_view expected;          // the driver, in words, for the refusal
};

// Where SwiftShader's Vulkan driver describes itself: $GLINT_SWIFTSHADER_ICD, else what CMake
// found in Debian's chromium-common (`dpkg -L chromium-common`) at configure time.
std::string swiftshaderIcd() {
    if (const char* e = std::getenv("GLINT_SWIFTSHADER_ICD"); e && *e) return e;
#ifdef GLINT_SWIFTSHADER_ICD
    return GLINT_SWIFTSHADER_ICD;
#else
    return {};
#endif
}

const std::vector<BackendSpec>& catalogue() {
    static const std::vector<BackendSpec> specs = {
        {"osmesa", ContextKind::osmesa, {{"GALLIUM_DRIVER", "llvmpipe"}}, "llvmpipe", "", "llvmpipe"},
        {"osmesa-softpipe", ContextKind::osmesa, {{"GALLIUM_DRIVER", "softpipe"}}, "softpipe", "", "softpipe"},
        {"egl", ContextKind::egl, {}, "", "", "whatever the system's EGL gives"},
        {"egl-llvmpipe",
         ContextKind::egl,
         {{"LIBGL_ALWAYS_SOFTWARE", "1"}, {"GALLIUM_DRIVER", "llvmpipe"}, {"MESA_LOADER_DRIVER_OVERRIDE", nullptr}},
         "llvmpipe",
         "",
         "llvmpipe"},
        {"egl-softpipe",
         ContextKind::egl,
         {{"LIBGL_ALWAYS_SOFTWARE", "1"}, {"GALLIUM_DRIVER", "softpipe"}, {"MESA_LOADER_DRIVER_OVERRIDE", nullptr}},
         "softpipe",
         "",
         "softpipe"},
        // Lavapipe's Vulkan device calls itself llvmpipe: zink's renderer is "zink (llvmpipe …)".
        // The Vulkan loader sees every installed driver; LIBGL_ALWAYS_SOFTWARE makes zink take a
        // CPU device. $GLINT_LAVAPIPE_ICD, where set, names the one driver (applyEnvironment).
        {"zink-lavapipe",
         ContextKind::egl,
         {{"LIBGL_ALWAYS_SOFTWARE", "1"},
          {"GALLIUM_DRIVER", "zink"},
          {"MESA_LOADER_DRIVER_OVERRIDE", nullptr},
          {"VK_ICD_FILENAMES", nullptr},
          {"VK_DRIVER_FILES", nullptr}},
         "zink",
         "llvmpipe",
         "zink on lavapipe"},
        // VK_ICD_FILENAMES and VK_DRIVER_FILES (its newer name, which wins where both are set) are
        // filled in by applyEnvironment.
        {"zink-swiftshader",
         ContextKind::egl,
         {{"LIBGL_ALWAYS_SOFTWARE", "1"},
          {"GALLIUM_DRIVER", "zink"},
          {"MESA_LOADER_DRIVER_OVERRIDE", nullptr},
          {"VK_ICD_FILENAMES", ""},
          {"VK_DRIVER_FILES", ""}},
         "zink",
         "swiftshader",
         "zink on SwiftShader"},
    };
    return specs;
}

void applyEnvironment(const BackendSpec& spec) {
    std::string icd;
    // A lavapipe other than the installed one (tools/mesa_next.sh: the unpacked Mesa's), named by
    // its ICD file; unset, the Vulkan loader finds the installed drivers.
    const char* lavapipe = std::getenv("GLINT_LAVAPIPE_ICD");
    if (spec.name == "zink-lavapipe" && lavapipe && *lavapipe) {
        if (!std::filesystem::exists(lavapipe))
            throw BackendUnavailable(
                fmt::format("{}: GLINT_LAVAPIPE_ICD names \"{}\", which does not exist", spec.name, lavapipe));
        icd = lavapipe;
    }
    if (spec.name == "zink-swiftshader") {
        icd = swiftshaderIcd();
        if (icd.empty() || !std::filesystem::exists(icd))
            throw BackendUnavailable(fmt::format(
                "{}: SwiftShader's Vulkan driver is not installed (looked for vk_swiftshader_icd.json at \"{}\"; "
                "install Debian's chromium-common and re-run cmake, or set GLINT_SWIFTSHADER_ICD)",
                spec.name, icd));
    }
    for (const EnvSetting& e : spec.environment) {
        const bool icdEntry = std::string_view(e.name) == "VK_ICD_FILENAMES" || std::string_view(e.name) == "VK_DRIVER_FILES";
        if (icdEntry && !icd.empty()) setenv(e.name, icd.c_str(), 1);
        else if (!e.value) unsetenv(e.name);
        else setenv(e.name, *e.value ? e.value : icd.c_str(), 1);
    }
}

std::string lower(std::string_view s) {
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return out;
}

// Whether GL_VERSION names the Mesa release $GLINT_EXPECT_GL_VERSION asks for ("Mesa 25.0.7"; unset
// or empty: any). Set by tools/mesa_next.sh, whose unpacked Mesa is reached through library
// paths: a path that does not lead there falls back to the installed Mesa without a word, and
// only GL_VERSION tells. The text must end where a version number ends ("Mesa 25.0.7" is not
// "Mesa 25.0.70").
bool versionIs(const std::string& version, std::string_view expected) {
    for (std::size_t at = version.find(expected); at != std::string::npos; at = version.find(expected, at + 1)) {
        const std::size_t end = at + expected.size();
        if (end == version.size() || !(std::isdigit(static_cast<unsigned char>(version[end])) || version[end] == '.'))
            return true;
    }
    return false;
}

bool rendererIs(const BackendSpec& spec, const std::string& renderer) {
    if (!spec.rendererPrefix.empty() && renderer.rfind(spec.rendererPrefix, 0) != 0) return false;
    return spec.rendererContains.empty() || lower(renderer).find(lower(spec.rendererContains)) != std::string::npos;
}

std::mutex gProcessMutex;
std::string gProcessBackend;  // the backend whose environment this process was given; empty before

const BackendSpec& specOf(std::string_view name) {
    for (const BackendSpec& s : catalogue())
        if (s.name == name) return s;
    throw std::invalid_argument(
        fmt::format("unknown backend \"{}\" (known: {})", name, fmt::join(backendNames(), ", ")));
}

}  // namespace

std::vector<std::string> backendNames() {
    std::vector<std::string> names;
    for (const BackendSpec& s : catalogue()) names.emplace_back(s.name);
    return names;
}

std::unique_ptr<GlContext> makeContext(std::string_view name) {
    const BackendSpec& spec = specOf(name);
    {
        const std::lock_guard lock(gProcessMutex);
        if (gProcessBackend.empty()) {
            applyEnvironment(spec);
            gProcessBackend = spec.name;
        } else if (gProcessBackend != spec.name) {
            throw BackendUnavailable(fmt::format(
                "{}: this process already created a {} context; gallium picks one driver per process (at the "
                "first context), so run {} in its own process",
                spec.name, gProcessBackend, spec.name));
        }
    }
    std::unique_ptr<GlContext> context =
        spec.kind == ContextKind::osmesa ? makeOsmesaContext(std::string(spec.name)) : makeEglContext(std::string(spec.name));
    if (!rendererIs(spec, context->renderer()))
        throw BackendUnavailable(fmt::format("{}: GL_RENDERER is \"{}\" (GL_VERSION \"{}\"), expected {}", spec.name,
                                             context->renderer(), context->version(), spec.expected));
    if (const char* want = std::getenv("GLINT_EXPECT_GL_VERSION"); want && *want && !versionIs(context->version(), want))
        throw BackendUnavailable(fmt::format("{}: GL_VERSION is \"{}\" (GL_RENDERER \"{}\"), expected {} "
                                             "(GLINT_EXPECT_GL_VERSION)",
                                             spec.name, context->version(), context->renderer(), want));
    return context;
}

std::unique_ptr<Backend> makeBackend(std::string_view name) { return makeGlBackend(makeContext(name)); }

}  // namespace glint::suite
