# Install rules and the exported CMake package (docs/python.md, "C and C++
# consumers").  Installed: the public headers include/alhazen/*.hpp; the
# library (static: the four component archives behind the INTERFACE target
# alhazen::alhazen; -DBUILD_SHARED_LIBS=ON: libalhazen.so alone, exporting
# only the public API); lib/cmake/alhazen/ (alhazenConfig.cmake: needs GMP
# and MPFR only, never CGAL or Boost; the warnings target alhazen_options is
# not exported); lib/pkgconfig/alhazen.pc; the CLI (bin/alhazen); and, when
# built, the Python package (python/CMakeLists.txt).
install(DIRECTORY include/alhazen DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(BUILD_SHARED_LIBS)
  install(TARGETS alhazen_shared EXPORT alhazenTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set(ALHAZEN_PC_LIBS "-lalhazen")
  set(ALHAZEN_PC_REQUIRES_KIND ".private")
  set(ALHAZEN_CONFIG_SHARED ON)
else()
  install(TARGETS alhazen ${ALHAZEN_COMPONENT_TARGETS} EXPORT alhazenTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  set(ALHAZEN_PC_LIBS "")
  set(_rev ${ALHAZEN_COMPONENT_TARGETS})
  list(REVERSE _rev)
  foreach(t IN LISTS _rev)
    string(APPEND ALHAZEN_PC_LIBS " -l${t}")
  endforeach()
  string(APPEND ALHAZEN_PC_LIBS " -pthread")
  string(STRIP "${ALHAZEN_PC_LIBS}" ALHAZEN_PC_LIBS)
  set(ALHAZEN_PC_REQUIRES_KIND "")
  set(ALHAZEN_CONFIG_SHARED OFF)
endif()
install(EXPORT alhazenTargets NAMESPACE alhazen:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/alhazen)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/alhazenConfig.cmake.in ${PROJECT_BINARY_DIR}/alhazenConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/alhazen)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/alhazenConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/alhazenConfig.cmake ${PROJECT_BINARY_DIR}/alhazenConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/alhazen)
# alhazen.pc: the prefix is substituted at install time (cmake --install --prefix P).
set(ALHAZEN_PC_PREFIX "@ALHAZEN_PC_PREFIX@")  # kept for install time
configure_file(cmake/alhazen.pc.in ${PROJECT_BINARY_DIR}/alhazen.pc.template @ONLY)
install(CODE "
  set(ALHAZEN_PC_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
  configure_file(\"${PROJECT_BINARY_DIR}/alhazen.pc.template\" \"${PROJECT_BINARY_DIR}/alhazen.pc\" @ONLY)
  file(INSTALL \"${PROJECT_BINARY_DIR}/alhazen.pc\" DESTINATION \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig\")
")
