# The `glint` command line.
file(GLOB glint_cli_sources CONFIGURE_DEPENDS *.cpp)
add_executable(glint ${glint_cli_sources})
target_link_libraries(glint PRIVATE glint_suite CLI11::CLI11 glint_warnings)
# The GL stack --version names: OSMesa's pkg-config version (its API version) and, on Debian, the
# Mesa package it came from, both as found at configure time.
execute_process(COMMAND dpkg-query -W -f=\${Version} libosmesa6
                OUTPUT_VARIABLE glint_mesa_package ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
set(glint_gl_stack "OSMesa ${OSMESA_VERSION} (pkg-config osmesa)")
if(glint_mesa_package)
  string(APPEND glint_gl_stack ", Mesa ${glint_mesa_package} (Debian libosmesa6)")
endif()
target_compile_definitions(glint PRIVATE GLINT_GL_STACK="${glint_gl_stack}")
