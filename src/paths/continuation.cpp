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

#include "core/interval.hpp"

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

// One Newton step on F from (x, y) at precision p (approximations only; Krawczyk's test
// checks the result).  step: the exponent of max(|dx|, |dy|) (LONG_MIN when both are 0).
bool newton_step(mpfr_ptr x, mpfr_ptr y, const ExactDiffs& e, mpfr_prec_t p, long& step) {
    mpfr_prec_round(x, p, MPFR_RNDN);
    mpfr_prec_round(y, p, MPFR_RNDN);
    MpfrVar s(p), l(p), n(p), nn(p), nl(p), ns(p), B(p), K(p), r2(p), f1(p), f2(p), t(p);
    MpfrVar j11(p), j12(p), j21(p), j22(p), det(p), dx(p), dy(p);
    for (mpfr_ptr z : {static_cast<mpfr_ptr>(nn), static_cast<mpfr_ptr>(nl), static_cast<mpfr_ptr>(ns),
                       static_cast<mpfr_ptr>(B), static_cast<mpfr_ptr>(K)})
        mpfr_set_zero(z, 1);
    for (int j = 0; j < 3; ++j) {
        set_dd(s, e.s[j]);
        set_dd(l, e.l[j]);
        mpfr_mul(n, x, s, MPFR_RNDN);
        mpfr_fma(n, y, l, n, MPFR_RNDN);
        mpfr_fma(nn, n, n, nn, MPFR_RNDN);
        mpfr_fma(nl, n, l, nl, MPFR_RNDN);
        mpfr_fma(ns, n, s, ns, MPFR_RNDN);
        mpfr_fma(B, s, l, B, MPFR_RNDN);
        mpfr_fma(K, l, l, K, MPFR_RNDN);
    }
    mpfr_set_d(r2, e.r, MPFR_RNDN);
    mpfr_sqr(r2, r2, MPFR_RNDN);
    mpfr_sub(f1, nn, r2, MPFR_RNDN);
    mpfr_sub(t, x, y, MPFR_RNDN);
    mpfr_sub_ui(t, t, 1, MPFR_RNDN);
    mpfr_mul(t, t, r2, MPFR_RNDN);
    mpfr_mul_2ui(f2, y, 1, MPFR_RNDN);
    mpfr_fma(f2, f2, nl, t, MPFR_RNDN);
    // J = [[2 N.s, 2 N.l], [2 B y + R^2, 2 N.l + 2 K y - R^2]]
    mpfr_mul_2ui(j11, ns, 1, MPFR_RNDN);
    mpfr_mul_2ui(j12, nl, 1, MPFR_RNDN);
    mpfr_mul(j21, B, y, MPFR_RNDN);
    mpfr_mul_2ui(j21, j21, 1, MPFR_RNDN);
    mpfr_add(j21, j21, r2, MPFR_RNDN);
    mpfr_fma(j22, K, y, nl, MPFR_RNDN);
    mpfr_mul_2ui(j22, j22, 1, MPFR_RNDN);
    mpfr_sub(j22, j22, r2, MPFR_RNDN);
    mpfr_mul(det, j11, j22, MPFR_RNDN);
    mpfr_mul(t, j12, j21, MPFR_RNDN);
    mpfr_sub(det, det, t, MPFR_RNDN);
    if (mpfr_zero_p(det) || !mpfr_number_p(det)) return false;
    mpfr_mul(dx, j22, f1, MPFR_RNDN);
    mpfr_mul(t, j12, f2, MPFR_RNDN);
    mpfr_sub(dx, dx, t, MPFR_RNDN);
    mpfr_div(dx, dx, det, MPFR_RNDN);
    mpfr_mul(dy, j11, f2, MPFR_RNDN);
    mpfr_mul(t, j21, f1, MPFR_RNDN);
    mpfr_sub(dy, dy, t, MPFR_RNDN);
    mpfr_div(dy, dy, det, MPFR_RNDN);
    mpfr_sub(x, x, dx, MPFR_RNDN);
    mpfr_sub(y, y, dy, MPFR_RNDN);
    if (!mpfr_number_p(x) || !mpfr_number_p(y)) return false;
    step = LONG_MIN;
    if (!mpfr_zero_p(dx)) step = static_cast<long>(mpfr_get_exp(dx));
    if (!mpfr_zero_p(dy)) step = std::max(step, static_cast<long>(mpfr_get_exp(dy)));
    return true;
}

// F(x, y) at precision p >= 106 (R^2 exact) in round to nearest, scaled by 2^t, as double
// intervals containing 2^t F (the a priori bound of continuation.hpp, step 2).
bool residual_scaled(mpfr_srcptr x, mpfr_srcptr y, const ExactDiffs& e, mpfr_prec_t p, long t, Iv& F1, Iv& F2) {
    MpfrVar s(p), l(p), n(p), nn(p), nl(p), r2(p), f1(p), f2(p), u(p), ebound(64);
    mpfr_set_zero(nn, 1);
    mpfr_set_zero(nl, 1);
    const double ax = mag_up(x), ay = mag_up(y);
    double perm_nn = 0.0, perm_nl = 0.0;
    for (int j = 0; j < 3; ++j) {
        set_dd(s, e.s[j]);
        set_dd(l, e.l[j]);
        mpfr_mul(n, x, s, MPFR_RNDN);
        mpfr_fma(n, y, l, n, MPFR_RNDN);
        mpfr_fma(nn, n, n, nn, MPFR_RNDN);
        mpfr_fma(nl, n, l, nl, MPFR_RNDN);
        const double pj = ax * mag_dd(e.s[j]) + ay * mag_dd(e.l[j]);
        perm_nn += pj * pj;
        perm_nl += pj * mag_dd(e.l[j]);
    }
    mpfr_set_d(r2, e.r, MPFR_RNDN);
    mpfr_sqr(r2, r2, MPFR_RNDN);  // exact: p >= 106
    mpfr_sub(f1, nn, r2, MPFR_RNDN);
    mpfr_sub(u, x, y, MPFR_RNDN);
    mpfr_sub_ui(u, u, 1, MPFR_RNDN);
    mpfr_mul(u, u, r2, MPFR_RNDN);
    mpfr_mul_2ui(f2, y, 1, MPFR_RNDN);
    mpfr_fma(f2, f2, nl, u, MPFR_RNDN);
    const double R2 = e.r * e.r * (1.0 + 0x1p-50);
    // At most 12 (F1) and 10 (F2) roundings per term: gamma_12 <= 16 u; 1 + 2^-40 covers the
    // roundings of these double sums (fewer than 30).
    const double perm1 = (perm_nn + R2) * (1.0 + 0x1p-40);
    const double perm2 = (2.0 * ay * perm_nl + R2 * (ax + ay + 1.0)) * (1.0 + 0x1p-40);
    if (!std::isfinite(perm1) || !std::isfinite(perm2)) return false;
    auto to_iv = [&](mpfr_ptr f, double perm, Iv& out) {
        mpfr_mul_2si(f, f, t, MPFR_RNDN);  // exact (no overflow: |f| is tiny)
        mpfr_set_d(ebound, 16.0 * perm, MPFR_RNDU);
        mpfr_mul_2si(ebound, ebound, t - static_cast<long>(p), MPFR_RNDU);
        const double m = mpfr_get_d(f, MPFR_RNDN);
        const double eb = mpfr_get_d(ebound, MPFR_RNDU);
        // |2^t f - m| <= u |m| (one rounding to double), |2^t (f - F)| <= eb.
        out = Iv{m, rad_up(eb + 0x1p-52 * std::fabs(m))};
        return std::isfinite(m) && std::isfinite(out.r);
    };
    return to_iv(f1, perm1, F1) && to_iv(f2, perm2, F2);
}

// The double-double box's solution in MPFR: x in mx + 2^-t kx (kx a double interval).
struct Box {
    long t = 0;  // the scale of kx, ky
    Iv kx, ky;
};

// Krawczyk's test (continuation.hpp, step 2) at (mx, my) with rho = 2^-t: true and the
// offsets of the zero (scaled by 2^t) when K(X) - m lies strictly inside [-rho, rho]^2.
bool krawczyk_mpfr(mpfr_srcptr mx, mpfr_srcptr my, const ExactDiffs& e, mpfr_prec_t pf, long t, Box& out) {
    Iv F1, F2;
    if (!residual_scaled(mx, my, e, pf, t, F1, F2)) return false;
    Iv A = iv_exact(0.0), B = iv_exact(0.0), K = iv_exact(0.0);
    for (int i = 0; i < 3; ++i) {
        const Iv si{e.s[i].h, std::fabs(e.s[i].l)}, li{e.l[i].h, std::fabs(e.l[i].l)};
        A = iv_add(A, iv_mul(si, si));
        B = iv_add(B, iv_mul(si, li));
        K = iv_add(K, iv_mul(li, li));
    }
    const double r2h = e.r * e.r, r2l = std::fma(e.r, e.r, -r2h);  // R^2 = r2h + r2l exactly (r >= 2^-400)
    const Iv R2i{r2h, std::fabs(r2l)};
    // X = m + [-rho, rho]^2 inside these double intervals (|m - RN(m)| <= 2^-53 |RN(m)|;
    // rho <= max(2^-1000, 2^-t) when 2^-t underflows).
    const double xd = mpfr_get_d(mx, MPFR_RNDN), yd = mpfr_get_d(my, MPFR_RNDN);
    const double rho_d = t <= 1000 ? std::ldexp(1.0, static_cast<int>(-t)) : 0x1p-1000;
    const Iv xi{xd, rad_up(0x1p-52 * std::fabs(xd) + rho_d)}, yi{yd, rad_up(0x1p-52 * std::fabs(yd) + rho_d)};
    const Iv two{2.0, 0.0};
    const Iv J11 = iv_mul(two, iv_add(iv_mul(xi, A), iv_mul(yi, B)));
    const Iv J12 = iv_mul(two, iv_add(iv_mul(xi, B), iv_mul(yi, K)));
    const Iv J21 = iv_add(iv_mul(iv_mul(two, B), yi), R2i);
    const Iv J22 = iv_sub(iv_add(iv_mul(iv_mul(two, B), xi), iv_mul(iv_mul(Iv{4.0, 0.0}, K), yi)), R2i);
    // Y: the inverse of the midpoint Jacobian (any real matrix: approximation).
    const double det = J11.m * J22.m - J12.m * J21.m;
    if (!(std::fabs(det) > 0.0) || !std::isfinite(det)) return false;
    const double Y11 = J22.m / det, Y12 = -J12.m / det, Y21 = -J21.m / det, Y22 = J11.m / det;
    const Iv M11 = iv_sub(iv_exact(1.0), iv_add(iv_mul_d(J11, Y11), iv_mul_d(J21, Y12)));
    const Iv M12 = iv_mul_d(iv_add(iv_mul_d(J12, Y11), iv_mul_d(J22, Y12)), -1.0);
    const Iv M21 = iv_mul_d(iv_add(iv_mul_d(J11, Y21), iv_mul_d(J21, Y22)), -1.0);
    const Iv M22 = iv_sub(iv_exact(1.0), iv_add(iv_mul_d(J12, Y21), iv_mul_d(J22, Y22)));
    const Iv d1 = iv_add(iv_mul_d(F1, Y11), iv_mul_d(F2, Y12));
    const Iv d2 = iv_add(iv_mul_d(F1, Y21), iv_mul_d(F2, Y22));
    // Scaled by 2^t: rho is 1, K(X) - m = -d + M [-1, 1]^2.
    out.t = t;
    out.kx = Iv{-d1.m, rad_up(d1.r + iv_mag(M11) + iv_mag(M12))};
    out.ky = Iv{-d2.m, rad_up(d2.r + iv_mag(M21) + iv_mag(M22))};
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
void add_offset(mpfr_ptr lo, mpfr_ptr hi, mpfr_srcptr c, const Iv& k, long t) {
    MpfrVar a(64), b(64);
    offset_bounds(a, b, k, t);
    mpfr_add(lo, c, a, MPFR_RNDD);
    mpfr_add(hi, c, b, MPFR_RNDU);
}

// True when [lo, hi] lies inside the real interval [v.m - v.r, v.m + v.r].
bool inside(mpfr_srcptr lo, mpfr_srcptr hi, const Iv& v) {
    MpfrVar a(128), b(128);
    mpfr_set_d(a, v.m, MPFR_RNDU);
    mpfr_sub_d(a, a, v.r, MPFR_RNDU);  // >= v.m - v.r
    mpfr_set_d(b, v.m, MPFR_RNDD);
    mpfr_add_d(b, b, v.r, MPFR_RNDD);  // <= v.m + v.r
    return mpfr_cmp(lo, a) >= 0 && mpfr_cmp(hi, b) <= 0;
}

// The endpoint z rounded outward (down when down) to 2^-(bits+3) of its binade's grid
// (at least 8 bits), as MPFR's "%Ra" text.
std::string endpoint_text(mpfr_srcptr z, int bits, bool down) {
    if (mpfr_zero_p(z)) return "0x0p+0";  // either sign of zero: the exact path's text
    mpfr_prec_t q = static_cast<mpfr_prec_t>(mpfr_get_prec(z));
    q = std::min(q, static_cast<mpfr_prec_t>(std::max(8L, mpfr_get_exp(z) + bits + 3)));
    MpfrVar r(q);
    mpfr_set(r, z, down ? MPFR_RNDD : MPFR_RNDU);
    char* s = nullptr;
    if (mpfr_asprintf(&s, "%Ra", static_cast<mpfr_ptr>(r)) < 0 || !s) return std::string();
    std::string out(s);
    mpfr_free_str(s);
    return out;
}

// Step 4: coordinate i from x in mx + 2^-t kx, y in my + 2^-t ky.
bool finish(const DoubleQuery& q, const ExactDiffs& e, double up, mpfr_srcptr mx, mpfr_srcptr my, const Box& bx,
            int bits, bool want_enclosure, const std::array<bool, 3>& round, const std::array<bool, 3>& enclose,
            Result& res) {
    const int k = std::ilogb(up);  // up = 2^k exactly
    const double ax = mag_up(mx), ay = mag_up(my);
    for (int i = 0; i < 3; ++i) {
        const bool enc = want_enclosure && enclose[i];
        if (!round[i] && !enc) continue;
        const double c = q.center[i];
        const long ec = c == 0.0 ? LONG_MIN / 4 : std::ilogb(c) + 1;
        const long E = std::max(ec, static_cast<long>(k) + 2);  // |N_i| <= |C_i| + up |N| < 2^E
        const mpfr_prec_t pN = static_cast<mpfr_prec_t>(std::max<long>(64, E + bits + 12));
        MpfrVar si(pN), li(pN), mid(pN), lo(pN), hi(pN), err(64);
        set_dd(si, e.s[i]);
        set_dd(li, e.l[i]);
        mpfr_mul(mid, mx, si, MPFR_RNDN);
        mpfr_fma(mid, my, li, mid, MPFR_RNDN);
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
        MpfrVar a(64), b(64);
        offset_bounds(a, b, off, bx.t - k);
        mpfr_sub(lo, mid, err, MPFR_RNDD);
        mpfr_add(lo, lo, a, MPFR_RNDD);
        mpfr_add(hi, mid, err, MPFR_RNDU);
        mpfr_add(hi, hi, b, MPFR_RNDU);
        if (!mpfr_number_p(lo) || !mpfr_number_p(hi) || mpfr_cmp(lo, hi) > 0) return false;
        if (round[i]) {
            // RN is monotone: equal roundings of both ends (both nonzero, one sign) decide it.
            const int slo = mpfr_sgn(static_cast<mpfr_ptr>(lo)), shi = mpfr_sgn(static_cast<mpfr_ptr>(hi));
            if (slo == 0 || shi == 0 || (slo > 0) != (shi > 0)) return false;
            const double dlo = mpfr_get_d(lo, MPFR_RNDN), dhi = mpfr_get_d(hi, MPFR_RNDN);
            if (!std::isfinite(dlo) || std::memcmp(&dlo, &dhi, sizeof dlo) != 0) return false;
            res.n[i] = dlo;
        }
        if (enc) {
            MpfrVar w(64);
            mpfr_sub(w, hi, lo, MPFR_RNDU);
            if (mpfr_cmp_si_2exp(w, 1, -(bits + 1)) > 0) return false;
            std::string tl = endpoint_text(lo, bits, true), th = endpoint_text(hi, bits, false);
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
    std::string tl = endpoint_text(v.lo, bits, true), th = endpoint_text(v.hi, bits, false);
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
        return finish(q, e, up, mx, my, bx, bits, want_enclosure, round, enclose, res);
    }
    // Steps 1-3: Newton's method in MPFR, Krawczyk's test, inside the double-double box.
    const long mag = std::max(0, std::max(std::ilogb(std::fabs(box.x.h) + 0x1p-1000),
                                          std::ilogb(std::fabs(box.y.h) + 0x1p-1000)) + 1);
    const mpfr_prec_t pf = static_cast<mpfr_prec_t>(std::max<long>(128, target + 2 * mag + 40));
    MpfrVar mx(pf), my(pf);
    set_dd(mx, box.x);
    set_dd(my, box.y);
    long acc = -(std::ilogb(rmax) + 1) - 2;  // about the double-double point's accuracy
    for (int it = 0; it < 16 && acc < target + 8; ++it) {
        const mpfr_prec_t pw = static_cast<mpfr_prec_t>(std::min<long>(pf, 2 * acc + mag + 40));
        long step = 0;
        if (!newton_step(mx, my, e, pw, step)) return false;
        const long a_step = step == LONG_MIN ? LONG_MAX / 4 : -step;
        if (a_step < acc - 8) return false;  // diverging
        acc = std::min<long>(a_step == LONG_MAX / 4 ? LONG_MAX / 4 : 2 * a_step - 4, pw - mag - 16);
    }
    if (acc < target + 8) return false;
    mpfr_prec_round(mx, pf, MPFR_RNDN);  // exact (precision raised)
    mpfr_prec_round(my, pf, MPFR_RNDN);
    Box bx;
    if (!krawczyk_mpfr(mx, my, e, pf, target + 1, bx)) return false;
    // Step 3: the zero found lies in the double-double certified box, so it is the solution.
    MpfrVar xlo(pf + 64), xhi(pf + 64), ylo(pf + 64), yhi(pf + 64);
    add_offset(xlo, xhi, mx, bx.kx, bx.t);
    add_offset(ylo, yhi, my, bx.ky, bx.t);
    if (!inside(xlo, xhi, box.xs) || !inside(ylo, yhi, box.ys)) return false;
    return finish(q, e, up, mx, my, bx, bits, want_enclosure, round, enclose, res);
}

}  // namespace alhazen::paths
