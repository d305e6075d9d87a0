// alhazen paths — the certified path's continuation in MPFR (docs/paths.md, "Certified path",
// step 8): when the double-double certificate holds but a coordinate's enclosure is wider than
// 2^-bits (huge |N|: 2^-bits absolute needs log2|N| + bits significant bits) or its rounding
// test declines, the solution is refined from the certified box instead of running the whole
// exact path.
//
// Method, on the scaled system F = (F1, F2) of krawczyk.hpp (F1 = |x s + y l|^2 - R^2,
// F2 = 2 y (N.l) + R^2 (x - y - 1), s, l the exact scaled differences):
//  1. Newton's method in MPFR (approximations only) from the double-double point to the
//     absolute accuracy target + 8, target = bits + 7 + log2(up) (the absolute accuracy of
//     x, y that N needs), on a schedule taken backward from it (a_0 = target + 8,
//     a_(k+1) = a_k / 2 + 4: each step doubles the accuracy): a step from accuracy a aiming at
//     a_k evaluates F at a_k + mag + 40 bits and the Jacobian and the solve at a_k - a + mag + 40
//     (the step's own relative accuracy), so only the last step's F and the residual below run
//     at full precision.  F is evaluated through the exact invariants A = s.s, B = s.l, K = l.l
//     (computed once, exactly): N.s = x A + y B, N.l = x B + y K, |N|^2 = x N.s + y N.l;
//  2. Krawczyk's test at that point m with X = m + [-rho, rho]^2 (rho <= 2^-(target+1)):
//     F(m) is evaluated the same way at precision pf in round to nearest with the a priori bound
//     |F^(m) - F(m)| <= 16 u perm (u = 2^-pf; at most 5 roundings per term, gamma_5 <= 16 u;
//     perm = sum_j P_j^2 + R^2 for F1, 2 |y| sum_j P_j |l_j| + R^2 (|x| + |y| + 1) for F2 with
//     P_j = |x s_j| + |y l_j|, which bound the same expressions on absolute values), the rest in
//     the double intervals of interval.hpp: K(X) - m = -Y F(m) + (I - Y J(X)) [-rho, rho]^2
//     strictly inside [-rho, rho]^2 proves a zero of F in X, inside m + K(X) - m;
//  3. that zero is the solution: m + (K(X) - m) must lie inside the double-double certified
//     box (krawczyk.hpp), which holds exactly one zero of F, the solution;
//  4. N_i = C_i + up (x s_i + y l_i) as a midpoint in MPFR at pN >= log2|N_i| + bits + 12 bits
//     (round to nearest, error <= 8 u (|C_i| + 2 up P_i), P_i = |mx s_i| + |my l_i|) plus the
//     box's contribution up ((x - mx) s_i + (y - my) l_i) in intervals; the rounding test
//     RN(lo) = RN(hi) (both nonzero); the endpoints rounded outward to 2^-(bits+3) of their
//     binade's grid (at least 8 bits) and written in MPFR's "%Ra" form, width <= 2^-bits.
// When the double-double box alone is already narrow enough (large |C| with a small sphere:
// extreme_offset), steps 1-3 are skipped and step 4 runs on that box.
// Any failed step returns false: the caller runs the exact path (its reason counted).
#pragma once

#include <array>

#include "alhazen/types.hpp"
#include "paths/degenerate.hpp"
#include "paths/interval.hpp"
#include "paths/kernel.hpp"

namespace alhazen::paths {

/// The certified path's solution box: the double-double point (x, y) and the box xs x ys
/// proved to contain the solution (the unique zero of F in a larger box; krawczyk.hpp).
struct CertifiedBox {
    DD x, y;
    Iv xs, ys;
};

/// Sets res.n[i] (when round[i]) and res.enclosure[i] (when want_enclosure and enclose[i])
/// for the coordinates asked; false when a step declines (res may be partly set).
bool continue_in_mpfr(const DoubleQuery& q, const ExactDiffs& e, double up, const CertifiedBox& box, int bits,
                      bool want_enclosure, const std::array<bool, 3>& round, const std::array<bool, 3>& enclose,
                      Result& res);

/// The closed forms' continuation (degenerate.hpp): coordinate i of a parallel or pole answer
/// (irrational, its rounding decided by the double-double enclosure) enclosed in MPFR
/// intervals (outward rounding) at max(64, log2|N_i| + bits + 24) bits from the same formula,
/// endpoints as in step 4 above; false when the width still exceeds 2^-(bits+1) or a guard
/// fails (grazing answers are rational: never asked).
bool closed_form_enclosure(const DoubleQuery& q, const ExactDiffs& e, double up, ClosedKind kind, int i, int bits,
                           Endpoint& lo, Endpoint& hi);

}  // namespace alhazen::paths
