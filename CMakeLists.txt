cmake_minimum_required(VERSION 3.25)
project(glint VERSION 0.2.0 LANGUAGES CXX
  DESCRIPTION "Phong and Blinn-Phong local illumination, rendered exactly as OpenGL's fixed-function pipeline")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(UNIX)
  set(glint_default_platform posix)
else()
  set(glint_default_platform portable)
endif()
option(GLINT_WERROR "Treat warnings as errors" OFF)
option(GLINT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GLINT_THREADS "Render, load and encode on several threads (oneTBB); OFF: serial, the same pixels" ON)
option(GLINT_TEACH "Build glint::teach (plots and sheets; cairo, FreeType) and the CLI's teaching commands" ON)
option(GLINT_CLI "Build the glint command line" ON)
option(GLINT_TESTS "Build the test suite (GoogleTest)" ON)
option(GLINT_REFERENCE "Build the Mesa reference: conformance tests and benchmarks (OSMesa)" ON)
option(GLINT_FUZZ "Build the libFuzzer targets (clang; implies the sanitizers)" OFF)
option(GLINT_PYTHON "Build the Python module glint (pybind11, numpy)" OFF)
option(GLINT_MODELS "Read STL, PLY, glTF, 3DS, COLLADA and FBX models through assimp" ON)
set(GLINT_DEFAULT_FONT /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf CACHE FILEPATH
  "The TrueType font of the teaching pictures where GLINT_FONT is not set")
set(GLINT_PLATFORM ${glint_default_platform} CACHE STRING "The platform layer: posix or portable (standard C++ alone)")
set_property(CACHE GLINT_PLATFORM PROPERTY STRINGS posix portable)
if(NOT GLINT_PLATFORM MATCHES "^(posix|portable)$")
  message(FATAL_ERROR "GLINT_PLATFORM must be posix or portable, not '${GLINT_PLATFORM}'")
endif()

find_package(PkgConfig REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)
pkg_check_modules(TINYOBJ REQUIRED IMPORTED_TARGET tinyobjloader)
pkg_check_modules(GLM REQUIRED IMPORTED_TARGET glm)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy libhwy-contrib)
if(GLINT_THREADS)
  find_package(TBB REQUIRED)
endif()
if(GLINT_TEACH)
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-svg cairo-ft freetype2)
endif()
include(cmake/teapot.cmake)

# The renderer computes what its scalar definitions compute, bit for bit, on
# every CPU: no products and sums fused into FMAs behind its back (g++ fuses
# by default on aarch64, clang++ wherever the target has FMA). For every
# target here: the library, the CLI, and the tests' own scalar definitions.
add_compile_options(-ffp-contract=off)

# Warnings and sanitizers travel on an INTERFACE target (not installed: a
# consumer's warnings are its own).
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

# glint::core: scenes, geometry, shading, rendering, images.
include(cmake/core-sources.cmake)
add_library(glint_core ${GLINT_CORE_SOURCES} src/platform/${GLINT_PLATFORM}.cpp)
add_library(glint::core ALIAS glint_core)
if(GLINT_PYTHON OR (GLINT_MODELS AND GLINT_PLATFORM STREQUAL posix))
  # Linked into the Python module and glint-assimp.so.
  set_target_properties(glint_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
set_target_properties(glint_core PROPERTIES OUTPUT_NAME glint EXPORT_NAME core
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  # The kernels keep vectors in structs and arrays, which SVE's sizeless
  # types cannot be: aarch64 gets Highway's NEON target (every ARMv8 CPU has it).
  target_compile_definitions(glint_core PUBLIC
    "HWY_DISABLED_TARGETS=(HWY_SVE|HWY_SVE2|HWY_SVE_256|HWY_SVE2_128)")
endif()
# Internal headers (src/, the tests) read GLINT_THREADS; the public ones do not.
target_compile_definitions(glint_core PRIVATE GLINT_PNG=1 GLINT_JPEG=1)
target_compile_definitions(glint_core PUBLIC $<BUILD_INTERFACE:GLINT_THREADS=$<BOOL:${GLINT_THREADS}>>)
target_include_directories(glint_core
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(glint_core
  PUBLIC PkgConfig::GLM $<BUILD_INTERFACE:glint_warnings>
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::TINYOBJ PNG::PNG PkgConfig::TURBOJPEG PkgConfig::HWY
  $<$<BOOL:${GLINT_THREADS}>:TBB::tbb>)
configure_file(cmake/version.hpp.in ${CMAKE_BINARY_DIR}/generated/glint/version.hpp @ONLY)
target_include_directories(glint_core PUBLIC $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)

# The shading explorer's engine (web/session.cpp), built natively too for its
# tests and fuzz target; the page's build is web/CMakeLists.txt.
if(GLINT_TESTS OR GLINT_FUZZ)
  add_library(glint_web_session STATIC web/session.cpp)
  target_include_directories(glint_web_session PUBLIC web PRIVATE src)
  target_link_libraries(glint_web_session PUBLIC glint_core nlohmann_json::nlohmann_json PRIVATE glint_warnings)
endif()

# glint's batches (glint/batch.hpp): manifests, shards, items on a pool of
# threads. Used by the CLI, the Python module and their tests; not installed.
if(GLINT_CLI OR GLINT_PYTHON OR GLINT_TESTS OR GLINT_FUZZ)
  # glint/models.hpp: model formats through Debian's assimp (OBJ stays on
  # glint's parser). GLINT_MODELS=OFF (the aarch64 cross build, whose assimp
  # package cannot sit beside the native one) reads OBJ alone.
  add_library(glint_models STATIC src/models/models.cpp src/models/reply.cpp)
  set_target_properties(glint_models PROPERTIES POSITION_INDEPENDENT_CODE ${GLINT_PYTHON})
  target_include_directories(glint_models PRIVATE src)
  target_link_libraries(glint_models PUBLIC glint_core PRIVATE glint_warnings)
  set(glint_assimp_module OFF)
  if(GLINT_MODELS)
    pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
    if(GLINT_PLATFORM STREQUAL posix)
      # assimp in a module of its own, loaded at the first model that needs
      # it (src/models/assimp.hpp): lib/glint/glint-assimp.so.
      set(glint_assimp_module ON)
      add_library(glint_assimp MODULE src/models/assimp.cpp src/models/reply.cpp)
      set_target_properties(glint_assimp PROPERTIES PREFIX "" OUTPUT_NAME glint-assimp
        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/glint CXX_VISIBILITY_PRESET hidden)
      target_include_directories(glint_assimp PRIVATE src)
      # Its copy of glint_core stays its own: nothing but the entry point is exported.
      target_link_libraries(glint_assimp PRIVATE glint_core PkgConfig::ASSIMP glint_warnings)
      target_link_options(glint_assimp PRIVATE -Wl,--exclude-libs,ALL -Wl,-Bsymbolic)
      install(TARGETS glint_assimp LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/glint)
      add_dependencies(glint_models glint_assimp)
      target_link_libraries(glint_models PRIVATE ${CMAKE_DL_LIBS})
      file(RELATIVE_PATH glint_assimp_from_bin /prefix/${CMAKE_INSTALL_BINDIR}
        /prefix/${CMAKE_INSTALL_LIBDIR}/glint/glint-assimp.so)
      target_compile_definitions(glint_models PRIVATE
        GLINT_ASSIMP_FROM_BIN="${glint_assimp_from_bin}"
        GLINT_ASSIMP_INSTALLED="${CMAKE_INSTALL_FULL_LIBDIR}/glint/glint-assimp.so"
        GLINT_ASSIMP_BUILT="$<TARGET_FILE:glint_assimp>")
    else()
      target_sources(glint_models PRIVATE src/models/assimp.cpp)
      target_link_libraries(glint_models PRIVATE PkgConfig::ASSIMP)
    endif()
  endif()
  target_compile_definitions(glint_models PUBLIC GLINT_ASSIMP=$<BOOL:${GLINT_MODELS}>
    PRIVATE GLINT_ASSIMP_MODULE=$<BOOL:${glint_assimp_module}>)
  add_library(glint_batch STATIC src/batch/batch.cpp)
  set_target_properties(glint_batch PROPERTIES POSITION_INDEPENDENT_CODE ${GLINT_PYTHON})
  target_include_directories(glint_batch PRIVATE src)
  target_link_libraries(glint_batch PUBLIC glint_core glint_models PRIVATE nlohmann_json::nlohmann_json glint_warnings)
endif()

set(glint_targets glint_core)
if(GLINT_TEACH)
  # glint::teach: the teaching pictures (BRDF plots, sheets, sweeps).
  add_library(glint_teach
    src/teach/canvas.cpp
    src/teach/sheet.cpp
    src/teach/lobe.cpp
    src/teach/sweep.cpp
    src/teach/terms_sheet.cpp
    src/teach/spectrum_plot.cpp)
  add_library(glint::teach ALIAS glint_teach)
  set_target_properties(glint_teach PROPERTIES OUTPUT_NAME glint-teach EXPORT_NAME teach
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_include_directories(glint_teach PRIVATE src)
  target_compile_definitions(glint_teach PRIVATE GLINT_DEFAULT_FONT="${GLINT_DEFAULT_FONT}")
  target_link_libraries(glint_teach PUBLIC glint_core PRIVATE $<BUILD_INTERFACE:glint_warnings> PkgConfig::CAIRO)
  list(APPEND glint_targets glint_teach)
endif()

if(GLINT_CLI)
  if(NOT GLINT_TEACH)
    message(FATAL_ERROR "The CLI's teaching commands need glint::teach: GLINT_CLI=ON needs GLINT_TEACH=ON")
  endif()
  add_executable(glint_cli apps/glint/main.cpp apps/glint/common.cpp apps/glint/render.cpp apps/glint/bench.cpp
    apps/glint/materials.cpp apps/glint/terms.cpp apps/glint/brdf.cpp apps/glint/sweep.cpp apps/glint/compare.cpp
    apps/glint/spectrum.cpp apps/glint/thumbnail.cpp apps/glint/batch.cpp)
  pkg_check_modules(CLI11 REQUIRED IMPORTED_TARGET CLI11)
  set_target_properties(glint_cli PROPERTIES OUTPUT_NAME glint RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  target_include_directories(glint_cli PRIVATE src)
  target_link_libraries(glint_cli PRIVATE glint_core glint_teach glint_batch glint_models glint_warnings PkgConfig::CLI11)
  install(TARGETS glint_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # The desktop thumbnailer entry (freedesktop thumbnail specification).
  install(FILES apps/glint/glint.thumbnailer DESTINATION ${CMAKE_INSTALL_DATADIR}/thumbnailers)
endif()

include(cmake/install.cmake)

if(GLINT_PYTHON)
  # Debian's own interpreter, where another python3 may come first on PATH.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
  add_subdirectory(python)
endif()

if(GLINT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(GLINT_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(GLINT_REFERENCE AND GLINT_THREADS)
    add_subdirectory(bench)
  endif()
endif()
