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
// iff f(k/lc(f)) = 0 (decided exactly).  A modular filter (f has no root
// modulo a small prime not dividing lc(f) => no rational root) usually
// decides first without refining.
// Fast isolation of one root (used by solve_exact before CGAL): Aberth's
// iteration in double on a 2^sigma-scaled copy of f gives approximations;
// certify_bracket turns one into a bracket with an exact sign change.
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

/// A polynomial h(2^sigma z) with coefficients rounded to doubles and scaled
/// by a common power of two (no overflow for any input size): for fast
/// approximate evaluation only (never for a decision).
struct ScaledPoly {
    std::vector<double> g;
    ScaledPoly(const ZPoly& h, long sigma);
    double operator()(double z) const;
    double derivative(double z) const;
};

/// Returns the exponent sigma that balances f's roots around magnitude 1
/// (y = 2^sigma z): sigma ~ log2 |f_0 / f_n|^(1/n).
long balancing_exponent(const ZPoly& f);

/// Returns the scales sigma at which f's roots lie (|y| ~ 2^sigma), one per
/// edge of f's Newton polygon (upper hull of (i, log2 |f_i|)), merged when
/// close: a single double-precision copy of f cannot hold roots of widely
/// different magnitudes, so each scale gets its own.
std::vector<long> root_scales(const ZPoly& f);

/// Approximates the real roots z of f(2^sigma z) in double (Aberth's
/// simultaneous iteration on the scaled polynomial, then Newton polishing);
/// returns approximations of the roots that look real, most real first.
/// An approximation only: callers certify it (certify_bracket).
std::vector<double> approximate_real_roots(const ZPoly& f, long sigma);

/// Tries to build a certified bracket around y ~ z 2^sigma: dyadic
/// endpoints (z -+ delta) 2^sigma with exact signs of f of opposite signs.
/// Returns false when the signs do not certify it (no bracket is made).
/// The caller must still prove that f has only one root in it (e.g. by the
/// selection rule and uniqueness, solve_exact.cpp) before using it.
bool certify_bracket(const ZPoly& f, double z, long sigma, RootBracket& out);

/// Resolves a cluster of close roots near y ~ z 2^sigma, where double
/// evaluation of f cannot separate them: f is shifted exactly to the
/// dyadic centre c (G(s) = 2^(kn) f((m + s)/2^k), c = m/2^k, integer Taylor
/// shift), G's roots nearest to c (its smallest root scale) are
/// approximated in double (now accurate relative to their distance from c)
/// and certified as for certify_bracket or by the sign change between the
/// midpoints to their neighbours; a group of still-coincident
/// approximations is shifted to again (one chain of shifts per cluster, at
/// most `depth` deep and 4096 shifts per call; each gains about 26 bits, so
/// roots 2^-8000 apart relative to their size need about 300).  Returns the
/// certified sign-change brackets (in y), possibly none.
std::vector<RootBracket> cluster_brackets(const ZPoly& f, double z, long sigma);
/// As above, shifting again (up to `depth` times) where a cluster persists.
std::vector<RootBracket> cluster_brackets(const ZPoly& f, double z, long sigma, int depth);

}  // namespace alhazen::core
