# glint_suite: scene loading, GL backends, comparison and tolerances, goldens, reports.
# GL contexts: OSMesa (top level) and EGL; GL itself is reached through each context's
# GetProcAddress (gl_context.h), so no libGL / libOpenGL is linked.
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
# SwiftShader's Vulkan driver, as Debian's chromium-common installs it (the zink-swiftshader backend).
execute_process(COMMAND dpkg -L chromium-common OUTPUT_VARIABLE glint_chromium_files ERROR_QUIET)
string(REGEX MATCH "[^\n]*/vk_swiftshader_icd\\.json" glint_swiftshader_icd "${glint_chromium_files}")
file(GLOB glint_suite_sources CONFIGURE_DEPENDS src/*.cpp src/scene_loader/*.cpp)
add_library(glint_suite STATIC ${glint_suite_sources})
target_include_directories(glint_suite PUBLIC include)
target_link_libraries(glint_suite
  PUBLIC glint_reference fmt::fmt
  PRIVATE tomlplusplus::tomlplusplus PkgConfig::OSMESA PkgConfig::EGL ${CMAKE_DL_LIBS} glint_warnings)
target_compile_definitions(glint_suite PUBLIC GLINT_VERSION="${GLINT_GIT_DESCRIBE}"
                                              GLINT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                       PRIVATE GLINT_IMAGEIO_MODULE="$<TARGET_FILE:glint_imageio>")
if(glint_swiftshader_icd)
  target_compile_definitions(glint_suite PRIVATE GLINT_SWIFTSHADER_ICD="${glint_swiftshader_icd}")
endif()
add_subdirectory(imageio)
# Every program that links glint_suite may open the module: build it with them.
add_dependencies(glint_suite glint_imageio)

if(GLINT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
