// alhazen paths — the error-bound calculus of the semi-static filters
// (docs/paths.md, "Filter error bounds").
//
// A predicate is a polynomial expression E in "leaves": the scaled input
// differences (S-C), (L-C), (S-L) (each one rounded subtraction, then an
// exact power-of-two scaling that makes every leaf at most 1 in magnitude)
// and the scaled radius (exact).  E is written once, as a template over its
// number type (filters.hpp, pred_*), and evaluated three ways:
//   double  -> the computed value V^;
//   Perm    -> the computed permanent P^ (same tree, |leaves|, '-' as '+');
//   Bound   -> at compile time, constants alpha, gamma, G such that
//              |V^ - V| <= alpha P + G  and  P <= gamma P^ + H,
// where V is the exact value of E on the exact differences and P the exact
// permanent on the computed leaves.  Per node (u = 2^-53, eta = 2^-1075 the
// largest absolute error of an underflowing product):
//   leaf, rounded:  alpha = u, beta = 1+u, G = 0, M = 1+u, Pm = 1
//                   (model x = RN(x)(1+d), |d| <= u, for the exact difference)
//   leaf, exact:    alpha = 0, beta = 1, G = 0, M = 1, Pm = 1
//   a +- b:         alpha = max(alpha_a + u beta_a, alpha_b + u beta_b)
//                   beta = (1+u) max(beta_a, beta_b), G = (1+u)(G_a + G_b)
//                   M = (1+u)(M_a + M_b), Pm = Pm_a + Pm_b
//   a * b:          alpha = alpha_a beta_b + beta_a alpha_b + u beta_a beta_b
//                   beta = (1+u) beta_a beta_b
//                   G = (1+u) G_a M_b + (alpha_a + (1+u) beta_a) Pm_a G_b + eta
//                   M = (1+2u) M_a M_b (>= (1+u) M_a M_b + eta: every M >= 1)
//                   Pm = Pm_a Pm_b
// (beta: |exact| <= beta P and |computed| <= beta P + G; M: absolute bound on
// both; Pm: absolute bound on P.)  The permanent's own rounding:
//   leaf gamma = 1, H = 0;  sum gamma = (1+u) max(gamma_a, gamma_b), H = H_a + H_b;
//   product gamma = (1+u) gamma_a gamma_b,
//           H = gamma_a gamma_b eta + 2 gamma_a Pm_a H_b + 2 H_a gamma_b Pm_b.
// The decision bound evaluated at run time is  bound = C * P^ + D  with
//   C = alpha gamma (1 + 2^-40),  D = (alpha H + G + 32) 2^-1074
//   (>= 2 (alpha H + G) eta + 2^-1070; G, H are counted in units of eta),
// and the static bound (no permanent; leaves have magnitude <= 1, so P <= Pm)
//   stat = alpha Pm (1 + 2^-40) + D,
// where the factor (1 + 2^-40) covers the rounding of these constants
// (computed here in double with fewer than 2^10 roundings each) and the two
// roundings of C * P^ + D at run time; |V^| > bound implies sign(V) = sign(V^).
// tests/paths/test_filters.cpp recomputes alpha, gamma, G, H in exact rational
// arithmetic and checks C and D against them, and checks |V^ - V| <= bound
// with GMP on random and adversarial near-degenerate inputs.
#pragma once

#include <algorithm>

namespace alhazen::paths {

/// The compile-time error-bound node (see the header comment).  G and H
/// are counted in units of eta = 2^-1075 (which is not a double).
struct Bound {
    double alpha = 0, beta = 1, G = 0, M = 1, Pm = 1;
    double gamma = 1, H = 0;
    int depth = 0;
};

inline constexpr double fb_u = 0x1p-53;

constexpr Bound bound_leaf_rounded() {
    Bound b;
    b.alpha = fb_u;
    b.beta = 1 + fb_u;
    b.M = 1 + fb_u;
    return b;
}

constexpr Bound bound_leaf_exact() { return Bound{}; }

constexpr double cmax(double a, double b) { return a > b ? a : b; }

constexpr Bound operator+(const Bound& a, const Bound& b) {
    Bound c;
    c.alpha = cmax(a.alpha + fb_u * a.beta, b.alpha + fb_u * b.beta);
    c.beta = (1 + fb_u) * cmax(a.beta, b.beta);
    c.G = (1 + fb_u) * (a.G + b.G);
    c.M = (1 + fb_u) * (a.M + b.M);
    c.Pm = a.Pm + b.Pm;
    c.gamma = (1 + fb_u) * cmax(a.gamma, b.gamma);
    c.H = a.H + b.H;
    c.depth = std::max(a.depth, b.depth) + 1;
    return c;
}

constexpr Bound operator-(const Bound& a, const Bound& b) { return a + b; }

constexpr Bound operator*(const Bound& a, const Bound& b) {
    Bound c;
    c.alpha = a.alpha * b.beta + a.beta * b.alpha + fb_u * a.beta * b.beta;
    c.beta = (1 + fb_u) * a.beta * b.beta;
    c.G = (1 + fb_u) * a.G * b.M + (a.alpha + (1 + fb_u) * a.beta) * a.Pm * b.G + 1.0;
    // |computed| <= (1+u) M_a M_b + eta <= (1+2u) M_a M_b, as every M >= 1.
    c.M = (1 + 2 * fb_u) * a.M * b.M;
    c.Pm = a.Pm * b.Pm;
    c.gamma = (1 + fb_u) * a.gamma * b.gamma;
    // P_a P_b <= (g_a P^_a + H_a)(g_b P^_b + H_b) and P^ <= (1+u)^depth Pm + ...:
    // the factors 2 cover (1+u)^depth and the H_a H_b eta^2 term.
    c.H = a.gamma * b.gamma + 2 * a.gamma * a.Pm * b.H + 2 * a.H * b.gamma * b.Pm;
    c.depth = std::max(a.depth, b.depth) + 1;
    return c;
}

/// The run-time constants of one predicate: the semi-static bound is
/// rel * P^ + abs; the static bound `stat` needs no permanent.
struct FilterConstants {
    double rel;
    double abs;
    double stat;
};

/// Returns the decision constants for a predicate's Bound:
/// rel = alpha gamma (1 + 2^-40), abs = (alpha H + G + 32) 2^-1074
/// (>= 2 (alpha H + G) eta + 2^-1070, see the header), and the static bound
/// stat = alpha Pm (1 + 2^-40) + abs >= alpha P + G eta, since the exact
/// permanent P of leaves of magnitude <= 1 is at most Pm.
constexpr FilterConstants constants_of(const Bound& b) {
    const double abs = (b.alpha * b.H + b.G + 32) * 0x1p-1074;
    return FilterConstants{b.alpha * b.gamma * (1 + 0x1p-40), abs, b.alpha * b.Pm * (1 + 0x1p-40) + abs};
}

}  // namespace alhazen::paths
