// alhazen paths — enclosure endpoints on a dyadic grid from a double-double
// interval (docs/paths.md, "Certified path": enclosure text), shared by the
// sphere's certified path and the ellipsoid's floating-point filter.
// endpoints(v, g, lo, hi): lo <= v.m - v.r and hi >= v.m + v.r, both on the grid
// 2^g (outward rounding: floor of the lower end, ceiling of the upper end, each
// computed exactly in 128-bit integers from the three doubles h, l, r scaled by
// 2^-g; the floor of the fractional sum may be one too small, which only
// widens the interval by one grid step).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include "alhazen/types.hpp"
#include "core/number_text.hpp"
#include "paths/interval.hpp"

namespace alhazen::paths {

using core::i128;

// The integer-valued double v (|v| < 2^126) as an i128, exactly.
inline i128 to_i128(double v) {
    if (std::fabs(v) < 0x1p62) return static_cast<i128>(static_cast<long long>(v));
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    const int e = static_cast<int>((bits >> 52) & 0x7ff) - 1075;  // v = mant 2^e, e >= 10 here
    const i128 mant = static_cast<i128>((bits & ((1ull << 52) - 1)) | (1ull << 52));
    const i128 m = mant << e;
    return (bits >> 63) ? -m : m;
}

// floor(x), exactly, without a library call: |x| >= 2^52 is an integer;
// otherwise truncation (exact in long long) corrected downward.
inline double floor_exact(double x) {
    if (!(std::fabs(x) < 0x1p52)) return x;
    const double t = static_cast<double>(static_cast<long long>(x));
    return t > x ? t - 1.0 : t;
}

// floor(a + b + c) - (0 or 1), a lower bound of the floor, exact in i128 for
// |a|, |b|, |c| < 2^126 (each split into integer part and fraction in [0,1)).
inline i128 floor_sum_lower(double a, double b, double c) {
    const double fa = floor_exact(a), fb = floor_exact(b), fc = floor_exact(c);
    const double frac = ((a - fa) + (b - fb)) + (c - fc);  // in [0, 3), error < 2^-50
    return to_i128(fa) + to_i128(fb) + to_i128(fc) + static_cast<long long>(floor_exact(frac - 0x1p-40));
}

// Outward-rounded endpoints of [c - r, c + r] on the grid 2^g (g = -(bits+3));
// false when out of range.
inline bool endpoints(const DI& v, int g, Endpoint& lo, Endpoint& hi) {
    const double s = exact_pow2(-g);
    const double H = v.m.h * s, Lo = v.m.l * s, Rd = v.r * s;
    if (!(std::fabs(H) < 0x1p125) || !(Rd < 0x1p60)) return false;
    const i128 klo = floor_sum_lower(H, Lo, -Rd);
    const i128 khi = -floor_sum_lower(-H, -Lo, -Rd);
    lo = core::dyadic_endpoint(klo, g);  // binary; its text is core::hex_dyadic(klo, g)
    hi = core::dyadic_endpoint(khi, g);
    return true;
}

}  // namespace alhazen::paths
