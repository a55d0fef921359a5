// Linked only into glint_fault_cli, a test build of the `glint` command line: the same objects as
// `glint`, linked with `-Wl,--wrap=<makeBackend>`, so that every makeBackend the CLI calls lands
// here. With GLINT_TEST_INJECT_GL_ERROR=<part of a scene path> set, the backend is the
// GL-error-injecting one (gl_error_injection.h); unset or empty, it is the real one. The production
// `glint` contains neither this file nor the variable.
#include "gl_error_injection.h"

#include <cstdlib>

using glint::suite::Backend;

// The mangled name of glint::suite::makeBackend(std::string_view), which CMake passes to --wrap.
extern "C" std::unique_ptr<Backend> __real__ZN5glint5suite11makeBackendESt17basic_string_viewIcSt11char_traitsIcEE(
    std::string_view name);

extern "C" std::unique_ptr<Backend> __wrap__ZN5glint5suite11makeBackendESt17basic_string_viewIcSt11char_traitsIcEE(
    std::string_view name) {
    const char* part = std::getenv("GLINT_TEST_INJECT_GL_ERROR");
    if (!part || !*part) return __real__ZN5glint5suite11makeBackendESt17basic_string_viewIcSt11char_traitsIcEE(name);
    return glint::test::makeGlErrorInjectingBackend(name, part);
}
