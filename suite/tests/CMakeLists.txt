# Unit tests of the suite: scene loading, comparator, image I/O, GL backends.
file(GLOB glint_suite_tests_sources CONFIGURE_DEPENDS *_test.cpp)
add_executable(glint_suite_tests ${glint_suite_tests_sources} support/gl_error_injection.cpp)
target_link_libraries(glint_suite_tests PRIVATE glint_suite glint_test_main glint_warnings)
# softpipe_rows_test.cpp checks the reference tests' emulation of softpipe's float planes
# (reference/tests/softpipe_emulation.h) against the driver itself.
target_include_directories(glint_suite_tests PRIVATE ${PROJECT_SOURCE_DIR}/reference/tests)
catch_discover_tests(glint_suite_tests PROPERTIES LABELS unit)
# Hidden from the all-tests run: gallium picks one driver per process, and the tests above
# create llvmpipe contexts. Each ctest entry is a process of its own.
catch_discover_tests(glint_suite_tests TEST_SPEC "[softpipe]" PROPERTIES LABELS unit)
# The scene budget's stress test (gigabytes, tens of seconds): label `stress`, not in the unit run.
catch_discover_tests(glint_suite_tests TEST_SPEC "[stress]" PROPERTIES LABELS stress)
# The EGL backends, each a driver of its own: the same one-process-per-entry rule.
foreach(backend egl-llvmpipe egl-softpipe zink-swiftshader)
  catch_discover_tests(glint_suite_tests TEST_SPEC "[${backend}]" TEST_SUFFIX "" PROPERTIES LABELS unit)
endforeach()
# The CLI tests (cli_errors, determinism, backend_fault) run the built `glint` as a child process.
target_compile_definitions(glint_suite_tests PRIVATE GLINT_CLI="$<TARGET_FILE:glint>")
add_dependencies(glint_suite_tests glint)

# glint_fault_cli: the `glint` command line with a GL error injected on request (the backend_fault
# test), a test build so that the production `glint` carries no test hook. The same sources as
# `glint`; every call of glint::suite::makeBackend(std::string_view) is redirected by the linker
# to support/cli_gl_error_injection.cpp, which wraps the real one.
file(GLOB glint_fault_cli_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tools/*.cpp)
add_executable(glint_fault_cli ${glint_fault_cli_sources} support/cli_gl_error_injection.cpp support/gl_error_injection.cpp)
target_include_directories(glint_fault_cli PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(glint_fault_cli PRIVATE glint_suite CLI11::CLI11 glint_warnings)
target_compile_definitions(glint_fault_cli PRIVATE $<TARGET_PROPERTY:glint,COMPILE_DEFINITIONS>)
target_link_options(glint_fault_cli PRIVATE
  "LINKER:--wrap=_ZN5glint5suite11makeBackendESt17basic_string_viewIcSt11char_traitsIcEE")
target_compile_definitions(glint_suite_tests PRIVATE GLINT_FAULT_CLI="$<TARGET_FILE:glint_fault_cli>")
add_dependencies(glint_suite_tests glint_fault_cli)
add_subdirectory(mutation)

# Passing tests leave nothing in the system temporary directory (catch_main.cpp redirects TMPDIR
# to a directory of the run and removes it): run the golden tests under a fresh TMPDIR, which must
# be empty afterwards (rmdir fails otherwise).
add_test(NAME suite.tests_leave_nothing_in_the_temporary_directory
         COMMAND sh -c "d=$(mktemp -d) && TMPDIR=\"$d\" \"$0\" '[unit][golden]' >/dev/null && rmdir \"$d\""
                 $<TARGET_FILE:glint_suite_tests>)
set_tests_properties(suite.tests_leave_nothing_in_the_temporary_directory PROPERTIES LABELS unit)
