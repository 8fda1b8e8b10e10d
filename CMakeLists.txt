cmake_minimum_required(VERSION 3.25)
project(glint VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GLINT_WERROR "Treat warnings as errors" OFF)
option(GLINT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GLINT_TESTS "Build the test suite (needs GoogleTest and OSMesa)" ON)
option(GLINT_FUZZ "Build the libFuzzer targets (clang; implies the sanitizers)" OFF)

find_package(PkgConfig REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(TINYOBJ REQUIRED IMPORTED_TARGET tinyobjloader)
pkg_check_modules(CLI11 REQUIRED IMPORTED_TARGET CLI11)
pkg_check_modules(GLM REQUIRED IMPORTED_TARGET glm)
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy libhwy-contrib)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-svg cairo-ft freetype2)
find_package(TBB REQUIRED)
include(cmake/teapot.cmake)

# Warnings and sanitizers travel on an INTERFACE target.
add_library(glint_warnings INTERFACE)
target_compile_options(glint_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wno-missing-field-initializers $<$<BOOL:${GLINT_WERROR}>:-Werror>
  # GCC 12 reports a false -Wrestrict inside std::string operator+ (GCC bug 105651).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(GLINT_FUZZ)
  set(GLINT_SANITIZE ON)
  # Every glint object file is instrumented for coverage; the targets link libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(GLINT_SANITIZE)
  target_compile_options(glint_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(glint_warnings INTERFACE -fsanitize=address,undefined)
endif()

add_library(glint_lib
  src/shading/shading.cpp
  src/shading/presets.cpp
  src/geometry/mesh.cpp
  src/geometry/obj.cpp
  src/geometry/revolve.cpp
  src/geometry/teapot.cpp
  src/scene/scene.cpp
  src/scene/default_scene.cpp
  src/render/transform.cpp
  src/render/render.cpp
  src/render/kernels.cpp
  src/image/image.cpp
  src/teach/canvas.cpp
  src/teach/sheet.cpp
  src/teach/terms.cpp
  src/teach/lobe.cpp
  src/teach/sweep.cpp
  src/util/threads.cpp)
set_target_properties(glint_lib PROPERTIES OUTPUT_NAME glint)
# The kernels compute what the scalar code computes, bit for bit where they
# say so: no products and sums fused into FMAs behind their back.
set_source_files_properties(src/render/kernels.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(glint_lib PUBLIC include PRIVATE src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(glint_lib
  PUBLIC PkgConfig::GLM glint_warnings
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::TINYOBJ PNG::PNG Threads::Threads PkgConfig::HWY TBB::tbb
  PkgConfig::CAIRO)

add_executable(glint_cli apps/glint.cpp)
set_target_properties(glint_cli PROPERTIES OUTPUT_NAME glint RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(glint_cli PRIVATE glint_lib PkgConfig::CLI11)

if(GLINT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(GLINT_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(bench)
endif()
