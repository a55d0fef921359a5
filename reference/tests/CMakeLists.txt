# Catch2's main, compiled once and shared by every test executable.
add_library(glint_test_main STATIC catch_main.cpp)
target_link_libraries(glint_test_main PUBLIC Catch2::Catch2)

# Unit tests of the reference: each term, each normal method, each Policy field.
file(GLOB glint_reference_tests_sources CONFIGURE_DEPENDS *_test.cpp)
add_executable(glint_reference_tests ${glint_reference_tests_sources})
target_link_libraries(glint_reference_tests PRIVATE glint_reference glint_test_main glint_warnings)
catch_discover_tests(glint_reference_tests PROPERTIES LABELS unit)
