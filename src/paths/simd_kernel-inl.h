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

HWY_BEFORE_NAMESPACE();
namespace alhazen::paths::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

/// Whether this target's kernel matches the scalar instantiation with FMA.
inline constexpr bool kSimdFma = HWY_NATIVE_FMA != 0;

template <class D>
struct SimdOps {
    using V = hn::Vec<D>;
    D d;

    HWY_INLINE V k(double x) const { return hn::Set(d, x); }
    // Finite <=> x - x == 0 (std::isfinite for every binary64 x).
    HWY_INLINE auto finite(V x) const { return (x - x) == hn::Zero(d); }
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
            e = hn::MulAdd(a, b, hn::Neg(p));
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
        if constexpr (kSimdFma) return hn::MulAdd(a, b, c);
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

/// Runs the generic case of the fast kernel on the lanes of one vector: in[j]
/// points at the lanes' sx, sy, sz, lx, ly, lz, cx, cy, cz, r (j = 0..9);
/// writes code, flags and N (see the header) at out[0..4].
template <class D>
HWY_INLINE void fast_lanes(D d, const double* const in[10], double* const out[5]) {
    using V = hn::Vec<D>;
    const SimdOps<D> o{d};
    const V zero = hn::Zero(d), one = o.k(1.0);
    V q[10];
    for (int j = 0; j < 10; ++j) q[j] = hn::LoadU(d, in[j]);
    const V* S = q;
    const V* L = q + 3;
    const V* C = q + 6;
    const V R = q[9];

    // --- make_leaves_inline (filters.hpp).
    V s[3], l[3], dl[3];
    V m = hn::Abs(R), all = R;
    for (int i = 0; i < 3; ++i) {
        s[i] = S[i] - C[i];
        l[i] = L[i] - C[i];
        dl[i] = S[i] - L[i];
        m = hn::Max(m, hn::Max(hn::Abs(s[i]), hn::Max(hn::Abs(l[i]), hn::Abs(dl[i]))));  // all finite below
        all = all + ((s[i] + l[i]) + dl[i]);
    }
    // k = exponent(m) + 1 <= 1022 <=> m < 2^1022; f = 2^-k, finv = 2^k from the biased exponent E of m.
    auto ok = hn::And(o.finite(all), hn::And(m >= o.k(0x1p-1022), m < o.k(0x1p1022)));
    const hn::RebindToUnsigned<D> du;
    const auto ebits = hn::And(hn::BitCast(du, m), hn::Set(du, 0x7ff0000000000000ull));
    const V f = hn::BitCast(d, hn::Sub(hn::Set(du, 2045ull << 52), ebits));
    const V finv = hn::BitCast(d, hn::Add(ebits, hn::Set(du, 1ull << 52)));
    for (int i = 0; i < 3; ++i) {
        const V a = s[i] * f, b = l[i] * f, c = dl[i] * f;
        ok = hn::And(ok, hn::And(a * finv == s[i], hn::And(b * finv == l[i], c * finv == dl[i])));
        s[i] = a;
        l[i] = b;
        dl[i] = c;
    }
    const V r = R * f;
    ok = hn::And(ok, r * finv == R);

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
    auto neg = [&](V v, FilterConstants c) { return hn::Neg(v) > o.k(c.stat); };
    const auto ar_p = pos(a_r2, K.a_r2), ar_n = neg(a_r2, K.a_r2);
    const auto kr_p = pos(k_r2, K.k_r2), kr_n = neg(k_r2, K.k_r2);
    const V cst = o.k(K.cross.stat);
    const auto cross_nz = hn::Or(hn::Abs(cr[0]) > cst, hn::Or(hn::Abs(cr[1]) > cst, hn::Abs(cr[2]) > cst));
    const auto s_is_l = hn::And(S[0] == L[0], hn::And(S[1] == L[1], S[2] == L[2]));
    const auto base = hn::And(hn::AndNot(s_is_l, R > zero),
                              hn::And(hn::Or(ar_p, ar_n), hn::And(hn::Or(kr_p, kr_n), cross_nz)));
    const auto invalid = hn::Or(kr_n, ar_n);
    const auto g_p = pos(g, K.g), g_n = neg(g, K.g);
    const auto shadow = hn::And(g_n, hn::And(pos(a_b, K.a_b), neg(b_k, K.b_k)));
    const auto pole_excl = hn::Or(pos(bb, K.b), hn::Or(pos(pole, K.pole), neg(pole, K.pole)));
    const auto refl = hn::And(hn::Or(g_p, hn::And(g_n, hn::Or(neg(a_b, K.a_b), pos(b_k, K.b_k)))), pole_excl);
    const auto decided = hn::And(ok, hn::And(base, hn::Or(invalid, hn::Or(shadow, refl))));
    const V status = hn::IfThenElse(invalid, o.k(2.0), hn::IfThenElse(shadow, one, zero));
    V code = hn::IfThenElseZero(decided, status + one);
    const V flags = hn::IfThenElseZero(kr_n, one) + hn::IfThenElseZero(ar_n, o.k(2.0));
    auto go = hn::And(decided, status == zero);  // reflects, flags 0: the generic case
    V n[3] = {zero, zero, zero};
    auto finish = [&](auto good) {
        code = hn::IfThenElse(hn::AndNot(good, hn::And(decided, status == zero)), zero, code);  // reflects: good only
        for (int i = 0; i < 3; ++i) n[i] = hn::IfThenElseZero(good, n[i]);
        hn::StoreU(code, d, out[0]);
        hn::StoreU(hn::IfThenElseZero(decided, flags), d, out[1]);
        for (int i = 0; i < 3; ++i) hn::StoreU(n[i], d, out[2 + i]);
    };
    if (hn::AllFalse(d, go)) return finish(go);

    // --- plane_of (kernel.hpp).
    const V ir2 = one / rr;
    const V am1 = a_r2 * ir2, cm1 = k_r2 * ir2, pb = bb * ir2;
    const V kk2 = (((cr[0] * cr[0] + cr[1] * cr[1]) + cr[2] * cr[2]) * ir2) * ir2;
    const V sigma = hn::Sqrt(one + am1), sp1 = sigma + one, sm1 = am1 / sp1, isig = one / sigma;
    const V l1 = pb * isig, l2 = hn::Sqrt(kk2) * isig, cc = one + cm1, lnorm = hn::Sqrt(cc);
    const V two = o.k(2.0);
    const V q0 = l2 * sm1, q1 = o.k(-2.0) * ((two * pb - l1) - sigma), q2 = (o.k(-6.0) * sigma) * l2;
    const V q3 = two * ((two * pb + l1) + sigma), q4 = l2 * sp1;
    go = hn::And(go, hn::And(l2 > zero, o.finite((q1 + q3) + q4)));
    if (hn::AllFalse(d, go)) return finish(go);
    const V tl = hn::IfThenElse(l1 >= zero, l2 / (lnorm + l1), (lnorm - l1) / l2);

    // --- plane_halley.
    const V ws = sm1 * isig, wl = cm1 / ((lnorm + one) * lnorm), rho = ws / (ws + wl);
    V t = (rho * tl) / (one + (one - rho) * (hn::Sqrt(one + tl * tl) - one));
    t = hn::IfThenElse(t < o.k(0.999), t, o.k(0.999));
    const V c12 = o.k(12.0) * q4, c6 = o.k(6.0) * q3, c2 = two * q2, c4 = o.k(4.0) * q4, c3 = o.k(3.0) * q3;
    auto active = go;
    auto conv = hn::And(go, zero > one);  // all false
    for (int it = 0; it < 8 && !hn::AllFalse(d, active); ++it) {
        const V d2q = o.fma_or(o.fma_or(c12, t, c6), t, c2);
        const V dq = o.fma_or(o.fma_or(o.fma_or(c4, t, c3), t, c2), t, q1);
        const V qv = o.fma_or(o.fma_or(o.fma_or(o.fma_or(q4, t, q3), t, q2), t, q1), t, q0);
        active = hn::And(active, dq < zero);
        const V step = ((two * qv) * dq) / ((two * dq) * dq - qv * d2q);
        t = hn::IfThenElse(active, t - step, t);
        active = hn::And(active, hn::And(t >= zero, t < one));
        const auto done = hn::And(active, hn::Abs(step) <= o.k(0x1p-17) * t + o.k(0x1p-200));
        conv = hn::Or(conv, done);
        active = hn::AndNot(done, active);
    }
    const V t2 = t * t;
    const auto vis_s = t2 * sp1 <= sm1 * o.k(1 + 0x1p-30);
    const V nl = (l1 * (one - t2) + (two * l2) * t) - (one + t2);
    const V nl_scale = (hn::Abs(l1) * (one + t2) + (two * l2) * t) + (one + t2);
    const auto vis_l = nl >= o.k(-0x1p-40) * nl_scale;
    go = hn::And(conv, hn::And(vis_s, hn::And(vis_l, hn::And(t >= zero, t <= tl * o.k(1 + 0x1p-40)))));
    // plane_to_xy.
    const V dt = one + t2, n1 = (one - t2) / dt;
    V y0 = (two * t) / (dt * l2);
    V x0 = (n1 - y0 * l1) / sigma;
    go = hn::And(go, hn::And(x0 > zero, y0 >= zero));
    if (hn::AllFalse(d, go)) return finish(go);

    // --- exact_diffs (down = f) and refine_xy(e, fv, x0, y0, 6, 2^-20).
    V sh[3], sl[3], lh[3], ll[3], ec[3];
    for (int i = 0; i < 3; ++i) {
        V e1, e2;
        const V a = o.two_sum(S[i], hn::Neg(C[i]), e1), b = o.two_sum(L[i], hn::Neg(C[i]), e2);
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
    auto converged = hn::And(go, zero > one);
    active = go;
    for (int step = 0; step < 6 && !hn::AllFalse(d, active); ++step) {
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
        o.acc_prod(nnh, nnl, hn::Neg(r), r);
        V f2h = zero, f2l = zero;
        o.acc_prod(f2h, f2l, two * y0, nlh);
        f2l = f2l + (two * y0) * nll;
        o.acc_prod(f2h, f2l, r2, x0);
        o.acc_prod(f2h, f2l, r2, hn::Neg(y0));
        o.acc_add(f2h, f2l, hn::Neg(r2));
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
        const V size = hn::Abs(x0) + hn::Abs(y0), corr = hn::Abs(dx) + hn::Abs(dy);
        const V last = corr / size;
        V dn2 = zero, dnl = zero;
        for (int i = 0; i < 3; ++i) {
            const V dn = dx * sh[i] + dy * lh[i];
            dn2 = dn2 + dn * dn;
            dnl = dnl + dn * lh[i];
        }
        const V qq1 = dn2, qq2 = (two * dy) * dnl;
        const V y11 = j22 / det, y12 = hn::Neg(j12) / det, y21 = hn::Neg(j21) / det, y22 = j11 / det;
        const V ex = hn::Abs(y11 * qq1 + y12 * qq2), ey = hn::Abs(y21 * qq1 + y22 * qq2);
        const V feps = o.k(0x1p-100) * ((hn::Abs(nnh) + r2 * (o.k(4.0) + size)) + two * hn::Abs(y0 * nlh));
        const V fx = (hn::Abs(y11) + hn::Abs(y12)) * feps, fy = (hn::Abs(y21) + hn::Abs(y22)) * feps;
        V smax = zero, lmax = zero;
        for (int i = 0; i < 3; ++i) {
            smax = hn::Max(smax, hn::Abs(sh[i]));  // finite: the same as the scalar ?:
            lmax = hn::Max(lmax, hn::Abs(lh[i]));
        }
        const V nscale = hn::Abs(x0) * smax + hn::Abs(y0) * lmax;
        auto okc = last <= o.k(0x1p-20);
        for (int i = 0; i < 3; ++i) {
            const V err = (ex + fx) * hn::Abs(sh[i]) + (ey + fy) * hn::Abs(lh[i]);
            okc = hn::And(okc, err <= o.k(0x1p-62) * hn::Abs(ec[i] + en[i]) + o.k(0x1p-100) * nscale);
        }
        // The lanes still iterating take this step's values (the scalar out.* of this step).
        xh = hn::IfThenElse(active, exh, xh);
        yh = hn::IfThenElse(active, eyh, yh);
        for (int i = 0; i < 3; ++i) {
            nh2[i] = hn::IfThenElse(active, en[i], nh2[i]);
            nl2[i] = hn::IfThenElse(active, enl[i], nl2[i]);
        }
        converged = hn::Or(converged, hn::And(active, okc));
        active = hn::AndNot(hn::Or(okc, hn::Not(last > o.k(0x1p-100))), active);
        x0 = hn::IfThenElse(active, exh, x0);
        y0 = hn::IfThenElse(active, eyh, y0);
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
        good = hn::And(good, o.finite(n[i]));
    }
    const V A = a_r2 + rr, Kq = k_r2 + rr;
    const V nss = (xh * A + yh * bb) - rr, nll2 = (xh * bb + yh * Kq) - rr;
    const V scale = (hn::Abs(xh) * A + hn::Abs(yh) * (hn::Abs(bb) + Kq)) + rr;
    const V slack = o.k(-0x1p-30) * scale;
    good = hn::And(good, hn::And(hn::And(xh > zero, yh >= zero), hn::And(nss >= slack, nll2 >= slack)));
    finish(good);
}

/// fast_lanes over queries [0, n) of the arrays in[0..9] (out[0..4] likewise);
/// a last partial vector is run on copies padded with its last query.
HWY_NOINLINE void FastBlock(const double* const* in, std::size_t n, double* const* out) {
    const hn::ScalableTag<double> d;
    const std::size_t N = hn::Lanes(d);
    const double* pin[10];
    double* pout[5];
    std::size_t i = 0;
    for (; i + N <= n; i += N) {
        for (int j = 0; j < 10; ++j) pin[j] = in[j] + i;
        for (int j = 0; j < 5; ++j) pout[j] = out[j] + i;
        fast_lanes(d, pin, pout);
    }
    if (i == n) return;
    constexpr std::size_t kMax = HWY_MAX_BYTES / sizeof(double);
    double bin[10][kMax], bout[5][kMax];
    for (int j = 0; j < 10; ++j) {
        for (std::size_t k = 0; k < N; ++k) bin[j][k] = in[j][i + k < n ? i + k : n - 1];
        pin[j] = bin[j];
    }
    for (int j = 0; j < 5; ++j) pout[j] = bout[j];
    fast_lanes(d, pin, pout);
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
