# The conformance catalogue under ctest: one entry per scene × backend × framebuffer format, each
# its own process (gallium chooses its driver once per process, at the first context; glint sets
# the backend's driver environment itself before that). Labels: `conformance` and the backend's
# name for the Mesa backends (osmesa, osmesa-softpipe, egl-llvmpipe), `swiftshader` alone for
# zink-swiftshader, so `ctest -L conformance` leaves it out and `ctest -L swiftshader` runs it.
# A backend whose driver is missing makes `glint check` exit 3 with the reason ("backend
# unavailable: …"): ctest counts that as a skip and shows the output, never as a pass. A context
# lost in the middle of a run is that scene's BACKEND-ERROR, exit 1, a failure.
file(GLOB_RECURSE glint_scenes CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} *.toml)
set(glint_backends osmesa osmesa-softpipe egl-llvmpipe zink-swiftshader)
set(glint_labels_osmesa conformance osmesa)
set(glint_labels_osmesa-softpipe conformance osmesa-softpipe)
set(glint_labels_egl-llvmpipe conformance egl-llvmpipe)
set(glint_labels_zink-swiftshader swiftshader)

# Known failures of zink-swiftshader that no policy models yet (README.md, "SwiftShader"); each
# entry must keep failing the comparison (a FAIL line for that scene; a crash, a backend error or a
# pass fails the ctest entry, so a fixed one is noticed):
# - hard/near_zero_w*: a triangle clipped at the near plane with one vertex at w → 0 comes out as
#   inf/NaN (float) or (1, 1, 0, 0) (rgba8) on every pixel it covers; probes with that vertex at
#   eye z = −1e-4 … −0.09 differ from the reference by 3.6e-4 … 5.5e-5, beyond τ, so SwiftShader's
#   clipped attributes lose precision as w shrinks.
# - surfaces/metaballs (float): one interior pixel 2.5e-4 away (τ 2.8e-5), not yet explained.
set(glint_xfail_zink-swiftshader hard/near_zero_w.toml.float hard/near_zero_w.toml.rgba8
    hard/near_zero_w_1e-30.toml.float hard/near_zero_w_1e-30.toml.rgba8 surfaces/metaballs.toml.float)

foreach(scene IN LISTS glint_scenes)
  string(REGEX REPLACE "\\.toml$" "" name "${scene}")
  string(REPLACE "/" "." name "${name}")
  foreach(backend IN LISTS glint_backends)
    foreach(fb float rgba8)
      set(test conformance.${backend}.${fb}.${name})
      add_test(NAME ${test}
               COMMAND glint check ${CMAKE_CURRENT_SOURCE_DIR}/${scene} --backend ${backend}
                       --framebuffer ${fb})
      # One llvmpipe thread per entry: ctest runs entries in parallel already.
      set_tests_properties(${test} PROPERTIES
        LABELS "${glint_labels_${backend}}"
        ENVIRONMENT "LP_NUM_THREADS=1"
        SKIP_RETURN_CODE 3)
      if("${scene}.${fb}" IN_LIST glint_xfail_${backend})
        string(REPLACE "." "\\." escaped "${scene}")
        set_tests_properties(${test} PROPERTIES PASS_REGULAR_EXPRESSION "FAIL +[^ ]*${escaped} \\[")
      endif()
    endforeach()
  endforeach()
endforeach()
