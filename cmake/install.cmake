# Installing glint: headers, libraries, the CMake package (find_package(glint
# CONFIG) gives glint::core and glint::teach) and glint.pc for pkg-config.
set(GLINT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/glint)

if(GLINT_TEACH)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/glint DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
else()
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/glint DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    PATTERN teach EXCLUDE)
endif()
install(FILES ${CMAKE_BINARY_DIR}/generated/glint/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/glint)
install(TARGETS ${glint_targets} EXPORT glintTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT glintTargets NAMESPACE glint:: DESTINATION ${GLINT_CMAKE_DIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/glintConfig.cmake.in
  ${CMAKE_BINARY_DIR}/glintConfig.cmake INSTALL_DESTINATION ${GLINT_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/glintConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/glintConfig.cmake ${CMAKE_BINARY_DIR}/glintConfigVersion.cmake
  DESTINATION ${GLINT_CMAKE_DIR})

# pkg-config: a static glint needs its dependencies' libraries too (Requires.private).
set(GLINT_PC_REQUIRES "glm")
set(GLINT_PC_REQUIRES_PRIVATE "libpng libturbojpeg tinyobjloader libhwy libhwy-contrib")
set(GLINT_PC_LIBS "-lglint")
if(GLINT_THREADS)
  string(APPEND GLINT_PC_REQUIRES_PRIVATE " tbb")
endif()
if(GLINT_TEACH)
  string(APPEND GLINT_PC_REQUIRES_PRIVATE " cairo cairo-svg cairo-ft freetype2")
  set(GLINT_PC_LIBS "-lglint-teach -lglint")
endif()
# Relocatable: the prefix is found from where glint.pc lies (cmake --install --prefix P).
file(RELATIVE_PATH GLINT_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
configure_file(${PROJECT_SOURCE_DIR}/cmake/glint.pc.in ${CMAKE_BINARY_DIR}/glint.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/glint.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The lecture's gallery, found by glint.gallery() in Python: the example
# scenes, and the mesh presets.json reads from beside them.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/glint/examples
  FILES_MATCHING PATTERN "*.json" PATTERN "*.png" PATTERN consumer EXCLUDE PATTERN notebooks EXCLUDE)
install(FILES ${PROJECT_SOURCE_DIR}/tests/conformance/meshes/sphere.obj
  DESTINATION ${CMAKE_INSTALL_DATADIR}/glint/tests/conformance/meshes)
