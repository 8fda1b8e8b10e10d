# The test suite: every GoogleTest case is its own CTest test, labelled
#   unit         the library's functions against closed forms (no OSMesa)
#   examples     the gallery re-rendered against its committed images
#   cli          the command line as a user runs it
#   conformance  glint against Mesa's llvmpipe (OSMesa; GLINT_REFERENCE)
#   docs         the README and docs/: links resolve inside the repository
#   python       the Python module and glint batch (pytest), the notebook (GLINT_PYTHON)
# `ctest -L unit` runs one label; `ctest -R Shading` one group.
find_package(GTest REQUIRED)
include(GoogleTest)

# Comparing images: shared by the examples and the conformance suite.
add_library(glint_test_support STATIC conformance.cpp)
target_include_directories(glint_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(glint_test_support PUBLIC glint_core)

# A test binary of `label`; its cases are discovered after it is built.
function(glint_test name label)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE glint_core glint_test_support GTest::gtest_main PkgConfig::HWY)
  target_compile_definitions(${name} PRIVATE GLINT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PROPERTIES LABELS ${label}
    DISCOVERY_TIMEOUT 60)
endfunction()

set(unit_sources shading_test.cpp scene_test.cpp mesh_test.cpp render_test.cpp kernels_test.cpp hostile_test.cpp
  presets_test.cpp fuzz_regressions_test.cpp explorer_test.cpp spectral_test.cpp batch_test.cpp models_test.cpp
  texture_test.cpp)
if(GLINT_TEACH)
  list(APPEND unit_sources teach_test.cpp)
endif()
glint_test(glint_unit_tests unit ${unit_sources})
target_link_libraries(glint_unit_tests PRIVATE glint_web_session glint_batch glint_models)
if(GLINT_TEACH)
  target_link_libraries(glint_unit_tests PRIVATE glint_teach)
endif()

glint_test(glint_examples_tests examples examples_test.cpp)
glint_test(glint_docs_tests docs docs_test.cpp)

if(GLINT_CLI)
  glint_test(glint_cli_tests cli cli_test.cpp)
  target_compile_definitions(glint_cli_tests PRIVATE GLINT_BINARY="$<TARGET_FILE:glint_cli>"
    GLINT_PROJECT_VERSION="${PROJECT_VERSION}")
  add_dependencies(glint_cli_tests glint_cli)
endif()

add_executable(make_test_meshes tools/make_test_meshes.cpp)
target_link_libraries(make_test_meshes PRIVATE glint_core)

if(GLINT_REFERENCE)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  pkg_check_modules(GLU REQUIRED IMPORTED_TARGET glu)
  # The OpenGL reference renderer: the same scene files drawn by Mesa through OSMesa.
  add_library(glint_gl_reference STATIC reference/gl_reference.cpp)
  target_include_directories(glint_gl_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(glint_gl_reference PUBLIC glint_core PRIVATE PkgConfig::OSMESA PkgConfig::GLU)

  glint_test(glint_conformance_tests conformance conformance_test.cpp)
  target_link_libraries(glint_conformance_tests PRIVATE glint_gl_reference)

  # A small tool to draw a scene with Mesa alone, for the docs and for debugging.
  add_executable(glint_gl_render reference/gl_render_main.cpp)
  target_link_libraries(glint_gl_render PRIVATE glint_gl_reference)
endif()

if(GLINT_PYTHON AND GLINT_CLI)
  # pytest, one CTest test per file, against the module in the build tree.
  set(python_env PYTHONPATH=${CMAKE_BINARY_DIR}/python GLINT_BINARY=$<TARGET_FILE:glint_cli> PYTHONDONTWRITEBYTECODE=1)
  foreach(name render errors batch probe lecture)
    add_test(NAME python.${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
      ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${name}.py WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    set_tests_properties(python.${name} PROPERTIES LABELS python ENVIRONMENT "${python_env}" TIMEOUT 600)
  endforeach()
  # The lecture's notebook, executed from top to bottom so that it cannot rot:
  # plain nbconvert, from outside the notebook's folder (python.lecture runs it
  # from stdin too, where the kernel knows no notebook path).
  add_test(NAME python.notebook COMMAND ${Python3_EXECUTABLE} -m nbconvert --to notebook --execute
    --ExecutePreprocessor.timeout=300 --output-dir ${CMAKE_BINARY_DIR}/notebooks
    ${PROJECT_SOURCE_DIR}/examples/notebooks/lecture.ipynb
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(python.notebook PROPERTIES LABELS python TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;PYDEVD_DISABLE_FILE_VALIDATION=1")
endif()
