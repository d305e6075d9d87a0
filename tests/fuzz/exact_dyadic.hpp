// Exact arithmetic on dyadic numbers D = (-1)^neg m 2^e (m < 2^128) for the oracles of the fuzz
// targets (fuzz_fast_certified_volume; docs/hardening.md, "Fuzzing"): the comparisons that GMP
// rationals or MPFR made, without allocation.  Checked against GMP rationals by
// tests/fuzz/test_exact_dyadic.cpp.
//
// Derivations (m, m' > 0; bitlen(m) = the number of bits of m, so 2^(bitlen-1) <= m < 2^bitlen):
//   - cmp: the signs (zero, either sign, is 0) decide unless they are equal and non-zero; then
//     |x| = m 2^e lies in [2^(t-1), 2^t) with t = bitlen(m) + e, so different t decide.  When
//     t = t' and e >= e', the shift d = e - e' = bitlen(m') - bitlen(m) is in [0, 127] and
//     bitlen(m << d) = bitlen(m'), so m << d is exact in 128 bits and |x| <=> |y| is
//     (m << d) <=> m'; symmetrically for e < e'.
//   - add: with e0 = min(e, e'), x + y = ((-1)^neg (m << (e - e0)) + (-1)^neg' (m' << (e' - e0)))
//     2^e0.  When both shifted magnitudes are below 2^127 (bitlen + shift <= 127) they are exact
//     in 128 bits and so is their sum (< 2^128) or difference; otherwise add returns false and
//     the caller must decide another way.  A zero operand returns the other exactly.
//   - of_double: a finite binary64 value is (-1)^sign (2^52 + frac) 2^(be - 1075) (be > 0) or
//     (-1)^sign frac 2^-1074 (be = 0), read from its bits (IEEE 754 binary64).
#pragma once

#include <cstdint>
#include <cstring>

#include "alhazen/types.hpp"

namespace alhazen_fuzz {

__extension__ typedef unsigned __int128 u128;

/// (-1)^neg m 2^e, exactly; m == 0 is zero (either sign).
struct Dyadic {
    bool neg = false;
    u128 m = 0;
    std::int64_t e = 0;
};

/// Returns the number of bits of m (0 for 0).
inline int bit_length(u128 m) {
    const auto hi = static_cast<unsigned long long>(m >> 64), lo = static_cast<unsigned long long>(m);
    return hi ? 128 - __builtin_clzll(hi) : lo ? 64 - __builtin_clzll(lo) : 0;
}

/// Returns the exact value of the finite double d.
inline Dyadic of_double(double d) {
    std::uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    const int be = static_cast<int>((bits >> 52) & 0x7ff);
    const std::uint64_t frac = bits & ((std::uint64_t(1) << 52) - 1);
    Dyadic x;
    x.neg = (bits >> 63) != 0;
    x.m = be ? (frac | (std::uint64_t(1) << 52)) : frac;
    x.e = be ? be - 1075 : -1074;
    return x;
}

/// Returns the exact value of a binary-form endpoint (form() != Endpoint::Form::text):
/// (-1)^negative() (mantissa_hi() 2^64 + mantissa_lo()) 2^exponent().
inline Dyadic of_endpoint(const alhazen::Endpoint& p) {
    Dyadic x;
    x.neg = p.negative();
    x.m = (static_cast<u128>(p.mantissa_hi()) << 64) | p.mantissa_lo();
    x.e = p.exponent();
    return x;
}

/// Returns the sign of a 2^ea - b 2^eb for a, b > 0.
inline int cmp_magnitude(u128 a, std::int64_t ea, u128 b, std::int64_t eb) {
    const std::int64_t ta = bit_length(a) + ea, tb = bit_length(b) + eb;
    if (ta != tb) return ta < tb ? -1 : 1;
    if (ea >= eb)
        a <<= static_cast<int>(ea - eb);  // ea - eb = bitlen(b) - bitlen(a) in [0, 127]
    else
        b <<= static_cast<int>(eb - ea);
    return a < b ? -1 : a > b ? 1 : 0;
}

/// Returns the sign of x - y (-1, 0 or 1).
inline int cmp(const Dyadic& x, const Dyadic& y) {
    const int sx = x.m == 0 ? 0 : x.neg ? -1 : 1, sy = y.m == 0 ? 0 : y.neg ? -1 : 1;
    if (sx != sy) return sx < sy ? -1 : 1;
    if (sx == 0) return 0;
    const int c = cmp_magnitude(x.m, x.e, y.m, y.e);
    return sx > 0 ? c : -c;
}

/// Sets out = x + y exactly and returns true when both operands align to the smaller exponent
/// below 2^127 (or one is zero); else returns false and leaves out unchanged.
inline bool add(const Dyadic& x, const Dyadic& y, Dyadic& out) {
    if (x.m == 0) {
        out = y;
        return true;
    }
    if (y.m == 0) {
        out = x;
        return true;
    }
    const std::int64_t e = x.e < y.e ? x.e : y.e, dx = x.e - e, dy = y.e - e;
    if (bit_length(x.m) + dx > 127 || bit_length(y.m) + dy > 127) return false;
    const u128 X = x.m << static_cast<int>(dx), Y = y.m << static_cast<int>(dy);
    if (x.neg == y.neg)
        out = Dyadic{x.neg, X + Y, e};
    else if (X >= Y)
        out = Dyadic{x.neg, X - Y, e};
    else
        out = Dyadic{y.neg, Y - X, e};
    return true;
}

}  // namespace alhazen_fuzz
