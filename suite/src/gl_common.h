// What the GL contexts and the scene drawer share: loading GlApi, reading GL errors and strings.
#pragma once

#include "glint/suite/backend.h"
#include "glint/suite/gl_context.h"

#include <fmt/format.h>

#include <string>
#include <string_view>

namespace glint::suite {

// Fills `api` from `getProc("glName")` (OSMesaGetProcAddress, eglGetProcAddress). A missing
// required entry point makes the context unusable: BackendUnavailable naming it.
template <class GetProc> GlApi loadGlApi(GetProc getProc, std::string_view context) {
    GlApi api;
    const auto need = [&](auto& fn, const char* name) {
        fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(getProc(name));
        if (!fn) throw BackendUnavailable(fmt::format("{}: the context has no {}", context, name));
    };
#define GLINT_LOAD11(f) need(api.f, "gl" #f);
#define GLINT_LOAD(f, type) need(api.f, "gl" #f);
    GLINT_GL11_FUNCTIONS(GLINT_LOAD11)
    GLINT_GL_LATER_FUNCTIONS(GLINT_LOAD)
#undef GLINT_LOAD11
#undef GLINT_LOAD
    api.ProvokingVertex = reinterpret_cast<PFNGLPROVOKINGVERTEXPROC>(getProc("glProvokingVertex"));
    return api;
}

// Collects every pending GL error (GL may queue several) and throws BackendError naming the codes
// and `site`, the calls after which they were found.
void checkGl(const GlApi& gl, std::string_view site);

// glGetString(e) as a string; "" where GL returns null.
[[nodiscard]] std::string glString(const GlApi& gl, GLenum e);

}  // namespace glint::suite
