// alhazen paths — exact proof that r has no rational root (irrationality.cpp;
// docs/paths.md, "Irrationality certificate").
#pragma once

#include "alhazen/types.hpp"

namespace alhazen::paths {

/// Returns true only if the quartic r(y) of q (docs/derivation.md §3) certainly has no
/// rational root: some odd prime p with p not dividing the leading
/// coefficient leaves r without a root modulo p.  false means "not proved"
/// (r may or may not have a rational root).  Requires non-parallel q.
bool quartic_has_no_rational_root(const DoubleQuery& q) noexcept;

/// For a reflecting q whose line LS is exactly tangent to the sphere (G = 0, decided here by the
/// floating-point expansions, exact_classify.hpp; false when G != 0 or undecided) at T = L + t (S - L), not grazing: r(y_T) = 0 with y_T = 1 - t = (A - B)/(A - 2B + K)
/// rational, so r = (y - y_T) g over Q and the modular test above can never succeed.  Returns
/// true only if g has no rational root: some odd prime p with A - 2B + K and lc(r) units modulo
/// p (then y_T and g are p-integral, and a rational root of g, whose leading coefficient is a
/// unit, would be p-integral and reduce to a root of g mod p) leaves g without a root modulo p.
/// With the certificate's N.S - 1 > 0 and den != 0 on the solution's box (T has N.S - 1 = 0,
/// and den != 0 fixes x from y), y* != y_T: y* is irrational.
/// Small dyadic inputs (degenerate_int.hpp, q = V 2^e) take the residues of the integers V
/// (every coefficient of R^6 r is homogeneous of degree 6, so the roots modulo p are the same)
/// when use_integers (the default; false: of the inputs, for the tests).
/// (Out of line: the expansions' ~150 KB frame stays out of the certified kernel's.)
bool tangent_line_root_irrational(const DoubleQuery& q, bool use_integers = true) noexcept;

}  // namespace alhazen::paths
