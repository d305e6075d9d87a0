// alhazen paths — the fast path's generic case, lane-parallel (Highway; one
// copy per instruction set, included by simd_fast.cpp through
// hwy/foreach_target.h).  docs/paths.md, "SIMD batch path".
//
// Why the answers are bit-identical to the scalar fast path (fast.cpp): this
// file repeats, lane by lane, the scalar instantiation fast_kernel<F> with
// F = HWY_NATIVE_FMA — the same IEEE operations on the same operands in the
// same order: filter_static and decide_classification (filters.hpp),
// exact_diffs, plane_of, plane_halley, refine_xy(..., 6, 2^-20) (kernel.hpp),
// the rounding of N and selection_holds (fast.cpp).  +, -, *, / and sqrt are
// correctly rounded in both (binary64, round to nearest, FLT_EVAL_METHOD 0,
// -ffp-contract=off on every file, so neither the scalar nor this code is
// contracted); an FMA appears exactly where the scalar F = true code calls
// std::fma (two_prod, q_eval), as hn::MulAdd, which is one fused instruction
// on the targets with HWY_NATIVE_FMA (AVX2, AVX-512) and is never used on the
// others (SSSE3, SSE4, scalar), whose F = false code uses Veltkamp's split as
// the scalar generic instantiation does.  A conditional expression becomes a
// select of both computed branches, a loop runs until no lane is active, and a
// lane leaves the loop exactly where the scalar loop breaks.
//
// A lane gets code 0 ("not decided here"; the caller runs the scalar path
// on it) whenever the scalar path would leave this common case: the static
// filter stage undecided (the semi-static stage, expansions, GMP, the
// degenerate closed forms, S on the sphere), plane_of failing, Halley not
// converging on the visible arc (the scalar path then bisects), refine_xy not
// converged, a non-finite N or the selection test failing (exact fallback).
// Other codes: 1 + Status (1 reflects, 2 shadowed, 3 invalid), with the flags
// filter_static sets and N (0 unless reflects), equal to the scalar answer.
#if defined(ALHAZEN_SIMD_KERNEL_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef ALHAZEN_SIMD_KERNEL_INL_H_
#undef ALHAZEN_SIMD_KERNEL_INL_H_
#else
#define ALHAZEN_SIMD_KERNEL_INL_H_
#endif

#include <cstddef>
#include <cstdint>

#include "hwy/highway.h"
#include "paths/filters.hpp"
#include "paths/simd_pack-inl.h"

HWY_BEFORE_NAMESPACE();
namespace alhazen::paths::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

/// Whether this target's kernel matches the scalar instantiation with FMA.
inline constexpr bool kSimdFma = HWY_NATIVE_FMA != 0;

/// Vectors per pack (simd_pack-inl.h): independent dependency chains in flight.
inline constexpr int kUnroll = 2;

template <class D, int U>
struct SimdOps {
    using V = Pack<D, U>;
    D d;

    HWY_INLINE V k(double x) const {
        V r;
        for (int j = 0; j < U; ++j) r.v[j] = hn::Set(d, x);
        return r;
    }
    // Finite <=> x - x == 0 (std::isfinite for every binary64 x).
    HWY_INLINE auto finite(V x) const { return (x - x) == k(0.0); }
    HWY_INLINE V two_sum(V a, V b, V& e) const {
        const V s = a + b, bb = s - a;
        e = (a - (s - bb)) + (b - bb);
        return s;
    }
    HWY_INLINE V fast_two_sum(V a, V b, V& e) const {
        const V s = a + b;
        e = b - (s - a);
        return s;
    }
    HWY_INLINE V two_prod(V a, V b, V& e) const {
        const V p = a * b;
        if constexpr (kSimdFma) {
            e = MulAdd(a, b, Neg(p));
        } else {
            const V split = k(134217729.0);
            const V ca = split * a, cb = split * b;
            const V ah = ca - (ca - a), al = a - ah;
            const V bh = cb - (cb - b), bl = b - bh;
            e = ((((ah * bh) - p) + ah * bl) + al * bh) + al * bl;
        }
        return p;
    }
    HWY_INLINE V fma_or(V a, V b, V c) const {  // q_eval's std::fma or a*b + c
        if constexpr (kSimdFma) return MulAdd(a, b, c);
        else return a * b + c;
    }
    // Acc<F>::add_prod / add (kernel.hpp).
    HWY_INLINE void acc_prod(V& h, V& l, V a, V b) const {
        V e, t;
        const V p = two_prod(a, b, e);
        h = two_sum(h, p, t);
        l = l + (t + e);
    }
    HWY_INLINE void acc_add(V& h, V& l, V x) const {
        V t;
        h = two_sum(h, x, t);
        l = l + t;
    }
};

/// kernel.hpp's step_error_bounded, lane by lane (the same operations in the
/// same order; the scalar early returns become one conjunction: a lane whose
/// earlier test fails is false whatever the later values are).
template <class D, int U>
HWY_INLINE PackMask<D, U> step_error_bounded(const SimdOps<D, U>& o, Pack<D, U> x0, Pack<D, U> y0,
                                             const Pack<D, U>* nh, const Pack<D, U>* nn, Pack<D, U> F1,
                                             Pack<D, U> F2, Pack<D, U> dx, Pack<D, U> dy, Pack<D, U> j11,
                                             Pack<D, U> j12, Pack<D, U> j21, Pack<D, U> j22, Pack<D, U> det,
                                             Pack<D, U> r2, const Pack<D, U>* sh, const Pack<D, U>* lh,
                                             const Pack<D, U>* ec) {
    using V = Pack<D, U>;
    const V zero = o.k(0.0), one = o.k(1.0), two = o.k(2.0), three = o.k(3.0), four = o.k(4.0), u = o.k(0x1p-53);
    const V twelve_u = o.k(12.0) * u, two_u = two * u;
    const V ax = Abs(x0), ay = Abs(y0), adx = Abs(dx), ady = Abs(dy);
    V smax = zero, lmax = zero, s1 = zero, l1 = zero, nmax = zero;
    for (int i = 0; i < 3; ++i) {
        const V as = Abs(sh[i]), al = Abs(lh[i]), an = Abs(nh[i]);
        smax = Max(smax, as);  // finite: the same as the scalar ?:
        lmax = Max(lmax, al);
        nmax = Max(nmax, an);
        s1 = s1 + as;
        l1 = l1 + al;
    }
    const V A = ax * smax + ay * lmax, W = nmax + A, Dn = adx * smax + ady * lmax;
    const V ps = W * s1, pl = W * l1, msl = smax * l1, ml = lmax * l1 + r2, ww = three * (W * W) + r2;
    const V q1 = three * (Dn * Dn), dns = Dn * s1, dnl = Dn * l1;
    const V dj = Abs(j11 * j22) + Abs(j12 * j21);
    auto ok = two_u * dj <= o.k(0x1p-10) * Abs(det);
    const V yk = o.k(1.0 + 0x1p-8);
    const V iad = yk / Abs(det), eps = u + (two_u * dj) * iad;
    const V y11 = Abs(j22) * iad, y12 = Abs(j12) * iad;
    const V y21 = Abs(j21) * iad, y22 = Abs(j11) * iad;
    const V ja11 = ps, ja12 = pl, ja21 = (two * ay) * msl + r2, ja22 = ((two * ax) * msl + (four * ay) * ml) + r2;
    const V e11 = twelve_u * ja11 + two * dns, e12 = twelve_u * ja12 + two * dnl;
    const V e21 = twelve_u * ja21 + (two * msl) * ady, e22 = twelve_u * ja22 + ((two * msl) * adx + (four * ml) * ady);
    const V m11 = y11 * e11 + y12 * e21, m12 = y11 * e12 + y12 * e22;
    const V m21 = y21 * e11 + y22 * e21, m22 = y21 * e12 + y22 * e22;
    const V quarter = o.k(0.25);
    ok = And(ok, And(And(m11 <= quarter, m22 <= quarter), m12 * m21 <= o.k(0.0625)));
    const V idet = one / ((one - m11) * (one - m22) - m12 * m21);
    const V i11 = ((one - m22) * idet) * yk, i12 = (m12 * idet) * yk, i21 = (m21 * idet) * yk,
            i22 = ((one - m11) * idet) * yk;
    const V ddx = two * (eps * adx + (two_u * (Abs(j12 * F2) + Abs(j22 * F1))) * iad);
    const V ddy = two * (eps * ady + (two_u * (Abs(j21 * F1) + Abs(j11 * F2))) * iad);
    const V fb1 = ((q1 + (two_u * Abs(F1) + o.k(0x1p-98) * ww)) + twelve_u * (ja11 * adx + ja12 * ady)) +
                  (Abs(j11) * ddx + Abs(j12) * ddy);
    const V fb2 = ((((two * ady) * dnl) + (two_u * Abs(F2) + o.k(0x1p-98) * (((two * ay) * pl) + r2 * ((ax + ay) + two)))) +
                   twelve_u * (ja21 * adx + ja22 * ady)) +
                  (Abs(j21) * ddx + Abs(j22) * ddy);
    const V gx = y11 * fb1 + y12 * fb2, gy = y21 * fb1 + y22 * fb2;
    const V b0x = i11 * gx + i12 * gy, b0y = i21 * gx + i22 * gy;
    const V bx = two * b0x, by = two * b0y;
    const V T = bx * smax + by * lmax;
    const V qb1 = three * (T * T), qb2 = (two * by) * (T * l1);
    const V hx = y11 * qb1 + y12 * qb2, hy = y21 * qb1 + y22 * qb2;
    ok = And(ok, And(i11 * hx + i12 * hy <= b0x, i21 * hx + i22 * hy <= b0y));
    const V sl = smax + lmax, abs_tol = o.k(0x1p-100) * Select(A < sl, A, sl);
    const V four_u = four * u;
    const V cx = bx + four_u * adx, cy = by + four_u * ady;
    for (int i = 0; i < 3; ++i) {
        const V err = (cx * Abs(sh[i]) + cy * Abs(lh[i])) + o.k(0x1p-102) * (Abs(nh[i]) + A);
        ok = And(ok, err <= o.k(0x1p-62) * Abs(ec[i] + nn[i]) + abs_tol);
    }
    return ok;
}

/// Runs the generic case of the fast kernel on the U * Lanes(d) lanes of one
/// pack: in[j] points at the lanes' sx, sy, sz, lx, ly, lz, cx, cy, cz, r
/// (j = 0..9); writes code, flags and N (see the header) at out[0..4].
template <class D, int U>
HWY_INLINE void fast_lanes(D d, const double* const in[10], double* const out[5]) {
    using V = Pack<D, U>;
    const SimdOps<D, U> o{d};
    const std::size_t N = hn::Lanes(d);
    const V zero = o.k(0.0), one = o.k(1.0);
    V q[10];
    for (int j = 0; j < 10; ++j)
        for (int u = 0; u < U; ++u) q[j].v[u] = hn::LoadU(d, in[j] + u * N);
    const V* S = q;
    const V* L = q + 3;
    const V* C = q + 6;
    const V R = q[9];

    // --- make_leaves_inline (filters.hpp).
    V s[3], l[3], dl[3];
    V m = Abs(R), all = R;
    for (int i = 0; i < 3; ++i) {
        s[i] = S[i] - C[i];
        l[i] = L[i] - C[i];
        dl[i] = S[i] - L[i];
        m = Max(m, Max(Abs(s[i]), Max(Abs(l[i]), Abs(dl[i]))));  // all finite below
        all = all + ((s[i] + l[i]) + dl[i]);
    }
    // k = exponent(m) + 1 <= 1022 <=> m < 2^1022; f = 2^-k, finv = 2^k from the biased exponent E of m.
    auto ok = And(o.finite(all), And(m >= o.k(0x1p-1022), m < o.k(0x1p1022)));
    const hn::RebindToUnsigned<D> du;
    V f, finv;
    for (int u = 0; u < U; ++u) {
        const auto ebits = hn::And(hn::BitCast(du, m.v[u]), hn::Set(du, 0x7ff0000000000000ull));
        f.v[u] = hn::BitCast(d, hn::Sub(hn::Set(du, 2045ull << 52), ebits));
        finv.v[u] = hn::BitCast(d, hn::Add(ebits, hn::Set(du, 1ull << 52)));
    }
    for (int i = 0; i < 3; ++i) {
        const V a = s[i] * f, b = l[i] * f, c = dl[i] * f;
        ok = And(ok, And(a * finv == s[i], And(b * finv == l[i], c * finv == dl[i])));
        s[i] = a;
        l[i] = b;
        dl[i] = c;
    }
    const V r = R * f;
    ok = And(ok, r * finv == R);

    // --- filter_static's predicates, then decide_classification.
    const V rr = r * r;
    const V a_r2 = ((s[0] * s[0] + s[1] * s[1]) + s[2] * s[2]) - rr;
    const V k_r2 = ((l[0] * l[0] + l[1] * l[1]) + l[2] * l[2]) - rr;
    const V bb = (s[0] * l[0] + s[1] * l[1]) + s[2] * l[2];
    V cr[3];
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, kk = (i + 2) % 3;
        cr[i] = dl[j] * s[kk] - dl[kk] * s[j];
    }
    const V ddd = (dl[0] * dl[0] + dl[1] * dl[1]) + dl[2] * dl[2];
    const V g = ((cr[0] * cr[0] + cr[1] * cr[1]) + cr[2] * cr[2]) - rr * ddd;
    const V a_b = (s[0] * dl[0] + s[1] * dl[1]) + s[2] * dl[2];
    const V b_k = (l[0] * dl[0] + l[1] * dl[1]) + l[2] * dl[2];
    const V kl = (l[0] * l[0] + l[1] * l[1]) + l[2] * l[2];
    const V pole = bb * ((bb + bb) - rr) - kl * rr;
    constexpr AllConstants K = filter_constants;
    auto pos = [&](V v, FilterConstants c) { return v > o.k(c.stat); };
    auto neg = [&](V v, FilterConstants c) { return Neg(v) > o.k(c.stat); };
    const auto ar_p = pos(a_r2, K.a_r2), ar_n = neg(a_r2, K.a_r2);
    const auto kr_p = pos(k_r2, K.k_r2), kr_n = neg(k_r2, K.k_r2);
    const V cst = o.k(K.cross.stat);
    const auto cross_nz = Or(Abs(cr[0]) > cst, Or(Abs(cr[1]) > cst, Abs(cr[2]) > cst));
    const auto s_is_l = And(S[0] == L[0], And(S[1] == L[1], S[2] == L[2]));
    const auto base = And(AndNot(s_is_l, R > zero),
                              And(Or(ar_p, ar_n), And(Or(kr_p, kr_n), cross_nz)));
    const auto invalid = Or(kr_n, ar_n);
    const auto g_p = pos(g, K.g), g_n = neg(g, K.g);
    const auto shadow = And(g_n, And(pos(a_b, K.a_b), neg(b_k, K.b_k)));
    const auto pole_excl = Or(pos(bb, K.b), Or(pos(pole, K.pole), neg(pole, K.pole)));
    const auto refl = And(Or(g_p, And(g_n, Or(neg(a_b, K.a_b), pos(b_k, K.b_k)))), pole_excl);
    const auto decided = And(ok, And(base, Or(invalid, Or(shadow, refl))));
    const V status = Select(invalid, o.k(2.0), Select(shadow, one, zero));
    V code = SelectZero(decided, status + one);
    const V flags = SelectZero(kr_n, one) + SelectZero(ar_n, o.k(2.0));
    auto go = And(decided, status == zero);  // reflects, flags 0: the generic case
    V n[3] = {zero, zero, zero};
    auto finish = [&](auto good) {
        code = Select(AndNot(good, And(decided, status == zero)), zero, code);  // reflects: good only
        for (int i = 0; i < 3; ++i) n[i] = SelectZero(good, n[i]);
        const V fl = SelectZero(decided, flags);
        for (int u = 0; u < U; ++u) {
            hn::StoreU(code.v[u], d, out[0] + u * N);
            hn::StoreU(fl.v[u], d, out[1] + u * N);
            for (int i = 0; i < 3; ++i) hn::StoreU(n[i].v[u], d, out[2 + i] + u * N);
        }
    };
    if (None(go)) return finish(go);

    // --- plane_of (kernel.hpp).
    const V ir2 = one / rr;
    const V am1 = a_r2 * ir2, cm1 = k_r2 * ir2, pb = bb * ir2;
    const V kk2 = (((cr[0] * cr[0] + cr[1] * cr[1]) + cr[2] * cr[2]) * ir2) * ir2;
    const V sigma = Sqrt(one + am1), sp1 = sigma + one, sm1 = am1 / sp1, isig = one / sigma;
    const V l1 = pb * isig, l2 = Sqrt(kk2) * isig, cc = one + cm1, lnorm = Sqrt(cc);
    const V two = o.k(2.0);
    const V q0 = l2 * sm1, q1 = o.k(-2.0) * ((two * pb - l1) - sigma), q2 = (o.k(-6.0) * sigma) * l2;
    const V q3 = two * ((two * pb + l1) + sigma), q4 = l2 * sp1;
    go = And(go, And(l2 > zero, o.finite((q1 + q3) + q4)));
    if (None(go)) return finish(go);
    const V tl = Select(l1 >= zero, l2 / (lnorm + l1), (lnorm - l1) / l2);

    // --- plane_halley.
    const V ws = sm1 * isig, wl = cm1 / ((lnorm + one) * lnorm), rho = ws / (ws + wl);
    V t = (rho * tl) / (one + (one - rho) * (Sqrt(one + tl * tl) - one));
    t = Select(t < o.k(0.999), t, o.k(0.999));
    const V c12 = o.k(12.0) * q4, c6 = o.k(6.0) * q3, c2 = two * q2, c4 = o.k(4.0) * q4, c3 = o.k(3.0) * q3;
    auto active = go;
    auto conv = And(go, zero > one);  // all false
    for (int it = 0; it < 8 && !None(active); ++it) {
        const V d2q = o.fma_or(o.fma_or(c12, t, c6), t, c2);
        const V dq = o.fma_or(o.fma_or(o.fma_or(c4, t, c3), t, c2), t, q1);
        const V qv = o.fma_or(o.fma_or(o.fma_or(o.fma_or(q4, t, q3), t, q2), t, q1), t, q0);
        active = And(active, dq < zero);
        const V step = ((two * qv) * dq) / ((two * dq) * dq - qv * d2q);
        t = Select(active, t - step, t);
        active = And(active, And(t >= zero, t < one));
        const auto done = And(active, Abs(step) <= o.k(0x1p-17) * t + o.k(0x1p-200));
        conv = Or(conv, done);
        active = AndNot(done, active);
    }
    const V t2 = t * t;
    const auto vis_s = t2 * sp1 <= sm1 * o.k(1 + 0x1p-30);
    const V nl = (l1 * (one - t2) + (two * l2) * t) - (one + t2);
    const V nl_scale = (Abs(l1) * (one + t2) + (two * l2) * t) + (one + t2);
    const auto vis_l = nl >= o.k(-0x1p-40) * nl_scale;
    go = And(conv, And(vis_s, And(vis_l, And(t >= zero, t <= tl * o.k(1 + 0x1p-40)))));
    // plane_to_xy.
    const V dt = one + t2, n1 = (one - t2) / dt;
    V y0 = (two * t) / (dt * l2);
    V x0 = (n1 - y0 * l1) / sigma;
    go = And(go, And(x0 > zero, y0 >= zero));
    if (None(go)) return finish(go);

    // --- exact_diffs (down = f) and refine_xy(e, fv, x0, y0, 6, 2^-20).
    V sh[3], sl[3], lh[3], ll[3], ec[3];
    for (int i = 0; i < 3; ++i) {
        V e1, e2;
        const V a = o.two_sum(S[i], Neg(C[i]), e1), b = o.two_sum(L[i], Neg(C[i]), e2);
        sh[i] = a * f;
        sl[i] = e1 * f;
        lh[i] = b * f;
        ll[i] = e2 * f;
        ec[i] = C[i] * f;
    }
    V r2l;
    const V r2 = o.two_prod(r, r, r2l);
    const V kq = k_r2 + r2;
    V xh = zero, yh = zero, nh2[3] = {zero, zero, zero}, nl2[3] = {zero, zero, zero};
    auto converged = And(go, zero > one);
    active = go;
    for (int step = 0; step < 6 && !None(active); ++step) {
        V nh[3], nlo[3];
        V nnh = zero, nnl = zero, nlh = zero, nll = zero, ns = zero;
        for (int i = 0; i < 3; ++i) {
            V e1, e2, e3;
            const V p1 = o.two_prod(x0, sh[i], e1), p2 = o.two_prod(y0, lh[i], e2);
            nh[i] = o.two_sum(p1, p2, e3);
            nlo[i] = ((e1 + e2) + e3) + (x0 * sl[i] + y0 * ll[i]);
            o.acc_prod(nnh, nnl, nh[i], nh[i]);
            nnl = nnl + (two * nh[i]) * nlo[i];
            o.acc_prod(nlh, nll, nh[i], lh[i]);
            nll = nll + (nh[i] * ll[i] + nlo[i] * lh[i]);
            ns = ns + nh[i] * sh[i];
        }
        o.acc_prod(nnh, nnl, Neg(r), r);
        V f2h = zero, f2l = zero;
        o.acc_prod(f2h, f2l, two * y0, nlh);
        f2l = f2l + (two * y0) * nll;
        o.acc_prod(f2h, f2l, r2, x0);
        o.acc_prod(f2h, f2l, r2, Neg(y0));
        o.acc_add(f2h, f2l, Neg(r2));
        f2l = f2l + r2l * ((x0 - y0) - one);
        const V j11 = two * ns, j12 = two * (nlh + nll);
        const V j21 = (two * bb) * y0 + r2, j22 = ((two * bb) * x0 + (o.k(4.0) * kq) * y0) - r2;
        const V det = j11 * j22 - j12 * j21;
        const V F1 = nnh + nnl, F2 = f2h + f2l;
        const V dx = (j12 * F2 - j22 * F1) / det;
        const V dy = (j21 * F1 - j11 * F2) / det;
        V exl, eyl, en[3], enl[3];  // (x, y).l are not used by the fast path
        const V exh = o.two_sum(x0, dx, exl), eyh = o.two_sum(y0, dy, eyl);
        for (int i = 0; i < 3; ++i) {
            const V lo = nlo[i] + (dx * sh[i] + dy * lh[i]);
            en[i] = o.two_sum(nh[i], lo, enl[i]);
        }
        const V size = Abs(x0) + Abs(y0), corr = Abs(dx) + Abs(dy);
        const V last = corr / size;
        V dn2 = zero, dnl = zero;
        for (int i = 0; i < 3; ++i) {
            const V dn = dx * sh[i] + dy * lh[i];
            dn2 = dn2 + dn * dn;
            dnl = dnl + dn * lh[i];
        }
        const V qq1 = dn2, qq2 = (two * dy) * dnl;
        const V y11 = j22 / det, y12 = Neg(j12) / det, y21 = Neg(j21) / det, y22 = j11 / det;
        const V ex = Abs(y11 * qq1 + y12 * qq2), ey = Abs(y21 * qq1 + y22 * qq2);
        const V feps = o.k(0x1p-100) * ((Abs(nnh) + r2 * (o.k(4.0) + size)) + two * Abs(y0 * nlh));
        const V fx = (Abs(y11) + Abs(y12)) * feps, fy = (Abs(y21) + Abs(y22)) * feps;
        V smax = zero, lmax = zero;
        for (int i = 0; i < 3; ++i) {
            smax = Max(smax, Abs(sh[i]));  // finite: the same as the scalar ?:
            lmax = Max(lmax, Abs(lh[i]));
        }
        const V nscale = Abs(x0) * smax + Abs(y0) * lmax;
        auto okc = last <= o.k(0x1p-20);
        for (int i = 0; i < 3; ++i) {
            const V err = (ex + fx) * Abs(sh[i]) + (ey + fy) * Abs(lh[i]);
            okc = And(okc, err <= o.k(0x1p-62) * Abs(ec[i] + en[i]) + o.k(0x1p-100) * nscale);
        }
        okc = And(okc, step_error_bounded(o, x0, y0, nh, en, F1, F2, dx, dy, j11, j12, j21, j22, det, r2, sh, lh, ec));
        // The lanes still iterating take this step's values (the scalar out.* of this step).
        xh = Select(active, exh, xh);
        yh = Select(active, eyh, yh);
        for (int i = 0; i < 3; ++i) {
            nh2[i] = Select(active, en[i], nh2[i]);
            nl2[i] = Select(active, enl[i], nl2[i]);
        }
        converged = Or(converged, And(active, okc));
        active = AndNot(Or(okc, Not(last > o.k(0x1p-100))), active);
        x0 = Select(active, exh, x0);
        y0 = Select(active, eyh, y0);
    }

    // --- N = dd_round(dd_add_d(dd_scale(n, up), c)); finite3, converged, selection_holds (fast.cpp).
    auto good = converged;
    for (int i = 0; i < 3; ++i) {
        V e, v2;
        const V h = nh2[i] * finv, lo = nl2[i] * finv;
        const V sm = o.two_sum(h, C[i], e);
        const V v = lo + e;
        const V rh = o.fast_two_sum(sm, v, v2);
        n[i] = rh + v2;
        good = And(good, o.finite(n[i]));
    }
    const V A = a_r2 + rr, Kq = k_r2 + rr;
    const V nss = (xh * A + yh * bb) - rr, nll2 = (xh * bb + yh * Kq) - rr;
    const V scale = (Abs(xh) * A + Abs(yh) * (Abs(bb) + Kq)) + rr;
    const V slack = o.k(-0x1p-30) * scale;
    good = And(good, And(And(xh > zero, yh >= zero), And(nss >= slack, nll2 >= slack)));
    finish(good);
}

/// fast_lanes over queries [0, n) of the arrays in[0..9] (out[0..4] likewise);
/// a last partial pack is run on copies padded with its last query.
HWY_NOINLINE void FastBlock(const double* const* in, std::size_t n, double* const* out) {
    const hn::ScalableTag<double> d;
    const std::size_t N = hn::Lanes(d) * kUnroll;
    const double* pin[10];
    double* pout[5];
    std::size_t i = 0;
    for (; i + N <= n; i += N) {
        for (int j = 0; j < 10; ++j) pin[j] = in[j] + i;
        for (int j = 0; j < 5; ++j) pout[j] = out[j] + i;
        fast_lanes<decltype(d), kUnroll>(d, pin, pout);
    }
    if (i == n) return;
    constexpr std::size_t kMax = HWY_MAX_BYTES / sizeof(double) * kUnroll;
    double bin[10][kMax], bout[5][kMax];
    for (int j = 0; j < 10; ++j) {
        for (std::size_t k = 0; k < N; ++k) bin[j][k] = in[j][i + k < n ? i + k : n - 1];
        pin[j] = bin[j];
    }
    for (int j = 0; j < 5; ++j) pout[j] = bout[j];
    fast_lanes<decltype(d), kUnroll>(d, pin, pout);
    for (int j = 0; j < 5; ++j)
        for (std::size_t k = 0; i + k < n; ++k) out[j][i + k] = bout[j][k];
}

/// The target this copy was compiled for (HWY_TARGET) and whether its
/// arithmetic matches the scalar instantiation with FMA.
HWY_NOINLINE std::int64_t KernelTarget() { return HWY_TARGET; }
HWY_NOINLINE bool KernelFma() { return kSimdFma; }

}  // namespace alhazen::paths::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // include guard (per target)
