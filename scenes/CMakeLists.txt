# The conformance catalogue under ctest: one entry per scene × backend × framebuffer format, each
# its own process (the Gallium driver is chosen per process, before the first context, by the
# ENVIRONMENT property). A backend whose context cannot be created reports "backend unavailable",
# which ctest counts as a skip, never as a pass.
file(GLOB_RECURSE glint_scenes CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} *.toml)
set(glint_backends osmesa osmesa-softpipe)
set(glint_driver_osmesa llvmpipe)
set(glint_driver_osmesa-softpipe softpipe)

foreach(scene IN LISTS glint_scenes)
  string(REGEX REPLACE "\\.toml$" "" name "${scene}")
  string(REPLACE "/" "." name "${name}")
  foreach(backend IN LISTS glint_backends)
    foreach(fb float rgba8)
      set(test conformance.${backend}.${fb}.${name})
      add_test(NAME ${test}
               COMMAND glint check ${CMAKE_CURRENT_SOURCE_DIR}/${scene} --backend ${backend}
                       --framebuffer ${fb})
      set_tests_properties(${test} PROPERTIES
        LABELS conformance
        ENVIRONMENT "GALLIUM_DRIVER=${glint_driver_${backend}};LP_NUM_THREADS=1"
        SKIP_REGULAR_EXPRESSION "backend unavailable")
    endforeach()
  endforeach()
endforeach()
