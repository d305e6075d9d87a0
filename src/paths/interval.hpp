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
