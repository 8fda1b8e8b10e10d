find_package(GTest REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(GLU REQUIRED IMPORTED_TARGET glu)

# The OpenGL reference renderer: the same scene files drawn by Mesa through OSMesa.
add_library(glint_gl_reference STATIC reference/gl_reference.cpp)
target_include_directories(glint_gl_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(glint_gl_reference PUBLIC glint_lib PRIVATE PkgConfig::OSMESA PkgConfig::GLU)

add_executable(glint_tests
  shading_test.cpp
  scene_test.cpp
  mesh_test.cpp
  render_test.cpp
  cli_test.cpp
  kernels_test.cpp
  hostile_test.cpp
  presets_test.cpp
  teach_test.cpp
  fuzz_regressions_test.cpp
  conformance_test.cpp)
target_include_directories(glint_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(glint_tests PRIVATE glint_lib glint_gl_reference GTest::gtest_main PkgConfig::HWY)
target_compile_definitions(glint_tests PRIVATE
  GLINT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GLINT_BINARY="$<TARGET_FILE:glint_cli>")
add_dependencies(glint_tests glint_cli)
add_test(NAME glint_tests COMMAND glint_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR})

# A small tool to draw a scene with Mesa alone, for the README and for debugging.
add_executable(glint_gl_render reference/gl_render_main.cpp)
target_link_libraries(glint_gl_render PRIVATE glint_gl_reference)

add_executable(make_test_meshes tools/make_test_meshes.cpp)
target_link_libraries(make_test_meshes PRIVATE glint_lib)
