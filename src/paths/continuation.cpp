// alhazen paths — the certified path's continuation in MPFR (method and proof:
// continuation.hpp; docs/paths.md, "Certified path", step 8).
#include "paths/continuation.hpp"

#include <mpfr.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "core/exact_number.hpp"
#include "core/interval.hpp"
#include "paths/krawczyk.hpp"

namespace alhazen::paths {

namespace {

using core::MpfrVar;

// The double-double v at z's precision, round to nearest (two roundings).
void set_dd(mpfr_ptr z, DD v) {
    mpfr_set_d(z, v.h, MPFR_RNDN);
    mpfr_add_d(z, z, v.l, MPFR_RNDN);
}

// An upper bound of |v| for a double-double v, in double.
double mag_dd(DD v) { return rad_up(std::fabs(v.h) + std::fabs(v.l)); }

// An upper bound of |z| as a double (+inf beyond the range).
double mag_up(mpfr_srcptr z) {
    const double d = mpfr_get_d(z, MPFR_RNDA);
    return std::fabs(d);
}

// The bits the exact value h + l of a double-double needs (from the leading bit of the larger
// part, one more for a carry, to the last bit of the smaller): at least 53.
mpfr_prec_t dd_prec(DD v) {
    if (v.h == 0.0 || v.l == 0.0) return 53;
    return static_cast<mpfr_prec_t>(std::abs(std::ilogb(v.h) - std::ilogb(v.l)) + 55);
}

// The sum t0 + t1 + t2 of exact MPFR numbers, exactly: every term is a multiple of 2^lsb (lsb
// the smallest EXP - PREC) and the sum is below 2^(emax+2), so emax - lsb + 2 bits hold it and
// each partial sum.
void exact_sum3(mpfr_ptr out, mpfr_srcptr t0, mpfr_srcptr t1, mpfr_srcptr t2) {
    long emax = LONG_MIN, lsb = LONG_MAX;
    for (mpfr_srcptr t : {t0, t1, t2})
        if (!mpfr_zero_p(t)) {
            emax = std::max(emax, static_cast<long>(mpfr_get_exp(t)));
            lsb = std::min(lsb, static_cast<long>(mpfr_get_exp(t)) - static_cast<long>(mpfr_get_prec(t)));
        }
    mpfr_set_prec(out, emax == LONG_MIN ? 2 : static_cast<mpfr_prec_t>(std::max(2L, emax - lsb + 2)));
    mpfr_add(out, t0, t1, MPFR_RNDN);  // exact
    mpfr_add(out, out, t2, MPFR_RNDN);  // exact
}

// The temporaries of one continuation, allocated once (at the largest precision it uses;
// mpfr_set_prec within the allocated size reallocates nothing) instead of per evaluation, and
// F's exact inputs: s_j, l_j in the bits they need (dd_prec), R^2 in 106 bits, and the
// invariants A = s.s, B = s.l, K = l.l exactly.
struct Work {
    Work(const ExactDiffs& e, mpfr_prec_t pmax)
        : s0(dd_prec(e.s[0])), s1(dd_prec(e.s[1])), s2(dd_prec(e.s[2])), l0(dd_prec(e.l[0])), l1(dd_prec(e.l[1])),
          l2(dd_prec(e.l[2])), r2(106), A(pmax), B(pmax), K(pmax), n(pmax), nn(pmax), nl(pmax), ns(pmax), f1(pmax),
          f2(pmax), t(pmax), j11(pmax), j12(pmax), j21(pmax), j22(pmax), det(pmax), dx(pmax), dy(pmax),
          prod(2 * pmax + 256), lo(pmax), hi(pmax), a(128), b(128), small(64) {
        for (int j = 0; j < 3; ++j) {
            set_dd(s(j), e.s[j]);  // exact: dd_prec bits
            set_dd(l(j), e.l[j]);
        }
        mpfr_set_d(r2, e.r, MPFR_RNDN);
        mpfr_sqr(r2, r2, MPFR_RNDN);  // exact: 106 bits
        // A, B, K: exact products (in lo, hi, j11: their precision sums), exact sums.
        mpfr_ptr q[3] = {lo, hi, j11};
        for (int k = 0; k < 3; ++k) {
            for (int j = 0; j < 3; ++j) {
                mpfr_srcptr u = k == 2 ? l(j) : s(j), v = k == 0 ? s(j) : l(j);
                mpfr_set_prec(q[j], mpfr_get_prec(u) + mpfr_get_prec(v));
                mpfr_mul(q[j], u, v, MPFR_RNDN);  // exact
            }
            exact_sum3(k == 0 ? A : k == 1 ? B : K, q[0], q[1], q[2]);
        }
    }
    mpfr_ptr s(int j) const { return j == 0 ? s0 : j == 1 ? s1 : s2; }
    mpfr_ptr l(int j) const { return j == 0 ? l0 : j == 1 ? l1 : l2; }
    MpfrVar s0, s1, s2, l0, l1, l2, r2, A, B, K;  // exact
    MpfrVar n, nn, nl, ns, f1, f2, t;
    MpfrVar j11, j12, j21, j22, det, dx, dy;
    MpfrVar prod;          // exact products (fma_exact)
    MpfrVar lo, hi, a, b;  // step 4 and the box tests
    MpfrVar small;         // 64-bit scratch
};

// r = RN(a b + c) at r's precision: the product exact in w.prod (prec(a) + prec(b) bits), then one
// correctly rounded addition (mpfr_fma's value, without its temporary allocation).
void fma_exact(Work& w, mpfr_ptr r, mpfr_srcptr a, mpfr_srcptr b, mpfr_srcptr c) {
    mpfr_set_prec(w.prod, mpfr_get_prec(a) + mpfr_get_prec(b));
    mpfr_mul(w.prod, a, b, MPFR_RNDN);  // exact
    mpfr_add(r, w.prod, c, MPFR_RNDN);
}

// The a priori bounds' expressions on absolute values (continuation.hpp, step 2).
struct Perm {
    double p1 = 0.0, p2 = 0.0;
};

// F(x, y) at precision p in round to nearest through the exact invariants (continuation.hpp,
// step 2): N.s = x A + y B, N.l = x B + y K, |N|^2 = x N.s + y N.l, F1 = |N|^2 - R^2,
// F2 = 2 y N.l + R^2 (x - y - 1); into w.f1, w.f2 (N.s, N.l in w.ns, w.nl: the Jacobian's
// entries).  With perm, the expressions perm1, perm2 of the bound |F^ - F| <= 16 u perm,
// u = 2^-p (p >= 106).
bool eval_F(Work& w, mpfr_srcptr x, mpfr_srcptr y, const ExactDiffs& e, mpfr_prec_t p, Perm* perm) {
    for (mpfr_ptr z : {static_cast<mpfr_ptr>(w.ns), static_cast<mpfr_ptr>(w.nl), static_cast<mpfr_ptr>(w.nn),
                       static_cast<mpfr_ptr>(w.f1), static_cast<mpfr_ptr>(w.f2), static_cast<mpfr_ptr>(w.t)})
        mpfr_set_prec(z, p);
    mpfr_mul(w.ns, y, w.B, MPFR_RNDN);
    fma_exact(w, w.ns, x, w.A, w.ns);  // RN(x A + RN(y B))
    mpfr_mul(w.nl, y, w.K, MPFR_RNDN);
    fma_exact(w, w.nl, x, w.B, w.nl);  // RN(x B + RN(y K))
    mpfr_mul(w.nn, y, w.nl, MPFR_RNDN);
    fma_exact(w, w.nn, x, w.ns, w.nn);  // RN(x N.s^ + RN(y N.l^))
    mpfr_sub(w.f1, w.nn, w.r2, MPFR_RNDN);
    mpfr_sub(w.t, x, y, MPFR_RNDN);
    mpfr_sub_ui(w.t, w.t, 1, MPFR_RNDN);
    mpfr_mul(w.t, w.t, w.r2, MPFR_RNDN);
    mpfr_mul_2ui(w.f2, y, 1, MPFR_RNDN);
    fma_exact(w, w.f2, w.f2, w.nl, w.t);
    if (perm) {
        // With X = |x|, Y = |y|: |N.s^ - N.s| <= g2 (X A + Y |B|), |N.l^ - N.l| <= g2 (X |B| + Y K),
        // |F1^ - F1| <= g5 (X (X A + Y |B|) + Y (X |B| + Y K) + R^2) and
        // |F2^ - F2| <= g5 (2 Y (X |B| + Y K) + R^2 (X + Y + 1)) (g_k = k u / (1 - k u) <= 16 u);
        // X A + Y |B| <= sum_j P_j |s_j|, X |B| + Y K <= sum_j P_j |l_j| (P_j = X |s_j| + Y |l_j|),
        // so the expressions on the s_j, l_j below bound them.
        const double ax = mag_up(x), ay = mag_up(y);
        double perm_nn = 0.0, perm_nl = 0.0;
        for (int j = 0; j < 3; ++j) {
            const double pj = ax * mag_dd(e.s[j]) + ay * mag_dd(e.l[j]);
            perm_nn += pj * pj;
            perm_nl += pj * mag_dd(e.l[j]);
        }
        const double R2 = e.r * e.r * (1.0 + 0x1p-50);
        // 1 + 2^-40 covers the roundings of these double sums (fewer than 30).
        perm->p1 = (perm_nn + R2) * (1.0 + 0x1p-40);
        perm->p2 = (2.0 * ay * perm_nl + R2 * (ax + ay + 1.0)) * (1.0 + 0x1p-40);
        if (!std::isfinite(perm->p1) || !std::isfinite(perm->p2)) return false;
    }
    return true;
}

// One Newton step on F from (x, y) (approximations only; Krawczyk's test checks the result):
// F at precision p, the Jacobian J = [[2 N.s, 2 N.l], [2 B y + R^2, 2 N.l + 2 K y - R^2]] and
// the solve at ph <= p (the step needs only its leading bits: relative accuracy 2^-ph of the
// step keeps the error about 2^-(a + ph) for a step of size 2^-a), x, y updated at p.
// step: the exponent of max(|dx|, |dy|) (LONG_MIN when both are 0).
bool newton_step(Work& w, mpfr_ptr x, mpfr_ptr y, const ExactDiffs& e, mpfr_prec_t p, mpfr_prec_t ph, long& step) {
    mpfr_prec_round(x, p, MPFR_RNDN);
    mpfr_prec_round(y, p, MPFR_RNDN);
    eval_F(w, x, y, e, p, nullptr);
    for (mpfr_ptr z : {static_cast<mpfr_ptr>(w.j11), static_cast<mpfr_ptr>(w.j12), static_cast<mpfr_ptr>(w.j21),
                       static_cast<mpfr_ptr>(w.j22), static_cast<mpfr_ptr>(w.det), static_cast<mpfr_ptr>(w.dx),
                       static_cast<mpfr_ptr>(w.dy), static_cast<mpfr_ptr>(w.a), static_cast<mpfr_ptr>(w.b)})
        mpfr_set_prec(z, ph);
    mpfr_ptr yh = w.hi;  // y, F1, F2 to ph bits: the solve's operands
    mpfr_set_prec(yh, ph);
    mpfr_set(yh, y, MPFR_RNDN);
    mpfr_prec_round(w.f1, ph, MPFR_RNDN);
    mpfr_prec_round(w.f2, ph, MPFR_RNDN);
    mpfr_mul_2ui(w.j11, w.ns, 1, MPFR_RNDN);
    mpfr_mul_2ui(w.j12, w.nl, 1, MPFR_RNDN);
    mpfr_mul(w.j21, w.B, yh, MPFR_RNDN);
    mpfr_mul_2ui(w.j21, w.j21, 1, MPFR_RNDN);
    mpfr_add(w.j21, w.j21, w.r2, MPFR_RNDN);
    fma_exact(w, w.j22, w.K, yh, w.nl);
    mpfr_mul_2ui(w.j22, w.j22, 1, MPFR_RNDN);
    mpfr_sub(w.j22, w.j22, w.r2, MPFR_RNDN);
    mpfr_mul(w.det, w.j11, w.j22, MPFR_RNDN);
    mpfr_mul(w.a, w.j12, w.j21, MPFR_RNDN);
    mpfr_sub(w.det, w.det, w.a, MPFR_RNDN);
    if (mpfr_zero_p(w.det) || !mpfr_number_p(w.det)) return false;
    mpfr_mul(w.dx, w.j22, w.f1, MPFR_RNDN);
    mpfr_mul(w.a, w.j12, w.f2, MPFR_RNDN);
    mpfr_sub(w.dx, w.dx, w.a, MPFR_RNDN);
    mpfr_div(w.dx, w.dx, w.det, MPFR_RNDN);
    mpfr_mul(w.dy, w.j11, w.f2, MPFR_RNDN);
    mpfr_mul(w.b, w.j21, w.f1, MPFR_RNDN);
    mpfr_sub(w.dy, w.dy, w.b, MPFR_RNDN);
    mpfr_div(w.dy, w.dy, w.det, MPFR_RNDN);
    mpfr_sub(x, x, w.dx, MPFR_RNDN);
    mpfr_sub(y, y, w.dy, MPFR_RNDN);
    if (!mpfr_number_p(x) || !mpfr_number_p(y)) return false;
    step = LONG_MIN;
    if (!mpfr_zero_p(w.dx)) step = static_cast<long>(mpfr_get_exp(w.dx));
    if (!mpfr_zero_p(w.dy)) step = std::max(step, static_cast<long>(mpfr_get_exp(w.dy)));
    return true;
}

// F(x, y) at precision p >= 106 in round to nearest, scaled by 2^t, as double intervals
// containing 2^t F (the a priori bound of continuation.hpp, step 2).
bool residual_scaled(Work& w, mpfr_srcptr x, mpfr_srcptr y, const ExactDiffs& e, mpfr_prec_t p, long t, Iv& F1,
                     Iv& F2) {
    Perm perm;
    if (!eval_F(w, x, y, e, p, &perm)) return false;
    mpfr_ptr ebound = w.small;
    mpfr_set_prec(ebound, 64);
    auto to_iv = [&](mpfr_ptr f, double pm, Iv& out) {
        mpfr_mul_2si(f, f, t, MPFR_RNDN);  // exact (no overflow: |f| is tiny)
        mpfr_set_d(ebound, 16.0 * pm, MPFR_RNDU);
        mpfr_mul_2si(ebound, ebound, t - static_cast<long>(p), MPFR_RNDU);
        const double m = mpfr_get_d(f, MPFR_RNDN);
        const double eb = mpfr_get_d(ebound, MPFR_RNDU);
        // |2^t f - m| <= u |m| (one rounding to double), |2^t (f - F)| <= eb.
        out = Iv{m, rad_up(eb + 0x1p-52 * std::fabs(m))};
        return std::isfinite(m) && std::isfinite(out.r);
    };
    return to_iv(w.f1, perm.p1, F1) && to_iv(w.f2, perm.p2, F2);
}

// The double-double box's solution in MPFR: x in mx + 2^-t kx (kx a double interval).
struct Box {
    long t = 0;  // the scale of kx, ky
    Iv kx, ky;
};

// Krawczyk's test (continuation.hpp, step 2) at (mx, my) with rho = 2^-t: true and the
// offsets of the zero (scaled by 2^t) when K(X) - m lies strictly inside [-rho, rho]^2.
bool krawczyk_mpfr(Work& w, mpfr_srcptr mx, mpfr_srcptr my, const ExactDiffs& e, mpfr_prec_t pf, long t, Box& out) {
    Iv F1, F2;
    if (!residual_scaled(w, mx, my, e, pf, t, F1, F2)) return false;
    const InvariantsIv inv = invariants_iv(e);  // krawczyk.hpp
    const double r2h = e.r * e.r, r2l = std::fma(e.r, e.r, -r2h);  // R^2 = r2h + r2l exactly (r >= 2^-400)
    const Iv R2i{r2h, std::fabs(r2l)};
    // X = m + [-rho, rho]^2 inside these double intervals (|m - RN(m)| <= 2^-53 |RN(m)|;
    // rho <= max(2^-1000, 2^-t) when 2^-t underflows).
    const double xd = mpfr_get_d(mx, MPFR_RNDN), yd = mpfr_get_d(my, MPFR_RNDN);
    const double rho_d = t <= 1000 ? std::ldexp(1.0, static_cast<int>(-t)) : 0x1p-1000;
    const Iv xi{xd, rad_up(0x1p-52 * std::fabs(xd) + rho_d)}, yi{yd, rad_up(0x1p-52 * std::fabs(yd) + rho_d)};
    const Mat2Iv J = jacobian_iv(inv, R2i, xi, yi);
    // Y: the inverse of the midpoint Jacobian (any real matrix: approximation).
    const double det = J.a11.m * J.a22.m - J.a12.m * J.a21.m;
    if (!(std::fabs(det) > 0.0) || !std::isfinite(det)) return false;
    const double Y11 = J.a22.m / det, Y12 = -J.a12.m / det, Y21 = -J.a21.m / det, Y22 = J.a11.m / det;
    const Mat2Iv M = contraction_iv(J, Y11, Y12, Y21, Y22);  // I - Y J(X)
    const Iv d1 = iv_add(iv_mul_d(F1, Y11), iv_mul_d(F2, Y12));
    const Iv d2 = iv_add(iv_mul_d(F1, Y21), iv_mul_d(F2, Y22));
    // Scaled by 2^t: rho is 1, K(X) - m = -d + M [-1, 1]^2.
    out.t = t;
    out.kx = Iv{-d1.m, rad_up(d1.r + iv_mag(M.a11) + iv_mag(M.a12))};
    out.ky = Iv{-d2.m, rad_up(d2.r + iv_mag(M.a21) + iv_mag(M.a22))};
    return iv_mag(out.kx) < 1.0 && iv_mag(out.ky) < 1.0;
}

// a <= 2^-t (k.m - k.r) and b >= 2^-t (k.m + k.r) (64 bits; MPFR's exponent range: no underflow).
void offset_bounds(mpfr_ptr a, mpfr_ptr b, const Iv& k, long t) {
    mpfr_set_d(a, k.m, MPFR_RNDD);  // exact
    mpfr_sub_d(a, a, k.r, MPFR_RNDD);
    mpfr_set_d(b, k.m, MPFR_RNDU);
    mpfr_add_d(b, b, k.r, MPFR_RNDU);
    mpfr_mul_2si(a, a, -t, MPFR_RNDD);  // exact
    mpfr_mul_2si(b, b, -t, MPFR_RNDU);
}

// [lo, hi] (outward, at their precision) containing the real interval c + 2^-t k.
void add_offset(Work& w, mpfr_ptr lo, mpfr_ptr hi, mpfr_srcptr c, const Iv& k, long t) {
    mpfr_set_prec(w.a, 64);
    mpfr_set_prec(w.b, 64);
    offset_bounds(w.a, w.b, k, t);
    mpfr_add(lo, c, w.a, MPFR_RNDD);
    mpfr_add(hi, c, w.b, MPFR_RNDU);
}

// True when [lo, hi] lies inside the real interval [v.m - v.r, v.m + v.r].
bool inside(Work& w, mpfr_srcptr lo, mpfr_srcptr hi, const Iv& v) {
    mpfr_set_prec(w.a, 128);
    mpfr_set_prec(w.b, 128);
    mpfr_set_d(w.a, v.m, MPFR_RNDU);
    mpfr_sub_d(w.a, w.a, v.r, MPFR_RNDU);  // >= v.m - v.r
    mpfr_set_d(w.b, v.m, MPFR_RNDD);
    mpfr_add_d(w.b, w.b, v.r, MPFR_RNDD);  // <= v.m + v.r
    return mpfr_cmp(lo, w.a) >= 0 && mpfr_cmp(hi, w.b) <= 0;
}

// The endpoint z rounded outward (down when down) to 2^-(bits+3) of its binade's grid
// (at least 8 bits), as MPFR's "%Ra" text (core::ra_text).  r: scratch.
std::string endpoint_text(mpfr_ptr r, mpfr_srcptr z, int bits, bool down) {
    if (mpfr_zero_p(z)) return "0x0p+0";  // either sign of zero: the exact path's text
    mpfr_prec_t q = static_cast<mpfr_prec_t>(mpfr_get_prec(z));
    q = std::min(q, static_cast<mpfr_prec_t>(std::max(8L, mpfr_get_exp(z) + bits + 3)));
    mpfr_set_prec(r, q);
    mpfr_set(r, z, down ? MPFR_RNDD : MPFR_RNDU);
    return core::ra_text(r);
}

// The largest precision step 4 uses for coordinate i (pN of continuation.hpp).
mpfr_prec_t finish_prec(const DoubleQuery& q, double up, int i, int bits) {
    const int k = std::ilogb(up);  // up = 2^k exactly
    const double c = q.center[i];
    const long ec = c == 0.0 ? LONG_MIN / 4 : std::ilogb(c) + 1;
    const long E = std::max(ec, static_cast<long>(k) + 2);  // |N_i| <= |C_i| + up |N| < 2^E
    return static_cast<mpfr_prec_t>(std::max<long>(64, E + bits + 12));
}

// Step 4: coordinate i from x in mx + 2^-t kx, y in my + 2^-t ky.
bool finish(Work& w, const DoubleQuery& q, const ExactDiffs& e, double up, mpfr_srcptr mx, mpfr_srcptr my,
            const Box& bx, int bits, bool want_enclosure, const std::array<bool, 3>& round,
            const std::array<bool, 3>& enclose, Result& res) {
    const int k = std::ilogb(up);  // up = 2^k exactly
    const double ax = mag_up(mx), ay = mag_up(my);
    for (int i = 0; i < 3; ++i) {
        const bool enc = want_enclosure && enclose[i];
        if (!round[i] && !enc) continue;
        const double c = q.center[i];
        const mpfr_prec_t pN = finish_prec(q, up, i, bits);
        mpfr_ptr mid = w.n, lo = w.lo, hi = w.hi, err = w.small;
        mpfr_set_prec(mid, pN);
        mpfr_set_prec(lo, pN);
        mpfr_set_prec(hi, pN);
        mpfr_set_prec(err, 64);
        mpfr_mul(mid, mx, w.s(i), MPFR_RNDN);
        fma_exact(w, mid, my, w.l(i), mid);
        mpfr_mul_2si(mid, mid, k, MPFR_RNDN);  // exact
        mpfr_add_d(mid, mid, c, MPFR_RNDN);
        // |mid - (C_i + up (mx s_i + my l_i))| <= 8 u (|C_i| + 2 up P_i), u = 2^-pN.
        const double Pi = (ax * mag_dd(e.s[i]) + ay * mag_dd(e.l[i])) * (1.0 + 0x1p-40);
        mpfr_set_d(err, Pi, MPFR_RNDU);
        mpfr_mul_2si(err, err, k + 1, MPFR_RNDU);
        mpfr_add_d(err, err, std::fabs(c), MPFR_RNDU);
        mpfr_mul_2si(err, err, 3 - static_cast<long>(pN), MPFR_RNDU);
        // The box: up ((x - mx) s_i + (y - my) l_i) in 2^-t up (kx s_i + ky l_i).
        const Iv si_iv{e.s[i].h, std::fabs(e.s[i].l)}, li_iv{e.l[i].h, std::fabs(e.l[i].l)};
        const Iv off = iv_add(iv_mul(bx.kx, si_iv), iv_mul(bx.ky, li_iv));
        if (!std::isfinite(off.m) || !std::isfinite(off.r)) return false;
        mpfr_set_prec(w.a, 64);
        mpfr_set_prec(w.b, 64);
        offset_bounds(w.a, w.b, off, bx.t - k);
        mpfr_sub(lo, mid, err, MPFR_RNDD);
        mpfr_add(lo, lo, w.a, MPFR_RNDD);
        mpfr_add(hi, mid, err, MPFR_RNDU);
        mpfr_add(hi, hi, w.b, MPFR_RNDU);
        if (!mpfr_number_p(lo) || !mpfr_number_p(hi) || mpfr_cmp(lo, hi) > 0) return false;
        if (round[i]) {
            // RN is monotone: equal roundings of both ends (both nonzero, one sign) decide it.
            const int slo = mpfr_sgn(lo), shi = mpfr_sgn(hi);
            if (slo == 0 || shi == 0 || (slo > 0) != (shi > 0)) return false;
            const double dlo = mpfr_get_d(lo, MPFR_RNDN), dhi = mpfr_get_d(hi, MPFR_RNDN);
            if (!std::isfinite(dlo) || std::memcmp(&dlo, &dhi, sizeof dlo) != 0) return false;
            res.n[i] = dlo;
        }
        if (enc) {
            mpfr_sub(err, hi, lo, MPFR_RNDU);
            if (mpfr_cmp_si_2exp(err, 1, -(bits + 1)) > 0) return false;
            std::string tl = endpoint_text(w.t, lo, bits, true), th = endpoint_text(w.t, hi, bits, false);
            if (tl.empty() || th.empty()) return false;
            // Each endpoint moved outward by at most 2^-(bits+3): width <= 2^-bits.
            res.enclosure[i].lo = Endpoint(std::move(tl));
            res.enclosure[i].hi = Endpoint(std::move(th));
        }
    }
    return true;
}

// An outward enclosure of the double-double v at z's precision.
void iv_dd(core::Ival& z, DD v) {
    mpfr_set_d(z.lo, v.h, MPFR_RNDD);
    mpfr_add_d(z.lo, z.lo, v.l, MPFR_RNDD);
    mpfr_set_d(z.hi, v.h, MPFR_RNDU);
    mpfr_add_d(z.hi, z.hi, v.l, MPFR_RNDU);
}

}  // namespace

bool closed_form_enclosure(const DoubleQuery& q, const ExactDiffs& e, double up, ClosedKind kind, int i, int bits,
                           Endpoint& lo, Endpoint& hi) {
    using core::Ival;
    if (kind == ClosedKind::grazing || !e.exact || !(e.r >= 0x1p-400) || !(up >= 0x1p-1000 && up <= 0x1p1000) ||
        bits < 1 || bits > 1000 || i < 0 || i > 2)
        return false;
    const int k = std::ilogb(up);
    const double c = q.center[i];
    const long ec = c == 0.0 ? LONG_MIN / 4 : std::ilogb(c) + 1;
    const long E = std::max(ec, static_cast<long>(k) + 2);  // |N_i| <= |C_i| + up R < 2^E
    const mpfr_prec_t p = static_cast<mpfr_prec_t>(std::max<long>(64, E + bits + 24));
    Ival v(p), t1(p), t2(p), t3(p), r(p), a(p), b(p), si(p), li(p), sj(p), lj(p);
    mpfr_set_d(r.lo, e.r, MPFR_RNDD);  // exact
    mpfr_set_d(r.hi, e.r, MPFR_RNDU);
    mpfr_set_zero(a.lo, 1);
    mpfr_set_zero(a.hi, 1);
    mpfr_set_zero(b.lo, 1);
    mpfr_set_zero(b.hi, 1);
    for (int j = 0; j < 3; ++j) {  // parallel: a = K = l.l; pole: a = A = s.s, b = B = s.l
        iv_dd(sj, e.s[j]);
        iv_dd(lj, e.l[j]);
        if (kind == ClosedKind::parallel) {
            core::iv_mul(t1, lj, lj);
        } else {
            core::iv_mul(t1, sj, sj);
            core::iv_mul(t2, sj, lj);
            core::iv_add(t3, b, t2);
            b = t3;
        }
        core::iv_add(t2, a, t1);
        a = t2;
    }
    iv_dd(si, e.s[i]);
    iv_dd(li, e.l[i]);
    if (kind == ClosedKind::parallel) {
        // N_i = C_i + up r l_i / sqrt(K)
        if (mpfr_sgn(a.lo) <= 0) return false;
        core::iv_sqrt(t1, a);
        core::iv_mul(t2, r, li);
        if (!core::iv_div(v, t2, t1)) return false;
    } else {
        // y0 = -R^2/(2B), x = R^2 (1 + sqrt D)/(2A), D = 1 + 2A/R^2 + A/B; N_i = C_i + up (x s_i + y0 l_i)
        Ival r2(p), y0(p), x(p), d(p);
        core::iv_mul(r2, r, r);
        core::iv_add(t1, b, b);
        if (!core::iv_div(t2, r2, t1)) return false;
        mpfr_neg(y0.lo, t2.hi, MPFR_RNDD);
        mpfr_neg(y0.hi, t2.lo, MPFR_RNDU);
        if (!core::iv_div(t1, a, r2) || !core::iv_div(t2, a, b)) return false;
        core::iv_add(t3, t1, t1);
        core::iv_add(d, t3, t2);
        mpfr_add_ui(d.lo, d.lo, 1, MPFR_RNDD);
        mpfr_add_ui(d.hi, d.hi, 1, MPFR_RNDU);
        if (mpfr_sgn(d.lo) <= 0) return false;
        core::iv_sqrt(t1, d);
        mpfr_add_ui(t1.lo, t1.lo, 1, MPFR_RNDD);
        mpfr_add_ui(t1.hi, t1.hi, 1, MPFR_RNDU);
        core::iv_mul(t2, t1, r2);
        core::iv_add(t3, a, a);
        if (!core::iv_div(x, t2, t3)) return false;
        core::iv_mul(t1, x, si);
        core::iv_mul(t2, y0, li);
        core::iv_add(v, t1, t2);
    }
    mpfr_mul_2si(v.lo, v.lo, k, MPFR_RNDD);  // exact
    mpfr_mul_2si(v.hi, v.hi, k, MPFR_RNDU);
    mpfr_add_d(v.lo, v.lo, c, MPFR_RNDD);
    mpfr_add_d(v.hi, v.hi, c, MPFR_RNDU);
    if (!mpfr_number_p(v.lo) || !mpfr_number_p(v.hi)) return false;
    MpfrVar w(64);
    mpfr_sub(w, v.hi, v.lo, MPFR_RNDU);
    if (mpfr_cmp_si_2exp(w, 1, -(bits + 1)) > 0) return false;
    std::string tl = endpoint_text(w, v.lo, bits, true), th = endpoint_text(w, v.hi, bits, false);
    if (tl.empty() || th.empty()) return false;
    lo = Endpoint(std::move(tl));
    hi = Endpoint(std::move(th));
    return true;
}

bool continue_in_mpfr(const DoubleQuery& q, const ExactDiffs& e, double up, const CertifiedBox& box, int bits,
                      bool want_enclosure, const std::array<bool, 3>& round, const std::array<bool, 3>& enclose,
                      Result& res) {
    if (!e.exact || !(e.r >= 0x1p-400) || !(up >= 0x1p-1000 && up <= 0x1p1000) || bits < 1 || bits > 1000) return false;
    if (!(box.xs.r >= 0.0) || !(box.ys.r >= 0.0) || !std::isfinite(box.xs.m) || !std::isfinite(box.ys.m)) return false;
    const int k = std::ilogb(up);
    // The absolute accuracy of x, y that N needs: 2 rho up (|s_i| + |l_i|) <= 2^-(bits+2), |s_i|, |l_i| < 2.
    const long target = std::max<long>(64, static_cast<long>(bits) + 7 + k);
    mpfr_prec_t pN = 64;  // step 4's largest precision
    for (int i = 0; i < 3; ++i) pN = std::max(pN, finish_prec(q, up, i, bits));
    // The double-double box alone, when narrow enough (no Newton step, no new certificate).
    const double rmax = std::max(box.xs.r, box.ys.r);
    if (rmax == 0.0 || std::ilogb(rmax) + 1 <= -(target + 1)) {
        MpfrVar mx(64), my(64);
        mpfr_set_d(mx, box.xs.m, MPFR_RNDN);  // exact
        mpfr_set_d(my, box.ys.m, MPFR_RNDN);
        const long t = rmax == 0.0 ? 0 : -(std::ilogb(rmax) + 1);  // rmax < 2^-t
        Box bx;
        bx.t = t;
        bx.kx = Iv{0.0, std::ldexp(box.xs.r, static_cast<int>(t))};
        bx.ky = Iv{0.0, std::ldexp(box.ys.r, static_cast<int>(t))};
        Work w(e, pN);
        return finish(w, q, e, up, mx, my, bx, bits, want_enclosure, round, enclose, res);
    }
    // Steps 1-3: Newton's method in MPFR, Krawczyk's test, inside the double-double box.
    const long mag = std::max(0, std::max(std::ilogb(std::fabs(box.x.h) + 0x1p-1000),
                                          std::ilogb(std::fabs(box.y.h) + 0x1p-1000)) + 1);
    const mpfr_prec_t pf = static_cast<mpfr_prec_t>(std::max<long>(128, target + 2 * mag + 40));
    MpfrVar mx(pf), my(pf);
    Work w(e, std::max(pf + 64, pN));
    set_dd(mx, box.x);
    set_dd(my, box.y);
    // Newton's accuracy schedule, backward from the goal a_0 = target + 8, a_(k+1) = a_k / 2 + 4:
    // from accuracy acc the next step aims at the first a_k with a_(k+1) <= acc (quadratic
    // convergence doubles the accuracy), F at a_k + mag + 40 bits (at most pf), the Jacobian
    // and the solve at a_k - acc + mag + 40 (the step's relative accuracy that a_k needs); acc
    // is then re-estimated from the step's size (approximations only: step 2 proves the result).
    const long goal = target + 8;
    long acc = -(std::ilogb(rmax) + 1) - 2;  // about the double-double point's accuracy
    for (int it = 0; it < 16 && acc < goal; ++it) {
        // The box's radius understates the point's accuracy (a double-double kernel's point has
        // about 100 bits): the first step plans on at least 96.
        const long plan = it == 0 ? std::max(acc, 96L) : acc;
        long next = goal;
        while (next > 16 && next / 2 + 4 > plan) next = next / 2 + 4;
        const mpfr_prec_t pw = static_cast<mpfr_prec_t>(std::min<long>(pf, next + mag + 40));
        const mpfr_prec_t ph = static_cast<mpfr_prec_t>(std::min<long>(pw, std::max<long>(64, next - plan + mag + 40)));
        long step = 0;
        if (!newton_step(w, mx, my, e, pw, ph, step)) return false;
        const long a_step = step == LONG_MIN ? LONG_MAX / 4 : -step;
        if (a_step < acc - 8) return false;  // diverging
        acc = a_step == LONG_MAX / 4
                  ? static_cast<long>(pw) - mag - 16
                  : std::min<long>({2 * a_step - 4, static_cast<long>(pw) - mag - 16, a_step + ph - mag - 24});
    }
    if (acc < target + 8) return false;
    mpfr_prec_round(mx, pf, MPFR_RNDN);  // exact (precision raised)
    mpfr_prec_round(my, pf, MPFR_RNDN);
    Box bx;
    if (!krawczyk_mpfr(w, mx, my, e, pf, target + 1, bx)) return false;
    // Step 3: the zero found lies in the double-double certified box, so it is the solution.
    mpfr_ptr xlo = w.lo, xhi = w.hi, ylo = w.j11, yhi = w.j12;
    for (mpfr_ptr z : {xlo, xhi, ylo, yhi}) mpfr_set_prec(z, pf + 64);
    add_offset(w, xlo, xhi, mx, bx.kx, bx.t);
    add_offset(w, ylo, yhi, my, bx.ky, bx.t);
    if (!inside(w, xlo, xhi, box.xs) || !inside(w, ylo, yhi, box.ys)) return false;
    return finish(w, q, e, up, mx, my, bx, bits, want_enclosure, round, enclose, res);
}

}  // namespace alhazen::paths
