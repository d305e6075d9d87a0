// alhazen core — refinement of an isolated real algebraic number, and exact
// signs of polynomials at it.
//
// A RootBracket holds a square-free integer polynomial f and either an exact
// rational root (exact == true, lo == hi) or rational endpoints lo < hi with
// f(lo) f(hi) < 0 and exactly one root y* of f in (lo, hi).
// Refinement: Newton's iteration in MPFR at doubling precision, started
// from the bracket's midpoint; the new bracket [z - e, z + e] (dyadic) is
// accepted only when exact signs of f at its endpoints (integer Horner
// evaluation at dyadics) show a sign change inside the old bracket: a sign
// change brackets a root, and the old bracket holds only y*, so the new
// bracket is certified.  When Newton's result fails that check (far from
// y*, or f' tiny), exact bisection steps shrink the bracket and Newton is
// retried: refinement always terminates with a certified bracket.
// Exact sign of h at y*: interval evaluation on the bracket decides when
// 0 is excluded; otherwise gcd(f, h) over Q: y* is a root of h iff the
// (square-free) gcd changes sign on the bracket; otherwise the bracket is
// refined until interval evaluation excludes 0 (h(y*) != 0, so it must).
// Rationality: a rational root p/q of the primitive f has q | lc(f), so
// y* rational <=> lc(f) y* is an integer; with a bracket of width
// < 1/|lc(f)| at most one integer k lies in lc(f) [lo, hi], and y* = k/lc(f)
// iff f(k/lc(f)) = 0 (decided exactly).  A modular filter (modular.hpp; f has no root
// modulo a small prime not dividing lc(f) => no rational root) usually
// decides first without refining.
// Approximating roots in double: root_approx.hpp; certified isolation from
// those approximations: isolation_fast.hpp.
// Internal header: GMP/MPFR types allowed.
#pragma once

#include <gmpxx.h>

#include <vector>

#include "core/interval.hpp"
#include "core/isolation.hpp"
#include "core/quartic.hpp"

namespace alhazen::core {

struct RootBracket {
    ZPoly f;
    mpq_class lo, hi;
    bool exact = false;
    int sign_lo = 0;  ///< sign of f(lo) (when !exact)
};

/// Builds a bracket for an isolated root of f.
RootBracket make_bracket(const ZPoly& f, const IsolatedRoot& r);

/// Returns floor(-log2(hi - lo)) (a large value when exact).
long width_log2(const RootBracket& b);

/// Shrinks b so that hi - lo <= 2^-k (or b becomes exact); the result
/// still brackets y*.  Newton steps where they converge fast, exact
/// bisection otherwise (more bisection steps after each failed Newton try).
void refine(RootBracket& b, long k);

/// Returns the exact sign of h(y*).
int sign_at_root(RootBracket& b, const QPoly& h);

/// Encloses y* in an interval at precision `prec` (the bracket as is).
void enclose_root(Ival& y, const RootBracket& b);

/// Returns true and sets v when y* is rational (decided exactly).
bool rational_root(RootBracket& b, mpq_class& v);

/// Returns m 2^e exactly (a dyadic rational).
mpq_class dyadic_q(const mpz_class& m, long e);

}  // namespace alhazen::core
