# Catch2's main, compiled once and shared by every test executable.
add_library(glint_test_main STATIC catch_main.cpp)
target_link_libraries(glint_test_main PUBLIC Catch2::Catch2)

# Unit tests of the reference: each term, each normal method, each Policy field.
file(GLOB glint_reference_tests_sources CONFIGURE_DEPENDS *_test.cpp)
add_executable(glint_reference_tests ${glint_reference_tests_sources})
target_link_libraries(glint_reference_tests PRIVATE glint_reference glint_test_main glint_warnings)
# The renderer's internals (src/pipeline, src/runtime) are tested where no image can show them.
target_include_directories(glint_reference_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
catch_discover_tests(glint_reference_tests PROPERTIES LABELS unit)

# The stability catalogue (issue 7): one test case per hard input, each printing its measured error
# and bound; GLINT_STABILITY_JSON=path writes them as a JSON array.
file(GLOB glint_stability_tests_sources CONFIGURE_DEPENDS stability/*.cpp)
add_executable(glint_stability_tests ${glint_stability_tests_sources})
target_link_libraries(glint_stability_tests PRIVATE glint_reference glint_test_main glint_warnings)
catch_discover_tests(glint_stability_tests PROPERTIES LABELS stability)
