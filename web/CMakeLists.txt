# The shading explorer's WebAssembly build: glint::core compiled with
# emscripten, serial (no threads in the page's worker) and with Highway's
# WASM SIMD128 target alone, bound to JavaScript by embind. Configured by
# web/build.sh (emcmake); not part of the native build.
cmake_minimum_required(VERSION 3.25)
# glint's version, from the native build's project().
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/../CMakeLists.txt glint_project REGEX "^project\\(glint VERSION ")
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" glint_version "${glint_project}")
project(glint_web VERSION ${glint_version} LANGUAGES CXX)
if(NOT EMSCRIPTEN)
  message(FATAL_ERROR "web/ builds with emscripten: run bash web/build.sh")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(root ${CMAKE_CURRENT_SOURCE_DIR}/..)

# The header-only dependencies, copied from Debian's packages: the system
# include folder itself must not be on em++'s path (glibc's headers break it).
set(deps ${CMAKE_BINARY_DIR}/deps/include)
foreach(dir nlohmann glm hwy fast_float)
  if(NOT IS_DIRECTORY /usr/include/${dir})
    message(FATAL_ERROR "/usr/include/${dir} is missing: run bash scripts/setup.sh")
  endif()
  file(COPY /usr/include/${dir} DESTINATION ${deps})
endforeach()
file(COPY /usr/include/tiny_obj_loader.h DESTINATION ${deps})

include(${root}/cmake/core-sources.cmake)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)  # the teapot's data lives in /usr/share
include(${root}/cmake/teapot.cmake)
configure_file(${root}/cmake/version.hpp.in ${CMAKE_BINARY_DIR}/generated/glint/version.hpp @ONLY)

# Every translation unit with SIMD128: Highway then compiles its WASM target
# statically (there is no run-time dispatch in WebAssembly).
add_compile_options(-msimd128 -ffp-contract=off -fexceptions)
add_link_options(-fexceptions)
add_library(glint_core STATIC ${GLINT_CORE_SOURCES} ${root}/src/platform/portable.cpp tinyobj.cpp)
target_compile_definitions(glint_core PUBLIC GLINT_THREADS=0 GLINT_PNG=0 GLINT_JPEG=0)
# Debian's Highway (1.0.3) has no double-precision comparisons, Abs or
# conversions on WASM: the setup kernel, which computes in doubles, takes
# Highway's portable EMU128 target (the same arithmetic, lane by lane).
set(kernels ${root}/src/render/kernels)
set_source_files_properties(${kernels}/shade.cpp ${kernels}/vertex.cpp ${kernels}/raster.cpp
  ${kernels}/raster_large.cpp ${kernels}/tile_io.cpp PROPERTIES COMPILE_DEFINITIONS HWY_COMPILE_ONLY_STATIC=1)
set_source_files_properties(${kernels}/setup.cpp PROPERTIES COMPILE_DEFINITIONS HWY_COMPILE_ONLY_EMU128=1)
target_include_directories(glint_core PUBLIC ${root}/include ${CMAKE_BINARY_DIR}/generated ${deps}
  PRIVATE ${root}/src)
target_compile_options(glint_core PRIVATE -Wall -Wextra -Wno-sign-conversion -Wno-missing-field-initializers)

# The explorer's module, twice: for the page's worker (one file, the
# WebAssembly embedded: it opens from file:// and any static host) and for
# Node (the tests: the real file system, files read where they lie).
set(module_flags --bind -sMODULARIZE=1 -sEXPORT_NAME=createGlint -sALLOW_MEMORY_GROWTH=1
  -sMAXIMUM_MEMORY=4GB -sINITIAL_MEMORY=64MB -sTOTAL_STACK=1MB -sDISABLE_EXCEPTION_CATCHING=0)
add_executable(glint_explorer bindings.cpp session.cpp)
target_include_directories(glint_explorer PRIVATE ${root}/src)
target_link_libraries(glint_explorer PRIVATE glint_core)
# The CIE tables of spectral color: colord-data's files, embedded where the
# library looks for them (Node reads the real ones).
set(colord /usr/share/colord)
foreach(f cmf/CIE1931-2deg-XYZ.cmf illuminant ref/CIE-TCS.sp)
  if(NOT EXISTS ${colord}/${f})
    message(FATAL_ERROR "${colord}/${f} is missing: install Debian's colord-data")
  endif()
  list(APPEND colord_files "SHELL:--embed-file ${colord}/${f}@${colord}/${f}")
endforeach()
target_link_options(glint_explorer PRIVATE ${module_flags} -sENVIRONMENT=worker -sSINGLE_FILE=1
  -sFILESYSTEM=1 -sEXPORTED_RUNTIME_METHODS=FS ${colord_files})
set_target_properties(glint_explorer PROPERTIES SUFFIX .js OUTPUT_NAME glint)
add_executable(glint_explorer_node bindings.cpp session.cpp)
target_include_directories(glint_explorer_node PRIVATE ${root}/src)
target_link_libraries(glint_explorer_node PRIVATE glint_core)
target_link_options(glint_explorer_node PRIVATE ${module_flags} -sENVIRONMENT=node -sNODERAWFS=1)
set_target_properties(glint_explorer_node PROPERTIES SUFFIX .js OUTPUT_NAME glint-node)
