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

# Two checks side by side (PROCESSORS 2): about 300 runs of the catalogue, 490 CPU-seconds on the
# build machine (~4 min on 2 idle cores; the timeout leaves room for a shared machine). Exit 3
# (backend unavailable) is a skip.
add_test(NAME mutation.osmesa COMMAND glint_mutation --jobs 2)
set_tests_properties(mutation.osmesa PROPERTIES LABELS mutation PROCESSORS 2 TIMEOUT 1800 SKIP_RETURN_CODE 3)

# The interposer on its own, one scene each: a mutant reaches GL (the scene that exercises it
# fails), and a name that is no mutant stops the run (exit 97) instead of running unmutated.
add_test(NAME mutation.interposer.mutant_reaches_gl
         COMMAND ${CMAKE_COMMAND} -E env LD_PRELOAD=$<TARGET_FILE:glint_mutate> GLINT_MUTANT=state.light_ambient_dropped
                 $<TARGET_FILE:glint> check ${PROJECT_SOURCE_DIR}/scenes/lighting/light_ambient.toml)
add_test(NAME mutation.interposer.unmutated_passes
         COMMAND ${CMAKE_COMMAND} -E env LD_PRELOAD=$<TARGET_FILE:glint_mutate>
                 $<TARGET_FILE:glint> check ${PROJECT_SOURCE_DIR}/scenes/lighting/light_ambient.toml)
add_test(NAME mutation.interposer.unknown_mutant_stops_the_run
         COMMAND ${CMAKE_COMMAND} -E env LD_PRELOAD=$<TARGET_FILE:glint_mutate> GLINT_MUTANT=no.such_mutant
                 $<TARGET_FILE:glint> check ${PROJECT_SOURCE_DIR}/scenes/lighting/light_ambient.toml)
set_tests_properties(mutation.interposer.mutant_reaches_gl PROPERTIES LABELS mutation
                     PASS_REGULAR_EXPRESSION "FAIL +[^\n]*lighting/light_ambient")
set_tests_properties(mutation.interposer.unmutated_passes PROPERTIES LABELS mutation ENVIRONMENT LP_NUM_THREADS=1)
set_tests_properties(mutation.interposer.unknown_mutant_stops_the_run PROPERTIES LABELS mutation
                     PASS_REGULAR_EXPRESSION "glint-mutation: GLINT_MUTANT=no.such_mutant: no such mutant")

# Issue 14's negative control for the per-pixel τ: GL_SHININESS × (1 ± 2^-9), a 0.195 % change,
# must FAIL in float on a Gouraud and on a Phong sphere, on llvmpipe and on softpipe (it failed
# before the per-pixel pow and lighting terms too; these keep the τ from growing past it).
foreach(backend osmesa osmesa-softpipe)
  foreach(scene gouraud_sphere phong_sphere)
    foreach(sign + -)
      if(sign STREQUAL "+")
        set(name plus)
      else()
        set(name minus)
      endif()
      set(test mutation.shininess_${name}_2pow-9.${backend}.${scene})
      add_test(NAME ${test}
               COMMAND ${CMAKE_COMMAND} -E env LD_PRELOAD=$<TARGET_FILE:glint_mutate> GLINT_MUTANT=ladder:shininess:${sign}9
                       $<TARGET_FILE:glint> check ${PROJECT_SOURCE_DIR}/scenes/shading/${scene}.toml --backend ${backend}
                       --framebuffer float)
      set_tests_properties(${test} PROPERTIES LABELS "mutation;sharpness" ENVIRONMENT LP_NUM_THREADS=1
                           PASS_REGULAR_EXPRESSION "FAIL +[^\n]*shading/${scene}")
    endforeach()
  endforeach()
endforeach()
