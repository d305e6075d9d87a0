// alhazen core — binary64 text and ordering (see number_text.hpp).
// %a form: a binary64 with biased exponent e and fraction f (52 bits) is
// 1.f * 2^(e-1023) when e > 0 (printed "0x1.<f>p<e-1023>"), 0.f * 2^-1022
// when e = 0 and f != 0 (printed "0x0.<f>p-1022"), and zero when both
// vanish; the 13 hex digits of f are printed without trailing zeros, and
// without the '.' when none remain.
// %Ra form of k 2^e: strip trailing zero bits of |k| (value unchanged); with
// P the exponent of the leading bit, the printed exponent is e4 = 4 floor(P/4),
// the leading digit floor(v / 2^e4) is in [1, 15], and the remaining bits
// follow as hex digits, the last one padded on the right (so it is nonzero).
// Shortest decimal (write_shortest_decimal), the text std::to_chars(p, q, d)
// writes, produced without it: the digits are Dragonbox's (Debian
// libdragonbox-dev, header only; Jeon, "Dragonbox: A New Floating-Point
// Binary-to-Decimal Conversion Algorithm", 2020, with its proof):
// jkj::dragonbox::to_decimal(d) = D 10^E, D of L digits without trailing
// zeros, the shortest decimal in d's rounding interval, the nearest to d
// among those, ties to even D -- the digits libstdc++'s Ryu computes (Ryu
// has the same specification: shortest, then nearest, ties to even).  The
// layout is libstdc++'s "plain" rule (floating_to_chars.cc,
// __floating_to_chars_shortest): fixed when -(L+3) <= E <= 5 (when L = 1:
// -(L+2) <= E <= 4), else scientific d[.ddd]e<sign><at least 2 digits>;
// fixed with E < 0 is the digits with the point inserted ("0.00ddd" below
// 1); fixed with E >= 0 is the exact integer value of d: when D 10^E < 2^53
// that is D followed by E zeros (D 10^E is then a binary64 value in d's
// rounding interval, so d itself), otherwise (rare: D 10^E >= 2^53 and
// E <= 5) std::to_chars writes it.  Zeros are "0" and "-0".  Checked against
// std::to_chars on random bit patterns and every decade boundary
// (tests/formats/test_records.cpp, shortest_decimal_matches_to_chars).
#include "core/number_text.hpp"

#include <dragonbox/dragonbox.h>

#include <charconv>
#include <cstring>
#if defined(__SSE2__) && defined(__x86_64__)
#include <emmintrin.h>
#endif

namespace alhazen::core {

namespace {

constexpr char hexdigits[] = "0123456789abcdef";
// The two hex digits of every byte, high digit first ("000102...ff").
constexpr struct HexPairs {
    char v[512];
    constexpr HexPairs() : v() {
        for (int b = 0; b < 256; ++b) {
            v[2 * b] = hexdigits[b >> 4];
            v[2 * b + 1] = hexdigits[b & 15];
        }
    }
} hex_pairs{};
// The two decimal digits of 0..99 ("000102...99").
constexpr struct DecPairs {
    char v[200];
    constexpr DecPairs() : v() {
        for (int b = 0; b < 100; ++b) {
            v[2 * b] = static_cast<char>('0' + b / 10);
            v[2 * b + 1] = static_cast<char>('0' + b % 10);
        }
    }
} dec_pairs{};

// The number of decimal digits of u >= 1: with b the bit length of u
// (2^(b-1) <= u < 2^b), u has t or t + 1 digits for t = floor(b log10 2),
// t + 1 exactly when u >= 10^t; floor(1233 b / 4096) = floor(b log10 2) for
// every b in [1, 64] (1233/4096 - log10 2 = -5.3e-6; checked b by b).
int decimal_length(std::uint64_t u) noexcept {
    static constexpr std::uint64_t pow10[20] = {1ull, 10ull, 100ull, 1000ull, 10000ull, 100000ull, 1000000ull,
                                                10000000ull, 100000000ull, 1000000000ull, 10000000000ull,
                                                100000000000ull, 1000000000000ull, 10000000000000ull,
                                                100000000000000ull, 1000000000000000ull, 10000000000000000ull,
                                                100000000000000000ull, 1000000000000000000ull,
                                                10000000000000000000ull};
    const int t = ((64 - __builtin_clzll(u)) * 1233) >> 12;
    return t + (t < 20 && u >= pow10[t]);
}

// Writes the n decimal digits of u (n = decimal_length(u)) at p, four then
// two per step from the right (two digits per table lookup); returns p + n.
char* write_digits(char* p, std::uint64_t u, int n) noexcept {
    char* q = p + n;
    while (u >= 10000) {
        const unsigned r = static_cast<unsigned>(u % 10000);
        u /= 10000;
        q -= 4;
        std::memcpy(q, dec_pairs.v + 2 * (r / 100), 2);
        std::memcpy(q + 2, dec_pairs.v + 2 * (r % 100), 2);
    }
    if (u >= 100) {
        q -= 2;
        std::memcpy(q, dec_pairs.v + 2 * (u % 100), 2);
        u /= 100;
    }
    if (u >= 10) {
        q -= 2;
        std::memcpy(q, dec_pairs.v + 2 * u, 2);
    } else {
        *--q = static_cast<char>('0' + u);
    }
    return p + n;
}

char* put(char* p, const char* s) noexcept {
    while (*s) *p++ = *s++;
    return p;
}

std::uint64_t bits_of(double d) noexcept {
    std::uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    return bits;
}

// Writes the text of a non-finite value (biased exponent 0x7FF) of bits `bits`.
char* write_nonfinite(char* p, std::uint64_t bits) noexcept {
    if ((bits & ((std::uint64_t{1} << 52) - 1)) != 0) return put(p, "NaN");
    return put(p, (bits >> 63) ? "-Infinity" : "Infinity");
}


// Writes the 16 hex digits of w at p, most significant first.  SSE2 (every
// x86-64): the bytes of the byte-reversed word split into high and low
// nibbles, interleaved (high first), and mapped to '0'-'9', 'a'-'f' by
// adding '0' and, where the nibble exceeds 9, 'a' - '0' - 10; elsewhere two
// digits per table lookup.
inline void hex16(char* p, std::uint64_t w) noexcept {
#if defined(__SSE2__) && defined(__x86_64__)
    const __m128i x = _mm_cvtsi64_si128(static_cast<long long>(__builtin_bswap64(w)));
    const __m128i m = _mm_set1_epi8(0x0f);
    const __m128i n = _mm_unpacklo_epi8(_mm_and_si128(_mm_srli_epi16(x, 4), m), _mm_and_si128(x, m));
    const __m128i letters = _mm_and_si128(_mm_cmpgt_epi8(n, _mm_set1_epi8(9)), _mm_set1_epi8('a' - '0' - 10));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(p), _mm_add_epi8(_mm_add_epi8(n, _mm_set1_epi8('0')), letters));
#else
    for (int k = 7; k >= 0; --k) {
        std::memcpy(p + 2 * k, &hex_pairs.v[2 * (w & 255)], 2);
        w >>= 8;
    }
#endif
}

int bit_length(u128 v) {
    const unsigned long long hi = static_cast<unsigned long long>(v >> 64), lo = static_cast<unsigned long long>(v);
    if (hi) return 128 - __builtin_clzll(hi);
    if (lo) return 64 - __builtin_clzll(lo);
    return 0;
}

int floor_div4(int p) { return p >= 0 ? p / 4 : -((-p + 3) / 4); }

}  // namespace

std::int64_t binary64_ordinal(double d) noexcept {
    const std::uint64_t b = bits_of(d);
    const auto mag = static_cast<std::int64_t>(b & 0x7fffffffffffffffull);
    return (b >> 63) ? -mag : mag;
}

std::int64_t binary64_order(double d) noexcept {
    return binary64_ordinal(d) - static_cast<std::int64_t>(bits_of(d) >> 63);
}

std::uint64_t ulp_distance(double a, double b) noexcept {
    const std::uint64_t ea = (bits_of(a) >> 52) & 0x7FF, eb = (bits_of(b) >> 52) & 0x7FF;
    if (ea == 0x7FF || eb == 0x7FF) return UINT64_MAX;
    const i128 d = static_cast<i128>(binary64_ordinal(a)) - static_cast<i128>(binary64_ordinal(b));
    return static_cast<std::uint64_t>(d < 0 ? -d : d);
}

char* write_hex_double(char* p, double d) noexcept {
    const std::uint64_t bits = bits_of(d);
    const int e = static_cast<int>((bits >> 52) & 0x7FF);
    if (e == 0x7FF) return write_nonfinite(p, bits);
    if (bits >> 63) *p++ = '-';
    std::uint64_t f = bits & ((std::uint64_t{1} << 52) - 1);
    *p++ = '0';
    *p++ = 'x';
    if (e == 0 && f == 0) return put(p, "0p+0");
    const char lead = e == 0 ? '0' : '1';
    if (f != 0) {
        // The lead digit, '.' and the 13 digits of f without its trailing
        // zeros: the 16 digits of f (three leading zeros) written from p - 1,
        // over the 'x', the lead digit's and the '.''s places, which are then
        // written again (p - 1 + 16 stays within max_double_text of the start).
        const int digits = 13 - __builtin_ctzll(f) / 4;
        hex16(p - 1, f);
        p[-1] = 'x';
        p[0] = lead;
        p[1] = '.';
        p += 2 + digits;
    } else {
        *p++ = lead;
    }
    const int x = e == 0 ? -1022 : e - 1023;
    *p++ = 'p';
    *p++ = x < 0 ? '-' : '+';
    return std::to_chars(p, p + 8, x < 0 ? -x : x).ptr;
}

std::string hex_double(double d) {
    char buf[max_double_text];
    return std::string(buf, write_hex_double(buf, d));
}

char* write_shortest_decimal(char* p, double d) noexcept {
    const std::uint64_t bits = bits_of(d);
    if (((bits >> 52) & 0x7FF) == 0x7FF) return write_nonfinite(p, bits);
    if (bits >> 63) *p++ = '-';
    if ((bits << 1) == 0) {
        *p = '0';
        return p + 1;
    }
    const auto v = jkj::dragonbox::to_decimal(d, jkj::dragonbox::policy::sign::ignore);
    const std::uint64_t D = v.significand;
    const int E = v.exponent;
    const int L = decimal_length(D);
    const bool fixed = L == 1 ? (E >= -3 && E <= 4) : (E >= -(L + 3) && E <= 5);
    if (!fixed) {
        // d[.ddd]e<sign>XX: the digits written one place right, the first moved left over the point.
        char* const e = write_digits(p + 1, D, L);
        p[0] = p[1];
        if (L > 1) p[1] = '.';
        char* q = L > 1 ? e : p + 1;
        const int x = E + L - 1;
        *q++ = 'e';
        *q++ = x < 0 ? '-' : '+';
        const unsigned a = static_cast<unsigned>(x < 0 ? -x : x);
        if (a >= 100) {
            *q++ = static_cast<char>('0' + a / 100);
            std::memcpy(q, dec_pairs.v + 2 * (a % 100), 2);
        } else {
            std::memcpy(q, dec_pairs.v + 2 * a, 2);
        }
        return q + 2;
    }
    if (E >= 0) {
        u128 m = D;
        for (int k = 0; k < E; ++k) m *= 10;  // < 10^17 10^5 < 2^128
        if (m >= (u128{1} << 53)) {
            if (bits >> 63) --p;
            return std::to_chars(p, p + max_double_text, d).ptr;  // the exact integer, past 2^53
        }
        char* q = write_digits(p, D, L);
        std::memset(q, '0', static_cast<std::size_t>(E));
        return q + E;
    }
    if (L <= -E) {
        // Below one: "0." then -E - L zeros, then the digits.
        p[0] = '0';
        p[1] = '.';
        const int zeros = -E - L;  // <= 3 (fixed needs E >= -(L + 3))
        for (int k = 0; k < zeros; ++k) p[2 + k] = '0';
        return write_digits(p + 2 + zeros, D, L);
    }
    // The point after the first L + E digits: written one place right, the
    // integer digits moved left over the point.
    const int whole = L + E;
    char* const e = write_digits(p + 1, D, L);
    std::memmove(p, p + 1, static_cast<std::size_t>(whole));
    p[whole] = '.';
    return e;
}

std::string shortest_decimal(double d) {
    char buf[max_double_text];
    return std::string(buf, write_shortest_decimal(buf, d));
}


char* write_hex_dyadic(char* p, bool neg, u128 u, int e) noexcept {
    if (u == 0) {
        std::memcpy(p, "0x0p+0", 6);
        return p + 6;
    }
    if (neg) *p++ = '-';
    const unsigned long long lo64 = static_cast<unsigned long long>(u);
    const int tz = lo64 ? __builtin_ctzll(lo64) : 64 + __builtin_ctzll(static_cast<unsigned long long>(u >> 64));
    u >>= tz;
    e += tz;
    const int nb = bit_length(u);
    const int P = nb - 1 + e;
    const int e4 = 4 * floor_div4(P);
    const int f = e4 - e;  // number of fraction bits, f <= nb - 1
    *p++ = '0';
    *p++ = 'x';
    if (f <= 0) {
        *p++ = hexdigits[static_cast<unsigned>(u << (-f))];
    } else {
        // Digits of V = u 2^pad (lead digit then nd fraction digits; V may
        // need 131 bits): the words lo, hi, top of V written right-aligned
        // into tmp sixteen digits at a time (hex16), the last `total` kept.
        const int nd = (f + 3) / 4, pad = 4 * nd - f;
        const unsigned long long lo = static_cast<unsigned long long>(u << pad);
        const unsigned long long hi = static_cast<unsigned long long>((u << pad) >> 64);
        const unsigned long long top = pad ? static_cast<unsigned long long>(u >> (128 - pad)) : 0;
        const int total = nd + 1;
        char digits[40];
        char* q = digits + sizeof digits - 16;
        hex16(q, lo);
        if (total > 16) hex16(q -= 16, hi);
        if (total > 32) *--q = hexdigits[top & 15];
        const char* tmp = digits + sizeof digits - total;
        *p++ = tmp[0];
        *p++ = '.';
        std::memcpy(p, tmp + 1, static_cast<std::size_t>(total - 1));
        p += total - 1;
    }
    *p++ = 'p';
    *p++ = e4 < 0 ? '-' : '+';
    unsigned ex = static_cast<unsigned>(e4 < 0 ? -e4 : e4);
    char tmp[12];
    int t = 0;
    do {
        tmp[t++] = static_cast<char>('0' + ex % 10);
        ex /= 10;
    } while (ex);
    while (t) *p++ = tmp[--t];
    return p;
}

std::string hex_dyadic(i128 k, int e) {
    char buf[max_dyadic_text];
    u128 u = k < 0 ? static_cast<u128>(-(k + 1)) + 1 : static_cast<u128>(k);  // |k| without overflow
    return std::string(buf, write_hex_dyadic(buf, k < 0, u, e));
}

namespace {

// A non-negative integer in base 10^9 limbs (least significant first), big
// enough for m 2^e with m < 2^128, 0 <= e <= max_dyadic_exponent (< 10^432).
struct Decimal {
    std::uint32_t limb[48];
    int n = 0;
    explicit Decimal(u128 v) {
        do {
            limb[n++] = static_cast<std::uint32_t>(v % 1000000000u);
            v /= 1000000000u;
        } while (v);
    }
    void shift(int e) {  // *= 2^e
        while (e > 0) {
            const int s = e < 29 ? e : 29;
            std::uint64_t carry = 0;
            for (int i = 0; i < n; ++i) {
                const std::uint64_t t = (static_cast<std::uint64_t>(limb[i]) << s) + carry;
                limb[i] = static_cast<std::uint32_t>(t % 1000000000u);
                carry = t / 1000000000u;
            }
            while (carry) {
                limb[n++] = static_cast<std::uint32_t>(carry % 1000000000u);
                carry /= 1000000000u;
            }
            e -= s;
        }
    }
    char* write(char* p) const {
        p = std::to_chars(p, p + 10, limb[n - 1]).ptr;
        for (int i = n - 2; i >= 0; --i) {
            std::uint32_t v = limb[i];
            for (int k = 8; k >= 0; --k) {
                p[k] = static_cast<char>('0' + v % 10);
                v /= 10;
            }
            p += 9;
        }
        return p;
    }
};

}  // namespace

char* write_dyadic_rational(char* p, bool neg, u128 m, int e) noexcept {
    if (m == 0) {
        *p++ = '0';
        return p;
    }
    if (neg) *p++ = '-';
    while (e < 0 && (m & 1) == 0) {
        m >>= 1;
        ++e;
    }
    if (e >= 0) {
        if (e == 0 || bit_length(m) + e <= 128) {
            Decimal d(m << e);
            return d.write(p);
        }
        Decimal d(m);
        d.shift(e);
        return d.write(p);
    }
    p = Decimal(m).write(p);
    *p++ = '/';
    if (e >= -127) return Decimal(static_cast<u128>(1) << -e).write(p);
    Decimal q(static_cast<u128>(1) << 127);
    q.shift(-e - 127);
    return q.write(p);
}

Endpoint double_endpoint(double d) noexcept {
    std::uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    const int be = static_cast<int>((bits >> 52) & 0x7FF);
    std::uint64_t m = bits & ((std::uint64_t(1) << 52) - 1);
    int e = -1074;
    if (be != 0) {
        m |= std::uint64_t(1) << 52;
        e = be - 1075;
    }
    return Endpoint::dyadic(Endpoint::Form::dyadic_rational, m != 0 && (bits >> 63) != 0, 0, m, e);
}

}  // namespace alhazen::core
