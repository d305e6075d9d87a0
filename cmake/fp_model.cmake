# The floating-point model the proofs rely on (docs/numeric.md, "What the
# floating-point code assumes"): the one place where its compiler flags are
# stated, and the checks that they hold.
#
#   ALHAZEN_FP_FLAGS    -ffp-contract=off -fno-fast-math, given to every
#                       translation unit of the library, CLI, tests, benches
#                       and the Python module (through alhazen_options).
#   -frounding-math     only for the CGAL translation unit (CGAL::CGAL adds
#                       it; target alhazen_core_cgal): CGAL's interval
#                       arithmetic switches the rounding mode; no other code
#                       does, so no other code needs it.
#
# Checked (1) at configure time: the compiler, given ALHAZEN_FP_FLAGS and an
# instruction set with fma (-mfma on x86-64), does not fuse a*b+c
# (cmake/fp_contract_check.cpp compiled to assembly, no fma instruction);
# the same file with -ffp-contract=fast must show one, else the check could
# not see a fusion and says so; (2) at compile time in every component
# (cmake/fp_model_check.cpp): FLT_EVAL_METHOD == 0 and no __FAST_MATH__.
set(ALHAZEN_FP_FLAGS -ffp-contract=off -fno-fast-math)

set(_fp_src ${CMAKE_CURRENT_LIST_DIR}/fp_contract_check.cpp)
set(_fp_isa)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64|i.86")
  set(_fp_isa -mfma)
endif()
function(_alhazen_fp_asm out)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -O2 ${_fp_isa} ${ARGN} -S -o - ${_fp_src}
    RESULT_VARIABLE _rc OUTPUT_VARIABLE _asm ERROR_VARIABLE _err)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "alhazen: the fp-contract check did not compile (${CMAKE_CXX_COMPILER} ${ARGN}): ${_err}")
  endif()
  set(${out} "${_asm}" PARENT_SCOPE)
endfunction()
_alhazen_fp_asm(_asm_ours ${ALHAZEN_FP_FLAGS})
if(_asm_ours MATCHES "fma|fmadd|fmla|fmsub")
  message(FATAL_ERROR "alhazen: with ${ALHAZEN_FP_FLAGS} the compiler still fuses a*b+c into an fma "
    "(cmake/fp_contract_check.cpp); the error bounds of the filters would not hold (docs/numeric.md)")
endif()
_alhazen_fp_asm(_asm_fused -ffp-contract=fast)
if(_asm_fused MATCHES "fma|fmadd|fmla|fmsub")
  message(STATUS "alhazen: fp-contract check: a*b+c is not fused with ${ALHAZEN_FP_FLAGS} (it is with -ffp-contract=fast)")
else()
  message(STATUS "alhazen: fp-contract check: no fusion seen even with -ffp-contract=fast on this target; nothing to detect")
endif()
