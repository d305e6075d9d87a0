// alhazen ellipsoid — the 4 x 4 linear solves of Newton's method on the KKT
// system (ell_approx.hpp; docs/ellipsoid.md §4, §9 step 3).  Approximations
// only: whatever they return is checked by a certificate or is the fast
// path's (uncertified) approximation.
//
// The matrix is J = [[-H, -n], [n^T, 0]] with H = (I - u u^T)/|l - X| +
// (I - v v^T)/|s - X| + mu D symmetric, positive definite when mu > 0
// (Lemma E3).  For J (w, t) = (b1, b2):
//   -H w - t n = b1,  n.w = b2   =>   w = -H^-1 (b1 + t n),
//   t = -(b2 + n.H^-1 b1) / (n.H^-1 n),
// with H^-1 applied through H = L D L^T (unit lower L, D diagonal; no square
// root).  solve_kkt uses it when every pivot of D and n.H^-1 n are positive
// (H then is positive definite in the computed sense) and falls back to
// Gaussian elimination with partial pivoting (lu4) otherwise.
// lu4_factor / lu4_solve: the elimination of solve4 with the multipliers kept
// (the same operations in the same order as eliminating the augmented matrix,
// so the same result bit for bit), for several right-hand sides.
#include <cmath>

#include "ellipsoid/ell_approx.hpp"

namespace alhazen::ellipsoid {

bool lu4_factor(const double J[4][4], Lu4& f) noexcept {
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) f.a[i][j] = J[i][j];
    for (int c = 0; c < 4; ++c) {
        int p = c;
        for (int r = c + 1; r < 4; ++r)
            if (std::fabs(f.a[r][c]) > std::fabs(f.a[p][c])) p = r;
        if (!(std::fabs(f.a[p][c]) > 0)) return false;
        f.piv[c] = p;
        if (p != c)  // columns >= c only: the multipliers of earlier steps stay where they were used
            for (int k = c; k < 4; ++k) std::swap(f.a[p][k], f.a[c][k]);
        const double ip = 1.0 / f.a[c][c];
        f.a[c][c] = ip;  // the reciprocal pivot, for the back substitution
        for (int r = c + 1; r < 4; ++r) {
            const double q = f.a[r][c] * ip;
            f.a[r][c] = q;
            for (int k = c + 1; k < 4; ++k) f.a[r][k] -= q * f.a[c][k];
        }
    }
    return true;
}

bool lu4_solve(const Lu4& f, const double b[4], double z[4]) noexcept {
    double y[4] = {b[0], b[1], b[2], b[3]};
    for (int c = 0; c < 4; ++c) {
        if (f.piv[c] != c) std::swap(y[c], y[f.piv[c]]);
        for (int r = c + 1; r < 4; ++r) y[r] -= f.a[r][c] * y[c];
    }
    for (int r = 3; r >= 0; --r) {
        double t = y[r];
        for (int k = r + 1; k < 4; ++k) t -= f.a[r][k] * z[k];
        z[r] = t * f.a[r][r];
    }
    return std::isfinite(z[0]) && std::isfinite(z[1]) && std::isfinite(z[2]) && std::isfinite(z[3]);
}

bool solve_linear4(const double J[4][4], const double b[4], double z[4]) noexcept {
    Lu4 f;
    return lu4_factor(J, f) && lu4_solve(f, b, z);
}

bool solve_kkt(const double J[4][4], const double b[4], double z[4]) noexcept {
    // H = -J[0..2][0..2], n = J[3][0..2].  L D L^T: d0, d1, d2 and l10, l20, l21.
    const double h00 = -J[0][0], h10 = -J[1][0], h11 = -J[1][1], h20 = -J[2][0], h21 = -J[2][1], h22 = -J[2][2];
    const double d0 = h00;
    if (d0 > 0) {
        const double i0 = 1.0 / d0, l10 = h10 * i0, l20 = h20 * i0;
        const double d1 = h11 - l10 * h10;
        if (d1 > 0) {
            const double i1 = 1.0 / d1, e21 = h21 - l20 * h10, l21 = e21 * i1;
            const double d2 = h22 - l20 * h20 - l21 * e21;
            if (d2 > 0) {
                const double i2 = 1.0 / d2;
                // x = H^-1 y: forward with L, scale by D^-1, back with L^T.
                auto hsolve = [&](double y0, double y1, double y2, double x[3]) {
                    y1 -= l10 * y0;
                    y2 -= l20 * y0 + l21 * y1;
                    x[2] = y2 * i2;
                    x[1] = y1 * i1 - l21 * x[2];
                    x[0] = y0 * i0 - l10 * x[1] - l20 * x[2];
                };
                const double n0 = J[3][0], n1 = J[3][1], n2 = J[3][2];
                double p[3], q[3];
                hsolve(b[0], b[1], b[2], p);
                hsolve(n0, n1, n2, q);
                const double nq = n0 * q[0] + n1 * q[1] + n2 * q[2];
                if (nq > 0) {
                    const double t = -(b[3] + (n0 * p[0] + n1 * p[1] + n2 * p[2])) / nq;
                    for (int i = 0; i < 3; ++i) z[i] = -(p[i] + t * q[i]);
                    z[3] = t;
                    if (std::isfinite(z[0]) && std::isfinite(z[1]) && std::isfinite(z[2]) && std::isfinite(z[3]))
                        return true;
                }
            }
        }
    }
    return solve_linear4(J, b, z);
}

}  // namespace alhazen::ellipsoid
