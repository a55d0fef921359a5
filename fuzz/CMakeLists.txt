# libFuzzer targets (GLINT_FUZZ=ON, clang only; `tools/run fuzz` configures build/fuzz with them).
# The loader and the reference are compiled into each target from their sources, instrumented
# for coverage with ASan and UBSan; the rest of glint_suite (OSMesa, OpenImageIO) is not needed
# and stays out, so none of Mesa or OIIO runs under the fuzzer.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "GLINT_FUZZ needs clang++ (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(glint_fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                     -fno-omit-frame-pointer -g -O1)
file(GLOB_RECURSE glint_fuzz_reference_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/reference/src/*.cpp)
file(GLOB glint_fuzz_loader_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/suite/src/scene_loader/*.cpp)
add_library(glint_fuzz_core STATIC ${glint_fuzz_reference_sources} ${glint_fuzz_loader_sources}
                                   ${CMAKE_SOURCE_DIR}/suite/src/scene_loader.cpp
                                   ${CMAKE_SOURCE_DIR}/suite/src/format.cpp)
target_include_directories(glint_fuzz_core PUBLIC ${CMAKE_SOURCE_DIR}/reference/include
                                                  ${CMAKE_SOURCE_DIR}/suite/include
                                           PRIVATE ${CMAKE_SOURCE_DIR}/reference/src)
target_compile_definitions(glint_fuzz_core PUBLIC GLM_ENABLE_EXPERIMENTAL)
target_compile_options(glint_fuzz_core PUBLIC ${glint_fuzz_flags})
target_link_libraries(glint_fuzz_core PUBLIC glm::glm fmt::fmt Threads::Threads
                                      PRIVATE tomlplusplus::tomlplusplus glint_warnings)

foreach(target scene_loader_fuzz render_fuzz)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE glint_fuzz_core glint_warnings)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
