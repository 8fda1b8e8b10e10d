# The Python module: the package glint (glint/*.py) around the compiled
# glint._glint, laid out in ${CMAKE_BINARY_DIR}/python so that
# PYTHONPATH=build/python imports it, and installed into the site-packages of
# the interpreter it was built for (Debian's python3 where it is found).
find_package(pybind11 2.10 CONFIG REQUIRED)

set(glint_python_dir ${CMAKE_BINARY_DIR}/python/glint)
pybind11_add_module(glint_python NO_EXTRAS module.cpp)
set_target_properties(glint_python PROPERTIES OUTPUT_NAME _glint LIBRARY_OUTPUT_DIRECTORY ${glint_python_dir})
target_include_directories(glint_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(glint_python PRIVATE glint_core glint_batch glint_models glint_warnings
  nlohmann_json::nlohmann_json)
if(TARGET glint_teach)
  # glint.brdf_plot: the lecture's labelled lobe plot (glint/teach/lobe.hpp).
  set_target_properties(glint_teach PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(glint_python PRIVATE glint_teach)
  target_compile_definitions(glint_python PRIVATE GLINT_PYTHON_TEACH=1)
endif()
# pybind11's headers are not ours to warn about.
target_compile_options(glint_python PRIVATE -Wno-shadow -Wno-conversion)

set(glint_python_files __init__.py _batch.py _glint.pyi py.typed)
foreach(file ${glint_python_files})
  configure_file(glint/${file} ${glint_python_dir}/${file} COPYONLY)
endforeach()

# Where the interpreter looks for packages, relative to the install prefix:
# lib/python3.X/dist-packages for Debian's (its /usr/local scheme), else
# site-packages.
if(NOT DEFINED GLINT_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c
    "import os, sys, sysconfig
base = '/usr/local' if sysconfig.get_default_scheme() == 'posix_local' else sys.prefix
print(os.path.relpath(sysconfig.get_path('platlib'), base))"
    OUTPUT_VARIABLE glint_python_site OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
  set(GLINT_PYTHON_INSTALL_DIR ${glint_python_site} CACHE STRING
    "Where cmake --install puts the Python package, relative to the prefix")
endif()
install(TARGETS glint_python LIBRARY DESTINATION ${GLINT_PYTHON_INSTALL_DIR}/glint)
# glint.gallery(): the examples installed under the prefix
# (DATADIR/glint/examples, found from where the package lies), or, for the
# package in this build tree and where none are installed, the source tree's.
file(RELATIVE_PATH glint_examples_from_python /prefix/${GLINT_PYTHON_INSTALL_DIR}/glint
  /prefix/${CMAKE_INSTALL_DATADIR}/glint/examples)
target_compile_definitions(glint_python PRIVATE GLINT_EXAMPLES_FROM_PYTHON="${glint_examples_from_python}"
  GLINT_SOURCE_EXAMPLES="${PROJECT_SOURCE_DIR}/examples" GLINT_BUILD_PACKAGE="${glint_python_dir}")
if(TARGET glint_assimp)
  # The installed package finds glint-assimp.so from where it lies, too.
  file(RELATIVE_PATH glint_assimp_from_python /prefix/${GLINT_PYTHON_INSTALL_DIR}/glint
    /prefix/${CMAKE_INSTALL_LIBDIR}/glint/glint-assimp.so)
  target_compile_definitions(glint_models PRIVATE GLINT_ASSIMP_FROM_PYTHON="${glint_assimp_from_python}")
endif()
foreach(file ${glint_python_files})
  install(FILES glint/${file} DESTINATION ${GLINT_PYTHON_INSTALL_DIR}/glint)
endforeach()
