// alhazen paths — rigorous intervals in round-to-nearest arithmetic
// (docs/paths.md, "Intervals without directed rounding").
//
// Two midpoint-radius types; each value x stands for the real interval
// [mid - rad, mid + rad] (mid evaluated exactly, as a real number):
//   DI: double-double midpoint, double radius (for residuals and N, where
//       ~2^-100 relative width is needed);
//   Iv: double midpoint, double radius (for Jacobians, Krawczyk's
//       contraction term and sign conditions).
// Containment is proved operation by operation.  For an operation on
// midpoints with result z (double-double or double), the rounding error is at
// most kappa u^2 |z.h| (DI; kappa is twice the Joldes-Muller-Popescu bound of
// dd.hpp) or u |z| (Iv; model |x op y - RN(x op y)| <= u |RN(x op y)|), plus
// at most a few 2^-1075 when an intermediate underflows.  Radii propagate as
//   add: ra + rb + err;   mul: |ma| rb + |mb| ra + ra rb + err,
// where |ma| <= |ma.h| (1 + u) for a normalized pair.  Every radius is a sum
// or product of nonnegative doubles computed in round to nearest with at most
// 9 roundings, each of which can lose a factor (1 - u); rad_up multiplies by
// (1 + 2^-49) >= (1 + u)(1 - u)^-10 and adds 2^-1060 (which covers every
// underflow term: there are fewer than 2^10 of them per radius), so the
// computed radius is never below the true bound.
// Overflow is excluded by the callers' magnitude checks (certified.cpp).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/uncertain.hpp"
#include "paths/dd.hpp"

namespace alhazen::paths {

/// Rounds a nonnegative radius computed in round to nearest upward enough to
/// cover its own rounding errors and underflow terms (see the header).
ALHAZEN_INLINE double rad_up(double x) noexcept { return x * (1.0 + 0x1p-49) + 0x1p-1060; }

/// Error constants (in units of u^2 |result|) of the double-double
/// operations: twice the published bounds (dd.hpp).
inline constexpr double kappa_add = 8.0;    // 2 (3 + 13u)
inline constexpr double kappa_add_d = 6.0;  // 2 (2 + 5u)
inline constexpr double kappa_mul = 16.0;   // 2 * 7 (no-fma variant; fma variant is 4)
inline constexpr double kappa_mul_d = 8.0;  // 2 * 3 (no-fma variant; fma variant is 2)
inline constexpr double u2 = 0x1p-106;

/// Double-double midpoint, double radius.
struct DI {
    DD m;
    double r = 0.0;
};

/// Double midpoint, double radius.
struct Iv {
    double m = 0.0;
    double r = 0.0;
};

ALHAZEN_INLINE DI di_exact(double x) noexcept { return DI{DD{x, 0.0}, 0.0}; }
ALHAZEN_INLINE DI di_exact(DD x) noexcept { return DI{x, 0.0}; }

template <bool Fma>
ALHAZEN_INLINE DI di_add(const DI& a, const DI& b) noexcept {
    DI z;
    z.m = dd_add<Fma>(a.m, b.m);
    z.r = rad_up(a.r + b.r + kappa_add * u2 * std::fabs(z.m.h));
    return z;
}

template <bool Fma>
ALHAZEN_INLINE DI di_sub(const DI& a, const DI& b) noexcept {
    return di_add<Fma>(a, DI{DD{-b.m.h, -b.m.l}, b.r});
}

template <bool Fma>
ALHAZEN_INLINE DI di_add_d(const DI& a, double b) noexcept {
    DI z;
    z.m = dd_add_d<Fma>(a.m, b);
    z.r = rad_up(a.r + kappa_add_d * u2 * std::fabs(z.m.h));
    return z;
}

template <bool Fma>
ALHAZEN_INLINE DI di_mul(const DI& a, const DI& b) noexcept {
    DI z;
    z.m = dd_mul<Fma>(a.m, b.m);
    z.r = rad_up(std::fabs(a.m.h) * b.r + std::fabs(b.m.h) * a.r + a.r * b.r + kappa_mul * u2 * std::fabs(z.m.h));
    return z;
}

template <bool Fma>
ALHAZEN_INLINE DI di_mul_d(const DI& a, double b) noexcept {
    DI z;
    z.m = dd_mul_d<Fma>(a.m, b);
    z.r = rad_up(std::fabs(b) * a.r + kappa_mul_d * u2 * std::fabs(z.m.h));
    return z;
}

/// Returns a * 2^k exactly scaled (pow2 a power of two; no over/underflow).
ALHAZEN_INLINE DI di_scale(const DI& a, double p2) noexcept { return DI{dd_scale(a.m, p2), a.r * p2}; }

/// Returns an upper bound of max |x| over a.
ALHAZEN_INLINE double di_mag(const DI& a) noexcept { return rad_up((std::fabs(a.m.h) + std::fabs(a.m.l)) + a.r); }

/// Returns a lower bound of min |x| over a (<= 0 when a may contain 0).
/// |x| >= |h| - (|l| + r) = |h| - X with X <= rad_up(|l| + r); the computed
/// RN(RN(|h| - X) (1 - 2^-50)) <= (|h| - X)(1 + u)^2 (1 - 2^-50) < |h| - X.
ALHAZEN_INLINE double di_min_abs(const DI& a) noexcept {
    return (std::fabs(a.m.h) - rad_up(std::fabs(a.m.l) + a.r)) * (1.0 - 0x1p-50);
}

/// Returns an interval containing a'/b' for every a' in a, b' in b; the
/// radius is +inf (callers' tests then fail) when b may contain 0.
/// Proof: q is an exact double-double; res = a - q b is enclosed rigorously
/// (di_mul, di_sub); |a'/b' - q| = |a' - q b'| / |b'| <= di_mag(res) / blo with
/// blo <= min |b'| (di_min_abs); RN of that quotient loses at most a factor
/// (1 - u), which rad_up covers.
template <bool Fma>
ALHAZEN_INLINE DI di_div(const DI& a, const DI& b) noexcept {
    const double blo = di_min_abs(b);
    DI z;
    z.m = dd_div<Fma>(a.m, b.m);
    if (!(blo > 0.0)) {
        z.r = HUGE_VAL;
        return z;
    }
    const DI res = di_sub<Fma>(a, di_mul<Fma>(di_exact(z.m), b));
    z.r = rad_up(di_mag(res) / blo);
    return z;
}

/// Returns an interval containing sqrt(a') for every a' in a; radius +inf
/// when a may contain a value <= 0.  Proof: q > 0 an exact double-double,
/// |sqrt(a') - q| = |a' - q^2| / (sqrt(a') + q) <= di_mag(a - q^2) / qlo with
/// qlo = RN(q.h (1 - 2^-50)) < q (|q.l| <= u |q.h|).
template <bool Fma>
ALHAZEN_INLINE DI di_sqrt(const DI& a) noexcept {
    DI z;
    if (!(di_min_abs(a) > 0.0) || !(a.m.h > 0.0)) {
        z.r = HUGE_VAL;
        return z;
    }
    z.m = dd_sqrt<Fma>(a.m);
    const double qlo = z.m.h * (1.0 - 0x1p-50);
    const DI res = di_sub<Fma>(a, di_mul<Fma>(di_exact(z.m), di_exact(z.m)));
    z.r = rad_up(di_mag(res) / qlo);
    return z;
}

// 2^e, the value std::ldexp(1.0, e) returns, without the library call when
// it is a normal double (the certified path's enclosure
// scales, its rounding gaps of normal doubles).
inline double exact_pow2(int e) noexcept {
    if (e < -1022 || e > 1023) return std::ldexp(1.0, e);
    const std::uint64_t b = static_cast<std::uint64_t>(e + 1023) << 52;
    double d;
    std::memcpy(&d, &b, sizeof d);
    return d;
}

/// The rounding test (docs/paths.md, "Certified path", step 6): returns
/// true and n = RN(v) for every v in a when certain: n = RN(m.h + m.l) and
/// |v - n| below half the smaller gap from n to its neighbours (strict: no
/// tie possible).  False for |n| < 2^-1000 or a non-finite n.
ALHAZEN_INLINE bool di_round_nearest(const DI& a, double& n) noexcept {
    n = a.m.h + a.m.l;
    if (!std::isfinite(n) || !(std::fabs(n) >= 0x1p-1000) || !(a.r < HUGE_VAL)) return false;
    const double g = (a.m.h - n) + a.m.l;  // a.m.h - n is exact
    const double dist = rad_up(std::fabs(g) + a.r + unit_roundoff * std::fabs(g));
    // The smaller gap from n to its neighbours: ulp(n), halved at a power of two.
    std::uint64_t bits;
    std::memcpy(&bits, &n, sizeof bits);
    const int be = static_cast<int>((bits >> 52) & 0x7ff);  // normal: |n| >= 2^-1000
    const bool pow2 = (bits & ((1ull << 52) - 1)) == 0;
    const double gap = exact_pow2(be - 1075 - (pow2 ? 1 : 0));
    return dist < 0.5 * gap;
}

/// Returns a double interval containing a.
ALHAZEN_INLINE Iv di_to_iv(const DI& a) noexcept { return Iv{a.m.h, rad_up(std::fabs(a.m.l) + a.r)}; }

ALHAZEN_INLINE Iv iv_exact(double x) noexcept { return Iv{x, 0.0}; }

ALHAZEN_INLINE Iv iv_add(const Iv& a, const Iv& b) noexcept {
    const double m = a.m + b.m;
    return Iv{m, rad_up(a.r + b.r + unit_roundoff * std::fabs(m))};
}

ALHAZEN_INLINE Iv iv_sub(const Iv& a, const Iv& b) noexcept {
    const double m = a.m - b.m;
    return Iv{m, rad_up(a.r + b.r + unit_roundoff * std::fabs(m))};
}

ALHAZEN_INLINE Iv iv_mul(const Iv& a, const Iv& b) noexcept {
    const double m = a.m * b.m;
    return Iv{m, rad_up(std::fabs(a.m) * b.r + std::fabs(b.m) * a.r + a.r * b.r + unit_roundoff * std::fabs(m))};
}

ALHAZEN_INLINE Iv iv_mul_d(const Iv& a, double b) noexcept {
    const double m = a.m * b;
    return Iv{m, rad_up(std::fabs(b) * a.r + unit_roundoff * std::fabs(m))};
}

/// Returns the sign of every point of a: positive / negative when a lies
/// strictly right / left of 0, zero for the point 0, else undecided (the same
/// convention as core::iv_sign, core/uncertain.hpp).
ALHAZEN_INLINE USign iv_sign(const Iv& a) noexcept {
    if (a.m == 0.0 && a.r == 0.0) return USign::certain(Sign::zero);
    return sign_beyond(a.m, a.r);
}

/// Returns an upper bound of max |x| over a.
ALHAZEN_INLINE double iv_mag(const Iv& a) noexcept { return rad_up(std::fabs(a.m) + a.r); }

}  // namespace alhazen::paths
