// alhazen core — the solution in closed form, where the classification
// finds it without isolating a root: x, y in a quadratic field Q(sqrt d)
// for the pole family and for a repeated root of r (docs/derivation.md
// §3.1, §3.3; the flags they decide are defined in predicates.hpp).
// Method: the candidates are written exactly in Q(sqrt d) and the selection
// rule of Theorem 2 is applied by exact signs there (quad_sign); by
// uniqueness (Theorem 1) at most one candidate passes (two throw
// std::logic_error, a bug the proofs exclude).
// Degenerate cases: d a rational square collapses to Q (d = 0); D = 0 at
// the pole gives one point for both signs; a repeated root at the pole
// (den = 0) is not selected here (the pole family handles it).
// Internal header: GMP types allowed.
#pragma once

#include <gmpxx.h>

#include "core/exact_number.hpp"
#include "core/predicates.hpp"
#include "core/quartic.hpp"

namespace alhazen::core {

/// Collapses Q(sqrt d) to Q when d is a rational square (then d = 0 and the
/// sqrt parts of x and y are folded in); with d = 0 the sqrt parts are
/// cleared.  Guaranteed: the values x, y are unchanged.
void collapse_field(mpq_class& d, Quad& x, Quad& y);

/// The pole family (c = 2b^2 - b with b < 0).  Returns true when the
/// solution is at y0 = -1/(2b), with x, y in Q(sqrt d) (normalises v).
bool pole_solution(Invariants& v, mpq_class& d, Quad& x, Quad& y);

/// Repeated roots of r (rz its primitive integer form).  Sets squarefree
/// and g = gcd(r, r') (monic; {1} when square-free, proven by a modular
/// certificate or over Q) and returns true when the solution is one of the
/// repeated roots other than the pole, with x, y in Q(sqrt d).
bool repeated_solution(Invariants& v, const ZPoly& rz, bool& squarefree, QPoly& g, mpq_class& d, Quad& x, Quad& y);

}  // namespace alhazen::core
