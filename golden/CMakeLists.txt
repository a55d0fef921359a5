# The golden tests under ctest (label `golden`): one entry per scene, `glint golden SCENE`, the
# reference's render against golden/<scene>.exr within kGoldenUlps (suite/golden.h). A missing
# golden fails and names the `glint bless` command that creates it. Also here, as they need the
# glint executable: the bless-under-SIGKILL fault test (`golden`) and the report in headless
# Chromium (`report`), both Catch2 cases hidden from the unit run.
file(GLOB_RECURSE glint_golden_scenes CONFIGURE_DEPENDS RELATIVE ${CMAKE_SOURCE_DIR}/scenes
     ${CMAKE_SOURCE_DIR}/scenes/*.toml)
foreach(scene IN LISTS glint_golden_scenes)
  string(REGEX REPLACE "\\.toml$" "" name "${scene}")
  string(REPLACE "/" "." name "${name}")
  add_test(NAME golden.${name}
           COMMAND glint golden ${CMAKE_SOURCE_DIR}/scenes/${scene}
                   --golden-dir ${CMAKE_CURRENT_SOURCE_DIR} --threads 1)
  set_tests_properties(golden.${name} PROPERTIES LABELS golden)
endforeach()

add_test(NAME golden.bless.sigkill_leaves_every_golden_old_or_new
         COMMAND glint_suite_tests "golden.bless.sigkill_leaves_every_golden_old_or_new")
set_tests_properties(golden.bless.sigkill_leaves_every_golden_old_or_new PROPERTIES
  LABELS "golden;fault" ENVIRONMENT "GLINT_CLI=$<TARGET_FILE:glint>" TIMEOUT 300)

add_test(NAME report.html.chromium_loads_every_image_of_a_failing_run
         COMMAND glint_suite_tests "report.html.chromium_loads_every_image_of_a_failing_run")
set_tests_properties(report.html.chromium_loads_every_image_of_a_failing_run PROPERTIES
  LABELS report TIMEOUT 300
  ENVIRONMENT "GLINT_CLI=$<TARGET_FILE:glint>;GALLIUM_DRIVER=llvmpipe;LP_NUM_THREADS=1")
