# libFuzzer targets (docs/hardening.md, "Fuzzing").  Included by the top-level
# CMakeLists.txt when -DALHAZEN_BUILD_FUZZERS=ON (preset `fuzz`, clang++).
#
# Every fuzz_*.cpp here becomes an executable linked with
# -fsanitize=fuzzer,${ALHAZEN_FUZZ_SANITIZE}; the library components it links are
# instrumented with -fsanitize=fuzzer-no-link,${ALHAZEN_FUZZ_SANITIZE} so that
# libFuzzer's coverage feedback and the sanitizers' checks reach into the library.
# ALHAZEN_FUZZ_SANITIZE is address,undefined (preset `fuzz`, CI's short run) or
# undefined (preset `fuzz-volume`, long runs: no ASan, whose allocator and shadow
# memory took most of an execution of the solver targets; docs/hardening.md, "Fuzzing").
# UBSan findings abort (-fno-sanitize-recover=all) so the fuzzer reports them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ALHAZEN_BUILD_FUZZERS needs clang++ (libFuzzer); use the `fuzz` preset")
endif()
set(ALHAZEN_FUZZ_SANITIZE "address,undefined" CACHE STRING
    "sanitizers of the fuzz targets besides libFuzzer (address,undefined or undefined)")
if(NOT ALHAZEN_FUZZ_SANITIZE MATCHES "^(address,undefined|undefined)$")
  message(FATAL_ERROR "ALHAZEN_FUZZ_SANITIZE must be address,undefined or undefined (got '${ALHAZEN_FUZZ_SANITIZE}')")
endif()

set(ALHAZEN_FUZZ_INSTRUMENT -fsanitize=fuzzer-no-link,${ALHAZEN_FUZZ_SANITIZE} -fno-sanitize-recover=all
    -fno-omit-frame-pointer -g)
foreach(comp_target IN LISTS ALHAZEN_COMPONENT_TARGETS ITEMS alhazen_core_cgal)
  target_compile_options(${comp_target} PRIVATE ${ALHAZEN_FUZZ_INSTRUMENT})
endforeach()

# reject_input.cpp (reject_input.hpp): clears the coverage counters; compiled without coverage
# instrumentation (an instrumented file naming the counters' section loses its registration).
add_library(alhazen_fuzz_reject OBJECT reject_input.cpp)
target_include_directories(alhazen_fuzz_reject PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(alhazen_fuzz_reject PRIVATE alhazen_options)
target_compile_options(alhazen_fuzz_reject PRIVATE -fsanitize=${ALHAZEN_FUZZ_SANITIZE} -fno-sanitize-recover=all)

file(GLOB ALHAZEN_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src IN LISTS ALHAZEN_FUZZ_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,${ALHAZEN_FUZZ_SANITIZE} -fno-sanitize-recover=all
    -fno-omit-frame-pointer -g)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${ALHAZEN_FUZZ_SANITIZE})
  target_link_libraries(${name} PRIVATE alhazen alhazen_options alhazen_fuzz_reject PkgConfig::MPFR PkgConfig::GMP
    Threads::Threads)
  list(APPEND ALHAZEN_FUZZ_TARGETS ${name})
endforeach()
# The option parser lives in the CLI (src/cli/app.cpp, CLI11 header-only):
# compiled into its fuzz target directly.
if(TARGET fuzz_options)
  target_sources(fuzz_options PRIVATE ${PROJECT_SOURCE_DIR}/src/cli/app.cpp)
endif()
add_custom_target(alhazen_fuzzers DEPENDS ${ALHAZEN_FUZZ_TARGETS})
