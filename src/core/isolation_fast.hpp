// alhazen core — fast certified isolation of the solution root y* (no CGAL;
// the CGAL isolation of every real root is isolation.hpp).
//
// Brackets from double approximations (root_approx.hpp): certify_bracket
// turns an approximation z 2^sigma into dyadic endpoints with an exact sign
// change of f; cluster_brackets resolves roots too close for double
// evaluation by exact integer Taylor shifts to the cluster's centre.
// fast_select picks the bracket of y* by the selection rule of Theorem 2
// (docs/derivation.md): strictly on the whole bracket by interval
// arithmetic, or exactly at the single root of a bracket proven isolating by
// Descartes' rule; uniqueness of the reflection point proves the chosen
// bracket isolates y* (proof at fast_select in isolation_fast.cpp).
// Degenerate cases: no candidate certified (returns false: the caller uses
// CGAL); exact rational roots found by a shift are reported exact and left
// to the exact path; non-finite double estimates give no bracket.
// Internal header: GMP/MPFR types allowed.
#pragma once

#include <gmpxx.h>

#include <vector>

#include "core/predicates.hpp"
#include "core/quartic.hpp"
#include "core/refinement.hpp"

namespace alhazen::core {

/// Integer selection polynomials (R^2 xnum, R^2 den, R^2 u, R^4 w with the
/// D-scaled invariants: same signs and the same ratio x = xnum/den as the
/// unit-sphere ones of quartic.hpp), trimmed.
struct SelectionPolys {
    ZPoly xnum, den, u, w;
    explicit SelectionPolys(const Invariants& v);
};

/// Tries to build a certified bracket around y ~ z 2^sigma: dyadic
/// endpoints (z -+ delta) 2^sigma with exact signs of f of opposite signs.
/// Returns false when the signs do not certify it (no bracket is made).
/// The caller must still prove that f has only one root in it (e.g. by the
/// selection rule and uniqueness, fast_select) before using it.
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

/// Returns true when f has exactly one root in (lo, hi) (f(lo), f(hi) != 0),
/// decided exactly by Descartes' rule of signs.
bool one_root_in(const ZPoly& f, const mpq_class& lo, const mpq_class& hi);

/// Returns true when the selection rule of Theorem 2 (den != 0, y >= 0,
/// xnum den > 0, u den >= 0, w den >= 0) holds at the root of f that b
/// isolates, decided by exact signs (sign_at_root, which may refine b); then
/// sets den_sign to sign(den(y)).  Guaranteed exact; b must isolate one root.
bool selection_exact(RootBracket& b, const SelectionPolys& sp, int& den_sign);

/// Returns true and sets `out` to a bracket guaranteed to isolate y* (the
/// root of the square-free f selected by the rule of Theorem 2, sp built
/// from the same query); false when the fast method does not succeed.
bool fast_select(const ZPoly& f, const SelectionPolys& sp, RootBracket& out);

}  // namespace alhazen::core
