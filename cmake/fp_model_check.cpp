// Compiled into every library component (cmake/fp_model.cmake) with that
// component's flags: fails the build when the floating-point model the
// error bounds assume does not hold (docs/numeric.md, "What the
// floating-point code assumes").  Defines nothing.
#include <cfloat>

static_assert(FLT_EVAL_METHOD == 0, "alhazen needs FLT_EVAL_METHOD == 0: no extended-precision intermediates (docs/numeric.md)");
#ifdef __FAST_MATH__
#error "alhazen must not be compiled with -ffast-math (docs/numeric.md)"
#endif
#if defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__
#error "alhazen must not be compiled with -ffinite-math-only (docs/numeric.md)"
#endif
static_assert(sizeof(double) == 8 && DBL_MANT_DIG == 53, "alhazen needs IEEE-754 binary64 doubles (docs/numeric.md)");
