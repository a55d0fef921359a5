cmake_minimum_required(VERSION 3.25)
project(glint VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GLINT_BUILD_TESTS "Build the Catch2 test suites" ON)
option(GLINT_FUZZ "Build the libFuzzer targets in fuzz/ (clang++ only)" OFF)

find_package(glm REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
# OpenImageIO through pkg-config: Debian 12's OpenImageIOConfig.cmake names /usr/include/opencv4
# and /usr/bin/iconvert, which libopenimageio-dev does not pull in.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(Threads REQUIRED)

# The reference's arithmetic is written as IEEE operation sequences (vector lanes that are the
# scalar code's own chains, emulations of a driver's float setup that tests compare bit for bit):
# no fused multiply-adds, which GCC would otherwise contract where the target has them
# (-ffp-contract=fast is GNU C++'s default; x86-64's baseline has no FMA, so this changes nothing
# there, and keeps an -march=native or non-x86 build computing the same values).
add_compile_options(-ffp-contract=off)

include(cmake/Warnings.cmake)
include(cmake/Version.cmake)

if(GLINT_BUILD_TESTS)
  find_package(Catch2 2.13 REQUIRED)
  include(CTest)
  include(Catch)
endif()

add_subdirectory(reference)
add_subdirectory(suite)
add_subdirectory(tools)
add_subdirectory(bench)
if(GLINT_FUZZ)
  add_subdirectory(fuzz)
endif()
if(GLINT_BUILD_TESTS)
  add_subdirectory(scenes)
  add_subdirectory(golden)
endif()
