# Every tests/<group>/test_*.cpp is one Boost.Test executable registered with
# CTest.  Tests link the whole library (never CGAL: only the library's
# isolation.cpp includes it); CLI tests get the tool's path.
find_package(Boost 1.74 REQUIRED COMPONENTS unit_test_framework)

# ALHAZEN_TEST_COMPILE_OPTIONS: extra options for the test programs only (not the library). The
# sanitizer presets set -O0: Boost.Test's macros make huge functions that ASan instruments slowly
# at -O2 (6x the compile time), while the library under test keeps its own optimisation.
set(ALHAZEN_TEST_COMPILE_OPTIONS "" CACHE STRING "Extra compile options for the test programs only, e.g. -O0")
file(GLOB ALHAZEN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
foreach(src IN LISTS ALHAZEN_TEST_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  get_filename_component(dir ${src} DIRECTORY)
  get_filename_component(group ${dir} NAME)
  set(tgt ${group}_${name})
  add_executable(${tgt} ${src})
  target_include_directories(${tgt} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${tgt} PRIVATE alhazen alhazen_options Boost::unit_test_framework
    PkgConfig::MPFR PkgConfig::GMP Threads::Threads)
  target_compile_definitions(${tgt} PRIVATE BOOST_TEST_DYN_LINK
    ALHAZEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${tgt} PRIVATE ${ALHAZEN_TEST_COMPILE_OPTIONS})
  if(TARGET alhazen_cli)
    add_dependencies(${tgt} alhazen_cli)
    target_compile_definitions(${tgt} PRIVATE ALHAZEN_CLI_PATH="$<TARGET_FILE:alhazen_cli>")
  endif()
  add_test(NAME ${group}.${name} COMMAND ${tgt} --log_level=test_suite --report_level=short)
  set_tests_properties(${group}.${name} PROPERTIES LABELS ${group} TIMEOUT 900)
endforeach()
