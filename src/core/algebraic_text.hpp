// alhazen core — the algebraic description of an exact solution as text
// (SolveOptions::want_algebraic; the fields are documented with
// AlgebraicDescription in include/alhazen/types.hpp).
// Internal header: GMP/MPFR types allowed.
#pragma once

#include "core/exact_solver.hpp"

namespace alhazen::core {

/// Fills `ad` with the description of sol's N (status reflects); normalises
/// sol's invariants.  Guaranteed: the interval [lo, hi] contains y* and
/// holds no other root of the written factor.
void fill_algebraic(ExactSolution& sol, AlgebraicDescription& ad);

}  // namespace alhazen::core
