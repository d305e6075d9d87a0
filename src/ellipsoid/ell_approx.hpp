// alhazen ellipsoid — the approximate KKT point in double (docs/ellipsoid.md §4).
//
// Unknowns z = (X, mu) in scaled coordinates (the centre at 0, semi-axes in
// (1/2, 1]); the KKT system of minimising f(X) = |X - l| + |X - s| on
// E = {q(X) <= 1}, q(X) = sum d_i X_i^2:
//   F(X, mu) = ( u + v - mu D X ,  (q(X) - 1) / 2 ),
//   u = (l - X)/|l - X|, v = (s - X)/|s - X|.
// Newton's method with a damped step (the residual |P_T(u + v)|, the
// tangential part of u + v, must decrease), X projected back onto the
// surface and mu reset to its least-squares value after each step.  The
// unknown is the offset delta = X - P from a base point P near the answer
// (the radial foot of the receiver or of the light, whichever is nearer the
// surface), and the caller supplies s - P, l - P and q(P) - 1 computed
// exactly: then a receiver a few ulps above the surface, whose distance to
// N is itself a few ulps, still gets an accurate direction v (computing
// s - X from rounded X would cancel every digit).  Start:
// the start X0 = D^(-1/2) normalise(h_l s' + h_s l') in the coordinates
// where E is the unit ball (s' = D^(1/2) s, h = |.| - 1: the flat-mirror
// split of the heights); if that fails, from the best of 256 points spread
// over the surface.  The result is only an approximation: the certified
// path proves it (ell_certify.hpp), the fast path returns it.
#pragma once

#include <array>
#include <cmath>

namespace alhazen::ellipsoid {

using V3d = std::array<double, 3>;

/// max |z_i| over i < 3, for finite z (no libm call, unlike std::fmax).
inline double max_abs3(const double z[]) noexcept {
    const double a = std::fabs(z[0]), b = std::fabs(z[1]), c = std::fabs(z[2]);
    const double m = a > b ? a : b;
    return m > c ? m : c;
}

/// The data in the local frame at P (see the file comment).
struct LocalFrame {
    V3d P{}, sp{}, lp{}, d{};  ///< base point, s - P, l - P, the quadratic form
    double qP1 = 0;            ///< q(P) - 1
    bool inf = false;          ///< light at infinity: u = dir (unit) everywhere, lp unused
    V3d dir{};
};

/// Returns true and (delta, mu), X = P + delta, when Newton's method
/// converged to a KKT point with mu > 0; false otherwise.  *quadratic (when
/// given) says whether the corrections showed quadratic convergence (one of
/// them <= 2^-36 relative and <= 2^20 times the square of the one before, and
/// the last one <= 2^-36):
/// the fast path returns N only then.
bool approximate_kkt(const LocalFrame& f, V3d& delta, double& mu, bool* quadratic = nullptr) noexcept;

/// The flat-mirror start of approximate_kkt (the offset delta from P; 0 when undefined).
void start_point(const LocalFrame& f, V3d& delta) noexcept;

/// Plain Newton's method from delta (no damping: the filter's first stage,
/// ell_filter.hpp): X projected onto the surface and mu reset to its least-squares
/// value after each step; returns true when a correction <= 2^-30 relative was
/// reached within 12 steps with mu > 0 (the step is taken), and J = the Jacobian of F
/// (rows: F's components; columns: X, mu) at the final iterate.  False otherwise
/// (the caller then uses approximate_kkt).  Only an approximation.
bool newton_quick(const LocalFrame& f, V3d& delta, double& mu, double J[4][4]) noexcept;

/// Solves J z = b (4 x 4, Gaussian elimination with partial pivoting, double);
/// false when a pivot is 0 or z is not finite (ell_kkt_linear.cpp).
bool solve_linear4(const double J[4][4], const double b[4], double z[4]) noexcept;

/// The factorization of solve_linear4, for several right-hand sides: the same
/// result bit for bit as solve_linear4 with the same J.
struct Lu4 {
    double a[4][4];  ///< multipliers below the diagonal, reciprocal pivots on it, U above
    int piv[4];      ///< the row exchanged with row c at step c
};
bool lu4_factor(const double J[4][4], Lu4& f) noexcept;
bool lu4_solve(const Lu4& f, const double b[4], double z[4]) noexcept;

/// Solves J z = b for the KKT Jacobian J = [[-H, -n], [n^T, 0]] (H symmetric) through
/// H = L D L^T and the Schur complement n.H^-1 n when those pivots are positive, by
/// solve_linear4 otherwise; false when z is not finite (ell_kkt_linear.cpp).
bool solve_kkt(const double J[4][4], const double b[4], double z[4]) noexcept;

}  // namespace alhazen::ellipsoid
