// alhazen ellipsoid — the filter's exact reduction and interval classification
// (ell_filter.hpp; docs/ellipsoid.md §9 proves each step, §2 the predicates).
//
// Reduction: two_sum gives S_i - C_i = h + l exactly (|S_i|, |C_i| <= 2^400: no
// overflow); scaling by 2^-e is exact unless a part underflows, which is checked
// by scaling back.  A semi-axis p/q (p, q < 2^63) is the exact quotient of two
// exact double-double integers, enclosed by di_div; d_i = 1 / A_i'^2 with
// A_i' = A_i 2^-e enclosed the same way.
// Classification: the invariants a = q(s), b = <s, l>, c = q(l) and
// G = (a - 1)(c - 1) - (b - 1)^2 of §2 in double intervals (Iv: each value is a
// proved enclosure); a sign is used only when certain (m > r, an exact
// comparison of doubles).  The filter answers only when the classification is
// flag-free: c > 1 (light outside), a > 1 (receiver outside, not on E), s x l
// certainly nonzero (not collinear, so neither parallel, antiparallel nor
// S = L), G certainly nonzero (not grazing); then shadowed <=> G < 0, b < a,
// b < c (Corollary E1), with those two signs certain when G < 0.  One flagged
// case is decided too: a < 1 with c > 1 and s x l != 0 is invalid with the one
// flag receiver_inside (every other flag's condition is then certainly false).
#include "ellipsoid/ell_filter.hpp"

#include <cmath>
#include <cstdint>
#include <string>

namespace alhazen::ellipsoid {

namespace {

constexpr bool kF = false;  // the generic (non-FMA) double-double operations

// p as an exact normalized double-double (p < 2^63): h = RN(p), p - h exact (|p - h| <= 2^10).
DD dd_of_u64(std::uint64_t p) {
    const double h = static_cast<double>(p);
    const auto hu = static_cast<std::uint64_t>(h);  // h <= 2^63 is an integer that fits
    const double diff = p >= hu ? static_cast<double>(p - hu) : -static_cast<double>(hu - p);
    return paths::dd_exact_sum(h, diff);
}

// Reads the canonical text "p" or "p/q" (p > 0, q > 0, both < 2^63); false otherwise, and
// also (conservatively: such axes take the MPFR path) for p or q above 10 * 2^59 + 9 ~ 5.76e18.
bool small_positive_rational(const std::string& t, std::uint64_t& p, std::uint64_t& q) {
    p = 0;
    q = 1;
    std::uint64_t* cur = &p;
    bool digits = false;
    for (const char ch : t) {
        if (ch == '/' && cur == &p && digits) {
            cur = &q;
            *cur = 0;
            digits = false;
            continue;
        }
        if (ch < '0' || ch > '9') return false;
        if (*cur > (static_cast<std::uint64_t>(1) << 59)) return false;  // the next digit could pass 2^63
        *cur = *cur * 10 + static_cast<std::uint64_t>(ch - '0');
        digits = true;
    }
    return digits && p > 0 && q > 0 && p < (static_cast<std::uint64_t>(1) << 63) &&
           q < (static_cast<std::uint64_t>(1) << 63);
}

// An enclosure of the semi-axis (positive), or false.
bool axis_interval(const Number& a, DI& out) {
    if (a.is_double()) {
        const double v = a.as_double();
        if (!(v > 0)) return false;
        out = paths::di_exact(v);
        return true;
    }
    std::uint64_t p = 0, q = 1;
    if (!small_positive_rational(a.exact_text(), p, q)) return false;
    out = paths::di_div<kF>(paths::di_exact(dd_of_u64(p)), paths::di_exact(dd_of_u64(q)));
    return out.r < HUGE_VAL && out.m.h > 0;
}

// x 2^k for a power of two p2, exactly, or false (a part underflowed).
bool scale_exact(const DD& x, double p2, double inv, DD& out) {
    out = DD{x.h * p2, x.l * p2};
    return out.h * inv == x.h && out.l * inv == x.l;
}

Iv iv_of(const DD& x) { return Iv{x.h, std::fabs(x.l)}; }  // contains h + l exactly

int sign_of(const Iv& x) { return x.m > x.r ? 1 : -x.m > x.r ? -1 : 0; }  // 0: not certain

bool same(const DD& a, const DD& b) { return a.h == b.h && a.l == b.l; }  // exact equality (normalized pairs)
DD neg(const DD& a) { return DD{-a.h, -a.l}; }

}  // namespace

namespace {

// The semi-axes' part of the setup (e, 2^e, 2^-e, d), which a stream of queries on one datum
// shares: each thread keeps the last one, keyed by the exact axes (Number::same_value: binary64
// values compared as doubles, rationals by their canonical text, without allocating).
struct AxesPart {
    bool ok = false;
    int e = 0;
    double up = 1.0, down = 1.0;
    std::array<DI, 3> d{};
};

struct AxesCache {
    bool valid = false;
    Point axes;
    AxesPart part;
};

AxesPart axes_part(const Point& axes) {
    AxesPart out;
    std::array<DI, 3> ax;
    double amax = 0, amin = HUGE_VAL;
    for (int i = 0; i < 3; ++i) {
        if (!axis_interval(axes[i], ax[i])) return out;
        amax = std::fmax(amax, axes[i].as_double());
        amin = std::fmin(amin, axes[i].as_double());
    }
    // A = B = C as doubles: possibly a sphere (its quartic flags come from the sphere's classifier).
    if (axes[0].as_double() == axes[1].as_double() && axes[1].as_double() == axes[2].as_double()) return out;
    if (!(amax >= 0x1p-300 && amax <= 0x1p300) || !(amin >= amax * 0x1p-20)) return out;
    (void)std::frexp(amax, &out.e);  // amax = m 2^e, m in [1/2, 1)
    out.up = std::ldexp(1.0, out.e);
    const double down = out.down = std::ldexp(1.0, -out.e);
    for (int i = 0; i < 3; ++i) {
        const DI a = paths::di_scale(ax[i], down);
        out.d[i] = paths::di_div<kF>(paths::di_exact(1.0), paths::di_mul<kF>(a, a));
        if (!(out.d[i].r < 0x1p-90 * out.d[i].m.h)) return out;  // a narrow enclosure, or none
    }
    out.ok = true;
    return out;
}

const AxesPart& cached_axes_part(const Point& axes) {
    thread_local AxesCache cache;
    bool hit = cache.valid;
    for (int i = 0; i < 3 && hit; ++i) hit = axes[i].same_value(cache.axes[i]);
    if (!hit) {
        cache.valid = false;  // until complete (copying or exact_text may throw)
        cache.axes = axes;
        cache.part = axes_part(axes);
        cache.valid = true;
    }
    return cache.part;
}

}  // namespace

bool make_double_setup(const EllipsoidQuery& q, DoubleSetup& ds) {
    if (q.l_is_direction) return false;
    for (int i = 0; i < 3; ++i)
        if (!q.s[i].is_double() || !q.l[i].is_double() || !q.center[i].is_double()) return false;
    const AxesPart& ap = cached_axes_part(q.axes);
    if (!ap.ok) return false;
    const double up = ap.up, down = ap.down;
    ds.up = up;
    ds.d = ap.d;
    for (int i = 0; i < 3; ++i) {
        const double S = q.s[i].as_double(), L = q.l[i].as_double(), C = q.center[i].as_double();
        if (!(std::fabs(S) <= 0x1p400 && std::fabs(L) <= 0x1p400 && std::fabs(C) <= 0x1p400)) return false;
        ds.c[i] = C;
        if (!scale_exact(paths::dd_exact_sum(S, -C), down, up, ds.s[i]) ||
            !scale_exact(paths::dd_exact_sum(L, -C), down, up, ds.l[i]))
            return false;
        for (const DD* v : {&ds.s[i], &ds.l[i]}) {
            const double m = std::fabs(v->h);
            if (m > 0x1p40 || (m != 0 && m < 0x1p-400)) return false;
        }
    }
    return true;
}

bool classify_double(const DoubleSetup& ds, Classification& out) noexcept {
    Iv a = paths::iv_exact(0.0), b = a, c = a;
    std::array<Iv, 3> s, l;
    for (int i = 0; i < 3; ++i) {
        s[i] = iv_of(ds.s[i]);
        l[i] = iv_of(ds.l[i]);
        const Iv d = paths::di_to_iv(ds.d[i]);
        a = paths::iv_add(a, paths::iv_mul(d, paths::iv_mul(s[i], s[i])));
        b = paths::iv_add(b, paths::iv_mul(d, paths::iv_mul(s[i], l[i])));
        c = paths::iv_add(c, paths::iv_mul(d, paths::iv_mul(l[i], l[i])));
    }
    const Iv one = paths::iv_exact(1.0);
    const Iv am1 = paths::iv_sub(a, one), bm1 = paths::iv_sub(b, one), cm1 = paths::iv_sub(c, one);
    const int sa = sign_of(am1);
    if (sign_of(cm1) <= 0 || sa == 0) return false;  // L not outside, or S on E: the exact classifier
    // s x l != 0: in double intervals, else in double-double intervals (S and L on one ray from
    // C up to rounding — a receiver under the transmitter — needs the exact low parts).
    bool collinear_possible = true;
    for (int i = 0; i < 3 && collinear_possible; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        if (sign_of(paths::iv_sub(paths::iv_mul(s[j], l[k]), paths::iv_mul(s[k], l[j]))) != 0)
            collinear_possible = false;
    }
    for (int i = 0; i < 3 && collinear_possible; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        const DI x = paths::di_sub<kF>(paths::di_mul<kF>(paths::di_exact(ds.s[j]), paths::di_exact(ds.l[k])),
                                       paths::di_mul<kF>(paths::di_exact(ds.s[k]), paths::di_exact(ds.l[j])));
        if (paths::di_min_abs(x) > 0) collinear_possible = false;
    }
    if (collinear_possible) return false;
    out = Classification{};
    if (sa < 0) {  // S in the interior: invalid, receiver_inside the only flag (L outside, not collinear)
        out.status = Status::invalid;
        out.flags.set(Flag::receiver_inside);
        return true;
    }
    const int g = sign_of(paths::iv_sub(paths::iv_mul(am1, cm1), paths::iv_mul(bm1, bm1)));
    if (g == 0) return false;
    out.status = Status::reflects;
    if (g < 0) {
        const int ab = sign_of(paths::iv_sub(a, b)), cb = sign_of(paths::iv_sub(c, b));
        if (ab == 0 || cb == 0) return false;
        if (ab > 0 && cb > 0) out.status = Status::shadowed;
    }
    return true;
}

bool has_symmetric_coordinate(const DoubleSetup& ds) noexcept {
    // As symmetric_zero (ell_solve.cpp): a flip of the axes in `mask` fixes S and L, or swaps them.
    // Every mask flips some axis k, which needs s_k = l_k = 0 (fixes) or s_k = -l_k (swaps): when
    // no axis allows either, no mask does.
    bool possible = false;
    for (int k = 0; k < 3; ++k)
        possible = possible || (ds.s[k].h == 0 && ds.l[k].h == 0) || same(neg(ds.s[k]), ds.l[k]);
    if (!possible) return false;
    for (int mask = 1; mask < 8; ++mask) {
        bool fixes = true, swaps = true;
        for (int k = 0; k < 3; ++k) {
            const bool flip = (mask & (1 << k)) != 0;
            const DD fs = flip ? neg(ds.s[k]) : ds.s[k], fl = flip ? neg(ds.l[k]) : ds.l[k];
            fixes = fixes && same(fs, ds.s[k]) && same(fl, ds.l[k]);
            swaps = swaps && same(fs, ds.l[k]) && same(fl, ds.s[k]);
        }
        if (fixes || swaps) return true;
    }
    return false;
}

}  // namespace alhazen::ellipsoid
