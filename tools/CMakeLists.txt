# The `glint` command line.
file(GLOB glint_cli_sources CONFIGURE_DEPENDS *.cpp)
add_executable(glint ${glint_cli_sources})
target_link_libraries(glint PRIVATE glint_suite CLI11::CLI11 glint_warnings)
