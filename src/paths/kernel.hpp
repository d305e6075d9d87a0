// alhazen paths — the floating-point solver shared by the fast and certified
// paths (docs/paths.md, "Fast path: method").
//
// Stage 1 (double, in the plane of C, S, L; units of R).  With sigma = |S'|,
// S' = (sigma, 0), L' = (l1, l2), l2 > 0 (l1 = b/sigma, l2 = sqrt(ac-b^2)/sigma)
// and N = ((1-t^2), 2t)/(1+t^2) (t = tan of half the angle from S'), the
// reflection condition "S-N is parallel to the mirror image of L-N" is
//   Q(t) = q0 + q1 t + q2 t^2 + q3 t^3 + q4 t^4 = 0,
//   q0 = l2 (sigma-1), q1 = -2 (2b - l1 - sigma), q2 = -6 sigma l2,
//   q3 = 2 (2b + l1 + sigma), q4 = l2 (sigma+1)
// (Q = (1+t^2)^2 [cross(N,L)(N.S-1) + cross(N,S)(N.L-1)], proportional to
// |L-N||S-N| sin(theta_L + theta_S)).  On the visible arc (N.S >= 1, N.L >= 1,
// N between S' and L') Q has exactly one zero, the solution, where it changes
// sign from + to -; the arc is [t_lo, t_hi] with t_hi = min(tan(alpha_S/2),
// tan(t_L/2)) <= sqrt((sigma-1)/(sigma+1)) < 1 and t_lo = max(0, tangent point
// from L).  Halley's method from the small-angle guess (sigma phi_S/(sigma-1)
// = |l| phi_L/(|l|-1)), checked to land on the visible arc with Q' < 0;
// otherwise safeguarded Newton-bisection on the arc.
// The zero is well conditioned at the pole (q is a product of two lines
// there) and at grazing (the reflected and transmitted branches cross).
// Stage 2 (double-double): one or more Newton steps on the system
//   F1 = |x s + y l|^2 - R^2 = 0,  F2 = 2 y (N.l) + R^2 (x - y - 1) = 0
// (R^2 p and R^2 q of docs/derivation.md §3, N = x s + y l), with the residual computed in
// double-double from the exact differences s = S-C, l = L-C, and the
// Jacobian in double.  The Jacobian is nonsingular at a simple intersection,
// which includes the pole (see docs/paths.md).  N - C = x s + y l is formed
// in double-double.
// Degenerate inputs with closed forms (parallel, S on the sphere, grazing)
// never reach this file (fast.cpp).  Scaling by 2^-k (filters.hpp) keeps
// every quantity in range; x and y are scale-free.
#pragma once

#include <array>
#include <cmath>

#include "alhazen/types.hpp"
#include "paths/dd.hpp"
#include "paths/filters.hpp"

namespace alhazen::paths {

/// Exact differences S-C, L-C as double-double pairs, scaled by `down`;
/// exact == true when the scaling lost nothing (exact_diffs<true>; false when
/// not checked).
struct ExactDiffs {
    std::array<DD, 3> s, l;
    std::array<double, 3> c{};  ///< the centre, scaled (rounded: used only in error estimates)
    double r = 0.0;
    bool exact = true;
};

/// Returns the scaled exact differences; Check: whether to find out if the
/// scaling was exact (else e.exact is false, unknown).
template <bool Check = true>
ALHAZEN_INLINE ExactDiffs exact_diffs(const DoubleQuery& q, double down) noexcept {
    ExactDiffs e;
    e.exact = Check;
    const double up = 1.0 / down;  // exact: down is a power of two
    auto sc = [&](double x) {
        const double y = x * down;
        if constexpr (Check) e.exact = e.exact && (y * up == x);
        return y;
    };
    for (int i = 0; i < 3; ++i) {
        DD s = dd_exact_sum(q.s[i], -q.center[i]);
        DD l = dd_exact_sum(q.l[i], -q.center[i]);
        e.s[i] = DD{sc(s.h), sc(s.l)};
        e.l[i] = DD{sc(l.h), sc(l.l)};
        e.c[i] = q.center[i] * down;
    }
    e.r = sc(q.radius);
    return e;
}

/// The result of stage 1.
struct PlaneApprox {
    double x = 0, y = 0;  ///< N' = x S' + y L'
    int iterations = 0;
    bool ok = false;      ///< converged on the visible arc
};

/// Plane quantities of stage 1 (units of R): sigma = |S'|, sm1 = sigma - 1,
/// L' = (l1, l2), lnorm = |L'|, b = B/R^2, sp1 = sigma + 1, cm1 = c - 1 with
/// c = K/R^2, isig = 1/sigma, tl = tan(t_L/2), q the coefficients of Q.
struct Plane {
    double sigma, sm1, l1, l2, lnorm, b;
    double sp1, cm1, c, isig, tl;
    double q[5];
};

/// Returns Q(t) and sets dq = Q'(t) (and d2q = Q''(t) when given).
template <bool F>
ALHAZEN_INLINE double q_eval(const Plane& p, double t, double& dq, double* d2q = nullptr) noexcept {
    const double* q = p.q;
    if constexpr (F) {
        if (d2q) *d2q = std::fma(std::fma(12 * q[4], t, 6 * q[3]), t, 2 * q[2]);
        dq = std::fma(std::fma(std::fma(4 * q[4], t, 3 * q[3]), t, 2 * q[2]), t, q[1]);
        return std::fma(std::fma(std::fma(std::fma(q[4], t, q[3]), t, q[2]), t, q[1]), t, q[0]);
    } else {
        if (d2q) *d2q = (12 * q[4] * t + 6 * q[3]) * t + 2 * q[2];
        dq = ((4 * q[4] * t + 3 * q[3]) * t + 2 * q[2]) * t + q[1];
        return (((q[4] * t + q[3]) * t + q[2]) * t + q[1]) * t + q[0];
    }
}

ALHAZEN_INLINE void plane_to_xy(const Plane& p, double t, double& x, double& y) noexcept {
    const double t2 = t * t, d = 1.0 + t2;
    const double n1 = (1.0 - t2) / d;  // two independent divisions
    y = (2.0 * t) / (d * p.l2);
    x = (n1 - y * p.l1) / p.sigma;
}

/// Sets p from the filter's values; returns false (stage 1 fails) when the
/// plane is numerically undetermined (l2 not > 0) or a coefficient of Q is
/// not finite.
ALHAZEN_INLINE bool plane_of(const FilterValues& fv, Plane& p) noexcept {
    const double r = fv.v.r, r2 = r * r, ir2 = 1.0 / r2;
    const double am1 = fv.a_r2 * ir2;
    p.cm1 = fv.k_r2 * ir2;
    p.b = fv.b * ir2;
    const double kk = ((fv.cross[0] * fv.cross[0] + fv.cross[1] * fv.cross[1]) + fv.cross[2] * fv.cross[2]) * ir2 * ir2;
    p.sigma = std::sqrt(1.0 + am1);
    p.sp1 = p.sigma + 1.0;
    p.sm1 = am1 / p.sp1;
    p.isig = 1.0 / p.sigma;
    p.l1 = p.b * p.isig;
    p.l2 = std::sqrt(kk) * p.isig;
    p.c = 1.0 + p.cm1;
    p.lnorm = std::sqrt(p.c);
    p.q[0] = p.l2 * p.sm1;
    p.q[1] = -2.0 * ((2.0 * p.b - p.l1) - p.sigma);
    p.q[2] = -6.0 * p.sigma * p.l2;
    p.q[3] = 2.0 * ((2.0 * p.b + p.l1) + p.sigma);
    p.q[4] = p.l2 * p.sp1;
    if (!(p.l2 > 0.0) || !std::isfinite(p.q[1] + p.q[3] + p.q[4])) return false;
    // tan(t_L / 2), well conditioned on both sides.
    p.tl = p.l1 >= 0.0 ? p.l2 / (p.lnorm + p.l1) : (p.lnorm - p.l1) / p.l2;
    return true;
}

/// Stage 1's fast attempt: Halley's method from the small-angle guess.
/// Returns true (out set, out.ok) when it converges on the visible arc with
/// x > 0, y >= 0; otherwise false (out.x, out.y may hold the rejected point).
template <bool F>
ALHAZEN_INLINE bool plane_halley(const Plane& p, PlaneApprox& out) noexcept {
    // Small-angle guess: sigma phi_S/(sigma-1) = |l| phi_L/(|l|-1), phi_S + phi_L = t_L,
    // i.e. phi_S = rho t_L; tan(rho t_L / 2) ~ rho T / (1 + (1 - rho)(sqrt(1 + T^2) - 1))
    // with T = tan(t_L / 2) (exact for rho = 0, 1/2, 1); the root is below 1.
    const double tl = p.tl;
    const double ws = p.sm1 * p.isig, wl = p.cm1 / ((p.lnorm + 1.0) * p.lnorm);
    const double rho = ws / (ws + wl);
    double t = (rho * tl) / (1.0 + (1.0 - rho) * (std::sqrt(1.0 + tl * tl) - 1.0));
    t = t < 0.999 ? t : 0.999;

    // Unsafeguarded Halley iteration from the guess (cubic convergence): a
    // step below 2^-17 t leaves an error ~2^-51 t, which stage 2 squares.
    bool conv = false;
    for (int it = 0; it < 8; ++it) {
        double dq, d2q;
        const double qv = q_eval<F>(p, t, dq, &d2q);
        ++out.iterations;
        if (!(dq < 0.0)) break;
        const double step = (2.0 * qv * dq) / (2.0 * dq * dq - qv * d2q);
        t -= step;
        if (!(t >= 0.0 && t < 1.0)) break;
        if (std::fabs(step) <= 0x1p-17 * t + 0x1p-200) {
            conv = true;
            break;
        }
    }
    if (!conv) return false;
    // On the visible arc, up to relative rounding slack: N.S >= 1 <=>
    // t^2 (sigma+1) <= sigma-1; N.L >= 1 <=> l1 (1-t^2) + 2 l2 t >= 1 + t^2;
    // between S' and L' <=> 0 <= t <= tan(t_L/2).  Division-free.
    const double t2 = t * t;
    const bool vis_s = t2 * p.sp1 <= p.sm1 * (1 + 0x1p-30);
    const double nl = (p.l1 * (1.0 - t2) + 2.0 * p.l2 * t) - (1.0 + t2);
    const double nl_scale = (std::fabs(p.l1) * (1.0 + t2) + 2.0 * p.l2 * t) + (1.0 + t2);
    const bool vis_l = nl >= -0x1p-40 * nl_scale;
    if (!(vis_s && vis_l && t >= 0.0 && t <= tl * (1 + 0x1p-40))) return false;
    plane_to_xy(p, t, out.x, out.y);
    out.ok = out.x > 0.0 && out.y >= 0.0;
    return out.ok;
}

/// Stage 1's safe attempt: safeguarded Newton-bisection on the visible arc.
/// Sets out (out.ok when finite); leaves out unchanged when Q does not change
/// sign from + to - on the arc's (widened) endpoints.
template <bool F>
ALHAZEN_INLINE void plane_bisect(const Plane& p, PlaneApprox& out) noexcept {
    const double tl = p.tl;
    const double mu = std::sqrt(p.cm1);
    double hi = std::sqrt(p.sm1 / p.sp1);
    hi = hi < tl ? hi : tl;
    double lo = (p.l2 - p.l1 * mu) / ((p.c + p.l1) + p.l2 * mu);
    // Widen slightly against rounding of the endpoints; then require the signs.
    lo = lo > 0.0 ? lo * (1 - 0x1p-40) : 0.0;
    hi = hi * (1 + 0x1p-40);
    hi = hi < 1.0 ? hi : 1.0;
    double dq;
    if (q_eval<F>(p, lo, dq) < 0.0) lo = 0.0;
    if (q_eval<F>(p, hi, dq) > 0.0) hi = tl * (1 + 0x1p-40) < 1.0 ? tl * (1 + 0x1p-40) : 1.0;
    if (q_eval<F>(p, lo, dq) < 0.0 || q_eval<F>(p, hi, dq) > 0.0) return;
    double t = 0.5 * (lo + hi);
    for (int it = 0; it < 200; ++it) {
        const double qv = q_eval<F>(p, t, dq);
        ++out.iterations;
        if (qv > 0.0)
            lo = t;
        else if (qv < 0.0)
            hi = t;
        else
            break;
        double nt = t - qv / dq;
        if (!(nt > lo && nt < hi)) nt = 0.5 * (lo + hi);
        const double step = nt - t;
        t = nt;
        if (std::fabs(step) <= 0x1p-52 * t + 0x1p-200 || !(hi > lo)) break;
    }
    plane_to_xy(p, t, out.x, out.y);
    out.ok = std::isfinite(out.x) && std::isfinite(out.y);
}

/// Stage 1: approximate x, y of the solution (the input reflects, is not
/// parallel, S is not on the sphere; fv from the filter, classify_filtered).
/// Returns out.ok == false when the plane is undetermined or neither attempt
/// lands on the visible arc (callers then start from parallel_start).
template <bool F>
ALHAZEN_INLINE PlaneApprox plane_solve(const FilterValues& fv) noexcept {
    PlaneApprox out;
    Plane p;
    if (!plane_of(fv, p)) return out;
    if (plane_halley<F>(p, out)) return out;
    plane_bisect<F>(p, out);
    return out;
}

/// The starting point used when stage 1 fails (the plane is numerically
/// undetermined: S x L rounds to 0 although S and L are not parallel): the
/// parallel solution N = R l/|l|, i.e. x = 0, y = R/|l|.
ALHAZEN_INLINE void parallel_start(const FilterValues& fv, double& x, double& y) noexcept {
    const double r = fv.v.r, k = fv.k_r2 + r * r;
    x = 0.0;
    y = r / std::sqrt(k);
}

/// The result of stage 2: x = x.h + x.l, y likewise, and N - C (scaled) in
/// double-double.
struct Refined {
    DD x, y;
    std::array<DD, 3> n;
    double last_step = 0;  ///< size of the last Newton correction (relative)
    bool converged = false;  ///< the last step was below tol and the predicted next correction moves each
                             ///< coordinate of N by at most 2^-62 of itself plus 2^-100 of the scale (refine_xy)
};

/// A compensated accumulator (Ogita, Rump, Oishi, "Accurate sum and dot
/// product", SIAM J. Sci. Comput. 26(6), 2005: Sum2/Dot2): h + l carries the
/// sum as if computed in twice the working precision.
template <bool F>
struct Acc {
    double h = 0.0, l = 0.0;
    ALHAZEN_INLINE void add_prod(double a, double b) noexcept {
        double e, t;
        const double p = two_prod<F>(a, b, e);
        h = two_sum(h, p, t);
        l += t + e;
    }
    ALHAZEN_INLINE void add(double x) noexcept {
        double t;
        h = two_sum(h, x, t);
        l += t;
    }
};

/// The fast path's a-posteriori error bound for one step of refine_xy
/// (docs/paths.md, "Fast path: error bound"): true when every coordinate of
/// N(z_new) - C, z_new = (x0 + dx, y0 + dy), as formed in n (double-double),
/// provably lies within 2^-62 |C_i + n_i| + 2^-100 min(nscale, |s|_inf + |l|_inf)
/// of a root of F.  Unlike refine_xy's quadratic model it accounts for the
/// rounding of the Jacobian (computed in double from N.s, N.l, which cancel
/// when N is nearly perpendicular to both s and l), the change of the
/// Jacobian over the step, the solve's and the residuals' rounding (the
/// latter at the scale |x||s_i| + |y||l_i| of the terms of N, not |N|), and
/// the rounding of the correction added to n.  z = (x, y) is the Newton
/// variable: with Y~ = J~^-1 (computed), E a bound on |J(z_new) - J~|,
/// M = |Y~| E, Fb a bound on |F(z_new)| and Q(e) the exact quadratic
/// remainder, the root's offset e satisfies e = -J(z_new)^-1 (F(z_new) + Q(e)),
/// |e| <= (I - M)^-1 |Y~| (Fb + |Q(e)|) (Neumann series, M's spectral radius
/// < 1); the box |e| <= b = 2 b0, b0 = (I - M)^-1 |Y~| Fb, is mapped into
/// itself when the Q(b) term is at most b0 (Brouwer: a root in the box).
/// Every bound below is a sum of products of nonnegative doubles, computed
/// with relative error below 2^-45, covered by the factor 2^9 between
/// 2^-62 |N_i| and the ulp the contract allows.  Costs about 110 flops (at
/// the accepted step only: refine_xy evaluates it when its own test passes).
ALHAZEN_INLINE bool step_error_bounded(const ExactDiffs& e, double x0, double y0, const double* nh,
                                       const std::array<DD, 3>& n, double F1, double F2, double dx, double dy,
                                       double j11, double j12, double j21, double j22, double det,
                                       double r2) noexcept {
    constexpr double u = 0x1p-53;
    const double ax = std::fabs(x0), ay = std::fabs(y0), adx = std::fabs(dx), ady = std::fabs(dy);
    // Norms of s, l and n (max and 1-norms) and majorants of the per-coordinate quantities:
    // a_i = |x||s_i| + |y||l_i| <= A (the terms of N_i), w_i = |nh_i| + a_i <= W,
    // dn_i = |dx||s_i| + |dy||l_i| <= D (>= |dN_i|, dN = dx s + dy l the step in N).
    double smax = 0.0, lmax = 0.0, s1 = 0.0, l1 = 0.0, nmax = 0.0;
    for (int i = 0; i < 3; ++i) {
        const double as = std::fabs(e.s[i].h), al = std::fabs(e.l[i].h), an = std::fabs(nh[i]);
        smax = smax > as ? smax : as;
        lmax = lmax > al ? lmax : al;
        nmax = nmax > an ? nmax : an;
        s1 += as;
        l1 += al;
    }
    const double A = ax * smax + ay * lmax, W = nmax + A, D = adx * smax + ady * lmax;
    // sum w_i|s_i|, sum w_i|l_i|, sum |s_i||l_i| (>= |B|), sum l_i^2 + R^2 (>= K), sum w_i^2 + R^2,
    // sum dn_i^2, sum dn_i|s_i|, sum dn_i|l_i|: bounded by the majorants.
    const double ps = W * s1, pl = W * l1, msl = smax * l1, ml = lmax * l1 + r2, ww = 3.0 * (W * W) + r2;
    const double q1 = 3.0 * (D * D), dns = D * s1, dnl = D * l1;
    // The 2x2 solve: |det~ - det(J~)| <= 2u (|j11 j22| + |j12 j21|) must be small.
    const double dj = std::fabs(j11 * j22) + std::fabs(j12 * j21);
    if (!(2.0 * u * dj <= 0x1p-10 * std::fabs(det))) return false;
    // |Y~| with the relative error of det~ and of the quotients and products (<= 2^-9): iad >= 1/|det|.
    constexpr double yk = 1.0 + 0x1p-8;
    const double iad = yk / std::fabs(det), eps = u + (2.0 * u * dj) * iad;
    const double y11 = std::fabs(j22) * iad, y12 = std::fabs(j12) * iad;
    const double y21 = std::fabs(j21) * iad, y22 = std::fabs(j11) * iad;
    // J~ - J(z_old) (rounding, >= 12u times the terms) and J(z_new) - J(z_old) (exactly linear in the step).
    const double ja11 = ps, ja12 = pl, ja21 = 2.0 * ay * msl + r2, ja22 = (2.0 * ax * msl + 4.0 * ay * ml) + r2;
    const double e11 = 12.0 * u * ja11 + 2.0 * dns, e12 = 12.0 * u * ja12 + 2.0 * dnl;
    const double e21 = 12.0 * u * ja21 + 2.0 * msl * ady, e22 = 12.0 * u * ja22 + (2.0 * msl * adx + 4.0 * ml * ady);
    const double m11 = y11 * e11 + y12 * e21, m12 = y11 * e12 + y12 * e22;
    const double m21 = y21 * e11 + y22 * e21, m22 = y21 * e12 + y22 * e22;
    if (!(m11 <= 0.25 && m22 <= 0.25 && m12 * m21 <= 0.0625)) return false;
    const double idet = 1.0 / ((1.0 - m11) * (1.0 - m22) - m12 * m21);  // >= 1/2: idet <= 2
    const double i11 = (1.0 - m22) * idet * yk, i12 = m12 * idet * yk, i21 = m21 * idet * yk,
                 i22 = (1.0 - m11) * idet * yk;  // >= (I - M)^-1, rounding included
    // |F(z_new)| <= |Q(d)| + |F~ - F(z_old)| + |J~ - J(z_old)| |d| + |J~| |d~ - J~^-1 F~|.
    const double ddx = 2.0 * (eps * adx + (2.0 * u * (std::fabs(j12 * F2) + std::fabs(j22 * F1))) * iad);
    const double ddy = 2.0 * (eps * ady + (2.0 * u * (std::fabs(j21 * F1) + std::fabs(j11 * F2))) * iad);
    const double fb1 = ((q1 + (2.0 * u * std::fabs(F1) + 0x1p-98 * ww)) + 12.0 * u * (ja11 * adx + ja12 * ady)) +
                       (std::fabs(j11) * ddx + std::fabs(j12) * ddy);
    const double fb2 = ((2.0 * ady * dnl + (2.0 * u * std::fabs(F2) + 0x1p-98 * ((2.0 * ay * pl) + r2 * ((ax + ay) + 2.0)))) +
                        12.0 * u * (ja21 * adx + ja22 * ady)) +
                       (std::fabs(j21) * ddx + std::fabs(j22) * ddy);
    const double gx = y11 * fb1 + y12 * fb2, gy = y21 * fb1 + y22 * fb2;
    const double b0x = i11 * gx + i12 * gy, b0y = i21 * gx + i22 * gy;
    const double bx = 2.0 * b0x, by = 2.0 * b0y;
    // The remainder Q(e) over the box |e| <= b: |e_x||s_i| + |e_y||l_i| <= T.
    const double T = bx * smax + by * lmax;
    const double qb1 = 3.0 * (T * T), qb2 = (2.0 * by) * (T * l1);
    const double hx = y11 * qb1 + y12 * qb2, hy = y21 * qb1 + y22 * qb2;
    if (!(i11 * hx + i12 * hy <= b0x && i21 * hx + i22 * hy <= b0y)) return false;
    // Each coordinate: the root's offset, the rounding of the correction added to n (dx s.h + dy l.h
    // in double, dx s.l + dy l.l dropped) and of n's low part (<= 12u^2 w_i).
    const double sl = smax + lmax, abs_tol = 0x1p-100 * (A < sl ? A : sl);
    const double cx = bx + (4.0 * u) * adx, cy = by + (4.0 * u) * ady;
    for (int i = 0; i < 3; ++i) {
        const double err = (cx * std::fabs(e.s[i].h) + cy * std::fabs(e.l[i].h)) + 0x1p-102 * (std::fabs(nh[i]) + A);
        if (!(err <= 0x1p-62 * std::fabs(e.c[i] + n[i].h) + abs_tol)) return false;
    }
    return true;
}

/// Stage 2: Newton steps from (x0, y0) with residuals in compensated
/// arithmetic (accurate to about u^2 times the terms' magnitudes, R^2), until
/// converged or max_steps are done.  Converged: the correction d is at most
/// `tol` (relative), and the next correction predicted by the exact
/// quadratic remainder, J^-1 (|dN|^2, 2 dy (dN.l)) (dN = dx s + dy l), plus
/// the residuals' rounding, moves each coordinate of N (scaled, centre
/// included) by at most 2^-62 of itself plus 2^-100 of the scale of N - C.
/// Near a double root J^-1 blows up and the test fails (callers fall back).
template <bool F, bool Strict = false>
ALHAZEN_INLINE Refined refine_xy(const ExactDiffs& e, const FilterValues& fv, double x0, double y0, int max_steps,
                                 double tol = 0x1p-45) noexcept {
    Refined out;
    double r2l;
    const double r2 = two_prod<F>(e.r, e.r, r2l);
    const double B = fv.b, K = fv.k_r2 + r2;
    for (int step = 0; step < max_steps; ++step) {
        double nh[3], nlo[3];
        Acc<F> nn, nl;
        double ns = 0.0;
        for (int i = 0; i < 3; ++i) {
            double e1, e2, e3;
            const double p1 = two_prod<F>(x0, e.s[i].h, e1), p2 = two_prod<F>(y0, e.l[i].h, e2);
            nh[i] = two_sum(p1, p2, e3);
            nlo[i] = ((e1 + e2) + e3) + (x0 * e.s[i].l + y0 * e.l[i].l);
            nn.add_prod(nh[i], nh[i]);
            nn.l += 2.0 * nh[i] * nlo[i];
            nl.add_prod(nh[i], e.l[i].h);
            nl.l += nh[i] * e.l[i].l + nlo[i] * e.l[i].h;
            ns += nh[i] * e.s[i].h;
        }
        nn.add_prod(-e.r, e.r);  // F1 = |N|^2 - R^2
        Acc<F> f2;               // F2 = 2 y (N.l) + R^2 (x - y - 1)
        f2.add_prod(2.0 * y0, nl.h);
        f2.l += 2.0 * y0 * nl.l;
        f2.add_prod(r2, x0);
        f2.add_prod(r2, -y0);
        f2.add(-r2);
        f2.l += r2l * ((x0 - y0) - 1.0);
        const double j11 = 2.0 * ns, j12 = 2.0 * (nl.h + nl.l);
        const double j21 = 2.0 * B * y0 + r2, j22 = (2.0 * B * x0 + 4.0 * K * y0) - r2;
        const double det = j11 * j22 - j12 * j21;
        const double F1 = nn.h + nn.l, F2 = f2.h + f2.l;
        const double dx = (j12 * F2 - j22 * F1) / det;
        const double dy = (j21 * F1 - j11 * F2) / det;
        out.x.h = two_sum(x0, dx, out.x.l);
        out.y.h = two_sum(y0, dy, out.y.l);
        for (int i = 0; i < 3; ++i) {
            const double lo = nlo[i] + (dx * e.s[i].h + dy * e.l[i].h);
            out.n[i].h = two_sum(nh[i], lo, out.n[i].l);
        }
        const double size = std::fabs(x0) + std::fabs(y0), corr = std::fabs(dx) + std::fabs(dy);
        out.last_step = corr / size;
        // Error after the step.  F is quadratic, so the residual at the new
        // point is exactly Q(d) = (|dN|^2, 2 dy (dN.l)), dN = dx s + dy l, up
        // to the residuals' rounding (compensated: below 2^-100 of the terms);
        // the next correction J^-1 Q(d) moves N - C by e'_x s + e'_y l.
        double dn[3], dn2 = 0.0, dnl = 0.0;
        for (int i = 0; i < 3; ++i) {
            dn[i] = dx * e.s[i].h + dy * e.l[i].h;
            dn2 += dn[i] * dn[i];
            dnl += dn[i] * e.l[i].h;
        }
        const double q1 = dn2, q2 = 2.0 * dy * dnl;
        const double y11 = j22 / det, y12 = -j12 / det, y21 = -j21 / det, y22 = j11 / det;
        const double ex = std::fabs(y11 * q1 + y12 * q2), ey = std::fabs(y21 * q1 + y22 * q2);
        const double feps = 0x1p-100 * ((std::fabs(nn.h) + r2 * (4.0 + size)) + 2.0 * std::fabs(y0 * nl.h));
        const double fx = (std::fabs(y11) + std::fabs(y12)) * feps, fy = (std::fabs(y21) + std::fabs(y22)) * feps;
        // Converged when that moves no coordinate of N (scaled, with the
        // centre) by more than 2^-62 of itself plus 2^-100 of the scale of N - C.
        double smax = 0.0, lmax = 0.0;
        for (int i = 0; i < 3; ++i) {
            smax = smax > std::fabs(e.s[i].h) ? smax : std::fabs(e.s[i].h);
            lmax = lmax > std::fabs(e.l[i].h) ? lmax : std::fabs(e.l[i].h);
        }
        const double nscale = std::fabs(x0) * smax + std::fabs(y0) * lmax;
        bool ok = out.last_step <= tol;
        for (int i = 0; i < 3; ++i) {
            const double err = (ex + fx) * std::fabs(e.s[i].h) + (ey + fy) * std::fabs(e.l[i].h);
            ok = ok && err <= 0x1p-62 * std::fabs(e.c[i] + out.n[i].h) + 0x1p-100 * nscale;
        }
        if constexpr (Strict) ok = ok && step_error_bounded(e, x0, y0, nh, out.n, F1, F2, dx, dy, j11, j12, j21, j22, det, r2);
        out.converged = ok;
        if (out.converged || !(out.last_step > 0x1p-100)) break;  // done (or NaN: caller checks)
        x0 = out.x.h;
        y0 = out.y.h;
    }
    return out;
}

}  // namespace alhazen::paths
