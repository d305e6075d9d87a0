// alhazen paths — exact integer arithmetic for the degenerate classes of
// small dyadic inputs (docs/paths.md, "Degenerate inputs in floating point").
//
// Every binary64 value is V 2^k with V an integer.  When the ten inputs of a
// query (S, L, C, R) are all integers times one power of two 2^e with
// |V| < 2^27 (IntQuery: the dataset families' integer and dyadic geometry,
// which spans at most 20 binades), every quantity the degenerate closed
// forms need is an exact integer of a known size, in units of a power of two:
//   differences s = S-C, l = L-C, d = S-L:    |.| < 2^28        (int64)
//   degree 2 (A, B, K, R^2, s x l, |d|^2):    |.| < 3 2^56      (int64)
//   degree 3 (a numerator of T or of N):       |.| < 2^88        (int128)
//   degree 4 (G R^4, P, m, w = R^2(A+B)+2AB):  |.| < 2^120       (int128)
// so no overflow is possible for those; the pole's rational x (a quotient of
// a square root of a degree-4 ratio) may grow beyond 127 bits, and every
// rational operation (Q128) therefore checks for overflow and declines
// (the caller then uses GMP, as before).  The canonical rational text
// (rational_text, i.e. mpq's get_str(10): "p/q" in lowest terms with q > 1,
// or "p"; "0" for zero) of V/W 2^e is written from the reduced fraction.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "alhazen/types.hpp"

namespace alhazen::paths {

__extension__ typedef __int128 i128;
__extension__ typedef unsigned __int128 u128;

/// The inputs of a query as V 2^e with |V| < 2^27 (see the header).
struct IntQuery {
    std::int64_t s[3], l[3], c[3], r;
    int e = 0;
};

/// Sets out to the integers of q; false when some input is not finite or the
/// ten values need 27 or more bits in one common unit 2^e.
inline bool int_query(const DoubleQuery& q, IntQuery& out) noexcept {
    const double v[10] = {q.s[0], q.s[1], q.s[2], q.l[0], q.l[1], q.l[2], q.center[0], q.center[1], q.center[2],
                          q.radius};
    std::uint64_t mant[10];
    int ex[10];
    bool neg[10];
    int lo = 1 << 20, hi = -(1 << 20);
    for (int k = 0; k < 10; ++k) {
        std::uint64_t bits;
        std::memcpy(&bits, &v[k], sizeof bits);
        const int be = static_cast<int>((bits >> 52) & 0x7ff);
        std::uint64_t m = bits & ((std::uint64_t(1) << 52) - 1);
        if (be == 0x7ff) return false;  // infinity or NaN
        int e = -1074;                  // |value| = m 2^e
        if (be != 0) {
            m |= std::uint64_t(1) << 52;
            e = be - 1075;
        }
        neg[k] = (bits >> 63) != 0;
        mant[k] = m;
        ex[k] = e;
        if (m == 0) continue;  // a zero fits every unit
        const int low = e + __builtin_ctzll(m), high = e + 63 - __builtin_clzll(m);  // lowest and highest set bit
        lo = low < lo ? low : lo;
        hi = high > hi ? high : hi;
    }
    if (hi < lo) lo = hi = 0;        // every input zero
    if (hi - lo > 25) return false;  // |V| < 2^(hi - lo + 1) <= 2^26 < 2^27
    out.e = lo;
    std::int64_t V[10];
    for (int k = 0; k < 10; ++k) {
        // V = m 2^(e - lo): exact (the bits below 2^lo are zero, the result is below 2^26).
        const int sh = ex[k] - lo;
        const std::uint64_t u = mant[k] == 0 ? 0 : sh >= 0 ? mant[k] << sh : mant[k] >> -sh;
        V[k] = neg[k] ? -static_cast<std::int64_t>(u) : static_cast<std::int64_t>(u);
    }
    for (int i = 0; i < 3; ++i) {
        out.s[i] = V[i];
        out.l[i] = V[3 + i];
        out.c[i] = V[6 + i];
    }
    out.r = V[9];
    return true;
}

/// The unsigned magnitude of a signed 128-bit value.
inline u128 mag(i128 v) noexcept { return v < 0 ? static_cast<u128>(-(v + 1)) + 1 : static_cast<u128>(v); }

inline int ctz128(u128 v) noexcept {
    const std::uint64_t low = static_cast<std::uint64_t>(v);
    return low ? __builtin_ctzll(low) : 64 + __builtin_ctzll(static_cast<std::uint64_t>(v >> 64));
}

/// Returns gcd(a, b) (binary gcd; gcd(0, b) = b).
inline u128 gcd128(u128 a, u128 b) noexcept {
    if (a == 0) return b;
    if (b == 0) return a;
    const int k = ctz128(a | b);
    a >>= ctz128(a);
    while (b != 0) {
        b >>= ctz128(b);
        if (a > b) {
            const u128 t = a;
            a = b;
            b = t;
        }
        b -= a;
    }
    return a << k;
}

/// Returns floor(sqrt(v)) exactly, for v < 2^124.
inline u128 isqrt128(u128 v) noexcept {
    u128 r = static_cast<u128>(std::sqrt(static_cast<long double>(v)));  // within a few units
    while (r > 0 && r * r > v) --r;
    while ((r + 1) * (r + 1) <= v) ++r;
    return r;
}

/// An exact rational n/d in lowest terms with d > 0, |n|, d < 2^126 (ok false
/// after an operation that would leave that range: the value is then lost).
struct Q128 {
    i128 n = 0, d = 1;
    bool ok = true;
};

/// Returns n/d reduced (d != 0); not ok when |n| or |d| >= 2^126.
inline Q128 q_make(i128 n, i128 d) noexcept {
    Q128 r;
    constexpr u128 lim = u128(1) << 126;
    if (d == 0 || mag(n) >= lim || mag(d) >= lim) {
        r.ok = false;
        return r;
    }
    if (d < 0) n = -n, d = -d;
    const u128 g = gcd128(mag(n), static_cast<u128>(d));
    r.n = n / static_cast<i128>(g);
    r.d = d / static_cast<i128>(g);
    return r;
}

/// a b, a + b (exact or not ok).
inline Q128 q_mul(const Q128& a, const Q128& b) noexcept {
    i128 n, d;
    if (!a.ok || !b.ok || __builtin_mul_overflow(a.n, b.n, &n) || __builtin_mul_overflow(a.d, b.d, &d)) {
        Q128 r;
        r.ok = false;
        return r;
    }
    return q_make(n, d);
}
inline Q128 q_add(const Q128& a, const Q128& b) noexcept {
    i128 x, y, n, d;
    if (!a.ok || !b.ok || __builtin_mul_overflow(a.n, b.d, &x) || __builtin_mul_overflow(b.n, a.d, &y) ||
        __builtin_add_overflow(x, y, &n) || __builtin_mul_overflow(a.d, b.d, &d)) {
        Q128 r;
        r.ok = false;
        return r;
    }
    return q_make(n, d);
}

/// Writes the decimal digits of v at p; returns the end.
inline char* write_u128(char* p, u128 v) noexcept {
    char t[40];
    int k = 0;
    while (v >> 64 != 0) {  // 128-bit divisions only above 2^64
        t[k++] = static_cast<char>('0' + static_cast<int>(v % 10));
        v /= 10;
    }
    std::uint64_t w = static_cast<std::uint64_t>(v);
    do {
        t[k++] = static_cast<char>('0' + static_cast<int>(w % 10));
        w /= 10;
    } while (w != 0);
    while (k > 0) *p++ = t[--k];
    return p;
}

/// Sets out to the canonical rational text of v 2^e (rational_text of the
/// same value: "p/q" in lowest terms, q > 1, or "p"); false when v is not ok
/// or the reduced numerator or denominator would need 127 bits or more.
inline bool q_text(const Q128& v, int e, std::string& out) noexcept {
    if (!v.ok) return false;
    u128 n = mag(v.n), d = static_cast<u128>(v.d);
    if (n == 0) {
        out = "0";
        return true;
    }
    // v is in lowest terms: 2^e only cancels powers of two against n or d.
    if (e > 0) {
        const int c = ctz128(d) < e ? ctz128(d) : e;
        d >>= c;
        e -= c;
        if (e >= 126 || (n >> (126 - e)) != 0) return false;
        n <<= e;
    } else if (e < 0) {
        const int c = ctz128(n) < -e ? ctz128(n) : -e;
        n >>= c;
        e += c;
        if (-e >= 126 || (d >> (126 + e)) != 0) return false;
        d <<= -e;
    }
    char buf[96];
    char* p = buf;
    if (v.n < 0) *p++ = '-';
    p = write_u128(p, n);
    if (d != 1) {
        *p++ = '/';
        p = write_u128(p, d);
    }
    out.assign(buf, static_cast<std::size_t>(p - buf));
    return true;
}

}  // namespace alhazen::paths
