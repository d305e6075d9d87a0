cmake_minimum_required(VERSION 3.25)
project(alhazen VERSION 0.1.0 DESCRIPTION "Certified point of reflection on a sphere" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ALHAZEN_WERROR "Treat warnings as errors" OFF)
option(ALHAZEN_BUILD_TESTS "Build the test suite" ON)
option(ALHAZEN_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(ALHAZEN_BUILD_BENCH "Build the benchmark executables bench/bench_*.cpp" ON)
set(ALHAZEN_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. address,undefined or thread")

include(GNUInstallDirs)

# --- Dependencies -----------------------------------------------------------
find_package(CGAL 5 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MPFR REQUIRED IMPORTED_TARGET mpfr)
pkg_check_modules(GMP REQUIRED IMPORTED_TARGET gmp gmpxx)
find_package(Threads REQUIRED)
# fast_float (header only, Debian libfast-float-dev): correctly rounded
# decimal-to-binary64 conversion for --numbers double (src/core/number_parse.cpp).
include(CheckIncludeFileCXX)
check_include_file_cxx(fast_float/fast_float.h ALHAZEN_HAVE_FAST_FLOAT)
if(NOT ALHAZEN_HAVE_FAST_FLOAT)
  message(FATAL_ERROR "fast_float/fast_float.h not found: install libfast-float-dev (scripts/install-deps.sh)")
endif()
# xxHash (Debian libxxhash-dev, used header-only: XXH_INLINE_ALL in
# src/datasets/checksum.cpp, so neither the build nor the installed library
# links libxxhash): the XXH3-64 checksum of dataset manifests.
check_include_file_cxx(xxhash.h ALHAZEN_HAVE_XXHASH)
if(NOT ALHAZEN_HAVE_XXHASH)
  message(FATAL_ERROR "xxhash.h not found: install libxxhash-dev (scripts/install-deps.sh)")
endif()

# Dragonbox (header only, Debian libdragonbox-dev): the shortest decimal
# digits of a binary64 value (src/core/number_text.cpp, write_shortest_decimal).
# Its headers live in a versioned directory; only number_text.cpp sees it.
find_package(dragonbox CONFIG QUIET)
if(TARGET dragonbox::dragonbox)
  get_target_property(ALHAZEN_DRAGONBOX_INCLUDE dragonbox::dragonbox INTERFACE_INCLUDE_DIRECTORIES)
else()
  find_path(ALHAZEN_DRAGONBOX_INCLUDE dragonbox/dragonbox.h PATH_SUFFIXES dragonbox-1.1.3)
endif()
if(NOT ALHAZEN_DRAGONBOX_INCLUDE OR NOT EXISTS "${ALHAZEN_DRAGONBOX_INCLUDE}/dragonbox/dragonbox.h")
  message(FATAL_ERROR "dragonbox/dragonbox.h not found: install libdragonbox-dev (scripts/install-deps.sh)")
endif()

# Highway (Debian libhwy-dev): the SIMD batch path's vector code, compiled once per
# instruction set and dispatched at run time (src/paths/simd_fast.cpp, the only file that
# includes it; docs/paths.md, "SIMD batch path").  libhwy.so chooses the target.
find_package(hwy 1.0 CONFIG QUIET)
if(NOT hwy_FOUND)
  message(FATAL_ERROR "Highway (hwy) not found: install libhwy-dev (scripts/install-deps.sh)")
endif()

# --- Common compile options ---------------------------------------------------
# The floating-point flags the error bounds rely on are stated and checked in
# cmake/fp_model.cmake (docs/numeric.md); alhazen_options carries them and the
# warnings to every target of the build (never exported).
include(cmake/fp_model.cmake)
add_library(alhazen_options INTERFACE)
target_compile_options(alhazen_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion ${ALHAZEN_FP_FLAGS})
if(ALHAZEN_WERROR)
  target_compile_options(alhazen_options INTERFACE -Werror)
endif()
if(ALHAZEN_SANITIZE)
  target_compile_options(alhazen_options INTERFACE -fsanitize=${ALHAZEN_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(alhazen_options INTERFACE -fsanitize=${ALHAZEN_SANITIZE})
endif()
target_compile_definitions(alhazen_options INTERFACE $<$<CONFIG:Release>:NDEBUG> $<$<CONFIG:RelWithDebInfo>:NDEBUG>)

# The version, from project() only: src/core/numbers.cpp includes the
# generated alhazen_version.hpp.
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/alhazen_version.hpp @ONLY)

# --- Library components (docs/architecture.md) ---------------------------------
# One static library per room, each linking exactly what its sources include:
#   core     : numbers, exact predicates, quartic, isolation, refinement,
#              rounding, exact solve, the worker pool     -> GMP, MPFR, Threads
#   paths    : fast path, filters, certified path, batches -> core
#   formats  : number text, record reading, JSON/CSV writing, output files -> core
#   datasets : families, generate, manifest, verify, plots -> ellipsoid, paths, formats, core
#   ellipsoid: the reflection point on an ellipsoid, datums         -> paths, core
# alhazen::alhazen links them all.  CGAL (header-only) reaches one translation
# unit only: the object library alhazen_core_cgal (src/core/isolation.cpp),
# whose objects go into alhazen_core; the installed archives need GMP and
# MPFR alone.
set(ALHAZEN_CGAL_SOURCES ${PROJECT_SOURCE_DIR}/src/core/isolation.cpp)
add_library(alhazen_core_cgal OBJECT ${ALHAZEN_CGAL_SOURCES})
target_include_directories(alhazen_core_cgal PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
# CGAL's usage requirements (-frounding-math, CGAL_USE_GMPXX, Boost's include
# path) stay on this target: PRIVATE, and the objects are added as sources.
target_link_libraries(alhazen_core_cgal PRIVATE alhazen_options CGAL::CGAL PkgConfig::GMP PkgConfig::MPFR)
target_compile_definitions(alhazen_core_cgal PRIVATE CGAL_DISABLE_ROUNDING_MATH_CHECK=1)
set_target_properties(alhazen_core_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)

# In dependency order (the static pkg-config Libs list them reversed): datasets uses ellipsoid.
set(ALHAZEN_COMPONENTS core paths formats ellipsoid datasets)
set(ALHAZEN_COMPONENT_TARGETS)
foreach(comp IN LISTS ALHAZEN_COMPONENTS)
  file(GLOB _srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${comp}/*.cpp)
  list(REMOVE_ITEM _srcs ${ALHAZEN_CGAL_SOURCES})
  add_library(alhazen_${comp} STATIC ${_srcs} ${PROJECT_SOURCE_DIR}/cmake/fp_model_check.cpp)
  target_include_directories(alhazen_${comp}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(alhazen_${comp} PRIVATE $<BUILD_INTERFACE:alhazen_options>)
  set_target_properties(alhazen_${comp} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${comp})
  list(APPEND ALHAZEN_COMPONENT_TARGETS alhazen_${comp})
endforeach()
# The true dependencies (the #includes and the symbols of each room).
target_sources(alhazen_core PRIVATE $<TARGET_OBJECTS:alhazen_core_cgal>)
# Only numbers.cpp sees the build tree's generated/ directory, so every other object's compile
# line names no build-tree path and is the same in any build tree of the same configuration
# (ccache reuses them: tests/consumer/run.sh's shared build after the CI build).
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/core/numbers.cpp PROPERTIES INCLUDE_DIRECTORIES ${PROJECT_BINARY_DIR}/generated)
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/core/number_text.cpp PROPERTIES INCLUDE_DIRECTORIES ${ALHAZEN_DRAGONBOX_INCLUDE})
target_link_libraries(alhazen_core PUBLIC PkgConfig::GMP PkgConfig::MPFR PRIVATE Threads::Threads)
target_link_libraries(alhazen_paths PUBLIC alhazen_core)
# The double kernels call sqrt on hot paths: -fno-math-errno lets it be the
# one correctly rounded instruction (sqrtsd) with no errno-setting library
# call behind it; the result is the same IEEE square root (docs/numeric.md).
# (A source property: it must come after alhazen_options' -fno-fast-math, which
# would turn math-errno back on.)
file(GLOB _alhazen_paths_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/paths/*.cpp)
set_source_files_properties(${_alhazen_paths_srcs} PROPERTIES COMPILE_OPTIONS -fno-math-errno)
# Highway's headers and its HWY_SHARED_DEFINE reach simd_fast.cpp only; alhazen_paths links libhwy.
# (Its include directory only when it is not the compiler's own: -I/usr/include would
# reorder the system headers and break libstdc++'s #include_next.)
get_target_property(_hwy_inc hwy::hwy INTERFACE_INCLUDE_DIRECTORIES)
list(REMOVE_ITEM _hwy_inc ${CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES})
# ALHAZEN_SIMD_COMPILE_OPTIONS (the sanitizer presets: -O0) are added to that file alone: under
# ASan+UBSan at -O2 its five Highway targets take ~540 s to compile (at -O0: 7 s).
set(ALHAZEN_SIMD_COMPILE_OPTIONS "" CACHE STRING "extra compile options for src/paths/simd_fast.cpp")
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/paths/simd_fast.cpp PROPERTIES
  COMPILE_DEFINITIONS HWY_SHARED_DEFINE INCLUDE_DIRECTORIES "${_hwy_inc}"
  COMPILE_OPTIONS "-fno-math-errno;${ALHAZEN_SIMD_COMPILE_OPTIONS}")
target_link_libraries(alhazen_paths PRIVATE $<LINK_ONLY:hwy::hwy>)
target_link_libraries(alhazen_formats PUBLIC alhazen_core)
target_link_libraries(alhazen_datasets PUBLIC alhazen_ellipsoid alhazen_paths alhazen_formats alhazen_core)
# ellipsoid: the reflection point on an ellipsoid (docs/ellipsoid.md); the sphere's exact
# classifier (core) is used for the quartic flags on A = B = C only.
# The floating-point filter (ell_filter.cpp, ell_krawczyk_dd.cpp) uses the paths' interval
# types (header-only) and endpoint writer, and calls sqrt on its hot path like the paths.
target_link_libraries(alhazen_ellipsoid PUBLIC alhazen_paths alhazen_core)
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/ellipsoid/ell_filter.cpp
  ${PROJECT_SOURCE_DIR}/src/ellipsoid/ell_krawczyk_dd.cpp ${PROJECT_SOURCE_DIR}/src/ellipsoid/ell_approx.cpp
  PROPERTIES COMPILE_OPTIONS -fno-math-errno)

add_library(alhazen INTERFACE)
target_link_libraries(alhazen INTERFACE ${ALHAZEN_COMPONENT_TARGETS})
target_include_directories(alhazen INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(alhazen INTERFACE cxx_std_17)

# The shared library (-DBUILD_SHARED_LIBS=ON; cmake/shared.cmake): libalhazen.so
# made of the component archives, exporting only the public API.
if(BUILD_SHARED_LIBS)
  include(cmake/shared.cmake)
endif()
add_library(alhazen::alhazen ALIAS alhazen)

# --- Command-line tool ----------------------------------------------------------
file(GLOB ALHAZEN_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.cpp)
if(ALHAZEN_CLI_SOURCES)
  add_executable(alhazen_cli ${ALHAZEN_CLI_SOURCES})
  set_target_properties(alhazen_cli PROPERTIES OUTPUT_NAME alhazen)
  target_include_directories(alhazen_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
  # The option parser (src/cli/app.hpp): CLI11, header-only (Debian libcli11-dev).
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp)
  if(NOT CLI11_INCLUDE_DIR)
    message(FATAL_ERROR "CLI11 not found (CLI/CLI.hpp): install libcli11-dev (scripts/install-deps.sh)")
  endif()
  target_include_directories(alhazen_cli SYSTEM PRIVATE ${CLI11_INCLUDE_DIR})
  target_link_libraries(alhazen_cli PRIVATE alhazen alhazen_options)
  install(TARGETS alhazen_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# --- Benchmarks: every bench/bench_*.cpp is an executable (figures, not tests) ---
# (OFF in the sanitizer and fuzz presets: nothing there runs them, and bench_exact compiles CGAL.)
if(ALHAZEN_BUILD_BENCH)
file(GLOB ALHAZEN_BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/bench_*.cpp)
foreach(src IN LISTS ALHAZEN_BENCH_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(alhazen_${name} ${src})
  target_include_directories(alhazen_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(alhazen_${name} PRIVATE alhazen alhazen_options)
  if(name STREQUAL "bench_exact")  # compares against CGAL directly
    target_link_libraries(alhazen_${name} PRIVATE CGAL::CGAL)
    target_compile_definitions(alhazen_${name} PRIVATE CGAL_DISABLE_ROUNDING_MATH_CHECK=1)
  endif()
endforeach()
endif()

# --- Python module (python/, docs/python.md) -------------------------------------
# ALHAZEN_PYTHON: ON builds the `alhazen` package and fails loudly when
# pybind11 or Python's development files are missing; OFF skips it; the
# default (AUTO) builds it when both are found and says so either way.
# A sanitizer build skips it under AUTO (an instrumented extension cannot be
# loaded by an uninstrumented python3).
set(ALHAZEN_PYTHON AUTO CACHE STRING "Build the Python module: ON, OFF or AUTO (when pybind11 and Python are found)")
if(ALHAZEN_PYTHON STREQUAL "AUTO" AND ALHAZEN_SANITIZE)
  message(STATUS "alhazen: NOT building the Python module in a sanitizer build (ALHAZEN_SANITIZE=${ALHAZEN_SANITIZE}; -DALHAZEN_PYTHON=ON forces it)")
elseif(NOT ALHAZEN_PYTHON STREQUAL "OFF")
  # The interpreter: the first of python3 on PATH and Debian's /usr/bin/python3
  # that imports numpy (the Python packages come from Debian), unless
  # -DPython_EXECUTABLE=... says otherwise.
  if(NOT Python_EXECUTABLE)
    find_program(_alhazen_path_python python3)
    foreach(_py IN ITEMS ${_alhazen_path_python} /usr/bin/python3)
      execute_process(COMMAND ${_py} -c "import numpy" RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
      if(_rc EQUAL 0)
        set(Python_EXECUTABLE ${_py} CACHE FILEPATH "The Python interpreter of the alhazen module")
        break()
      endif()
    endforeach()
  endif()
  if(ALHAZEN_PYTHON STREQUAL "AUTO")
    find_package(Python 3 COMPONENTS Interpreter Development.Module)
    if(Python_FOUND)
      find_package(pybind11 CONFIG QUIET)
    endif()
    set(_rc 1)
    if(Python_FOUND)
      execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy" RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
    endif()
    if(Python_FOUND AND pybind11_FOUND AND _rc EQUAL 0)
      message(STATUS "alhazen: building the Python module (pybind11 ${pybind11_VERSION}, Python ${Python_VERSION}); -DALHAZEN_PYTHON=OFF skips it")
      set(_alhazen_python ON)
    else()
      message(STATUS "alhazen: NOT building the Python module: pybind11-dev, python3-dev or python3-numpy not found (scripts/install-deps.sh installs them; -DALHAZEN_PYTHON=ON makes this an error)")
      set(_alhazen_python OFF)
    endif()
  else()
    find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
    find_package(pybind11 CONFIG REQUIRED)
    execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy" RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
    if(NOT _rc EQUAL 0)
      message(FATAL_ERROR "ALHAZEN_PYTHON=ON: ${Python_EXECUTABLE} cannot import numpy (install python3-numpy: scripts/install-deps.sh)")
    endif()
    message(STATUS "alhazen: building the Python module (pybind11 ${pybind11_VERSION}, ${Python_EXECUTABLE}, Python ${Python_VERSION})")
    set(_alhazen_python ON)
  endif()
  if(_alhazen_python)
    add_subdirectory(python)
  endif()
else()
  message(STATUS "alhazen: NOT building the Python module (-DALHAZEN_PYTHON=OFF)")
endif()

# --- Install and export (cmake/install.cmake): headers, the library, the
# CMake package (alhazen::alhazen; needs GMP and MPFR only) and alhazen.pc.
include(cmake/install.cmake)

# --- Tests -----------------------------------------------------------------------
if(ALHAZEN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ALHAZEN_BUILD_FUZZERS AND EXISTS ${PROJECT_SOURCE_DIR}/tests/fuzz/CMakeLists.txt)
  add_subdirectory(tests/fuzz)
endif()
