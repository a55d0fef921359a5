# The mutation self-test (issue 14): libglint_mutate.so injects one driver bug (mutants.h) into
# the GL calls of `glint check` (LD_PRELOAD, interposer.cpp); glint_mutation (runner.cpp) runs the
# catalogue under each and asserts that glint catches them. ctest label `mutation`; rerun the
# table alone with `build/default/suite/tests/mutation/glint_mutation --table`.
#
# Not under a sanitizer build: an ASan runtime cannot be preloaded after the process starts, and
# the interposer would have to be loaded before it (the asan preset runs -L 'unit|stability' only).
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  return()
endif()

add_library(glint_mutate SHARED interposer.cpp)
# Only the GL, EGL and OSMesa headers: the driver is reached with dlsym(RTLD_NEXT), never linked.
target_include_directories(glint_mutate PRIVATE $<TARGET_PROPERTY:PkgConfig::OSMESA,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(glint_mutate PRIVATE ${CMAKE_DL_LIBS} glint_warnings)
set_target_properties(glint_mutate PROPERTIES CXX_VISIBILITY_PRESET hidden)

add_executable(glint_mutation runner.cpp)
target_link_libraries(glint_mutation PRIVATE glint_suite CLI11::CLI11 glint_warnings)
target_compile_definitions(glint_mutation PRIVATE GLINT_CLI="$<TARGET_FILE:glint>"
                                                  GLINT_MUTATE_LIB="$<TARGET_FILE:glint_mutate>")
add_dependencies(glint_mutation glint glint_mutate)

# Two checks side by side (PROCESSORS 2); exit 3 (backend unavailable) is a skip.
add_test(NAME mutation.osmesa COMMAND glint_mutation --jobs 2)
set_tests_properties(mutation.osmesa PROPERTIES LABELS mutation PROCESSORS 2 TIMEOUT 900 SKIP_RETURN_CODE 3)
