// alhazen paths — the certificate of the certified path (docs/paths.md,
// "The certificate").
//
// Given the approximate root m = (xm, ym) (double-double) of
//   F1 = |x s + y l|^2 - R^2,  F2 = 2 y (N.l) + R^2 (x - y - 1)   (N = x s + y l)
// on the exact (scaled) differences s, l and radius R, this file proves:
//  1. Krawczyk (Krawczyk 1969; Moore 1977): with X = m + [-rho, rho]^2,
//     J(X) an interval enclosure of the Jacobian over X, Y any real matrix,
//       K(X) = m - Y F(m) + (I - Y J(X)) (X - m)  strictly inside X
//     implies that F has exactly one zero in X, and it lies in K(X).  F(m) is
//     enclosed in double-double intervals (interval.hpp), J(X), Y and the
//     contraction term in double intervals.
//  2. Selection (docs/derivation.md §3.2, Theorem 2): on K(X), x > 0, y > 0, N.S - 1 > 0
//     (x A + y B - R^2 > 0), N.L - 1 > 0 (x B + y K - R^2 > 0), so the zero is
//     a root of {p, q} passing the selection rule: it IS the solution (the
//     rule singles out one root).
//  3. Flags: den = 2 B y + R^2 != 0 on K(X): not the pole; det J != 0 on X:
//     r'(y*) = -den det J(x*, y*) / R^4 != 0, so y* is a simple root of r
//     (multiple_root unset).  (With classification "reflects, no flags" this
//     re-proves the filter's claim; failure sends the query to the exact path.)
//  4. Enclosure of N_i = C_i + 2^k (N_i(m) + (x - xm) s_i + (y - ym) l_i).
// Any failed step returns false (the caller falls back to the exact path).
#pragma once

#include <array>
#include <cmath>

#include "paths/interval.hpp"
#include "paths/kernel.hpp"

namespace alhazen::paths {

/// A certified enclosure of N: coordinate i lies in [n[i].m - n[i].r, n[i].m + n[i].r].
struct CertifiedN {
    std::array<DI, 3> n;
    Iv xs, ys;  ///< the solution's (x, y) lies in this box (the certified K(X))
};

/// The invariants A = s.s, B = s.l, K = l.l as double intervals (s, l exact double-doubles:
/// s_i in [s_i.h - |s_i.l|, s_i.h + |s_i.l|]).
struct InvariantsIv {
    Iv A, B, K;
};

/// Encloses A, B, K of the exact differences e (shared by the certificate and the
/// continuation's Krawczyk test, continuation.cpp).
ALHAZEN_INLINE InvariantsIv invariants_iv(const ExactDiffs& e) noexcept {
    InvariantsIv v{iv_exact(0.0), iv_exact(0.0), iv_exact(0.0)};
    for (int i = 0; i < 3; ++i) {
        const Iv si{e.s[i].h, std::fabs(e.s[i].l)}, li{e.l[i].h, std::fabs(e.l[i].l)};
        v.A = iv_add(v.A, iv_mul(si, si));
        v.B = iv_add(v.B, iv_mul(si, li));
        v.K = iv_add(v.K, iv_mul(li, li));
    }
    return v;
}

/// A 2x2 matrix of double intervals.
struct Mat2Iv {
    Iv a11, a12, a21, a22;
};

/// Encloses F's Jacobian J = [[2 (x A + y B), 2 (x B + y K)], [2 B y + R^2, 2 B x + 4 K y - R^2]]
/// over the box xi x yi (R2: an enclosure of R^2).
ALHAZEN_INLINE Mat2Iv jacobian_iv(const InvariantsIv& v, const Iv& R2, const Iv& xi, const Iv& yi) noexcept {
    const Iv two{2.0, 0.0};
    return Mat2Iv{iv_mul(two, iv_add(iv_mul(xi, v.A), iv_mul(yi, v.B))),
                  iv_mul(two, iv_add(iv_mul(xi, v.B), iv_mul(yi, v.K))),
                  iv_add(iv_mul(iv_mul(two, v.B), yi), R2),
                  iv_sub(iv_add(iv_mul(iv_mul(two, v.B), xi), iv_mul(iv_mul(Iv{4.0, 0.0}, v.K), yi)), R2)};
}

/// Encloses Krawczyk's contraction I - Y J for the real matrix Y = [[Y11, Y12], [Y21, Y22]].
ALHAZEN_INLINE Mat2Iv contraction_iv(const Mat2Iv& J, double Y11, double Y12, double Y21, double Y22) noexcept {
    return Mat2Iv{iv_sub(iv_exact(1.0), iv_add(iv_mul_d(J.a11, Y11), iv_mul_d(J.a21, Y12))),
                  iv_mul_d(iv_add(iv_mul_d(J.a12, Y11), iv_mul_d(J.a22, Y12)), -1.0),
                  iv_mul_d(iv_add(iv_mul_d(J.a11, Y21), iv_mul_d(J.a21, Y22)), -1.0),
                  iv_sub(iv_exact(1.0), iv_add(iv_mul_d(J.a12, Y21), iv_mul_d(J.a22, Y22)))};
}

/// Returns true and the enclosure of N when the certificate (1-4 above)
/// succeeds for the approximate root (x, y) of the scaled problem.
template <bool F>
ALHAZEN_INLINE bool certify_root(const DoubleQuery& q, const ExactDiffs& e, double up, DD x, DD y, CertifiedN& out) noexcept {
    // Magnitude guards: no overflow, and the exact products below stay exact.
    if (!(e.r >= 0x1p-400) || !(up >= 0x1p-1000 && up <= 0x1p1000)) return false;
    const DI X = di_exact(x), Yv = di_exact(y);
    const DD r2dd = dd_exact_prod<F>(e.r, e.r);
    const DI R2 = di_exact(r2dd);
    std::array<DI, 3> N;
    DI nn = di_exact(0.0), nl = di_exact(0.0), nsd = di_exact(0.0), Bd = di_exact(0.0);
    for (int i = 0; i < 3; ++i) {
        const DI S = di_exact(e.s[i]), L = di_exact(e.l[i]);
        N[i] = di_add<F>(di_mul<F>(X, S), di_mul<F>(Yv, L));
        nn = di_add<F>(nn, di_mul<F>(N[i], N[i]));
        nl = di_add<F>(nl, di_mul<F>(N[i], L));
        nsd = di_add<F>(nsd, di_mul<F>(N[i], S));
        Bd = di_add<F>(Bd, di_mul<F>(S, L));
    }
    // den = 2 B y + R^2 at m, in double-double (it is small near the pole).
    const DI den_m = di_add<F>(di_mul_d<F>(di_mul<F>(Bd, Yv), 2.0), R2);
    const DI F1 = di_sub<F>(nn, R2);
    const DI xm1 = di_add_d<F>(di_sub<F>(X, Yv), -1.0);
    const DI F2 = di_add<F>(di_mul_d<F>(di_mul<F>(Yv, nl), 2.0), di_mul<F>(R2, xm1));
    const Iv f1 = di_to_iv(F1), f2 = di_to_iv(F2);

    // Invariants as double intervals (s, l exact double-double).
    const InvariantsIv inv = invariants_iv(e);
    const Iv &A = inv.A, &B = inv.B, &K = inv.K;
    const Iv R2i{r2dd.h, std::fabs(r2dd.l)};

    // Jacobian at the midpoint (approximate) and its inverse Y.
    const double xh = x.h, yh = y.h;
    const double j11 = 2.0 * (xh * A.m + yh * B.m), j12 = 2.0 * (xh * B.m + yh * K.m);
    const double j21 = 2.0 * B.m * yh + R2i.m, j22 = (2.0 * B.m * xh + 4.0 * K.m * yh) - R2i.m;
    const double det = j11 * j22 - j12 * j21;
    if (!(std::fabs(det) > 0.0) || !std::isfinite(det)) return false;
    const double Y11 = j22 / det, Y12 = -j12 / det, Y21 = -j21 / det, Y22 = j11 / det;

    // -Y F(m)
    const Iv d1 = iv_add(iv_mul_d(f1, Y11), iv_mul_d(f2, Y12));
    const Iv d2 = iv_add(iv_mul_d(f1, Y21), iv_mul_d(f2, Y22));
    double rx = rad_up(2.0 * iv_mag(d1) + 0x1p-100 * std::fabs(xh)) + 0x1p-1000;
    double ry = rad_up(2.0 * iv_mag(d2) + 0x1p-100 * std::fabs(yh)) + 0x1p-1000;
    for (int attempt = 0; attempt < 2; ++attempt, rx *= 64.0, ry *= 64.0) {
        const Iv xi = iv_add(Iv{xh, std::fabs(x.l)}, Iv{0.0, rx});
        const Iv yi = iv_add(Iv{yh, std::fabs(y.l)}, Iv{0.0, ry});
        const Iv two{2.0, 0.0};
        const Mat2Iv J = jacobian_iv(inv, R2i, xi, yi);
        const Iv &J11 = J.a11, &J12 = J.a12, &J21 = J.a21, &J22 = J.a22;
        const Mat2Iv M = contraction_iv(J, Y11, Y12, Y21, Y22);  // I - Y J(X)
        // K(X) - m = -d + M [-rho, rho]
        const Iv kx{-d1.m, rad_up(d1.r + iv_mag(M.a11) * rx + iv_mag(M.a12) * ry)};
        const Iv ky{-d2.m, rad_up(d2.r + iv_mag(M.a21) * rx + iv_mag(M.a22) * ry)};
        if (!(iv_mag(kx) < rx && iv_mag(ky) < ry)) continue;

        // Unique zero in X, inside m + (kx, ky).  Selection and flags on it.
        const Iv xs = iv_add(Iv{xh, std::fabs(x.l)}, kx), ys = iv_add(Iv{yh, std::fabs(y.l)}, ky);
        // R^2 (N.S - 1) = N.s - R^2 and R^2 (N.L - 1) = N.l - R^2 over the
        // enclosure: the value at m (double-double: small near grazing) plus
        // the linear change A (x - xm) + B (y - ym), resp. B (x - xm) + K (y - ym).
        const Iv ns = iv_add(di_to_iv(di_sub<F>(nsd, R2)), iv_add(iv_mul(kx, A), iv_mul(ky, B)));
        const Iv nlv = iv_add(di_to_iv(di_sub<F>(nl, R2)), iv_add(iv_mul(kx, B), iv_mul(ky, K)));
        // den over the enclosure: den(m) + 2 B (y - ym).
        const Iv den = iv_add(di_to_iv(den_m), iv_mul(iv_mul(two, B), ky));
        const Iv detJ = iv_sub(iv_mul(J11, J22), iv_mul(J12, J21));
        if (!iv_sign(xs).is(Sign::positive) || !iv_sign(ys).is(Sign::positive) || !iv_sign(ns).is(Sign::positive) ||
            !iv_sign(nlv).is(Sign::positive) || !certainly_nonzero(iv_sign(den)) || !certainly_nonzero(iv_sign(detJ)))
            return false;

        out.xs = xs;
        out.ys = ys;
        // N_i = C_i + up (N_i(m) + (x - xm) s_i + (y - ym) l_i).
        for (int i = 0; i < 3; ++i) {
            const Iv si{e.s[i].h, std::fabs(e.s[i].l)}, li{e.l[i].h, std::fabs(e.l[i].l)};
            const Iv off = iv_add(iv_mul(kx, si), iv_mul(ky, li));
            DI ni = di_add_d<F>(N[i], off.m);
            ni.r = rad_up(ni.r + off.r);
            ni = di_mul_d<F>(ni, up);
            out.n[i] = di_add_d<F>(ni, q.center[i]);
        }
        return true;
    }
    return false;
}

}  // namespace alhazen::paths
