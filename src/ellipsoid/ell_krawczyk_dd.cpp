// alhazen ellipsoid — the filter's approximation and Krawczyk certificate in
// double-double intervals (ell_filter.hpp; docs/ellipsoid.md §9 is the proof).
//
// F(X, mu) = (u + v - mu D X, (q(X) - 1)/2), u = (l - X)/|l - X|,
// v = (s - X)/|s - X| (§4), evaluated by kkt_eval in DI (interval.hpp: a
// double-double midpoint and a double radius; every operation's result encloses
// the exact result for every point of its operands, rounding errors included),
// or in plain double-double for the approximation (the same midpoints, no radius).
// kkt_eval over a box (each X_i = m_i + [-rho_i, rho_i], mu likewise) encloses
// F and its Jacobian J over the box and for every d_i in its enclosure; it fails
// unless |l - X| and |s - X| are proved > 0 on the box (di_sqrt, di_div).
// Krawczyk (1969; Moore 1977): with Y any real 4 x 4 matrix (here J(m)^-1 in
// double), Z = m + [-rho, rho]^4 and
//   K = m - Y F(m) + (I - Y J(Z)) (Z - m),
// K inside the interior of Z proves that F has exactly one zero in Z, in K.  The
// test used is the sufficient |Y F(m)|_i + R_i < rho_i with
// R_i = sum_j |I - Y J(Z)|_ij rho_j, all bounds rounded up (paths::rad_up);
// then K_i lies in m_i + [-(|Y F(m)|_i + R_i), +(...)], the enclosure returned.
// mu > 0 on K (mu_m > its radius: an exact comparison) makes the zero a KKT point
// with a positive multiplier: the reflection point (Lemma E2).
#include <cmath>

#include "ellipsoid/ell_approx.hpp"
#include "ellipsoid/ell_filter.hpp"
#include "paths/fma_dispatch.hpp"

namespace alhazen::ellipsoid {

namespace {

using paths::di_add;
using paths::di_add_d;
using paths::di_div;
using paths::di_exact;
using paths::di_mul;
using paths::di_sqrt;
using paths::di_sub;

// The arithmetic of kkt_eval: DIops encloses (the certificate), DDops approximates with
// the same double-double midpoints and no radius (the fast path's residual).
template <bool F>
struct DIops {
    using T = DI;
    ALHAZEN_INLINE static T of(const DD& x) { return di_exact(x); }
    ALHAZEN_INLINE static T of(const DI& x) { return x; }
    ALHAZEN_INLINE static T add(const T& a, const T& b) { return di_add<F>(a, b); }
    ALHAZEN_INLINE static T sub(const T& a, const T& b) { return di_sub<F>(a, b); }
    ALHAZEN_INLINE static T mul(const T& a, const T& b) { return di_mul<F>(a, b); }
    ALHAZEN_INLINE static T add_d(const T& a, double b) { return di_add_d<F>(a, b); }
    ALHAZEN_INLINE static T half(const T& a) { return paths::di_scale(a, 0.5); }
    ALHAZEN_INLINE static T neg(const T& a) { return DI{DD{-a.m.h, -a.m.l}, a.r}; }
    ALHAZEN_INLINE static T inv_sqrt(const T& a) { return di_div<F>(di_exact(1.0), di_sqrt<F>(a)); }
    ALHAZEN_INLINE static bool ok(const T& a) { return a.r < HUGE_VAL; }  // +inf when not proved positive
};

template <bool F>
struct DDops {
    using T = DD;
    ALHAZEN_INLINE static T of(const DD& x) { return x; }
    ALHAZEN_INLINE static T of(const DI& x) { return x.m; }
    ALHAZEN_INLINE static T add(const T& a, const T& b) { return paths::dd_add<F>(a, b); }
    ALHAZEN_INLINE static T sub(const T& a, const T& b) { return paths::dd_sub<F>(a, b); }
    ALHAZEN_INLINE static T mul(const T& a, const T& b) { return paths::dd_mul<F>(a, b); }
    ALHAZEN_INLINE static T add_d(const T& a, double b) { return paths::dd_add_d<F>(a, b); }
    ALHAZEN_INLINE static T half(const T& a) { return paths::dd_scale(a, 0.5); }
    ALHAZEN_INLINE static T neg(const T& a) { return DD{-a.h, -a.l}; }
    // 1/sqrt(a): y0 = RN(1/RN(sqrt(a.h))) (relative error below 2^-51), one Newton step for
    // a^(-1/2), y = y0 (1 + e/2) with e = 1 - a y0^2 in double-double (|e| < 2^-50): relative
    // error about (3/8) e^2 + 2^-104 (an approximation: no bound is used).
    ALHAZEN_INLINE static T inv_sqrt(const T& a) {
        if (!(a.h > 0)) return DD{HUGE_VAL, 0.0};
        const double y0 = 1.0 / std::sqrt(a.h);
        const DD w = paths::dd_mul_d<F>(paths::dd_mul_d<F>(a, y0), y0);
        const double e = (1.0 - w.h) - w.l;  // 1 - w.h is exact (w.h within 2^-50 of 1)
        DD y;
        y.h = paths::fast_two_sum(y0, 0.5 * e * y0, y.l);
        return y;
    }
    ALHAZEN_INLINE static bool ok(const T& a) { return std::isfinite(a.h); }
};

// F over the box (x, mu) and, when J != nullptr, its Jacobian; false when |l - X| or
// |s - X| is not proved positive (DIops) or is not positive (DDops).
template <class O>
ALHAZEN_INLINE bool kkt_eval(const DoubleSetup& ds, const std::array<typename O::T, 3>& x, const typename O::T& mu,
              std::array<typename O::T, 4>& F, typename O::T (*J)[4]) noexcept {
    using T = typename O::T;
    std::array<T, 3> wl, ws, n, u, v, d;
    T rl2 = O::of(DD{0.0, 0.0}), rs2 = rl2, qx = rl2;
    for (int i = 0; i < 3; ++i) {
        d[i] = O::of(ds.d[i]);
        wl[i] = O::sub(O::of(ds.l[i]), x[i]);
        ws[i] = O::sub(O::of(ds.s[i]), x[i]);
        n[i] = O::mul(d[i], x[i]);
        rl2 = O::add(rl2, O::mul(wl[i], wl[i]));
        rs2 = O::add(rs2, O::mul(ws[i], ws[i]));
        qx = O::add(qx, O::mul(n[i], x[i]));
    }
    const T irl = O::inv_sqrt(rl2), irs = O::inv_sqrt(rs2);  // 1/|l - X|, 1/|s - X|
    if (!O::ok(irl) || !O::ok(irs)) return false;
    for (int i = 0; i < 3; ++i) {
        u[i] = O::mul(wl[i], irl);
        v[i] = O::mul(ws[i], irs);
        F[i] = O::sub(O::add(u[i], v[i]), O::mul(mu, n[i]));
    }
    F[3] = O::half(O::add_d(qx, -1.0));
    if (!J) return true;
    for (int i = 0; i < 3; ++i) {
        for (int j = i; j < 3; ++j) {  // -(I - u u^T)/|l - X| - (I - v v^T)/|s - X| - mu D: symmetric
            const T del = O::of(DD{i == j ? 1.0 : 0.0, 0.0});
            T c = O::add(O::mul(O::sub(del, O::mul(u[i], u[j])), irl), O::mul(O::sub(del, O::mul(v[i], v[j])), irs));
            if (i == j) c = O::add(c, O::mul(mu, d[i]));
            J[i][j] = J[j][i] = O::neg(c);
        }
        J[i][3] = O::neg(n[i]);
        J[3][i] = n[i];
    }
    J[3][3] = O::of(DD{0.0, 0.0});
    return true;
}

ALHAZEN_INLINE bool finite_dd(const DD& a) { return std::isfinite(a.h) && std::isfinite(a.l); }



template <bool Fm>
ALHAZEN_INLINE bool approximate_dd_t(const DoubleSetup& ds, KktPoint& m) noexcept {
    // The local frame (ell_approx.hpp) at the radial foot P of the nearer of S and L.
    LocalFrame f;
    double qs = 0, ql = 0;
    for (int i = 0; i < 3; ++i) {
        f.d[i] = ds.d[i].m.h;
        qs += f.d[i] * ds.s[i].h * ds.s[i].h;
        ql += f.d[i] * ds.l[i].h * ds.l[i].h;
    }
    const std::array<DD, 3>& base = qs <= ql ? ds.s : ds.l;
    const double k = 1.0 / std::sqrt(qs <= ql ? qs : ql);
    DD qp{0.0, 0.0};
    for (int i = 0; i < 3; ++i) {
        f.P[i] = base[i].h * k;
        f.sp[i] = paths::dd_round(paths::dd_add_d<Fm>(ds.s[i], -f.P[i]));
        f.lp[i] = paths::dd_round(paths::dd_add_d<Fm>(ds.l[i], -f.P[i]));
        qp = paths::dd_add<Fm>(qp, paths::dd_mul<Fm>(ds.d[i].m, paths::dd_exact_prod<Fm>(f.P[i], f.P[i])));
    }
    f.qP1 = paths::dd_round(paths::dd_add_d<Fm>(qp, -1.0));
    if (!std::isfinite(k) || !std::isfinite(f.qP1)) return false;
    V3d dl;
    double mu = 0;
    start_point(f, dl);
    if (!newton_quick(f, dl, mu, m.J)) {
        // The robust (damped, several starts) iteration, then one quick step for J.
        if (!approximate_kkt(f, dl, mu) || !newton_quick(f, dl, mu, m.J)) return false;
    }
    for (int i = 0; i < 3; ++i) m.x[i] = paths::dd_exact_sum(f.P[i], dl[i]);
    m.mu = mu;
    // Newton steps with the residual in double-double and the double Jacobian of the final
    // double iterate.  A step multiplies the error by about that Jacobian's relative error,
    // itself about the iterate's error delta (the step's correction) over the distance r to the
    // nearer of S and L (J's entries vary like 1/r): after a step with correction z the error is
    // about z^2 / r.  A second (and third) step is taken only while that exceeds 2^-90 (a
    // receiver metres above E: r ~ 2^-20); certify_dd takes more steps when it needs them.
    for (int step = 0; step < 3; ++step) {
        std::array<DD, 4> F;
        if (!kkt_eval<DDops<Fm>>(ds, m.x, DD{m.mu, 0.0}, F, nullptr)) return false;
        double b[4], z[4];
        for (int i = 0; i < 4; ++i) b[i] = -paths::dd_round(F[i]);
        if (!solve_kkt(m.J, b, z)) return false;
        for (int i = 0; i < 3; ++i) m.x[i] = paths::dd_add_d<Fm>(m.x[i], z[i]);
        m.mu += z[3];
        double rs2 = 0, rl2 = 0;
        for (int i = 0; i < 3; ++i) {
            rs2 += (ds.s[i].h - m.x[i].h) * (ds.s[i].h - m.x[i].h);
            rl2 += (ds.l[i].h - m.x[i].h) * (ds.l[i].h - m.x[i].h);
        }
        const double zmax = max_abs3(z);
        if (!(zmax * zmax > 0x1p-90 * std::sqrt(std::fmin(rs2, rl2)))) break;
    }
    return finite_dd(m.x[0]) && finite_dd(m.x[1]) && finite_dd(m.x[2]) && m.mu > 0 && std::isfinite(m.mu);
}

template <bool Fm>
ALHAZEN_INLINE bool certify_dd_t(const DoubleSetup& ds, const KktPoint& m0, std::array<DI, 3>& n) noexcept {
    KktPoint m = m0;
    // Y = J^-1, column by column (any real matrix is valid; a good one makes the test pass).
    double Y[4][4];
    Lu4 lu;
    if (!lu4_factor(m.J, lu)) return false;
    for (int c = 0; c < 4; ++c) {
        double e[4] = {0, 0, 0, 0}, col[4];
        e[c] = 1.0;
        if (!lu4_solve(lu, e, col)) return false;
        for (int r = 0; r < 4; ++r) Y[r][c] = col[r];
    }
    // Y F(m); while its X part exceeds 2^-96 relative (m not yet at the double-double floor),
    // m - Y F(m) is a better centre (a Newton step; at most two): the box, and so the
    // enclosure, is then as narrow as F's own rounding allows.
    std::array<Iv, 4> YF;
    const double xs = std::fmax(std::fmax(std::fabs(m.x[0].h), std::fabs(m.x[1].h)), std::fabs(m.x[2].h));
    for (int step = 0;; ++step) {
        const std::array<DI, 3> xm{di_exact(m.x[0]), di_exact(m.x[1]), di_exact(m.x[2])};
        std::array<DI, 4> F;
        if (!kkt_eval<DIops<Fm>>(ds, xm, di_exact(m.mu), F, nullptr)) return false;
        for (int i = 0; i < 4; ++i) {
            Iv acc = paths::iv_exact(0.0);
            for (int k = 0; k < 4; ++k) acc = paths::iv_add(acc, paths::iv_mul_d(paths::di_to_iv(F[k]), Y[i][k]));
            YF[i] = acc;
        }
        const double big = std::fmax(std::fmax(std::fabs(YF[0].m), std::fabs(YF[1].m)), std::fabs(YF[2].m));
        if (step == 2 || !(big > 0x1p-96 * xs)) break;
        for (int i = 0; i < 3; ++i) m.x[i] = paths::dd_add_d<Fm>(m.x[i], -YF[i].m);
        m.mu -= YF[3].m;
        if (!(m.mu > 0)) return false;
    }
    double rho[4];
    const double scale[4] = {std::fabs(m.x[0].h), std::fabs(m.x[1].h), std::fabs(m.x[2].h), std::fabs(m.mu)};
    for (int i = 0; i < 4; ++i) rho[i] = paths::rad_up(4.0 * paths::iv_mag(YF[i]) + scale[i] * 0x1p-98 + 0x1p-1000);
    for (int attempt = 0; attempt < 3; ++attempt) {
        if (attempt > 0)
            for (double& r : rho) r *= 0x1p8;
        const std::array<DI, 3> xz{DI{m.x[0], rho[0]}, DI{m.x[1], rho[1]}, DI{m.x[2], rho[2]}};
        std::array<DI, 4> FZ;
        DI JZ[4][4];
        if (!kkt_eval<DIops<Fm>>(ds, xz, DI{DD{m.mu, 0.0}, rho[3]}, FZ, JZ)) return false;
        double rad[4];
        bool inside = true;
        for (int i = 0; i < 4 && inside; ++i) {
            double R = 0;
            for (int j = 0; j < 4; ++j) {
                Iv s = paths::iv_exact(i == j ? 1.0 : 0.0);
                for (int k = 0; k < 4; ++k) s = paths::iv_sub(s, paths::iv_mul_d(paths::di_to_iv(JZ[k][j]), Y[i][k]));
                R += paths::iv_mag(s) * rho[j];
            }
            rad[i] = paths::rad_up(paths::iv_mag(YF[i]) + paths::rad_up(R));
            inside = rad[i] < rho[i];  // false for NaN
        }
        if (!inside) continue;
        if (!(m.mu > rad[3])) return false;  // the multiplier is not proved positive
        for (int i = 0; i < 3; ++i)
            n[i] = paths::di_add_d<Fm>(paths::di_scale(DI{m.x[i], rad[i]}, ds.up), ds.c[i]);
        return true;
    }
    return false;
}

bool approx_generic(const DoubleSetup& ds, KktPoint& m) noexcept { return approximate_dd_t<false>(ds, m); }
ALHAZEN_TARGET_FMA bool approx_fma(const DoubleSetup& ds, KktPoint& m) noexcept { return approximate_dd_t<true>(ds, m); }
bool certify_generic(const DoubleSetup& ds, const KktPoint& m, std::array<DI, 3>& n) noexcept {
    return certify_dd_t<false>(ds, m, n);
}
ALHAZEN_TARGET_FMA bool certify_fma(const DoubleSetup& ds, const KktPoint& m, std::array<DI, 3>& n) noexcept {
    return certify_dd_t<true>(ds, m, n);
}

}  // namespace

// The FMA instantiation when the CPU has it (paths/fma_dispatch.hpp): both meet every bound
// (interval.hpp's constants are those of the variant without FMA, the larger).
bool approximate_dd(const DoubleSetup& ds, KktPoint& m, bool allow_fma) noexcept {
    static const auto fn = paths::pick_instantiation(&approx_generic, &approx_fma);
    return (allow_fma ? fn : &approx_generic)(ds, m);
}

bool certify_dd(const DoubleSetup& ds, const KktPoint& m, std::array<DI, 3>& n, bool allow_fma) noexcept {
    static const auto fn = paths::pick_instantiation(&certify_generic, &certify_fma);
    return (allow_fma ? fn : &certify_generic)(ds, m, n);
}

double rounded_coordinate(const DoubleSetup& ds, const KktPoint& m, int i) noexcept {
    // C_i + 2^e x_i in double-double (no product: the same with or without FMA), rounded once
    // (+ 0.0: an exact 0 is +0).
    return paths::dd_round(paths::dd_add_d<false>(paths::dd_scale(m.x[i], ds.up), ds.c[i])) + 0.0;
}

}  // namespace alhazen::ellipsoid
