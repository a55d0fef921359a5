# Unit tests of the suite: scene loading, comparator, image I/O, GL backends.
file(GLOB glint_suite_tests_sources CONFIGURE_DEPENDS *_test.cpp)
add_executable(glint_suite_tests ${glint_suite_tests_sources})
target_link_libraries(glint_suite_tests PRIVATE glint_suite glint_test_main glint_warnings)
catch_discover_tests(glint_suite_tests PROPERTIES LABELS unit)
# Hidden from the all-tests run: gallium picks one driver per process, and the tests above
# create llvmpipe contexts. Each ctest entry is a process of its own.
catch_discover_tests(glint_suite_tests TEST_SPEC "[softpipe]" PROPERTIES LABELS unit)
# The CLI tests (cli_errors, determinism, backend_fault) run the built `glint` as a child process.
target_compile_definitions(glint_suite_tests PRIVATE GLINT_CLI="$<TARGET_FILE:glint>")
add_dependencies(glint_suite_tests glint)
