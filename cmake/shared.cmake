# The shared library libalhazen.so (-DBUILD_SHARED_LIBS=ON; docs/python.md,
# "C and C++ consumers").  The component archives (PIC) are linked whole into
# one shared object; the version script alhazen.map exports only the public
# API of include/alhazen/ (every other symbol, including the library's copies
# of CGAL/Boost templates, is local), so the ABI is what the headers declare.
add_library(alhazen_shared SHARED ${PROJECT_SOURCE_DIR}/cmake/shared_stub.cpp)
set_target_properties(alhazen_shared PROPERTIES OUTPUT_NAME alhazen EXPORT_NAME alhazen
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LINK_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/alhazen.map)
set(_whole)
foreach(t IN LISTS ALHAZEN_COMPONENT_TARGETS)
  list(APPEND _whole $<TARGET_FILE:${t}>)
endforeach()
add_dependencies(alhazen_shared ${ALHAZEN_COMPONENT_TARGETS})
target_link_libraries(alhazen_shared PRIVATE -Wl,--whole-archive ${_whole} -Wl,--no-whole-archive
  PkgConfig::MPFR PkgConfig::GMP hwy::hwy Threads::Threads)
target_link_options(alhazen_shared PRIVATE "LINKER:--version-script=${PROJECT_SOURCE_DIR}/cmake/alhazen.map"
  "LINKER:--no-undefined")
target_include_directories(alhazen_shared INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(alhazen_shared INTERFACE cxx_std_17)
