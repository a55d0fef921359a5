# glint_reference: the lighting, normals, surfaces, transforms and rasterizer. GLM only: no GL,
# no image I/O, no scene parsing.
# src/pipeline: the renderer's stages; src/runtime: the threads and tables they run on.
file(GLOB glint_reference_sources CONFIGURE_DEPENDS src/*.cpp src/pipeline/*.cpp)
add_library(glint_reference STATIC ${glint_reference_sources})
target_include_directories(glint_reference PUBLIC include PRIVATE src)
target_link_libraries(glint_reference PUBLIC glm::glm Threads::Threads PRIVATE glint_warnings)
target_compile_definitions(glint_reference PUBLIC GLM_ENABLE_EXPERIMENTAL)

if(GLINT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
