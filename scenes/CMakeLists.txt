# The conformance catalogue under ctest: one entry per scene × backend × framebuffer format, each
# its own process (gallium chooses its driver once per process, at the first context; glint sets
# the backend's driver environment itself before that). Labels: `conformance` and the backend's
# name for the Mesa backends (osmesa, osmesa-softpipe, egl-llvmpipe; egl-softpipe and zink-lavapipe
# as one whole-catalogue entry each, below), `swiftshader` alone for
# zink-swiftshader, so `ctest -L conformance` leaves it out and `ctest -L swiftshader` runs it.
# The llvmpipe float entries (conformance.osmesa.float.*) check every draw path (`--draw all`:
# glBegin/glEnd, glDrawArrays, glDrawElements, buffer objects), each against the same reference.
# A backend whose driver is missing makes `glint check` exit 3 with the reason ("backend
# unavailable: …"): ctest counts that as a skip and shows the output, never as a pass. A context
# lost in the middle of a run is that scene's BACKEND-ERROR, exit 1, a failure. Each entry writes
# its report (page and images) to build/<preset>/report/<entry>/, for CI to keep.
file(GLOB_RECURSE glint_scenes CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} *.toml)
set(glint_backends osmesa osmesa-softpipe egl-llvmpipe zink-swiftshader)
set(glint_labels_osmesa conformance osmesa)
set(glint_labels_osmesa-softpipe conformance osmesa-softpipe)
set(glint_labels_egl-llvmpipe conformance egl-llvmpipe)
set(glint_labels_zink-swiftshader swiftshader)

# Known failures of a backend are [[fail]] entries of its expectations (suite/expectations/), not
# ctest properties: glint reports them XFAIL, and XPASS-stale (a failure) once they pass.

foreach(scene IN LISTS glint_scenes)
  string(REGEX REPLACE "\\.toml$" "" name "${scene}")
  string(REPLACE "/" "." name "${name}")
  foreach(backend IN LISTS glint_backends)
    foreach(fb float rgba8)
      set(test conformance.${backend}.${fb}.${name})
      set(draw "")
      if(backend STREQUAL "osmesa" AND fb STREQUAL "float")
        set(draw --draw all)
      endif()
      add_test(NAME ${test}
               COMMAND glint check ${CMAKE_CURRENT_SOURCE_DIR}/${scene} --backend ${backend}
                       --framebuffer ${fb} ${draw} --report ${CMAKE_BINARY_DIR}/report/${test})
      # One llvmpipe thread per entry: ctest runs entries in parallel already.
      set_tests_properties(${test} PROPERTIES
        LABELS "${glint_labels_${backend}}"
        ENVIRONMENT "LP_NUM_THREADS=1"
        SKIP_RETURN_CODE 3)
    endforeach()
  endforeach()
endforeach()

# egl-softpipe and zink-lavapipe: one entry per backend and framebuffer format for the whole
# catalogue (one process, one context, one worker), not one per scene: their verdicts equal
# softpipe's and llvmpipe's (README, Backends), so these guard the backends' plumbing (driver
# environment, renderer check, FBO fill convention, zink's quads) at a fraction of 296 process
# starts each. Measured on the loaded 2-core build machine: 12 to 30 s an entry, 80 s of test time
# and 41 s wall for the four at ctest -j2. A missing driver
# (no lavapipe ICD, no EGL) is exit 3, a skip with the reason.
foreach(backend egl-softpipe zink-lavapipe)
  foreach(fb float rgba8)
    set(test conformance.${backend}.${fb}.catalogue)
    add_test(NAME ${test}
             COMMAND glint check ${CMAKE_CURRENT_SOURCE_DIR} --backend ${backend} --framebuffer ${fb}
                     --jobs 1 --report ${CMAKE_BINARY_DIR}/report/${test})
    set_tests_properties(${test} PROPERTIES
      LABELS "conformance;${backend}"
      ENVIRONMENT "LP_NUM_THREADS=1"
      SKIP_RETURN_CODE 3)
  endforeach()
endforeach()

# Issue 14's sharpness goal, one whole-catalogue entry per driver: every scene's largest per-pixel
# τ within max(20 × its largest observed error, 2e-5) (tools/tau_ratio.py), float; the scenes still
# over it are named in tools/tau_ratio_known.txt, and one named there that is no longer over fails
# the entry too, so the list can only shrink. A few seconds each.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  foreach(backend osmesa osmesa-softpipe)
    set(test sharpness.${backend}.tau_within_20x_observed)
    add_test(NAME ${test}
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/tau_ratio.py --glint $<TARGET_FILE:glint>
                     --backend ${backend} --known ${PROJECT_SOURCE_DIR}/tools/tau_ratio_known.txt --fail
                     ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(${test} PROPERTIES LABELS "conformance;sharpness;${backend}"
                         ENVIRONMENT "LP_NUM_THREADS=1" SKIP_RETURN_CODE 3)
  endforeach()
else()
  message(STATUS "python3 not found: the sharpness.*.tau_within_20x_observed entries are not registered")
endif()

# Mesa 25.0.7 (tools/run mesa-next): the scenes whose verdicts or GL images differ from 22.3.6's,
# on the five backends, float and rgba8, every draw path, against suite/expectations/mesa-25/. It
# fetches nothing (--no-fetch): where build/mesa-next/ holds no unpacked Mesa (CI, a fresh
# checkout) it is exit 3, a skip that says to run tools/run mesa-next.
add_test(NAME mesa_next.changed_scenes
         COMMAND env GLINT=$<TARGET_FILE:glint> ${CMAKE_SOURCE_DIR}/tools/mesa_next.sh --no-fetch
                 ${CMAKE_CURRENT_SOURCE_DIR}/material/back_color_material_back.toml
                 ${CMAKE_CURRENT_SOURCE_DIR}/material/back_color_material_front.toml
                 ${CMAKE_CURRENT_SOURCE_DIR}/material_changes/back_face.toml
                 ${CMAKE_CURRENT_SOURCE_DIR}/phong/two_side_color_material.toml
                 ${CMAKE_CURRENT_SOURCE_DIR}/lighting/attenuation_constant.toml
                 ${CMAKE_CURRENT_SOURCE_DIR}/hard/vertex_at_light.toml)
set_tests_properties(mesa_next.changed_scenes PROPERTIES LABELS mesa-next SKIP_RETURN_CODE 3 PROCESSORS 2)
